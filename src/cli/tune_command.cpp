// pbtune tune SPEC [-o GAINS.yaml] [--log FILE.jsonl] [--seed N] [--max-evaluations N]
//                  [--max-time S] [--threads N] [--quiet] [--save-on-interrupt]
//                  [--max-samples N] [--max-steps N]
// pbtune evaluate SPEC --gains FILE [--metrics-json OUT] [--max-samples N] [--max-steps N]
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "commands.hpp"
#include "pbtune/error.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/simulate_output.hpp"
#include "pbtune/io/tune_output.hpp"
#include "pbtune/io/tune_spec_loader.hpp"
#include "pbtune/plot/figures.hpp"
#include "pbtune/tune/tuner.hpp"
#include "progress_line.hpp"

namespace pbtune::cli {
namespace {

struct TuneArgs {
  std::string spec;
  std::string output;
  std::string log;
  long seed{-1};
  int max_evaluations{0};
  double max_time{-1.0};
  int threads{0};
  bool quiet{false};
  bool save_on_interrupt{false};
  std::string plot;
  WorkLimits limits;
};

// SIGINT / SIGTERM during a tune: the handler only raises a flag that the search checks before
// each evaluation; the tune then reports its best design. The handler is in place while a tune
// runs; SA_RESETHAND restores the default after the first signal, so a second one ends the
// process at once.
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
extern "C" void OnStopSignal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// Live progress of the search (ProgressLine: rewritten on a terminal, every 5 s otherwise).
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : line_(quiet) {}
  void operator()(const TuneProgress& p) {
    const bool last = p.evaluations >= p.budget;
    if (!line_.Due(p.elapsed, last)) return;
    const double rate = p.elapsed > 0 ? p.evaluations / p.elapsed : 0.0;
    const double remaining = rate > 0 ? (p.budget - p.evaluations) / rate : 0.0;
    line_.Show("tune: " + std::to_string(p.evaluations) + "/" + std::to_string(p.budget) +
                   " evaluations (" + p.stage + "), best feasible cost " +
                   (p.feasible_found ? Fmt(p.best_cost) : std::string("none yet")) +
                   ", last design " +
                   (p.violation <= 0 ? "feasible" : "violates by " + Fmt(p.violation, 3)) + ", " +
                   Fmt(p.elapsed, 3) + " s elapsed, ~" + Fmt(remaining, 3) + " s left",
               p.elapsed, last);
  }
  void Finish() { line_.Finish(); }

 private:
  ProgressLine line_;
};

// After SIGINT/SIGTERM: the best feasible design so far, and how to keep it. Exit 128 + signal.
int ReportInterrupted(const TuneArgs& args, const TuneSpecFile& file, const TuneResult& r,
                      const std::string& output, std::ofstream& log, const std::string& log_tmp) {
  const TuneSpec& spec = file.spec;
  const int sig = g_signal != 0 ? static_cast<int>(g_signal) : SIGINT;
  std::cerr << "pbtune: tune " << args.spec << " interrupted by "
            << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << ": " << r.message << " in "
            << Fmt(r.elapsed, 3) << " s\n";
  const bool keep = args.save_on_interrupt && r.feasible_found;
  if (log.is_open()) {
    log.close();
    if (keep) {
      std::filesystem::rename(log_tmp, args.log);
      std::cout << "wrote " << args.log << " (the evaluations until the interruption)\n";
    } else {
      std::filesystem::remove(log_tmp);
    }
  }
  if (!r.feasible_found) {
    std::cout << "no feasible design found yet; nothing to save\n";
    return 128 + sig;
  }
  std::cout << "best feasible design so far (cost " << Fmt(r.evaluation.cost) << "):";
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    const DesignVariable& v = spec.variables[i];
    std::cout << " " << v.name << "[" << v.joint + 1 << "] = " << Fmt(r.values[i], 9);
  }
  std::cout << "\n" << ControllerSummary(spec.plant, r.controller);
  if (keep) {
    WriteFileAtomic(output, TunedGainFile(file, r, output));
    std::cout << "wrote " << output
              << " (the best design when interrupted; verify it before use)\n";
  } else {
    std::cout << "not saved: run again with --save-on-interrupt to write the best design to "
              << output
              << " when interrupted, or continue from it by making these values the spec's initial "
                 "values\n";
  }
  return 128 + sig;
}

