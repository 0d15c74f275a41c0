// pbtune identify CONFIG [-o PLANT.yaml] [--report-json FILE] [--method M] [--plot FILE]
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "commands.hpp"
#include "pbtune/error.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/friction_map_output.hpp"
#include "pbtune/io/identify_config.hpp"
#include "pbtune/io/identify_output.hpp"
#include "pbtune/io/log_reader.hpp"
#include "pbtune/plot/figures.hpp"
#include "progress_line.hpp"

namespace pbtune::cli {
namespace {

struct IdentifyArgs {
  std::string config;
  std::string output;
  std::string report_json;
  std::string method;
  double max_steps{0.0};
  bool require_convergence{false};
  bool quiet{false};
  std::string validate;
  std::string plot;
};

void WriteIdentifyPlot(const IdentifyResult& r, const std::string& path) {
  if (path.empty()) return;
  plot::WritePlot(plot::IdentifyFigure(r), path);
  std::cout << "wrote " << path << "\n";
}

void WriteJson(const std::string& path, const nlohmann::json& j) {
  if (path.empty()) return;
  WriteFileAtomic(path, j.dump(2) + "\n");
  std::cout << "wrote " << path << "\n";
}

// Every file the command writes is checked before any work (none overwrites an input).
void CheckOutputs(const IdentifyArgs& args) {
  std::vector<OutputPath> outputs;
  if (!args.output.empty()) outputs.push_back({"-o", args.output});
  if (!args.report_json.empty()) outputs.push_back({"--report-json", args.report_json});
  if (!args.plot.empty()) outputs.push_back({"--plot", args.plot});
  CheckOutputPaths(outputs);
}

std::vector<LogData> ReadLogs(const std::vector<LogSpec>& specs, const Plant& plant) {
  std::vector<LogData> logs;
  for (const LogSpec& s : specs) logs.push_back(ReadLog(s, plant));
  return logs;
}

// --validate PLANT: the figures of a given plant on the logs, nothing fitted.
int RunValidate(const IdentifyArgs& args, const IdentifySetup& setup,
                const std::vector<LogData>& estimation, const std::vector<LogData>& validation) {
  const IdentifyConfig& cfg = setup.config;
  if (!args.output.empty())
    throw InputError("--validate " + args.validate + ": -o is not allowed (nothing is fitted)");
  const Plant plant = LoadPlantFile(args.validate);
  if (plant.params.family != cfg.plant.params.family ||
      plant.coordinates != cfg.plant.coordinates) {
    throw InputError(args.validate + ": coordinates: expected the family and coordinates of " +
                     setup.PlantProvenance() + " (the config's plant)");
  }
  const IdentifyResult r = Validate(cfg, plant, estimation, validation);
  std::cout << "validate " << args.validate << " (no fit)\n" << IdentifyReport(setup, r);
  if (!args.report_json.empty()) {
    nlohmann::json j = IdentifyJson(setup, r);
    j["validated_plant"] = args.validate;
    WriteJson(args.report_json, j);
  }
  WriteIdentifyPlot(r, args.plot);
  return kExitOk;
}

// The fit by inverse dynamics or output error, its report and files.
int RunFit(const IdentifyArgs& args, const IdentifySetup& setup,
           const std::vector<LogData>& estimation, const std::vector<LogData>& validation) {
  const auto start = std::chrono::steady_clock::now();
  // Solves that take over a second show their iterations (the cost Ceres minimises).
  IdentifyResult r;
  {
    ProgressLine line(args.quiet, 1.0);
    r = Identify(setup.config, estimation, validation, [&line](const IdentifyIteration& it) {
      const double elapsed = line.Elapsed();
      if (!line.Due(elapsed)) return;
      line.Show("identify: " + it.stage + ": iteration " + std::to_string(it.iteration) +
                    ", cost " + Fmt(it.cost) + ", " + Fmt(elapsed, 3) + " s elapsed",
                elapsed);
    });
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << IdentifyReport(setup, r) << "solved in " << seconds << " s: " << r.termination
            << "\n";
  if (!r.usable()) {
    for (const std::string& w : r.warnings) std::cerr << "pbtune: warning: identify: " << w << "\n";
  }
  WriteJson(args.report_json, IdentifyJson(setup, r));
  if (!args.output.empty()) {
    WriteFileAtomic(args.output, IdentifiedPlantFile(setup, r, args.output));
    std::cout << "wrote " << args.output << "\n";
  }
  WriteIdentifyPlot(r, args.plot);
  return kExitOk;
}

// Method friction_map: the points of the tables and runs, fitted with the friction law.
int RunFrictionMap(const IdentifyArgs& args, const IdentifySetup& setup) {
  for (const auto& [flag, given] :
       {std::pair<const char*, bool>{"--validate", !args.validate.empty()},
        {"--method", !args.method.empty()},
        {"--plot", !args.plot.empty()}}) {
    if (given)
      throw InputError(std::string(flag) + ": not available for method friction_map (" +
                       setup.path + ")");
  }
  const std::vector<std::vector<FrictionPoint>> points = ReadFrictionMapPoints(setup);
  CheckOutputs(args);
  std::size_t total = 0;
  for (const auto& p : points) total += p.size();
  std::cout << "identify " << args.config << ": friction_map, " << setup.config.free.size()
            << " free parameter(s), " << total << " point(s) from " << setup.map.tables.size()
            << " table(s) and " << setup.map.runs.size() << " run log(s)" << std::endl;
  const FrictionMapResult r =
      FitFrictionMap(setup.config.plant, setup.config.free, points, setup.map.options, setup.path);
  if (args.require_convergence && !r.usable())
    throw NumericalError("identify: " + r.message + " (--require-convergence is set)");
  std::cout << FrictionMapReport(setup, points, r);
  for (const std::string& w : r.warnings) std::cerr << "pbtune: warning: identify: " << w << "\n";
  WriteJson(args.report_json, FrictionMapJson(setup, points, r));
  if (!args.output.empty()) {
    WriteFileAtomic(args.output, FrictionMapPlantFile(setup, r, args.output));
    std::cout << "wrote " << args.output << "\n";
  }
  return kExitOk;
}

int RunIdentify(const IdentifyArgs& args) {
  if (!args.plot.empty()) plot::CheckPlotDevice("--plot", args.plot);
  IdentifySetup setup = LoadIdentifyConfig(args.config);
  if (setup.friction_map) return RunFrictionMap(args, setup);
  IdentifyConfig& cfg = setup.config;
  if (!args.method.empty()) ParseIdMethod(args.method, cfg.method);  // CLI11 checked the name
  if (args.max_steps > 0) cfg.max_steps = args.max_steps;
  if (args.require_convergence) cfg.require_convergence = true;
  const std::vector<LogData> estimation = ReadLogs(setup.estimation, cfg.plant);
  const std::vector<LogData> validation = ReadLogs(setup.validation, cfg.plant);
  CheckOutputs(args);
  std::size_t samples = 0;
  for (const LogData& l : estimation) samples += l.size();
  std::cout << "identify " << args.config << ": " << ToString(cfg.method) << ", " << cfg.free.size()
            << " free parameter(s), " << estimation.size() << " estimation log(s) (" << samples
            << " samples), " << validation.size() << " validation log(s)" << std::endl;
  if (!args.validate.empty()) return RunValidate(args, setup, estimation, validation);
  return RunFit(args, setup, estimation, validation);
}

}  // namespace

void AddIdentifyCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* cmd =
      app.add_subcommand("identify", "Fit friction and plant parameters to logged data (Ceres)");
  cmd->add_option("CONFIG", args->config, "identify config (YAML)")->required();
  cmd->add_option("-o,--output", args->output,
                  "plant file to write, with the estimates and their standard deviations")
      ->check(NonEmptyPath());
  cmd->add_option("--report-json", args->report_json, "write the report as JSON")
      ->check(NonEmptyPath());
  cmd->add_option("--max-steps", args->max_steps,
                  "most output-error RK4 steps per residual evaluation (default 2e8)")
      ->check(FiniteNumber() & CLI::PositiveNumber);
  cmd->add_option("--method", args->method, "override the config's method")
      ->check(CLI::IsMember({"inverse_dynamics", "output_error"}));
  cmd->add_option("--validate", args->validate,
                  "no fit: the figures of this plant file on the config's logs (input error for "
                  "inverse dynamics, "
                  "simulated position error for output error)");
  cmd->add_option(
         "--plot", args->plot,
         "draw the identified friction force against velocity with its +-2 sd band (.png or .svg)")
      ->check(NonEmptyPath());
  cmd->add_flag(
      "--require-convergence", args->require_convergence,
      "a solve that stops without converging (max_iterations) is a numerical failure (exit 3), "
      "not a warning");
  cmd->add_flag("--quiet", args->quiet, "no progress line (a fit over 1 s shows one on stderr)");
  cmd->callback([args, &action] { action = [args] { return RunIdentify(*args); }; });
}

}  // namespace pbtune::cli
