// The Ceres options every identify solve shares (identify layer internal): the stopping rules of
// SolverOptions, one thread (Ceres' threaded Schur elimination sums in a varying order, and the
// estimates must not change from run to run) and no logging.
#pragma once

#include <ceres/ceres.h>

#include "pbtune/identify/identify.hpp"

namespace pbtune::detail {

inline void ApplySolverOptions(const SolverOptions& solver, ceres::Solver::Options& o) {
  o.function_tolerance = solver.function_tolerance;
  o.parameter_tolerance = solver.parameter_tolerance;
  o.gradient_tolerance = solver.gradient_tolerance;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
}

}  // namespace pbtune::detail
