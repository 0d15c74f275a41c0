// Tuning: the search against a dense grid on a reduced problem, reproducibility across thread
// counts, feasibility of what is returned, infeasible specs, requirements, spec validation,
// and the shipped specs against the paper's designs.
#include "pbtune/tune/tuner.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/tune_output.hpp"
#include "pbtune/io/tune_spec_loader.hpp"
#include "pbtune/io/verify_output.hpp"
#include "pbtune/model/equilibrium.hpp"
#include "pbtune/verify/verify.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;

// A single axis with dry friction and a quantised encoder, lag with K and T free.
const char* kAxisPlant = R"(family: single_axis
joint: revolute
parameters: {inertia: 0.01}
damping: [0.05]
friction:
  axis: {coulomb: 0.004, breakaway: 0.005, stribeck_velocity: 0.05}
actuator: {limit: [0.5]}
encoder: {counts_per_rev: [4096]}
)";

const char* kAxisSpec = R"(plant: plant.yaml
controller: {type: lag}
design:
  K: {min: [0.05], max: [5.0]}
  T: {min: [0.05], max: [5.0]}
  alpha: {fixed: [1.5]}
scenarios:
  step: {type: step, target: [0.5], duration: 4.0}
  back: {type: step, target: [-0.2], duration: 4.0, weight: 0.5}
cost:
  steady_state_error: {weight: 1.0, scale: 0.01}
  overshoot: {weight: 1.0, scale: 5.0}
  iae: {weight: 1.0, scale: 0.1}
constraints: {corollary1_margin: 0.1}
search: {max_evaluations: 300, seed: 7, threads: 2}
)";

class TuneFiles : public test::TempFolderTest {
 protected:
  void SetUp() override { Write("plant.yaml", kAxisPlant); }
  std::string Spec(const std::string& from = "", const std::string& to = "") {
    std::string text = kAxisSpec;
    if (!from.empty()) text.replace(text.find(from), from.size(), to);
    return Write("spec.yaml", text);
  }
};

// Every check the tuner constrains holds. The lag's input_regime (u inside the limits for the
// whole step, so that Theorem 2 covers it) is not a constraint of the search: tuned with the
// clamp in the loop, a lag may leave it; verify reports that as a failure.
void ExpectVerifiedButForTheInputRegime(const VerifyReport& v) {
  for (const Check& c : v.checks) {
    if (c.id != "input_regime") { EXPECT_NE(c.status, CheckStatus::kFail) << VerifyTable(v, {}); }
  }
}

TEST_F(TuneFiles, WithinTwoPercentOfADenseGrid) {
  const TuneSpec spec = LoadTuneSpec(Spec());
  const TuneResult r = Tune(spec);
  ASSERT_TRUE(r.usable()) << r.message;
  // Dense grid over the same log box (the search's coordinates), 40 x 40, feasible points only.
  DesignSpace space(spec);
  Evaluator ev(spec, 2);
  const auto lo = space.Lower(), hi = space.Upper();
  double grid_best = std::numeric_limits<double>::infinity();
  const int N = 40;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      const std::vector<double> y = {lo[0] + (hi[0] - lo[0]) * i / (N - 1),
                                     lo[1] + (hi[1] - lo[1]) * j / (N - 1)};
      const Controller c = space.ToController(y);
      bool feasible = true;
      for (const Constraint& k : space.Constraints(c)) feasible = feasible && k.holds();
      if (!feasible) continue;
      const Evaluation e = ev.Evaluate(c);
      if (e.ok) grid_best = std::min(grid_best, e.cost);
    }
  }
  ASSERT_TRUE(std::isfinite(grid_best));
  EXPECT_LE(r.evaluation.cost, 1.02 * grid_best)
      << "tuned " << r.evaluation.cost << " after " << r.evaluations << " evaluations, grid "
      << grid_best;
  RecordProperty("tuned_cost", std::to_string(r.evaluation.cost));
  RecordProperty("grid_cost", std::to_string(grid_best));
}

