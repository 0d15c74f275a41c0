#include "pbtune/model/equilibrium.hpp"

#include <string>

#include "pbtune/error.hpp"

namespace pbtune {

Vec EquilibriumFromLinks(const Plant& plant, const Vec& q_link) {
  const int n = plant.n(), m = plant.m();
  if (q_link.size() != m) {
    throw InvalidParameter("target", -1,
                           "the link target has " + std::to_string(q_link.size()) +
                               " entries; the plant has " + std::to_string(m) + " joints");
  }
  Vec q(n);
  if (plant.params.family != PlantFamily::kChain) {
    // The 2DSFJ's springs are unloaded at rest (no gravity), the single axis has no link.
    q.head(plant.l()) = q_link.head(plant.l());
    q.tail(m) = q_link;
    return q;
  }
  const ChainPlantParams<double>& c = plant.params.chain;
  double g[kMaxChainDof];
  GravityInto(c.chain, q_link.data(), g);
  for (int j = 0; j < c.joints(); ++j) {
    q[c.LinkIndex(j)] = q_link[j];
    if (c.drives[j].flexible) q[c.ActuatedIndex(j)] = q_link[j] + g[j] / c.drives[j].stiffness;
  }
  return q;
}

Vec StaticInput(const Plant& plant, const Vec& q_star) {
  return PotentialGradient(plant.params, q_star).tail(plant.m());
}

}  // namespace pbtune
