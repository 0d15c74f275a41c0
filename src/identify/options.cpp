// The rules of identify's options (Validate of each options struct) and the loss names.
#include <cmath>
#include <string>

#include "format_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/identify/identify.hpp"

namespace pbtune {

using detail::Num;

const char* ToString(Loss loss) { return NameIn(kLossNames, loss); }
bool ParseLoss(const std::string& name, Loss& loss) { return ValueIn(kLossNames, name, loss); }

namespace {

[[noreturn]] void Fail(const std::string& key, const std::string& message) {
  throw InvalidParameter(key, -1, message);
}

// Runs a section's Validate with its key below `section`.
template <typename Options>
void ValidateSection(const Options& o, const std::string& section) {
  try {
    o.Validate();
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(section + "." + e.key(), e.index(), e.what());
  }
}

}  // namespace

void InverseDynamicsOptions::Validate() const {
  if (!(cutoff >= 0.0) || !std::isfinite(cutoff))
    Fail("cutoff", "cutoff must be positive (Hz), or 0 for sample rate / 100; got " + Num(cutoff));
  if (order < 1 || order > 16)
    Fail("order", "order must be in 1..16, got " + std::to_string(order));
  if (decimation < 0)
    Fail("decimation",
         "decimation must be >= 1 (0 = automatic), got " + std::to_string(decimation));
  if (std::isnan(min_speed) || std::isinf(min_speed))
    Fail("min_speed", "min_speed must be a finite number (< 0 = automatic)");
  if (std::isnan(sliding_margin) || std::isinf(sliding_margin))
    Fail("sliding_margin", "sliding_margin must be a finite number (s; < 0 = one cut-off period)");
  if (!(loss_scale > 0.0) || !std::isfinite(loss_scale))
    Fail("loss_scale", "loss_scale must be positive, got " + Num(loss_scale));
}

void OutputErrorOptions::Validate() const {
  if (!(segment_duration > 0.0) || !std::isfinite(segment_duration))
    Fail("segment_duration", "segment_duration must be positive (s), got " + Num(segment_duration));
  if (!(smoothing_velocity > 0.0) || !std::isfinite(smoothing_velocity)) {
    Fail("smoothing_velocity",
         "smoothing_velocity must be positive (rad/s or m/s), got " + Num(smoothing_velocity));
  }
  if (substeps < 0)
    Fail("substeps", "substeps must be >= 0 (0 = automatic), got " + std::to_string(substeps));
}

void IdentifiabilityOptions::Validate() const {
  if (!(max_condition > 1.0))
    Fail("max_condition", "max_condition must be > 1, got " + Num(max_condition));
  if (!(max_relative_std > 0.0))
    Fail("max_relative_std", "max_relative_std must be positive, got " + Num(max_relative_std));
}

void IdentifyConfig::Validate() const {
  ValidateSection(inverse_dynamics, "inverse_dynamics");
  ValidateSection(output_error, "output_error");
  ValidateSection(identifiability, "identifiability");
  ValidateSection(solver, "solver");
  if (free.empty()) Fail("free", "no free parameters");
  for (const FreeParameter& f : free) {
    const std::string key = "free." + plant.ParameterName(f.id);
    if (!(f.lower < f.upper)) Fail(key, "bounds must satisfy lower < upper");
    if (!(f.initial >= f.lower && f.initial <= f.upper)) {
      Fail(key, "initial value " + std::to_string(f.initial) + " " + plant.ParameterUnit(f.id) +
                    " lies outside the bounds");
    }
  }
  if (max_iterations < 1)
    Fail("max_iterations", "max_iterations must be >= 1, got " + std::to_string(max_iterations));
  if (!(input_delay >= 0.0) || !std::isfinite(input_delay))
    Fail("input_delay", "input_delay must be >= 0 (s)");
  if (input_delay_free) {
    if (!(input_delay_lower >= 0.0 && input_delay_lower < input_delay_upper) ||
        !std::isfinite(input_delay_upper))
      Fail("input_delay", "input_delay bounds must satisfy 0 <= lower < upper (s)");
    if (!(input_delay >= input_delay_lower && input_delay <= input_delay_upper))
      Fail("input_delay", "input_delay initial value lies outside its bounds (s)");
  }
  if (!(max_steps > 0.0)) Fail("max_steps", "max_steps must be positive, got " + Num(max_steps));
}

}  // namespace pbtune
