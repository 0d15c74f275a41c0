// Hostile inputs (docs/reliability.md lists every class and names the test here that drives
// it): strict YAML and CSV, outputs that would replace an input, bounded work, exceptions
// crossing NLopt and the evaluator's threads, interruption of a running tune by a signal.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "fuzz/fuzz_common.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/identify_config.hpp"
#include "pbtune/io/log_reader.hpp"
#include "pbtune/io/simulate_output.hpp"
#include "pbtune/io/tune_spec_loader.hpp"
#include "pbtune/tune/cost.hpp"
#include "pbtune/tune/tuner.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;
using test::ErrorOf;

const char* kAxisPlant = R"(family: single_axis
joint: revolute
coordinates: [axis]
parameters: {inertia: 0.01}
damping: [0.05]
friction:
  axis: {coulomb: 0.004, breakaway: 0.005, stribeck_velocity: 0.05}
actuator: {limit: [0.5]}
encoder: {counts_per_rev: [4096]}
)";

const char* kAxisSimulate = R"(plant: plant.yaml
controller: {type: lag, K: [0.5], T: [0.5], alpha: [1.5]}
scenarios:
  step: {type: step, target: [0.5], duration: 2.0}
)";

const char* kAxisGains = R"(plant: plant.yaml
controller: {type: lag, K: [0.5], T: [0.5], alpha: [1.5]}
)";

const char* kAxisSpec = R"(plant: plant.yaml
controller: {type: lag}
design:
  K: {min: [0.05], max: [5.0]}
  T: {min: [0.05], max: [5.0]}
  alpha: {fixed: [1.5]}
scenarios:
  step: {type: step, target: [0.5], duration: 2.0}
  back: {type: step, target: [-0.2], duration: 2.0, weight: 0.5}
cost:
  steady_state_error: {weight: 1.0, scale: 0.01}
  iae: {weight: 1.0, scale: 0.1}
constraints: {corollary1_margin: 0.1}
search: {max_evaluations: 300, seed: 7, threads: 2}
)";

const char* kAxisIdentify = R"(plant: plant.yaml
method: inverse_dynamics
free:
  axis:
    inertia: {initial: 0.01, bounds: [0.001, 1.0]}
estimation:
  - {file: log.csv, time: "t[s]", positions: {axis: "q[rad]"}, inputs: {axis: "u[N m]"}}
)";

// A uniformly sampled log of a driven axis (any motion serves the checks here).
std::string AxisLog(int rows, double dt = 1e-3) {
  std::ostringstream s;
  s << "t[s],q[rad],u[N m]\n";
  for (int k = 0; k < rows; ++k) {
    const double t = k * dt;
    s << t << "," << 0.3 * std::sin(2.0 * t) << "," << 0.1 * std::cos(2.0 * t) << "\n";
  }
  return s.str();
}

std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test edit: '" + from + "' not in the text");
  return text.replace(at, from.size(), to);
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Hostile : public test::TempFolderTest {
 protected:
  void SetUp() override {
    Write("plant.yaml", kAxisPlant);
    ForgetInputFiles();
  }
  bool AnyTemporary() const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
    }
    return false;
  }
};

// ---- strict YAML ----------------------------------------------------------------------------

