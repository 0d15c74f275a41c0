#include "pbtune/control/compensation.hpp"

#include <cmath>
#include <string>

#include "format_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/model/equilibrium.hpp"

namespace pbtune {

void RequireAssignable(const Plant& plant, const Vec& q_star) {
  const int n = plant.n(), l = plant.l();
  if (q_star.size() != n) {
    throw InvalidParameter("target", -1,
                           "q* has " + std::to_string(q_star.size()) + " entries; the plant has " +
                               std::to_string(n) + " coordinates");
  }
  const Vec grad = PotentialGradient(plant.params, q_star);
  std::string off;
  int first = -1;
  for (int i = 0; i < l; ++i) {
    if (!(std::abs(grad[i]) <= 1e-9)) {
      if (first < 0) first = i;
      off += (off.empty() ? "" : ", ") + plant.coordinates[i] +
             " (dV/dq = " + detail::Num(grad[i]) + " " + plant.ForceUnit() + ")";
    }
  }
  if (first >= 0) {
    throw InvalidParameter("target", first,
                           "the target is not an assignable equilibrium (5): no input holds " +
                               off + " at rest; grad_{q_u} V(q*) must be 0");
  }
}

Vec CompensationAt(const Controller& controller, const Plant& plant, const Vec& qa_star) {
  if (!controller.gravity_compensation) return Vec::Zero(plant.m());
  const Vec q_star = plant.Equilibrium(qa_star);
  RequireAssignable(plant, q_star);
  return StaticInput(plant, q_star);
}

}  // namespace pbtune
