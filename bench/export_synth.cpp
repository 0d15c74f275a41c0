// Writes synthetic 6-joint exports for bench/export_bench.cpp: no 6-DoF plant exists in pbtune
// yet, so the coefficients are made up (of the sizes of the 2DSFJ's tuned designs), one law per
// family, at 1 kHz. Usage: pbtune_export_synth OUTDIR
#include <fstream>
#include <iostream>
#include <string>

#include "pbtune/export/export.hpp"

namespace {

pbtune::DiscreteLaw Synthetic(pbtune::ControllerType family, pbtune::AntiWindup aw) {
  pbtune::DiscreteLaw law;
  law.family = family;
  law.anti_windup = aw;
  law.sample_rate = 1000.0;
  law.dt = 1e-3;
  law.provenance.source = "synthetic 6-joint coefficients (bench/export_synth.cpp)";
  law.provenance.source_sha256 = "none";
  for (int i = 0; i < 6; ++i) {
    const double s = 1.0 + 0.1 * i;
    law.joints.push_back("joint" + std::to_string(i + 1));
    law.K_P.push_back(0.9 * s);
    law.K_I.push_back(0.05 * s);
    law.R_c.push_back(60.0 / s);
    law.alpha_1.push_back(0.5);
    law.alpha_2.push_back(0.1);
    law.beta_1.push_back(2.5 * s);
    law.beta_2.push_back(0.5 * s);
    law.G_P.push_back(4.0 * s);
    law.G_D.push_back(0.5 * s);
    law.G_I.push_back(4.5 * s);
    law.derivative_cutoff.push_back(400.0);
    law.tracking_time.push_back(0.3);
    law.law_limit.push_back(0.5);
    law.limit.push_back(0.5);
    law.resolution.push_back(2.0 * 3.141592653589793 / 4096.0);
  }
  law.ComputeDecay();
  return law;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: pbtune_export_synth OUTDIR\n";
    return 2;
  }
  using pbtune::AntiWindup;
  using pbtune::ControllerType;
  const std::pair<const char*, pbtune::DiscreteLaw> laws[] = {
      {"synth6_lag", Synthetic(ControllerType::kLag, AntiWindup::kNone)},
      {"synth6_satlag", Synthetic(ControllerType::kSaturatedLag, AntiWindup::kNone)},
      {"synth6_pid", Synthetic(ControllerType::kPid, AntiWindup::kNone)},
      {"synth6_pid_clamping", Synthetic(ControllerType::kPid, AntiWindup::kClamping)},
      {"synth6_pid_backcalc", Synthetic(ControllerType::kPid, AntiWindup::kBackCalculation)},
  };
  try {
    for (const auto& [name, law] : laws) {
      const pbtune::CExport c = pbtune::ExportC(law, name, std::string(name) + ".h");
      std::ofstream(std::string(argv[1]) + "/" + name + ".h") << c.header;
      std::ofstream(std::string(argv[1]) + "/" + name + ".c") << c.source;
    }
  } catch (const std::exception& e) {
    std::cerr << "pbtune_export_synth: " << e.what() << "\n";
    return 4;
  }
  return 0;
}