TEST_F(Hostile, DuplicateKeysAreErrorsInEveryFileKind) {
  // yaml-cpp keeps the first of two equal keys; every pbtune file kind refuses the second, at
  // its line and column.
  const std::string plant = Write(
      "dup_plant.yaml", Edit(kAxisPlant, "damping: [0.05]", "damping: [0.05]\ndamping: [0.5]"));
  EXPECT_EQ(ErrorOf([&] { LoadPlantFile(plant); }),
            plant + ":6:1: duplicate key 'damping' (each key may appear once)");
  const std::string sim =
      Write("dup_sim.yaml", Edit(kAxisSimulate, "K: [0.5],", "K: [0.5], K: [0.7],"));
  EXPECT_EQ(ErrorOf([&] { LoadSimulateConfig(sim); }),
            sim + ":2:35: duplicate key 'K' (each key may appear once)");
  const std::string gains =
      Write("dup_gains.yaml", std::string(kAxisGains) + "plant: other.yaml\n");
  const Plant p = LoadPlantFile(Path("plant.yaml"));
  EXPECT_EQ(ErrorOf([&] { LoadGainFile(gains, p); }),
            gains + ":3:1: duplicate key 'plant' (each key may appear once)");
  const std::string spec = Write("dup_spec.yaml", Edit(kAxisSpec, "seed: 7,", "seed: 7, seed: 8,"));
  EXPECT_NE(ErrorOf([&] { LoadTuneSpec(spec); }).find(spec + ":14:"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadTuneSpec(spec); }).find("duplicate key 'seed'"), std::string::npos);
  const std::string id =
      Write("dup_id.yaml", Edit(kAxisIdentify, "method: inverse_dynamics",
                                "method: inverse_dynamics\nmethod: output_error"));
  EXPECT_EQ(ErrorOf([&] { LoadIdentifyConfig(id); }),
            id + ":3:1: duplicate key 'method' (each key may appear once)");
}