TEST_F(TuneFiles, ReturnedDesignSatisfiesEveryConstraintAndVerifies) {
  const TuneSpec spec = LoadTuneSpec(Spec());
  const TuneResult r = Tune(spec);
  ASSERT_TRUE(r.usable());
  for (const Constraint& k : r.constraints) EXPECT_TRUE(k.holds()) << k.name << " " << k.value;
  // Corollary 1 with the spec's 10 % margin, in physical terms.
  EXPECT_GE(r.controller.lag.R_c[0] * 0.05, 1.1 * (1 - 1e-12));
  const VerifyReport v =
      Verify(spec.plant, r.controller, {spec.scenarios[0].scenario.target}, VerifyOptions{});
  ExpectVerifiedButForTheInputRegime(v);
}

TEST_F(TuneFiles, SameSeedGivesByteIdenticalGainFilesWithOneOrTwoThreads) {
  ::setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  TuneSpecFile file = LoadTuneSpecFile(Spec("max_evaluations: 300", "max_evaluations: 120"));
  TuneSpec& spec = file.spec;
  std::vector<std::string> files;
  for (int threads : {1, 2, 2}) {
    spec.search.threads = threads;
    const TuneResult r = Tune(spec);
    ASSERT_TRUE(r.usable());
    files.push_back(TunedGainFile(file, r, (dir_ / "gains.yaml").string()));
  }
  EXPECT_EQ(files[0], files[1]);
  EXPECT_EQ(files[1], files[2]);
  EXPECT_NE(files[0].find("date: 2023-11-14"), std::string::npos);
  // And a different seed searches differently.
  spec.search.seed = 8;
  EXPECT_NE(TunedGainFile(file, Tune(spec), (dir_ / "gains.yaml").string()), files[0]);
  ::unsetenv("SOURCE_DATE_EPOCH");
}

TEST_F(TuneFiles, GainFileReadsBackToTheSameController) {
  const TuneSpecFile file = LoadTuneSpecFile(Spec());
  const TuneSpec& spec = file.spec;
  const TuneResult r = Tune(spec);
  const std::string path =
      Write("gains.yaml", TunedGainFile(file, r, (dir_ / "gains.yaml").string()));
  const GainFile g = LoadGainFile(path, spec.plant);
  EXPECT_EQ(g.controller.lag.K_P, r.controller.lag.K_P);
  EXPECT_EQ(g.controller.lag.R_c, r.controller.lag.R_c);
  // The rate the gains were tuned at, which `export` needs.
  EXPECT_EQ(g.sample_rate,
            spec.simulation.mode == SimMode::kSampled ? spec.simulation.sample_rate : 0.0);
  Evaluator ev(spec, 1);
  EXPECT_EQ(ev.Evaluate(g.controller).cost, r.evaluation.cost);
  Plant plant;
  std::string plant_path;
  ASSERT_TRUE(LoadGainFilePlant(path, plant, plant_path));
  EXPECT_EQ(fs::path(plant_path).lexically_normal(), (dir_ / "plant.yaml").lexically_normal());
}

TEST_F(TuneFiles, InfeasibleBoundsAreReportedNotReturned) {
  // (alpha - 1) T K >= 0.5 * 1 * 1 = 0.5 > D / 1.1 = 0.045 everywhere in the box.
  const TuneSpec spec =
      LoadTuneSpec(Spec("K: {min: [0.05], max: [5.0]}\n  T: {min: [0.05], max: [5.0]}",
                        "K: {min: [1.0], max: [5.0]}\n  T: {min: [1.0], max: [5.0]}"));
  const TuneResult r = Tune(spec);
  EXPECT_FALSE(r.usable());
  EXPECT_TRUE(
      std::regex_search(r.message, std::regex("^no feasible design found in [0-9]+ evaluations")))
      << r.message;
  EXPECT_NE(r.message.find("corollary1 axis"), std::string::npos) << r.message;
}

