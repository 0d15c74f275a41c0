// pbtune simulate CONFIG [--scenario NAME] [-o TRAJ.csv] [--metrics-json FILE] [--plot FILE]
//                 [--gains GAINS]...
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "commands.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/simulate_output.hpp"
#include "pbtune/plot/figures.hpp"
#include "progress_line.hpp"

namespace pbtune::cli {
namespace {

struct SimulateArgs {
  std::string config;
  std::string scenario;
  std::string trajectory;
  std::string metrics_json;
  bool quiet{false};
  std::string plot;
  std::vector<std::string> gains;  // more designs, run on the config's plant and scenarios
  WorkLimits limits;
};

// TRAJ.csv for a single scenario; TRAJ_<name>.csv when several are written.
std::string TrajectoryPath(const std::string& base, const std::string& name, bool several) {
  if (!several) return base;
  const std::filesystem::path p(base);
  return (p.parent_path() / (p.stem().string() + "_" + name + p.extension().string())).string();
}

// PLOT.png for a single scenario; PLOT_<name>.png when several are drawn.
std::string PlotPath(const std::string& base, const std::string& name, bool several) {
  return TrajectoryPath(base, name, several);
}

// The config's design first, then each --gains design on the config's plant.
std::vector<std::pair<std::string, Controller>> DesignsOf(const SimulateConfig& cfg,
                                                          const SimulateArgs& args) {
  std::vector<std::pair<std::string, Controller>> designs = {
      {std::filesystem::path(cfg.controller_path.empty() ? cfg.path : cfg.controller_path)
           .stem()
           .string(),
       cfg.controller}};
  for (const std::string& g : args.gains) {
    designs.emplace_back(std::filesystem::path(g).stem().string(),
                         LoadGainFile(g, cfg.plant).controller);
  }
  return designs;
}

// Before any work: bounded runs, and outputs that replace no input and no other output.
void CheckBeforeRunning(const SimulateConfig& cfg, const SimulateArgs& args,
                        const std::vector<const Scenario*>& chosen) {
  for (const Scenario* sc : chosen) CheckWork(*sc, cfg.options, args.limits, cfg.path);
  const bool several = chosen.size() > 1;
  std::vector<OutputPath> outputs;
  if (!args.trajectory.empty()) {
    for (const Scenario* sc : chosen)
      outputs.push_back({"-o", TrajectoryPath(args.trajectory, sc->name, several)});
  }
  if (!args.metrics_json.empty()) outputs.push_back({"--metrics-json", args.metrics_json});
  if (!args.plot.empty()) {
    for (const Scenario* sc : chosen)
      outputs.push_back({"--plot", PlotPath(args.plot, sc->name, several)});
  }
  CheckOutputPaths(outputs);
}

void PrintSetting(const SimulateConfig& cfg) {
  std::cout << "plant " << cfg.plant.name << " (" << cfg.plant_path << ")\n"
            << ControllerSummary(cfg.plant, cfg.controller);
  std::cout << "simulation "
            << (cfg.options.mode == SimMode::kSampled
                    ? "sampled at " + std::to_string(static_cast<int>(cfg.options.sample_rate)) +
                          " Hz"
                    : "continuous, RK4 step " + std::to_string(cfg.options.step) + " s")
            << (cfg.plant.HasFriction() ? ", dry friction" : "")
            << (cfg.options.quantise && cfg.plant.encoder.resolution.maxCoeff() > 0
                    ? ", quantised encoders"
                    : "")
            << "\n\n";
}

// One run, with a note before a long one and a progress line during a run over a second.
SimResult RunScenario(const SimulateConfig& cfg, const Controller& controller, const Scenario& sc,
                      bool quiet) {
  if (const SimWork w = EstimateWork(sc, cfg.options); w.steps > 1e7) {
    std::cerr << "simulate: scenario " << sc.name << ": " << w.steps << " RK4 steps, " << w.samples
              << " samples to record; this takes a while" << std::endl;
  }
  ProgressLine progress(quiet, 1.0);
  SimOptions options = cfg.options;
  double started = 0.0;  // s of wall time at the first step (after the buffers are allocated)
  options.progress = [&progress, &started, &sc](double t) {
    const double elapsed = progress.Elapsed();
    if (!(t > 0.0)) started = elapsed;
    if (!progress.Due(elapsed) || !(t > 0.0)) return;
    const double left = (elapsed - started) * (sc.duration - t) / t;
    progress.Show("simulate: scenario " + sc.name + ": " + Fmt(t, 4) + " of " +
                      Fmt(sc.duration, 4) + " s simulated (" + Fmt(100.0 * t / sc.duration, 3) +
                      " %), " + Fmt(elapsed, 3) + " s elapsed, ~" + Fmt(left, 3) + " s left",
                  elapsed);
  };
  SimResult r = Simulate(cfg.plant, controller, sc, options);
  progress.Finish();
  return r;
}

// False, with the numerical failure on stderr, for a diverged or non-finite run.
bool Usable(const SimulateConfig& cfg, const Scenario& sc, const SimResult& r) {
  if (!r.summary.usable()) {
    // Divergence of a stiff plant is often the integrator's, not the loop's: say what to try.
    const std::string hint = cfg.options.mode == SimMode::kSampled
                                 ? "; if the plant is stiff, raise simulation.substeps (now " +
                                       std::to_string(cfg.options.substeps) + ")"
                                 : "; if the plant is stiff, lower simulation.step (now " +
                                       std::to_string(cfg.options.step) + " s)";
    std::cerr << "pbtune: numerical failure: " << cfg.path << ": scenario " << sc.name << ": "
              << r.summary.message << hint << "\n";
    return false;
  }
  if (const std::string bad = FirstNonFinite(cfg.plant, r.trajectory); !bad.empty()) {
    std::cerr << "pbtune: numerical failure: " << cfg.path << ": scenario " << sc.name
              << ": the trajectory is not finite: " << bad << "\n";
    return false;
  }
  return true;
}

int RunSimulate(const SimulateArgs& args) {
  // The plot's driver first: PLplot ends the process when it is missing, and no run should be
  // wasted on an output that cannot be drawn.
  if (!args.plot.empty()) plot::CheckPlotDevice("--plot", args.plot);
  const SimulateConfig cfg = LoadSimulateConfig(args.config);
  // Further designs (--gains): their controllers on the config's plant, scenarios and options.
  const std::vector<std::pair<std::string, Controller>> designs = DesignsOf(cfg, args);
  std::vector<const Scenario*> chosen;
  if (!args.scenario.empty()) {
    chosen.push_back(&cfg.FindScenario(args.scenario));
  } else {
    for (const auto& s : cfg.scenarios) chosen.push_back(&s);
  }
  const bool several = chosen.size() > 1;
  CheckBeforeRunning(cfg, args, chosen);
  PrintSetting(cfg);

  nlohmann::json metrics_json = {{"config", cfg.path},
                                 {"plant", cfg.plant_path},
                                 {"controller", ControllerJson(cfg.controller)},
                                 {"scenarios", nlohmann::json::object()}};
  std::vector<std::pair<std::string, std::string>> files;
  std::vector<std::pair<std::string, plot::Figure>> plots;
  bool failed = false;
  for (const Scenario* sc : chosen) {
    std::vector<SimResult> results;  // per design, for the plot
    for (std::size_t d = 0; d < designs.size(); ++d) {
      const Controller& controller = designs[d].second;
      if (d > 0)
        std::cout << "design " << designs[d].first << " (--gains)\n"
                  << ControllerSummary(cfg.plant, controller);
      SimResult r = RunScenario(cfg, controller, *sc, args.quiet);
      if (!Usable(cfg, *sc, r)) {
        failed = true;
        continue;
      }
      const Metrics m = ComputeMetrics(cfg.plant, *sc, r, cfg.metrics);
      std::cout << MetricsTable(cfg.plant, *sc, m) << "\n";
      if (d == 0) {
        metrics_json["scenarios"][sc->name] = MetricsJson(cfg.plant, m);
        if (!args.trajectory.empty()) {
          files.emplace_back(TrajectoryPath(args.trajectory, sc->name, several),
                             TrajectoryCsv(cfg.plant, cfg.controller, r.trajectory));
        }
      } else {
        metrics_json["designs"][designs[d].first][sc->name] = MetricsJson(cfg.plant, m);
      }
      results.push_back(std::move(r));
    }
    if (!args.plot.empty() && results.size() == designs.size()) {
      std::vector<plot::SimulatedRun> runs;
      for (std::size_t d = 0; d < designs.size(); ++d)
        runs.push_back({designs[d].first, &results[d].trajectory});
      plots.emplace_back(PlotPath(args.plot, sc->name, several),
                         plot::SimulateFigure(cfg.plant, *sc, runs));
    }
  }
  // Nothing is written when any scenario failed: no partial or NaN results.
  if (failed) return kExitNumerical;
  if (!args.metrics_json.empty())
    files.emplace_back(args.metrics_json, metrics_json.dump(2) + "\n");
  for (const auto& [path, content] : files) {
    WriteFileAtomic(path, content);
    std::cout << "wrote " << path << "\n";
  }
  for (const auto& [path, figure] : plots) {
    plot::WritePlot(figure, path);
    std::cout << "wrote " << path << "\n";
  }
  return kExitOk;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd =
      app.add_subcommand("simulate", "Simulate the closed loop of a config's scenarios");
  cmd->add_option("CONFIG", args->config, "simulate config (YAML)")->required();
  cmd->add_option("--scenario", args->scenario, "run only this named scenario");
  cmd->add_option("-o,--output", args->trajectory,
                  "trajectory CSV (TRAJ_<scenario>.csv when several scenarios run)")
      ->check(NonEmptyPath());
  cmd->add_option("--metrics-json", args->metrics_json, "metrics of every scenario as JSON")
      ->check(NonEmptyPath());
  cmd->add_flag("--quiet", args->quiet, "no progress line (a run over 1 s shows one on stderr)");
  cmd->add_option("--plot", args->plot,
                  "draw positions with targets, inputs with limits and H_d (.png or .svg; "
                  "PLOT_<scenario>.png "
                  "when several scenarios run)")
      ->check(NonEmptyPath());
  cmd->add_option("--gains", args->gains,
                  "another design (gain file) to run on the config's plant and scenarios and "
                  "overlay in the plot "
                  "(repeatable); its metrics are printed and go to --metrics-json under designs")
      ->check(NonEmptyPath());
  AddWorkLimitOptions(cmd, args->limits);
  cmd->callback([args, &action] { action = [args] { return RunSimulate(*args); }; });
}

}  // namespace pbtune::cli