TEST_F(Hostile, NonScalarKeysAndWrappingIntegersAreInputErrors) {
  const std::string plant = Write("key.yaml", std::string(kAxisPlant) + "? [a, b]\n: 1\n");
  EXPECT_EQ(ErrorOf([&] { LoadPlantFile(plant); }),
            plant + ":10:3: a key must be a plain name, not a list or mapping");
  // 4294967300 = 2^32 + 4 ran as order 4 before.
  Write("log.csv", AxisLog(100));
  const std::string id =
      Write("order.yaml", std::string(kAxisIdentify) + "inverse_dynamics: {order: 4294967300}\n");
  const std::string msg = ErrorOf([&] { LoadIdentifyConfig(id); });
  EXPECT_NE(msg.find(id + ":8:27: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("inverse_dynamics.order: expected a whole number in [-2147483648, "
                     "2147483647], got 4294967300"),
            std::string::npos)
      << msg;
  // Ten levels of ten aliases: 1e10 nodes in a 300-byte file; the checks stop at 1e6.
  std::string bomb = "l0: &l0 [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n";
  for (int i = 1; i <= 10; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    bomb += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + prev;
    for (int j = 1; j < 10; ++j) bomb += ", " + prev;
    bomb += "]\n";
  }
  const std::string bombed = Write("bomb.yaml", bomb);
  EXPECT_NE(ErrorOf([&] {
              LoadPlantFile(bombed);
            }).find("too many YAML nodes (more than 1000000; aliases expanding?)"),
            std::string::npos);
  const std::string spec =
      Write("evals.yaml", Edit(kAxisSpec, "max_evaluations: 300", "max_evaluations: 4294967596"));
  EXPECT_NE(ErrorOf([&] {
              LoadTuneSpec(spec);
            }).find("search.max_evaluations: expected a whole number in"),
            std::string::npos);
}

TEST_F(Hostile, ByteOrderMarksAreAcceptedInYamlAndCsv) {
  const std::string plant = Write("bom.yaml", "\xEF\xBB\xBF" + std::string(kAxisPlant));
  EXPECT_DOUBLE_EQ(LoadPlantFile(plant).params.inertia, 0.01);
  const Plant p = LoadPlantFile(plant);
  const LogSpec spec = fuzz::AxisLogSpec(Write("bom.csv", "\xEF\xBB\xBF" + AxisLog(50)));
  const LogData log = ReadLog(spec, p);
  EXPECT_EQ(log.size(), 50u);
  EXPECT_NEAR(log.dt, 1e-3, 1e-12);
}

TEST_F(Hostile, FolderGivenAsAFileIsAnInputError) {
  fs::create_directories(dir_ / "folder.yaml");
  EXPECT_EQ(ErrorOf([&] { LoadSimulateConfig(Path("folder.yaml")); }),
            Path("folder.yaml") + ": is a folder, expected a file");
  const std::string sim =
      Write("sim.yaml", Edit(kAxisSimulate, "plant: plant.yaml", "plant: folder.yaml"));
  EXPECT_EQ(ErrorOf([&] { LoadSimulateConfig(sim); }),
            Path("folder.yaml") + ": is a folder, expected a file");
}

TEST_F(Hostile, DuplicateCoordinatesAndAmpsWithoutForcePerAmpAreErrors) {
  const std::string two = Write("two.yaml", R"(family: quanser_2dsfj
coordinates: [link1, link2, motor1, link1]
parameters: {a1: 0.068, a2: 0.013, b: 0.018, motor_inertia: [0.042, 0.007], spring_stiffness: [9.4, 4.2]}
damping: [0.38, 0.30, 0.30, 0.14]
)");
  EXPECT_EQ(ErrorOf([&] { LoadPlantFile(two); }),
            two +
                ":2:37: coordinates[3]: duplicate coordinate name 'link1' (each coordinate needs "
                "its own name)");
  // Gains per amp with no torque constant in the plant: 1 N m/A was assumed before.
  const std::string sim =
      Write("amps.yaml", Edit(kAxisSimulate, "type: lag,", "type: lag, units: A,"));
  const std::string msg = ErrorOf([&] { LoadSimulateConfig(sim); });
  EXPECT_NE(
      msg.find(
          sim +
          ":2:32: controller.units: gains in A need the plant's actuator.force_per_amp (N m/A)"),
      std::string::npos)
      << msg;
  Write("plant.yaml", Edit(kAxisPlant, "limit: [0.5]", "limit: [0.5], force_per_amp: [0.1]"));
  EXPECT_NEAR(LoadSimulateConfig(sim).controller.lag.K_P[0],
              0.1 * LoadSimulateConfig(Write("si.yaml", kAxisSimulate)).controller.lag.K_P[0],
              1e-15);
}

TEST_F(Hostile, BoundsThatAdmitUnphysicalParametersAreErrors) {
  Write("log.csv", AxisLog(100));
  const std::string id =
      Write("neg.yaml", Edit(kAxisIdentify, "bounds: [0.001, 1.0]", "bounds: [-1.0, 1.0]"));
  const std::string msg = ErrorOf([&] { LoadIdentifyConfig(id); });
  EXPECT_NE(msg.find(id + ":5:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("free.axis.inertia.bounds: inertia must be positive; the lower bound is -1"),
            std::string::npos)
      << msg;
}

// ---- bounded work ---------------------------------------------------------------------------

TEST_F(Hostile, IdentifyCutoffAndSubstepsAreCheckedAgainstTheLogs) {
  Write("log.csv", AxisLog(400));
  // 0.1 Hz at 1 kHz trims 2 fs / fc = 20000 samples at each end of a 400-sample log.
  IdentifySetup setup = LoadIdentifyConfig(
      Write("low.yaml", std::string(kAxisIdentify) + "inverse_dynamics: {cutoff: 0.1}\n"));
  const IdentifyConfig* cfg = &setup.config;
  std::vector<LogData> logs = {ReadLog(setup.estimation[0], cfg->plant)};
  EXPECT_EQ(ErrorOf([&] { Identify(*cfg, logs, {}); }),
            setup.path + ": inverse_dynamics.cutoff: 0.1 Hz drops 20000 samples at each end of " +
                Path("log.csv") +
                ", which has 400; raise the cutoff above 10.0756 Hz or use a longer log");
  // Output error at 1e8 RK4 steps per sample interval on a 2000-sample log.
  Write("log.csv", AxisLog(2000));
  logs = {ReadLog(setup.estimation[0], cfg->plant)};
  setup = LoadIdentifyConfig(Write(
      "oe.yaml", Edit(kAxisIdentify, "method: inverse_dynamics", "method: output_error") +
                     "output_error: {substeps: 100000000, start_from_inverse_dynamics: false}\n"));
  const std::string msg = ErrorOf([&] { Identify(*cfg, logs, {}); });
  EXPECT_NE(
      msg.find(setup.path + ": output_error.substeps: 2e+11 RK4 steps per residual evaluation "
                            "exceed the limit of 2e+08"),
      std::string::npos)
      << msg;
  EXPECT_NE(msg.find("--max-steps"), std::string::npos);
}

TEST_F(Hostile, PoorFitsAreNotedAndGoodFitsAreNot) {
  // u unrelated to q: no inertia explains it. A 2-million-row log that fit with 63 % relative
  // error used to pass without a word.
  Write("log.csv", AxisLog(3000));
  const IdentifySetup setup = LoadIdentifyConfig(Write("id.yaml", kAxisIdentify));
  const IdentifyConfig& cfg = setup.config;
  const IdentifyResult bad = Identify(cfg, {ReadLog(setup.estimation[0], cfg.plant)}, {});
  ASSERT_EQ(bad.fits.size(), 1u);
  EXPECT_GT(bad.fits[0].relative_error, kPoorFitPercent);
  bool noted = false;
  for (const std::string& n : bad.notes)
    noted = noted || n.find("the fit of " + Path("log.csv") + " is poor: ") == 0;
  EXPECT_TRUE(noted);
  // u from the plant's own inverse dynamics (inertia 0.01, damping 0.05, the Stribeck friction).
  std::ostringstream log;
  log << "t[s],q[rad],u[N m]\n";
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 1e-3, q = 0.3 * std::sin(2.0 * t), v = 0.6 * std::cos(2.0 * t),
                 a = -1.2 * std::sin(2.0 * t);
    const double sign = v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0);
    const double friction = sign * (0.004 + 0.001 * std::exp(-(v / 0.05) * (v / 0.05)));
    log << t << "," << q << "," << 0.01 * a + 0.05 * v + friction << "\n";
  }
  Write("log.csv", log.str());
  const IdentifyResult good = Identify(cfg, {ReadLog(setup.estimation[0], cfg.plant)}, {});
  EXPECT_LT(good.fits[0].relative_error, kPoorFitPercent);
  EXPECT_NEAR(good.estimate[0], 0.01, 1e-3) << "kg m^2";
  for (const std::string& n : good.notes) EXPECT_EQ(n.find("is poor"), std::string::npos) << n;
}