// tune --plot: the best feasible cost so far, the tuned design's constraint margins and the step
// responses of the initial and the tuned design on the spec's first scenario (nominal plant).
void WriteTunePlot(const TuneSpecFile& file, const TuneResult& r,
                   const std::vector<std::pair<int, double>>& best, const std::string& path) {
  const TuneSpec& spec = file.spec;
  plot::Series curve;
  for (const auto& [k, c] : best) curve.x.push_back(k), curve.y.push_back(c);
  std::vector<plot::ConstraintMargin> margins;
  for (const Constraint& k : r.constraints) {
    margins.push_back({k.name, plot::RelativeMargin(k.quantity, k.relation, k.bound)});
  }
  const DesignSpace space(spec);
  const Controller initial = space.ToController(space.Initial());
  const Scenario& sc = spec.scenarios.front().scenario;
  SimOptions options = spec.simulation;
  options.record_energy = true;
  const SimResult a = Simulate(spec.plant, initial, sc, options),
                  b = Simulate(spec.plant, r.controller, sc, options);
  if (!a.summary.usable() || !b.summary.usable()) {
    throw NumericalError(file.path + ": --plot: the step response of the " +
                         (a.summary.usable() ? "tuned" : "initial") +
                         " design failed: " + (a.summary.usable() ? b : a).summary.message);
  }
  plot::WritePlot(plot::TuneFigure(spec.plant, sc, curve, margins,
                                   {{"initial", &a.trajectory}, {"tuned", &b.trajectory}}),
                  path);
  std::cout << "wrote " << path << "\n";
}

// One line of the --log JSON lines: the evaluation's design, cost and constraint values.
std::string EvaluationLogLine(const TuneSpec& spec, const EvaluationRecord& r) {
  nlohmann::json cons = nlohmann::json::object();
  for (const Constraint& k : r.constraints) {
    cons[k.name] = std::isfinite(k.value) ? nlohmann::json(k.value) : nlohmann::json(nullptr);
  }
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    const DesignVariable& v = spec.variables[i];
    values[v.name + "[" + std::to_string(v.joint + 1) + "]"] = r.values[i];
  }
  return nlohmann::json{{"evaluation", r.index},
                        {"stage", r.stage},
                        {"design", values},
                        {"ok", r.ok},
                        {"cost", r.ok ? nlohmann::json(r.cost) : nlohmann::json(nullptr)},
                        {"constraints", cons},
                        {"feasible", r.feasible}}
      .dump();
}

// Opens the --log file's temporary (renamed to `path` when the search ends), creating its folder.
void OpenLog(const std::string& path, const std::string& tmp, std::ofstream& log) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  log.open(tmp, std::ios::trunc);
  if (!log) throw InputError(path + ": cannot write file");
}

// The command line's overrides of the spec's search options (each flag checked by its rule).
void ApplySearchFlags(const TuneArgs& args, SearchOptions& search) {
  if (args.seed >= 0) search.seed = static_cast<unsigned>(args.seed);
  if (args.max_evaluations > 0) search.max_evaluations = args.max_evaluations;
  if (args.max_time >= 0) search.max_time = args.max_time;
  if (args.threads > 0) search.threads = args.threads;
}

// The run's pace: evaluations, designs and simulations per second, and the algorithms.
void PrintPace(const TuneResult& r, const TuneSpec& spec) {
  std::cout << r.evaluations << " evaluations in " << Fmt(r.elapsed, 3) << " s ("
            << Fmt(r.evaluations / std::max(r.elapsed, 1e-9), 4) << " designs/s, "
            << Fmt(static_cast<double>(r.evaluations) *
                       static_cast<double>(spec.scenarios.size() * spec.variants.size()) /
                       std::max(r.elapsed, 1e-9),
                   4)
            << " simulations/s), " << r.algorithm << "\n";
}

