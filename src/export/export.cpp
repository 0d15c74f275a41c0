#include "pbtune/export/export.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "export_text.hpp"
#include "format_internal.hpp"
#include "pbtune/control/compensation.hpp"
#include "pbtune/error.hpp"

namespace pbtune {

using namespace export_detail;
using detail::Exact;

std::string IdentifierFromStem(const std::string& stem) {
  std::string s = stem;
  for (char& ch : s) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) ch = '_';
  }
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) s = "pbtune_" + s;
  return s;
}

void DiscreteLaw::ComputeDecay() {
  const int mm = m();
  decay.assign(mm, 1.0);
  for (int i = 0; i < mm; ++i) {
    // The expressions of Controller::Advance, so that the factors agree to the bit.
    switch (family) {
      case ControllerType::kLag: decay[i] = std::exp(-R_c[i] * K_I[i] * dt); break;
      case ControllerType::kSaturatedLag: {
        const double b = beta_2[i];
        decay[i] = std::exp(-R_c[i] * K_I[i] * alpha_2[i] * b * dt);
        break;
      }
      case ControllerType::kPid: decay[i] = std::exp(-derivative_cutoff[i] * dt); break;
    }
  }
  // The back-calculation divisor G_I T_t, the product the controller's gain 1 / (G_I T_t) divides
  // by; +inf where G_I = 0 (no integral action to unwind), so that the C's 1 / back_divisor is
  // the controller's 0 there.
  back_divisor.clear();
  if (family == ControllerType::kPid && anti_windup == AntiWindup::kBackCalculation) {
    for (int i = 0; i < mm; ++i) {
      back_divisor.push_back(G_I[i] > 0.0 ? G_I[i] * tracking_time[i] : HUGE_VAL);
    }
  }
}

void DiscreteLaw::Validate() const {
  const int mm = m();
  if (mm < 1) throw InvalidParameter("joints", -1, "the law has no joints");
  if (!(sample_rate > 0.0) || !std::isfinite(sample_rate)) {
    throw InvalidParameter("sample_rate", -1, "sample_rate must be a positive number of Hz");
  }
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InvalidParameter("dt", -1, "dt must be positive (s)");
  if (rk4_substeps < 1) throw InvalidParameter("rk4_substeps", -1, "rk4_substeps must be >= 1");
  for (const Field& f : Fields(*this)) {
    if (static_cast<int>(f.values->size()) != mm) {
      throw InvalidParameter(f.name, -1,
                             f.name + " has " + std::to_string(f.values->size()) +
                                 " entries; the law has " + std::to_string(mm) + " joints");
    }
  }
  for (int i = 0; i < mm; ++i) {
    RequireIdentifier(joints[i], "joint name");
    if (!(limit[i] > 0.0)) {
      throw InvalidParameter("limit", i, "limit of " + joints[i] + " must be positive");
    }
    if (!(resolution[i] >= 0.0) || !std::isfinite(resolution[i])) {
      throw InvalidParameter("resolution", i, "resolution of " + joints[i] + " must be >= 0");
    }
    if (gravity_compensation && !std::isfinite(u_star[i])) {
      throw InvalidParameter("u_star", i, "u_star of " + joints[i] + " must be finite");
    }
  }
}

DiscreteLaw MakeDiscreteLaw(const Controller& c, const Plant& plant, const SimOptions& options,
                            const ExportProvenance& provenance, const Vec& qa_star) {
  if (options.mode != SimMode::kSampled) {
    throw InputError(provenance.source +
                     ": simulation.mode: continuous; an export needs the sampled law "
                     "(mode: sampled and its sample_rate in Hz)");
  }
  options.Validate();
  c.Validate();
  if (c.m() != plant.m()) {
    throw InvalidParameter("controller", -1,
                           "the controller has " + std::to_string(c.m()) +
                               " joints; the plant has " + std::to_string(plant.m()) + " inputs");
  }
  DiscreteLaw law;
  law.family = c.type;
  law.anti_windup = c.type == ControllerType::kPid ? c.anti_windup : AntiWindup::kNone;
  for (int i = 0; i < plant.m(); ++i) law.joints.push_back(plant.coordinates[plant.l() + i]);
  law.position_unit = plant.PositionUnit();
  law.force_unit = plant.ForceUnit();
  law.sample_rate = options.sample_rate;
  // The period ClosedLoop::Run advances the controller by: h * per_sample, h = Step().
  law.dt = options.Step() * static_cast<double>(options.substeps);
  if (c.type == ControllerType::kPid) {
    law.G_P = ToStd(c.G_P);
    law.G_D = ToStd(c.G_D);
    law.G_I = ToStd(c.G_I);
    law.derivative_cutoff = ToStd(c.derivative_cutoff);
    law.tracking_time = ToStd(c.tracking_time);
    law.law_limit = ToStd(c.limit);
  } else {
    law.K_P = ToStd(c.lag.K_P);
    law.K_I = ToStd(c.lag.K_I);
    law.R_c = ToStd(c.lag.R_c);
    if (c.type == ControllerType::kSaturatedLag) {
      law.alpha_1 = ToStd(c.alpha_1);
      law.alpha_2 = ToStd(c.alpha_2);
      law.beta_1 = ToStd(c.beta_1);
      law.beta_2 = ToStd(c.beta_2);
    }
  }
  if (c.gravity_compensation) {
    if (qa_star.size() != plant.m()) {
      throw InputError(provenance.source +
                       ": target: missing; a controller with gravity_compensation needs the target "
                       "q_a* (" +
                       std::to_string(plant.m()) + " entries) its u* is exported for");
    }
    law.gravity_compensation = true;
    law.target = ToStd(qa_star);
    law.u_star = ToStd(CompensationAt(c, plant, qa_star));
  }
  law.limit = ToStd(plant.actuator.limit);
  law.resolution.assign(plant.m(), 0.0);
  if (options.quantise) {
    for (int i = 0; i < plant.m(); ++i) law.resolution[i] = plant.encoder.resolution[plant.l() + i];
  }
  for (const std::string& joint : law.joints) {
    if (!IsIdentifier(joint)) {
      throw InputError(provenance.plant + ": coordinates: joint name '" + joint +
                       "' is not an identifier (letters, digits and '_'); an export writes it "
                       "into ros2 parameter names and C and MATLAB code");
    }
  }
  law.provenance = provenance;
  law.ComputeDecay();
  law.Validate();
  return law;
}

}  // namespace pbtune