TEST_F(Hostile, SimulationWorkIsBoundedBeforeTheRun) {
  SimulateConfig cfg = LoadSimulateConfig(
      Write("sim.yaml", Edit(kAxisSimulate, "duration: 2.0", "duration: 100000")));
  const Scenario& sc = cfg.scenarios[0];
  const SimWork w = EstimateWork(sc, cfg.options);
  EXPECT_DOUBLE_EQ(w.steps, 1e8);        // 1 kHz, 1 substep
  EXPECT_DOUBLE_EQ(w.samples, 1e8 + 2);  // every 1 ms, and the last step
  EXPECT_EQ(ErrorOf([&] { CheckWork(sc, cfg.options, WorkLimits{}, "cfg.yaml"); }),
            "cfg.yaml: scenario step: 1e+08 recorded samples (duration 1e+05 s / record_interval "
            "0.001 s) exceed the "
            "limit of 1e+06; shorten the duration, raise simulation.record_interval, or raise the "
            "limit with --max-samples");
  cfg.options.record_interval = 10.0;
  cfg.options.substeps = 100;
  EXPECT_NE(ErrorOf([&] {
              CheckWork(sc, cfg.options, WorkLimits{}, "cfg.yaml");
            }).find("1e+10 RK4 steps"),
            std::string::npos);
  EXPECT_NO_THROW(CheckWork(sc, cfg.options, WorkLimits{1e6, 1e11}, "cfg.yaml"));
  // A realistic run (the same rig for 2 s) is far from the limits.
  const SimulateConfig ok = LoadSimulateConfig(Write("ok.yaml", kAxisSimulate));
  EXPECT_DOUBLE_EQ(EstimateWork(ok.scenarios[0], ok.options).samples, 2002.0);
  EXPECT_EQ(Simulate(ok.plant, ok.controller, ok.scenarios[0], ok.options).trajectory.size(), 2001u)
      << "the estimate is an upper bound of the rows recorded";
}

