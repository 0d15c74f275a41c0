// pbtune analyze GAINS... [--plant PLANT] [--json OUT.json] [--sample-rate HZ]
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "commands.hpp"
#include "pbtune/analyze/analyze.hpp"
#include "pbtune/error.hpp"
#include "pbtune/io/analyze_output.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/plot/figures.hpp"

namespace pbtune::cli {
namespace {

struct AnalyzeArgs {
  std::vector<std::string> files;
  std::string plant;
  std::string json;
  std::string plot;
  double sample_rate{0.0};  // Hz; 0: each file's sample_rate, else 1000
  AnalyzeOptions options;
};

// One design: its plant, controller, target and rate, as verify reads a gain file.
struct Design {
  std::string file, plant_path;
  Plant plant;
  Controller controller;
  Vec target;
  double sample_rate{1000.0};
  Analysis analysis;
};

Design LoadDesign(const std::string& file, const AnalyzeArgs& args) {
  Design d;
  d.file = file;
  if (IsSimulateConfig(file)) {
    throw InputError(file +
                     ": is a simulate config; analyze takes gain files (configs/gains/*.yaml)");
  }
  if (!args.plant.empty()) {
    d.plant_path = args.plant;
    d.plant = LoadPlantFile(args.plant);
  } else if (!LoadGainFilePlant(file, d.plant, d.plant_path)) {
    throw InputError(file + ": a gain file that names no plant needs --plant PLANT");
  }
  const GainFile g = LoadGainFile(file, d.plant);
  d.controller = g.controller;
  d.target = Vec::Ones(d.plant.m());
  if (g.target.size() == d.plant.n() && d.plant.n() != d.plant.m()) {
    d.target = g.target.tail(d.plant.m());
  } else if (g.target.size()) {
    d.target = g.target;
  }
  d.sample_rate = args.sample_rate > 0.0 ? args.sample_rate
                  : g.sample_rate > 0.0  ? g.sample_rate
                                         : 1000.0;
  return d;
}

// Whether every number of the analysis is finite (a result file holds no NaN or infinity).
bool Finite(const Analysis& a) {
  auto all = [](const std::vector<double>& v) {
    for (double x : v)
      if (!std::isfinite(x)) return false;
    return true;
  };
  for (const CompensatorBode& b : a.bode) {
    if (!all(b.magnitude) || !all(b.magnitude_db) || !all(b.phase)) return false;
  }
  for (const auto* modes : {&a.continuous, &a.sampled}) {
    for (const Mode& m : *modes) {
      if (!std::isfinite(m.s.real()) || !std::isfinite(m.s.imag()) || !std::isfinite(m.damping))
        return false;
    }
  }
  for (const auto* loops : {&a.loops, &a.sampled_loops}) {
    for (const LoopMargins& l : *loops) {
      for (const auto& z : l.response) {
        if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) return false;
      }
    }
  }
  return true;
}

int RunAnalyze(const AnalyzeArgs& args) {
  if (!args.plot.empty()) plot::CheckPlotDevice("--plot", args.plot);
  std::vector<Design> designs;
  for (const std::string& f : args.files) designs.push_back(LoadDesign(f, args));
  for (const Design& d : designs) {
    if (d.plant.m() != designs[0].plant.m()) {
      throw InputError(d.file + ": its plant has " + std::to_string(d.plant.m()) +
                       " actuated joints, " + designs[0].file + "'s has " +
                       std::to_string(designs[0].plant.m()) +
                       "; designs analysed together share the joints");
    }
  }
  std::vector<OutputPath> outputs;
  if (!args.json.empty()) outputs.push_back({"--json", args.json});
  if (!args.plot.empty()) outputs.push_back({"--plot", args.plot});
  CheckOutputPaths(outputs);
  nlohmann::json out = {{"designs", nlohmann::json::array()}};
  for (Design& d : designs) {
    AnalyzeOptions options = args.options;
    options.sample_rate = d.sample_rate;
    d.analysis = Analyze(d.plant, d.controller, d.target, options);
    if (!Finite(d.analysis)) {
      throw NumericalError(d.file + ": the analysis is not finite (a singular linearisation?)");
    }
    std::cout << "analyze " << d.file << " on " << d.plant.name << " (" << d.plant_path << "), "
              << ToString(d.controller.type) << ", target q_a* = (";
    for (int i = 0; i < d.target.size(); ++i) std::cout << (i ? ", " : "") << d.target[i];
    std::cout << ") " << d.plant.PositionUnit() << "\n"
              << AnalysisTable(d.plant, d.controller, d.analysis) << "\n";
    nlohmann::json j = AnalysisJson(d.plant, d.controller, d.analysis);
    j["file"] = d.file, j["plant"] = d.plant_path;
    out["designs"].push_back(j);
  }
  if (!args.json.empty()) {
    WriteFileAtomic(args.json, out.dump(2) + "\n");
    std::cout << "wrote " << args.json << "\n";
  }
  if (!args.plot.empty()) {
    std::vector<plot::AnalyzedDesign> shown;
    for (const Design& d : designs) {
      shown.push_back({std::filesystem::path(d.file).stem().string(), &d.analysis});
    }
    plot::WritePlot(plot::AnalyzeFigure(designs[0].plant, shown), args.plot);
    std::cout << "wrote " << args.plot << "\n";
  }
  return kExitOk;
}

}  // namespace

void AddAnalyzeCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "Frequency analysis of gain files: compensator Bode (24), closed-loop modes, loop margins");
  cmd->add_option("GAINS", args->files, "gain file(s) (YAML)")->required();
  cmd->add_option("--plant", args->plant, "plant file (required for a gain file that names none)")
      ->check(NonEmptyPath());
  cmd->add_option("--json", args->json, "write the analysis (with the Bode and loop grids) as JSON")
      ->check(NonEmptyPath());
  cmd->add_option("--plot", args->plot,
                  "draw the compensators' Bode (Fig. 1 style) and the broken loops with their "
                  "margins (.png or .svg)")
      ->check(NonEmptyPath());
  cmd->add_option(
         "--sample-rate", args->sample_rate,
         "Hz, controller rate of the sampled modes (default: the file's sample_rate, else 1000)")
      ->check(FiniteNumber() & RuleOf(&AnalyzeOptions::sample_rate));
  cmd->add_option("--points-per-decade", args->options.points_per_decade,
                  "Bode grid points per decade (2 to 10000; default 50)")
      ->check(RuleOf(&AnalyzeOptions::points_per_decade));
  cmd->add_option("--decades", args->options.decades,
                  "decades of the Bode grid beyond the corner frequencies (0 < d <= 6; default 1)")
      ->check(FiniteNumber() & RuleOf(&AnalyzeOptions::decades));
  cmd->callback([args, &action] { action = [args] { return RunAnalyze(*args); }; });
}

}  // namespace pbtune::cli