TEST_F(TuneFiles, RequirementsAreConstraints) {
  // Without a requirement the best design overshoots a little; require at most 0.5 %.
  const TuneSpec free = LoadTuneSpec(
      Spec("overshoot: {weight: 1.0, scale: 5.0}", "overshoot: {weight: 0.0, scale: 5.0}"));
  const TuneResult rf = Tune(free);
  ASSERT_TRUE(rf.usable());
  const double free_overshoot =
      rf.evaluation.parts[0].values[static_cast<int>(CostMetric::kOvershoot)];
  EXPECT_GT(free_overshoot, 0.5);
  const TuneSpec req = LoadTuneSpec(Write("spec2.yaml", [&] {
    std::string t = kAxisSpec;
    t.replace(t.find("overshoot: {weight: 1.0, scale: 5.0}"), 36,
              "overshoot: {weight: 0.0, scale: 5.0}");
    t.replace(t.find("duration: 4.0}"), 14, "duration: 4.0, requirements: {overshoot: 0.5}}");
    return t;
  }()));
  const TuneResult rr = Tune(req);
  ASSERT_TRUE(rr.usable()) << rr.message;
  EXPECT_LE(rr.evaluation.parts[0].values[static_cast<int>(CostMetric::kOvershoot)], 0.5);
}