TEST_F(Hostile, NonFiniteTrajectoryEntriesAreNamed) {
  const SimulateConfig cfg = LoadSimulateConfig(Write("sim.yaml", kAxisSimulate));
  SimResult r = Simulate(cfg.plant, cfg.controller, cfg.scenarios[0], cfg.options);
  EXPECT_EQ(FirstNonFinite(cfg.plant, r.trajectory), "");
  r.trajectory.v[5] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FirstNonFinite(cfg.plant, r.trajectory), "v_axis at t = 0.005 s is inf");
}

// ---- outputs --------------------------------------------------------------------------------

TEST_F(Hostile, OutputsNeverNameAnInputOrEachOther) {
  const std::string in = Path("plant.yaml");
  ReadInputFile(in);
  fs::create_directories(dir_ / "sub");
  fs::create_symlink(in, dir_ / "link.yaml");
  fs::create_hard_link(in, dir_ / "hard.yaml");
  for (const std::string& alias :
       {in, Path("sub/../plant.yaml"), Path("link.yaml"), Path("hard.yaml")}) {
    SCOPED_TRACE(alias);
    EXPECT_EQ(ErrorOf([&] {
                CheckOutputPaths({{"-o", alias}});
              }),
              alias + ": -o would overwrite " + in +
                  ", a file this command reads; choose another output path");
  }
  EXPECT_EQ(ErrorOf([&] {
              CheckOutputPaths({{"-o", Path("a.csv")}, {"--metrics-json", Path("sub/../a.csv")}});
            }),
            Path("sub/../a.csv") +
                ": --metrics-json and -o name the same file; give each output its own path");
  EXPECT_EQ(ErrorOf([&] {
              CheckOutputPaths({{"--log", ""}});
            }),
            "--log: empty path; expected the path of a file to write");
  EXPECT_EQ(ErrorOf([&] {
              CheckOutputPaths({{"-o", Path("sub")}});
            }),
            Path("sub") + ": -o names a folder; expected the path of a file to write");
  EXPECT_EQ(ErrorOf([&] {
              CheckOutputPaths({{"-o", Path("plant.yaml/x/g.yaml")}});
            }),
            Path("plant.yaml/x/g.yaml") + ": -o: " + in +
                " is a file, not a folder; cannot create the output there");
  if (::geteuid() != 0) {  // root may write anywhere
    fs::create_directories(dir_ / "ro");
    fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_EQ(ErrorOf([&] {
                CheckOutputPaths({{"-o", Path("ro/new/g.yaml")}});
              }),
              Path("ro/new/g.yaml") + ": -o: cannot write in folder " + Path("ro"));
    fs::permissions(dir_ / "ro", fs::perms::owner_all);
  }
  EXPECT_NO_THROW(
      CheckOutputPaths({{"-o", Path("new/deeper/g.yaml")}, {"--log", Path("new/g.jsonl")}}));
  EXPECT_EQ(TemporaryPath("out/g.yaml"), "out/g.yaml.tmp." + std::to_string(::getpid()));
}

// ---- exceptions across NLopt and the evaluator's threads ------------------------------------

TEST_F(Hostile, EvaluatorRethrowsAWorkerThreadsException) {
  const TuneSpec spec = LoadTuneSpec(Write("spec.yaml", kAxisSpec));
  Evaluator ev(spec, 2);
  ASSERT_EQ(ev.Simulations(), 2);  // one task per thread: both threads throw
  // A two-joint controller on the one-joint axis: Simulate throws inside every task (a worker
  // thread's exception called std::terminate before).
  const Vec two = test::V2(1.0, 1.0);
  const Controller wrong = MakeLag({two, two * 0.5, two * 0.1});
  EXPECT_EQ(ErrorOf<InvalidParameter>([&] { ev.Evaluate(wrong); }),
            "the controller has 2 joints; the plant has 1 inputs");
  // The pool is intact afterwards.
  const Controller right = MakeLag({test::V1(1.0), test::V1(0.5), test::V1(0.1)});
  EXPECT_TRUE(ev.Evaluate(right).ok);
}

