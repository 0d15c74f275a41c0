#include "pbtune/sim/loop_stability.hpp"

#include <Eigen/Eigenvalues>
#include <limits>

#include "pbtune/control/compensation.hpp"

namespace pbtune {

StateSpace LoopPlantAt(const Plant& plant, const Controller& controller, const Vec& qa_star,
                       bool sampled, double period) {
  const StateSpace p =
      LinearisePlant(plant, plant.Equilibrium(qa_star), CompensationAt(controller, plant, qa_star));
  return sampled ? DiscretiseZoh(p, period) : p;  // exact; the simulator's RK4 approximates it
}

Eigen::MatrixXd LoopMatrix(const StateSpace& loop_plant, const Controller& controller, bool sampled,
                           double period) {
  return ClosedLoopMatrix(loop_plant, LineariseController(controller, sampled, period));
}

double LoopGrowth(const Eigen::MatrixXd& L, bool sampled) {
  if (!L.allFinite()) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(L).eigenvalues();
  return sampled ? ev.cwiseAbs().maxCoeff() : ev.real().maxCoeff();
}

}  // namespace pbtune