TEST_F(TuneFiles, SpecRulesFireWithFileKeyAndLine) {
  struct Case {
    std::string from, to, key, message;
  };
  const std::vector<Case> cases = {
      {"  alpha: {fixed: [1.5]}\n", "", "design", "missing key 'alpha'"},
      {"alpha: {fixed: [1.5]}", "alpha: {fixed: [1.5]}\n  gamma: {fixed: [1]}", "design.gamma",
       "unknown key 'gamma'"},
      {"K: {min: [0.05]", "K: {min: [0.0]", "design.K.min[0]",
       "min of K must be > 0 (searched on a log scale)"},
      {"T: {min: [0.05], max: [5.0]}", "T: {min: [0.05], max: [0.01]}", "design.T.max[0]",
       "max of T is below its min"},
      {"alpha: {fixed: [1.5]}", "alpha: {fixed: [1.0]}", "design.alpha.fixed[0]",
       "alpha must be > 1 (a lag)"},
      {"K: {min: [0.05], max: [5.0]}", "K: {min: [0.05], max: [5.0], initial: [9]}",
       "design.K.initial[0]", "initial K must lie within [min, max]"},
      {"duration: 4.0}\n  back", "duration: 4.0, requirements: {speed: 1}}\n  back",
       "scenarios.step.requirements.speed",
       "unknown metric 'speed' (metrics: steady_state_error, overshoot, settling_time, iae, "
       "saturation or input_variation)"},
      {"duration: 4.0}\n  back", "duration: 4.0, requirements: {overshoot: 0}}\n  back",
       "scenarios.step.requirements.overshoot", "a requirement's bound must be positive (%)"},
      {"duration: 4.0}\n  back", "duration: 0.5}\n  back", "scenarios.step",
       "duration is shorter than metrics.final_window"},
      {"cost:\n", "variants: {light: {weight: 0}}\ncost:\n", "variants.light.weight",
       "weight must be positive"},
      {"overshoot: {weight: 1.0,", "overshoot: {weight: -1.0,", "cost.overshoot.weight",
       "weight must be >= 0"},
      {"threads: 2}", "threads: 2, max_time: -1}", "search.max_time",
       "max_time must be >= 0 s (0 = no limit)"},
      {"threads: 2}", "threads: 2, global_fraction: 1}", "search.global_fraction",
       "global_fraction must lie in [0, 1)"},
      {"threads: 2}", "threads: 2, xtol_rel: 0}", "search.xtol_rel", "xtol_rel must be positive"},
      {"threads: 2}", "threads: 1000}", "search.threads", "threads must be >= 1 and <= 256"},
      {"weight: 0.5}", "weight: -1}", "scenarios.back.weight", "weight must be positive"},
      {"iae: {weight: 1.0, scale: 0.1}", "iae: {weight: 1.0, scale: 0}", "cost.iae.scale",
       "scale must be positive (rad s)"},
      {"cost:\n", "cost:\n  coordinates: [elbow]\n", "cost.coordinates[0]",
       "unknown coordinate 'elbow'"},
      {"max_evaluations: 300", "max_evaluations: 3", "search.max_evaluations",
       "max_evaluations must be >= 10"},
      {"threads: 2", "threads: 0", "search.threads", "threads must be >= 1"},
      {"controller: {type: lag}", "controller: {type: lead}", "controller.type",
       "unknown controller type 'lead'"},
      {"constraints: {corollary1_margin: 0.1}", "constraints: {corollary1_margin: -1}",
       "constraints.corollary1_margin", "corollary1_margin is -1; it must be > 0"},
      {"constraints: {corollary1_margin: 0.1}", "constraints: {corollary1_margin: 0}",
       "constraints.corollary1_margin",
       "corollary1_margin is 0; it must be > 0 (Corollary 1 is strict"},
      {"cost:\n", "variants: {sticky: {sigma: 2}}\ncost:\n", "variants.sticky.sigma",
       "sigma needs a plant file with standard deviations"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    const std::string path = Spec(c.from, c.to);
    const std::string msg = test::ErrorOf([&] { LoadTuneSpec(path); });
    EXPECT_TRUE(std::regex_search(msg, std::regex("^" + path + ":[0-9]+:[0-9]+: "))) << msg;
    EXPECT_NE(msg.find(c.key + ": "), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
  }
}

// The rules the loader applies above are the structs' own: each fires from the struct, with the
// key of the spec file (relative to its section; TuneSpec::Validate gives the whole path).
TEST_F(TuneFiles, SpecStructsValidateThemselvesWithTheFilesKeys) {
  using test::ErrorOf;
  const auto key_of = test::KeyOf;
  DesignVariable k{"K", 1, 0.1, 1.0, 0.3, false};
  EXPECT_NO_THROW(k.Validate());
  DesignVariable bad = k;
  bad.lower = 0.0;
  EXPECT_EQ(key_of([&] { bad.Validate(); }), "min[1]");
  EXPECT_NE(ErrorOf([&] { bad.Validate(); }).find("min of K must be > 0"), std::string::npos);
  bad = k, bad.upper = 0.05;
  EXPECT_EQ(key_of([&] { bad.Validate(); }), "max[1]");
  bad = k, bad.initial = 2.0;
  EXPECT_EQ(key_of([&] { bad.Validate(); }), "initial[1]");
  DesignVariable alpha{"alpha", 0, 1.0, 1.0, 1.0, true};
  EXPECT_EQ(key_of([&] { alpha.Validate(); }), "fixed[0]");
  EXPECT_NE(ErrorOf([&] { alpha.Validate(); }).find("alpha must be > 1 (a lag)"),
            std::string::npos);
  alpha.lower = alpha.upper = alpha.initial = 1.2;
  EXPECT_NO_THROW(alpha.Validate());

  EXPECT_EQ(key_of([] { CostTerm{-1.0, 1.0}.Validate(CostMetric::kIae); }), "weight[-1]");
  EXPECT_NE(ErrorOf([] {
              CostTerm{1.0, 0.0}.Validate(CostMetric::kIae);
            }).find("scale must be positive (rad s)"),
            std::string::npos);
  EXPECT_EQ(key_of([] {
              Requirement{0, CostMetric::kSettlingTime, 0.0}.Validate();
            }),
            "settling_time[-1]");
  TuneScenario ts;
  ts.weight = 0.0;
  EXPECT_EQ(key_of([&] { ts.Validate(); }), "weight[-1]");
  PlantVariant v;
  v.plant = MakeSingleAxis(JointKind::kRevolute, 0.01, 0.05);
  v.weight = std::nan("");
  EXPECT_EQ(key_of([&] { v.Validate(); }), "weight[-1]");

  for (const auto& [field, key] :
       std::vector<std::pair<std::function<void(SearchOptions&)>, std::string>>{
           {[](SearchOptions& s) { s.max_evaluations = 9; }, "max_evaluations"},
           {[](SearchOptions& s) { s.max_evaluations = 100000001; }, "max_evaluations"},
           {[](SearchOptions& s) { s.max_time = -1.0; }, "max_time"},
           {[](SearchOptions& s) { s.threads = 0; }, "threads"},
           {[](SearchOptions& s) { s.threads = 257; }, "threads"},
           {[](SearchOptions& s) { s.global_fraction = 1.0; }, "global_fraction"},
           {[](SearchOptions& s) { s.xtol_rel = 0.0; }, "xtol_rel"}}) {
    SCOPED_TRACE(key);
    SearchOptions s;
    EXPECT_NO_THROW(s.Validate());
    field(s);
    EXPECT_EQ(key_of([&] { s.Validate(); }), key + "[-1]");
  }

  // The whole spec: the parts' keys under their sections, and the spec's own rules.
  const TuneSpec spec = LoadTuneSpec(Spec());
  EXPECT_NO_THROW(spec.Validate());
  TuneSpec broken = spec;
  broken.corollary1_margin = 0.0;
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "constraints.corollary1_margin[-1]");
  broken = spec, broken.variables[1].upper = 0.01;  // T (joint 0) below its min
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "design.T.max[0]");
  broken = spec, broken.scenarios[1].weight = -1.0;
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "scenarios.back.weight[-1]");
  broken = spec, broken.scenarios[0].scenario.duration = 0.5;  // below the 1 s window
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "scenarios.step.duration[-1]");
  broken = spec, broken.terms[static_cast<int>(CostMetric::kIae)].scale = 0.0;
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "cost.iae.scale[-1]");
  broken = spec, broken.requirements.push_back({1, CostMetric::kOvershoot, -2.0});
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "scenarios.back.requirements.overshoot[-1]");
  broken = spec, broken.requirements.push_back({2, CostMetric::kOvershoot, 2.0});
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "scenarios[-1]");
  broken = spec, broken.search.threads = 0;
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "search.threads[-1]");
  broken = spec, broken.cost_coordinates = {1};
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "cost.coordinates[-1]");
  broken = spec, broken.variants.clear();
  EXPECT_EQ(key_of([&] { broken.Validate(); }), "variants[-1]");
}