TEST_F(Hostile, TuneRethrowsAnExceptionRaisedInsideNlopt) {
  const TuneSpec spec = LoadTuneSpec(Write("spec.yaml", kAxisSpec));
  int seen = 0;
  TuneCallbacks cb;
  cb.progress = [&](const TuneProgress& p) {
    seen = p.evaluations;
    if (p.evaluations == 40) throw std::logic_error("progress sink failed at evaluation 40");
  };
  // Before: NLopt's wrapper turned it into a failure code, the stage ended, the tune "succeeded".
  EXPECT_EQ(ErrorOf<std::logic_error>([&] { Tune(spec, cb); }),
            "progress sink failed at evaluation 40");
  EXPECT_EQ(seen, 40) << "the search stops at the exception";
}

TEST_F(Hostile, TuneStopsAtTheStopFlagWithTheBestFeasibleDesign) {
  const TuneSpec spec = LoadTuneSpec(Write("spec.yaml", kAxisSpec));
  std::atomic<bool> stop{false};
  TuneCallbacks cb;
  cb.stop = &stop;
  cb.progress = [&](const TuneProgress& p) {
    if (p.evaluations == 60) stop = true;
  };
  const TuneResult r = Tune(spec, cb);
  EXPECT_EQ(r.status, TuneStatus::kInterrupted);
  EXPECT_FALSE(r.usable());
  EXPECT_EQ(r.evaluations, 60);
  EXPECT_EQ(r.message, "interrupted after 60 evaluations");
  ASSERT_TRUE(r.feasible_found);
  for (const Constraint& k : r.constraints) EXPECT_TRUE(k.holds()) << k.name;
  EXPECT_TRUE(std::isfinite(r.evaluation.cost));
}

// ---- fuzzing: the seed corpus loads, every crash found stays fixed ---------------------------

TEST(FuzzInputs, SeedsLoadAndRegressionInputsAreAnsweredWithoutCrashing) {
  // Seeds are valid files (they lead the fuzzer deep into each loader); a regression input is one
  // that once crashed or threw a non-pbtune exception: now it must load or throw pbtune::Error.
  int seeds = 0, regressions = 0;
  for (const char* target : fuzz::kTargets) {
    const fs::path corpus = test::SourcePath(std::string("tests/fuzz/corpus/") + target);
    ASSERT_TRUE(fs::is_directory(corpus)) << corpus;
    for (const auto& e : fs::directory_iterator(corpus)) {
      SCOPED_TRACE(e.path().string());
      EXPECT_EQ(fuzz::RunOne(target, ReadAll(e.path())), "");
      ++seeds;
    }
    const fs::path crashes = test::SourcePath(std::string("tests/fuzz/regressions/") + target);
    if (!fs::is_directory(crashes)) continue;
    for (const auto& e : fs::directory_iterator(crashes)) {
      SCOPED_TRACE(e.path().string());
      EXPECT_NO_THROW(fuzz::RunOne(target, ReadAll(e.path())));
      ++regressions;
    }
  }
  EXPECT_GE(seeds, 11);
  RecordProperty("regression_inputs", regressions);
}

// ---- the command line -----------------------------------------------------------------------

using test::CliRun;

class HostileCli : public Hostile {
 protected:
  CliRun Pbtune(const std::string& args) { return test::RunPbtune(args, dir_); }
};

