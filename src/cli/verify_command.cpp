// pbtune verify FILE [--plant PLANT] [--junit OUT.xml] [--json OUT.json]
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "commands.hpp"
#include "pbtune/files.hpp"
#include "pbtune/config.hpp"
#include "pbtune/error.hpp"
#include "pbtune/output.hpp"
#include "pbtune/verify.hpp"

namespace pbtune::cli {
namespace {

struct VerifyArgs {
  std::string file;
  std::string plant;
  std::string junit;
  std::string json;
  VerifyOptions options;
};

int RunVerify(const VerifyArgs& args) {
  Plant plant;
  Controller controller;
  std::vector<Vec> targets;
  ExpectedFailures expected;
  std::string plant_path;
  VerifyOptions options = args.options;
  if (IsSimulateConfig(args.file)) {
    const SimulateConfig cfg = LoadSimulateConfig(args.file, GainRules::kReport);
    plant = args.plant.empty() ? cfg.plant : LoadPlantFile(args.plant);
    plant_path = args.plant.empty() ? cfg.plant_path : args.plant;
    controller = cfg.controller;
    for (const Scenario& s : cfg.scenarios) {
      bool seen = false;
      for (const Vec& t : targets) seen = seen || t == s.target;
      if (!seen) targets.push_back(s.target);
    }
    expected = cfg.expected_failures;
    if (cfg.options.mode == SimMode::kSampled) options.sample_rate = cfg.options.sample_rate;
  } else {
    if (!args.plant.empty()) {
      plant_path = args.plant;
      plant = LoadPlantFile(plant_path);
    } else if (!LoadGainFilePlant(args.file, plant, plant_path)) {
      throw InputError(args.file + ": a gain file that names no plant needs --plant PLANT");
    }
    const GainFile g = LoadGainFile(args.file, plant, GainRules::kReport);
    controller = g.controller;
    // Without a target in the file: 1 rad (or m) on every actuated joint.
    targets.push_back(g.target.size() ? g.target : Vec::Ones(plant.m()));
    expected = g.expected_failures;
  }
  std::vector<OutputPath> outputs;
  if (!args.junit.empty()) outputs.push_back({"--junit", args.junit});
  if (!args.json.empty()) outputs.push_back({"--json", args.json});
  CheckOutputPaths(outputs);
  std::cout << "verify " << args.file << " on " << plant.name << " (" << plant_path << "), "
            << ToString(controller.type) << "\n";
  const VerifyReport report = Verify(plant, controller, targets, options);
  std::cout << VerifyTable(report, expected);
  std::cout << (report.passed() ? "all checks hold" : std::to_string(report.failures()) + " check(s) fail")
            << "\n";
  if (!args.junit.empty()) WriteFileAtomic(args.junit, VerifyJunit(report, args.file));
  if (!args.json.empty()) {
    WriteFileAtomic(args.json, VerifyJson(report, args.file, expected).dump(2) + "\n");
  }
  return report.passed() ? kExitOk : kExitCheckFailed;
}

}  // namespace

void AddVerifyCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify", "Check a gain file or simulate config against the theory's conditions (exit 1 if any fails)");
  cmd->add_option("FILE", args->file, "gain file or simulate config (YAML)")->required();
  cmd->add_option("--plant", args->plant, "plant file (required for a gain file that names none)")
      ->check(NonEmptyPath());
  cmd->add_option("--junit", args->junit, "write JUnit XML (one testcase per check and joint)")
      ->check(NonEmptyPath());
  cmd->add_option("--json", args->json, "write the checks as JSON")->check(NonEmptyPath());
  cmd->add_option("--seed", args->options.seed, "seed of the certificate's random initial states");
  cmd->add_option("--random-states", args->options.random_states,
                  "random initial states of the energy certificate (at most 10000; each is a simulation)")
      ->check(CLI::Range(0, 10000));
  cmd->callback([args, &action] { action = [args] { return RunVerify(*args); }; });
}

}  // namespace pbtune::cli