TEST(EnumNames, CostMetricsRoundTrip) {
  test::ExpectRoundTrip(kCostMetricNames, static_cast<const char* (*)(CostMetric)>(&ToString),
                        &ParseCostMetric);
  // The table is in the enum's order (the cost's arrays are indexed by it) and complete.
  ASSERT_EQ(std::size(kCostMetricNames), static_cast<std::size_t>(kCostMetrics));
  for (int i = 0; i < kCostMetrics; ++i)
    EXPECT_EQ(kCostMetricNames[i].value, static_cast<CostMetric>(i));
  EXPECT_EQ(NamesIn(kCostMetricNames),
            "steady_state_error, overshoot, settling_time, iae, saturation or input_variation");
}

TEST_F(TuneFiles, SigmaVariantsMoveIdentifiedParametersByTheirStandardDeviations) {
  // A plant file as identify writes it: Coulomb level 0.004 +- 0.0005 N m, viscous 0.05 +- 0.002.
  Write("plant.yaml", std::string(kAxisPlant) +
                          "standard_deviation:\n  axis: {coulomb: 0.0005, viscous: 0.002}\n");
  const TuneSpec spec = LoadTuneSpec(Spec(
      "cost:\n",
      "variants:\n  nominal: {}\n  high: {sigma: 2}\n  low: {sigma: -2, weight: 0.5}\ncost:\n"));
  ASSERT_EQ(spec.variants.size(), 3u);
  const Plant& high = spec.variants[1].plant;
  const Plant& low = spec.variants[2].plant;
  EXPECT_NEAR(high.params.friction[0].coulomb, 0.005, 1e-15);
  EXPECT_NEAR(high.params.damping(0, 0), 0.054, 1e-15);
  EXPECT_NEAR(low.params.friction[0].coulomb, 0.003, 1e-15);
  // The breakaway level keeps its ratio 5/4 to the moved Coulomb level.
  EXPECT_NEAR(high.params.friction[0].breakaway, 0.00625, 1e-15);
  EXPECT_NEAR(low.params.friction[0].breakaway, 0.00375, 1e-15);
  // Moved too far, the plant breaks a rule: the message says so at the key.
  const std::string path = Spec("cost:\n", "variants: {absurd: {sigma: -10}}\ncost:\n");
  const std::string msg = test::ErrorOf([&] { LoadTuneSpec(path); });
  EXPECT_NE(msg.find("variants.absurd.sigma: the plant moved by -10"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Coulomb level of axis is -0.001"), std::string::npos) << msg;
}

// pbtune's exit status; what it printed is in dir/stdout and dir/stderr.
int RunCli(const std::string& args, const fs::path& dir) {
  return test::RunPbtune(args, dir).status;
}

std::string ReadText(const fs::path& p) { return test::ReadFile(p); }

TEST_F(TuneFiles, CliTuneWritesGainsAndLogEvaluateReadsThem) {
  const std::string spec = Spec("max_evaluations: 300", "max_evaluations: 60");
  // Output folders that do not exist yet are made (a fresh clone has no out/).
  const fs::path gains = dir_ / "new" / "gains.yaml", log = dir_ / "logs" / "log.jsonl",
                 json = dir_ / "cost.json";
  ASSERT_EQ(RunCli("tune " + spec + " -o " + gains.string() + " --log " + log.string(), dir_), 0)
      << ReadText(dir_ / "stderr");
  EXPECT_TRUE(fs::exists(gains));
  // One JSON line per evaluation, each with its design, cost, constraints and feasibility.
  std::ifstream in(log);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_TRUE(j.contains("design") && j.contains("constraints") && j.contains("feasible"));
    ++lines;
  }
  EXPECT_EQ(lines, 60);
  EXPECT_NE(ReadText(dir_ / "stderr").find("tune: 60/60 evaluations"), std::string::npos);
  ASSERT_EQ(
      RunCli("evaluate " + spec + " --gains " + gains.string() + " --metrics-json " + json.string(),
             dir_),
      0);
  const nlohmann::json cost = nlohmann::json::parse(ReadText(json));
  EXPECT_GT(cost["cost"].get<double>(), 0.0);
  EXPECT_EQ(cost["parts"].size(), 2u);
  EXPECT_EQ(RunCli("verify " + gains.string(), dir_), 0) << ReadText(dir_ / "stdout");
}

TEST_F(TuneFiles, CliInfeasibleExitsThreeAndWritesNoGains) {
  const std::string spec = Spec("K: {min: [0.05], max: [5.0]}\n  T: {min: [0.05], max: [5.0]}",
                                "K: {min: [1.0], max: [5.0]}\n  T: {min: [1.0], max: [5.0]}");
  const fs::path gains = dir_ / "gains.yaml";
  EXPECT_EQ(RunCli("tune " + spec + " --max-evaluations 40 -o " + gains.string(), dir_), 3);
  EXPECT_NE(ReadText(dir_ / "stderr").find("no feasible design found"), std::string::npos);
  EXPECT_FALSE(fs::exists(gains));
  EXPECT_EQ(RunCli("tune " + Spec("type: lag", "type: lead") + " -o " + gains.string(), dir_), 2);
}

// The acceptance of the shipped specs, on a reduced budget: the tuned design beats the paper's.
TEST(ShippedSpecs, TunedDesignsCostLessThanThePapers) {
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"configs/tune/quanser_2dsfj_lag.yaml", "configs/paper/exp1_red.yaml"},
      {"configs/tune/quanser_2dsfj_satlag.yaml", "configs/paper/exp2_satlag.yaml"},
      {"configs/tune/quanser_2dsfj_pid.yaml", "configs/paper/exp2_pid.yaml"},
  };
  for (const auto& [spec_file, paper_file] : pairs) {
    SCOPED_TRACE(spec_file);
    TuneSpec spec = LoadTuneSpec(test::SourcePath(spec_file));
    spec.search.max_evaluations = 400;
    const TuneResult r = Tune(spec);
    ASSERT_TRUE(r.usable()) << r.message;
    Evaluator ev(spec, 2);
    const double paper =
        ev.Evaluate(LoadSimulateConfig(test::SourcePath(paper_file)).controller).cost;
    EXPECT_LT(r.evaluation.cost, paper);
    if (spec.family != ControllerType::kPid) {
      const VerifyReport v =
          Verify(spec.plant, r.controller, {test::V2(1.0, -1.0)}, VerifyOptions{});
      ExpectVerifiedButForTheInputRegime(v);
    }
  }
}

}  // namespace
}  // namespace pbtune