TEST_F(HostileCli, OutputNamingAnInputIsRefusedBeforeAnyWork) {
  const std::string sim = Write("sim.yaml", kAxisSimulate), plant = Path("plant.yaml");
  const std::string gains = Write("gains.yaml", kAxisGains), spec = Write("spec.yaml", kAxisSpec);
  Write("log.csv", AxisLog(400));
  const std::string id = Write("id.yaml", kAxisIdentify);
  fs::create_symlink(plant, dir_ / "alias.csv");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"simulate " + sim + " -o " + sim, sim},
      {"simulate " + sim + " -o " + Path("alias.csv"), plant},
      {"simulate " + sim + " --metrics-json " + plant, plant},
      {"verify " + gains + " --junit " + gains, gains},
      {"verify " + gains + " --json " + plant, plant},
      {"tune " + spec + " -o " + spec, spec},
      {"tune " + spec + " -o " + Path("g.yaml") + " --log " + plant, plant},
      {"evaluate " + spec + " --gains " + gains + " --metrics-json " + gains, gains},
      {"identify " + id + " -o " + Path("log.csv"), Path("log.csv")},
      {"identify " + id + " --report-json " + plant, plant},
  };
  for (const auto& [args, victim] : cases) {
    SCOPED_TRACE(args);
    const std::string before = ReadAll(victim);
    const CliRun r = Pbtune(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("would overwrite " + victim + ", a file this command reads"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line";
    EXPECT_EQ(ReadAll(victim), before);
  }
  const CliRun both =
      Pbtune("simulate " + sim + " -o " + Path("x.json") + " --metrics-json " + Path("x.json"));
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("--metrics-json and -o name the same file"), std::string::npos)
      << both.err;
  EXPECT_FALSE(fs::exists(Path("x.json")));
}

TEST_F(HostileCli, EmptyPathsNonFiniteOptionsAndFoldersAreInputErrors) {
  const std::string sim = Write("sim.yaml", kAxisSimulate), spec = Write("spec.yaml", kAxisSpec);
  for (const std::string& args :
       {"simulate " + sim + " -o ''", "tune " + spec + " --log ''",
        "tune " + spec + " --max-time nan", "tune " + spec + " --max-time inf",
        "simulate " + sim + " --max-samples nan"}) {
    SCOPED_TRACE(args);
    const CliRun r = Pbtune(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_TRUE(r.err.find("empty path") != std::string::npos ||
                r.err.find("expected a finite number") != std::string::npos)
        << r.err;
  }
  const CliRun dir = Pbtune("simulate " + dir_.string());
  EXPECT_EQ(dir.status, 2);
  EXPECT_EQ(dir.err, "pbtune: " + dir_.string() + ": is a folder, expected a file\n");
  // An unwritable -o is found before the tune, not after it.
  const CliRun bad = Pbtune("tune " + spec + " -o " + Path("spec.yaml/g.yaml"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("is a file, not a folder"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.out, "") << "no evaluation ran";
}

TEST_F(HostileCli, CommandLineErrorsAreOneLineNamingTheFirstMistake) {
  const std::string sim = Write("sim.yaml", kAxisSimulate);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"frob",
       "pbtune: unknown command 'frob'; expected one of simulate, verify, tune, evaluate, "
       "identify, export, analyze, report "
       "(see pbtune --help)\n"},
      {"simulate --bogus",
       "pbtune simulate: unexpected argument '--bogus' (see pbtune simulate --help)\n"},
      {"simulate " + sim + " --bogus",
       "pbtune simulate: unexpected argument '--bogus' (see pbtune simulate --help)\n"},
      {"simulate", "pbtune simulate: CONFIG is required (see pbtune simulate --help)\n"},
      {"verify", "pbtune verify: FILE is required (see pbtune verify --help)\n"},
  };
  for (const auto& [args, expected] : cases) {
    SCOPED_TRACE(args);
    const CliRun r = Pbtune(args);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err, expected);
    EXPECT_EQ(r.out, "");
  }
  // A run of under a second shows no progress line; --quiet is accepted.
  const CliRun quiet = Pbtune("simulate " + sim + " --quiet");
  EXPECT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}