int RunTune(const TuneArgs& args) {
  if (!args.plot.empty()) plot::CheckPlotDevice("--plot", args.plot);
  TuneSpecFile file = LoadTuneSpecFile(args.spec);
  TuneSpec& spec = file.spec;
  ApplySearchFlags(args, spec.search);
  const std::string output =
      args.output.empty()
          ? "out/" + std::filesystem::path(args.spec).stem().string() + "_gains.yaml"
          : args.output;
  // Before any work: bounded simulations, and outputs that replace no input and no other output
  // and lie in folders we can write.
  for (const TuneScenario& ts : spec.scenarios)
    CheckWork(ts.scenario, spec.simulation, args.limits, args.spec);
  std::vector<OutputPath> outputs = {{args.output.empty() ? "-o (default)" : "-o", output}};
  if (!args.log.empty()) outputs.push_back({"--log", args.log});
  if (!args.plot.empty()) outputs.push_back({"--plot", args.plot});
  CheckOutputPaths(outputs);
  std::ofstream log;
  const std::string log_tmp = TemporaryPath(args.log);
  if (!args.log.empty()) OpenLog(args.log, log_tmp, log);
  ProgressPrinter printer(args.quiet);
  TuneCallbacks cb;
  cb.progress = [&](const TuneProgress& p) { printer(p); };
  StopSignals signals;
  cb.stop = &g_stop;
  std::vector<std::pair<int, double>> best;  // (evaluation, best feasible cost so far), for --plot
  if (log.is_open() || !args.plot.empty()) {
    cb.record = [&](const EvaluationRecord& r) {
      if (r.ok && r.feasible && (best.empty() || r.cost < best.back().second)) {
        if (!best.empty()) best.emplace_back(r.index, best.back().second);  // a step, not a ramp
        best.emplace_back(r.index, r.cost);
      }
      if (log.is_open()) log << EvaluationLogLine(spec, r) << "\n";
    };
  }
  std::cout << "tune " << args.spec << ": " << ToString(spec.family) << " on " << spec.plant.name
            << ", " << spec.scenarios.size() << " scenario(s) x " << spec.variants.size()
            << " plant variant(s), " << spec.search.max_evaluations << " evaluations, seed "
            << spec.search.seed << ", " << spec.search.threads << " thread(s)\n";
  TuneResult r;
  try {
    r = Tune(spec, cb);
  } catch (...) {
    if (log.is_open()) {
      log.close();
      std::filesystem::remove(log_tmp);  // nothing half-written stays behind
    }
    throw;
  }
  printer.Finish();
  if (r.status == TuneStatus::kInterrupted)
    return ReportInterrupted(args, file, r, output, log, log_tmp);
  if (log.is_open()) {
    log.close();
    std::filesystem::rename(log_tmp, args.log);
  }
  PrintPace(r, spec);
  if (!r.usable()) {
    std::cerr << "pbtune: numerical failure: " << args.spec << ": " << r.message << "\n";
    return kExitNumerical;
  }
  std::cout << ControllerSummary(spec.plant, r.controller) << "constraints (g <= 0 holds):";
  for (const Constraint& k : r.constraints)
    std::cout << " " << k.name << " " << Fmt(k.value, 3) << ";";
  std::cout << "\n";
  for (const std::string& note : r.notes) std::cout << "note: " << note << "\n";
  std::cout << CostTable(r.evaluation);
  WriteFileAtomic(output, TunedGainFile(file, r, output));
  std::cout << "wrote " << output << "\n";
  if (!args.plot.empty()) {
    if (!best.empty())
      best.emplace_back(r.evaluations, best.back().second);  // the curve runs to the end
    WriteTunePlot(file, r, best, args.plot);
  }
  return kExitOk;
}

struct EvaluateArgs {
  std::string spec;
  std::string gains;
  std::string metrics_json;
  WorkLimits limits;
};

