// The closed-loop cost of a controller under a tune spec: every scenario on every plant variant,
//   cost = sum_s w_s sum_v w_v sum_m w_m metric_m(s, v) / scale_m,
// evaluated in parallel threads (one simulation per task, results summed in a fixed order, so
// that the number of threads never changes the result).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "pbtune/control/controller.hpp"
#include "pbtune/tune/tune_spec.hpp"

namespace pbtune {

struct ScenarioCost {
  std::string scenario, variant;
  double weight{1.0};                         // w_s w_v
  std::array<double, kCostMetrics> values{};  // metric values in their units
  std::array<double, kCostMetrics> terms{};   // w_m value / scale
  double total{0.0};                          // weight * sum of terms
};

struct Evaluation {
  bool ok{true};        // false when a simulation diverged
  std::string message;  // the divergence
  double cost{0.0};
  std::vector<ScenarioCost> parts;  // scenario-major, variants inner
  // max over variants of metric / bound - 1 per requirement (<= 0 holds)
  std::vector<double> requirement_values;
};

class Evaluator {
 public:
  Evaluator(const TuneSpec& spec, int threads);
  ~Evaluator();
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

  // The controller must have the plant's number of joints.
  Evaluation Evaluate(const Controller& controller);
  int Simulations() const;  // per evaluation

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pbtune
