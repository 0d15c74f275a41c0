// verify's loop_stability, shared with the tuner's constraint of the same name (tune/tuner.hpp):
// the closed loop linearised at xi* = (q*, 0, x_c = 0) of the target q_a*, sampled with the
// zero-order hold or continuous (linearise.hpp for the parts). The plant's part depends on the
// controller only through Controller::gravity_compensation (the input it holds, u*), so a
// search that tries many gains linearises it once per target (LoopPlantAt) and pairs it with
// each controller (LoopMatrix, LoopGrowth).
#pragma once

#include <Eigen/Core>

#include "pbtune/control/controller.hpp"
#include "pbtune/model/plant.hpp"
#include "pbtune/sim/linearise.hpp"

namespace pbtune {

// A mode closer than this to the stability boundary is marginal, not stable: the controller's
// Jacobians err by about 1e-10 (linearise.hpp). Sampled: 1 - spectral radius > kLoopMarginal
// (dimensionless); continuous: -max Re(eigenvalue) > kLoopMarginal (1/s).
constexpr double kLoopMarginal = 1e-10;

// The plant at q* = plant.Equilibrium(qa_star) with the input held at the u* that `controller`
// adds there (CompensationAt), discretised exactly with the zero-order hold over `period` s
// when `sampled` (DiscretiseZoh), else continuous.
StateSpace LoopPlantAt(const Plant& plant, const Controller& controller, const Vec& qa_star,
                       bool sampled, double period);

// The closed-loop matrix of `loop_plant` (LoopPlantAt) under `controller` linearised at (0, 0),
// sampled over `period` s or continuous as the plant part (ClosedLoopMatrix).
Eigen::MatrixXd LoopMatrix(const StateSpace& loop_plant, const Controller& controller, bool sampled,
                           double period);

// The spectral radius of L (sampled; 1) or the largest real part of its eigenvalues
// (continuous; 1/s): the loop is stable when it is below 1 (sampled) or 0 (continuous) by more
// than kLoopMarginal. +inf when L is not finite.
double LoopGrowth(const Eigen::MatrixXd& L, bool sampled);

}  // namespace pbtune