int RunEvaluate(const EvaluateArgs& args) {
  const TuneSpec spec = LoadTuneSpec(args.spec);
  const Controller controller = IsSimulateConfig(args.gains)
                                    ? LoadSimulateConfig(args.gains).controller
                                    : LoadGainFile(args.gains, spec.plant).controller;
  for (const TuneScenario& ts : spec.scenarios)
    CheckWork(ts.scenario, spec.simulation, args.limits, args.spec);
  std::vector<OutputPath> outputs;
  if (!args.metrics_json.empty()) outputs.push_back({"--metrics-json", args.metrics_json});
  CheckOutputPaths(outputs);
  if (controller.type != spec.family) {
    std::cout << "note: " << args.gains << " holds a " << ToString(controller.type)
              << " controller; the spec tunes " << ToString(spec.family) << "\n";
  }
  Evaluator evaluator(spec, spec.search.threads);
  const Evaluation e = evaluator.Evaluate(controller);
  std::cout << "evaluate " << args.gains << " under " << args.spec << "\n"
            << ControllerSummary(spec.plant, controller);
  if (!e.ok) {
    std::cerr << "pbtune: numerical failure: " << e.message << "\n";
    return kExitNumerical;
  }
  std::cout << CostTable(e);
  for (std::size_t i = 0; i < spec.requirements.size(); ++i) {
    const Requirement& q = spec.requirements[i];
    std::cout << "requirement " << ToString(q.metric) << " <= " << q.bound << " "
              << UnitOf(q.metric) << " in " << spec.scenarios[q.scenario].scenario.name << ": "
              << (e.requirement_values[i] <= 0 ? "holds" : "broken") << "\n";
  }
  if (!args.metrics_json.empty()) {
    nlohmann::json j = CostJson(e, spec);
    j["spec"] = args.spec;
    j["gains"] = args.gains;
    j["controller"] = ControllerJson(controller);
    WriteFileAtomic(args.metrics_json, j.dump(2) + "\n");
    std::cout << "wrote " << args.metrics_json << "\n";
  }
  return kExitOk;
}

}  // namespace

void AddTuneCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "Search gains that satisfy the theory and minimise the closed-loop cost");
  cmd->add_option("SPEC", args->spec, "tune spec (YAML)")->required();
  cmd->add_option("-o,--output", args->output, "gain file to write (default out/<spec>_gains.yaml)")
      ->check(NonEmptyPath());
  cmd->add_option("--log", args->log, "record every evaluation as JSON lines")
      ->check(NonEmptyPath());
  cmd->add_option("--seed", args->seed, "random seed (overrides the spec)")
      ->check(CLI::Range(0L, 4294967295L));
  cmd->add_option("--max-evaluations", args->max_evaluations,
                  "evaluation budget (overrides the spec)")
      ->check(RuleOf(&SearchOptions::max_evaluations));
  cmd->add_option("--max-time", args->max_time, "time limit in s, 0 = none (overrides the spec)")
      ->check(FiniteNumber() & RuleOf(&SearchOptions::max_time));
  cmd->add_option("--threads", args->threads, "parallel scenario evaluations")
      ->check(RuleOf(&SearchOptions::threads));
  cmd->add_flag("--quiet", args->quiet, "no progress lines");
  cmd->add_option("--plot", args->plot,
                  "draw the best feasible cost against evaluations, the tuned design's constraint "
                  "margins and the "
                  "step responses of the initial and tuned design (.png or .svg)")
      ->check(NonEmptyPath());
  cmd->add_flag("--save-on-interrupt", args->save_on_interrupt,
                "on SIGINT/SIGTERM write the best feasible design so far to -o (and the --log)");
  AddWorkLimitOptions(cmd, args->limits);
  cmd->callback([args, &action] { action = [args] { return RunTune(*args); }; });

  auto eargs = std::make_shared<EvaluateArgs>();
  CLI::App* ev = app.add_subcommand(
      "evaluate", "Cost and breakdown of a gain file (or simulate config) under a tune spec");
  ev->add_option("SPEC", eargs->spec, "tune spec (YAML)")->required();
  ev->add_option("--gains", eargs->gains, "gain file or simulate config")
      ->required()
      ->check(NonEmptyPath());
  ev->add_option("--metrics-json", eargs->metrics_json, "write the cost and breakdown as JSON")
      ->check(NonEmptyPath());
  AddWorkLimitOptions(ev, eargs->limits);
  ev->callback([eargs, &action] { action = [eargs] { return RunEvaluate(*eargs); }; });
}

}  // namespace pbtune::cli