TEST_F(HostileCli, NonFiniteResultsExitThreeAndHugeRunsAreRefused) {
  const std::string far =
      Write("far.yaml", Edit(kAxisSimulate, "target: [0.5]", "target: [1e300]"));
  const CliRun r =
      Pbtune("simulate " + far + " -o " + Path("t.csv") + " --metrics-json " + Path("m.json"));
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("numerical failure: " + far + ": scenario step: "), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Path("t.csv")));
  EXPECT_FALSE(fs::exists(Path("m.json")));
  const std::string huge =
      Write("huge.yaml", Edit(kAxisSimulate, "duration: 2.0", "duration: 100000"));
  const CliRun h = Pbtune("simulate " + huge + " -o " + Path("t.csv"));
  EXPECT_EQ(h.status, 2);
  EXPECT_NE(h.err.find("exceed the limit of 1e+06; shorten the duration, raise "
                       "simulation.record_interval, or raise "
                       "the limit with --max-samples"),
            std::string::npos)
      << h.err;
  const CliRun states =
      Pbtune("verify " + Write("gains.yaml", kAxisGains) + " --random-states 100000");
  EXPECT_EQ(states.status, 2);
  EXPECT_NE(states.err.find("--random-states"), std::string::npos) << states.err;
}

// Starts `pbtune tune` as a child, waits until its log holds `lines` evaluations, sends `sig`.
struct Interrupted {
  int status{-1};
  std::string out, err;
};

Interrupted TuneAndSignal(const std::string& spec, const std::vector<std::string>& extra,
                          const fs::path& dir, int sig, std::size_t lines) {
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  std::vector<std::string> args = {PBTUNE_CLI,
                                   "tune",
                                   spec,
                                   "-o",
                                   (dir / "g.yaml").string(),
                                   "--log",
                                   (dir / "t.jsonl").string(),
                                   "--max-evaluations",
                                   "1000000"};
  args.insert(args.end(), extra.begin(), extra.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  const fs::path tmp = (dir / "t.jsonl").string() + ".tmp." + std::to_string(pid);
  // Poll the child's temporary log (no time limit: the test ends when the child has worked).
  for (;;) {
    std::ifstream in(tmp);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    if (n >= lines) break;
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return {-2, ReadAll(out), ReadAll(err)};
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, sig);
  int st = 0;
  ::waitpid(pid, &st, 0);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ReadAll(out), ReadAll(err)};
}

TEST_F(HostileCli, SigintDuringTuneReportsAndSavesTheBestDesign) {
  const std::string spec = Write("spec.yaml", kAxisSpec);
  const Interrupted r = TuneAndSignal(spec, {"--save-on-interrupt", "--quiet"}, dir_, SIGINT, 50);
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("pbtune: tune " + spec + " interrupted by SIGINT: interrupted after "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("best feasible design so far (cost "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrote " + Path("g.yaml")), std::string::npos) << r.out;
  // The saved design is a gain file that loads and satisfies the theory's condition the tuner
  // enforces.
  const Plant plant = LoadPlantFile(Path("plant.yaml"));
  const GainFile g = LoadGainFile(Path("g.yaml"), plant);
  EXPECT_GE(g.controller.lag.R_c[0] * 0.05, 1.1 * (1 - 1e-12))
      << "corollary 1 with the 10 % margin";
  EXPECT_TRUE(fs::exists(Path("t.jsonl")));
  EXPECT_FALSE(AnyTemporary());
}

TEST_F(HostileCli, SigtermDuringTuneLeavesNoFiles) {
  const std::string spec = Write("spec.yaml", kAxisSpec);
  const Interrupted r = TuneAndSignal(spec, {"--quiet"}, dir_, SIGTERM, 20);
  EXPECT_EQ(r.status, 143) << r.err;
  EXPECT_NE(r.err.find("interrupted by SIGTERM"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("not saved: run again with --save-on-interrupt"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(Path("g.yaml")));
  EXPECT_FALSE(fs::exists(Path("t.jsonl")));
  EXPECT_FALSE(AnyTemporary());
}

}  // namespace
}  // namespace pbtune
