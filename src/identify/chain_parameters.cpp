// A chain link's inertial parameters: the rule of a physical body (chain_parameters.hpp).
#include "pbtune/identify/chain_parameters.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "pbtune/error.hpp"

namespace pbtune {
namespace {

std::string Num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

}  // namespace

std::string InertialProblem(double mass, const Eigen::Matrix3d& inertia) {
  if (!(mass > 0.0) || !std::isfinite(mass)) return "mass " + Num(mass) + " kg is not > 0";
  if (!inertia.allFinite()) return "the inertia tensor is not finite";
  const double scale = std::max(1e-300, inertia.cwiseAbs().maxCoeff());
  if ((inertia - inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    return "the inertia tensor is not symmetric";
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
  const double tol = 1e-12 * std::max(1e-300, e.cwiseAbs().maxCoeff());
  if (!(e[0] > tol) || e[2] > e[0] + e[1] + tol) {
    return "the inertia tensor's principal moments (" + Num(e[0]) + ", " + Num(e[1]) + ", " +
           Num(e[2]) +
           " kg m^2) are not a body's (each must be > 0 and at most the sum of the other two)";
  }
  return "";
}

void CheckLinkInertials(const Plant& plant, const std::vector<ParameterId>& free) {
  if (plant.params.family != PlantFamily::kChain) return;
  const ChainPlantParams<double>& c = plant.params.chain;
  for (int j = 0; j < c.joints(); ++j) {
    bool fitted = false;
    for (const ParameterId& id : free)
      fitted = fitted || (IsLinkInertial(id.kind) && id.coordinate == c.LinkIndex(j));
    if (!fitted) continue;
    const ChainBody<double> b = OwnBody(c, j);
    const std::string problem = InertialProblem(b.mass, b.inertia);
    if (!problem.empty()) {
      throw NumericalError("identify: the estimates make link '" + b.joint + "' (" +
                           plant.coordinates[c.LinkIndex(j)] + ".link_*) no physical body: " +
                           problem + " (bound the free link parameters, or free fewer of them)");
    }
  }
}

}  // namespace pbtune
