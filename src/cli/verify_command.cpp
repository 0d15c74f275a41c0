// pbtune verify FILE [--plant PLANT] [--sample-rate HZ] [--junit OUT.xml] [--json OUT.json]
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "commands.hpp"
#include "pbtune/error.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/verify_output.hpp"
#include "pbtune/verify/verify.hpp"

namespace pbtune::cli {
namespace {

struct VerifyArgs {
  std::string file;
  std::string plant;
  std::string junit;
  std::string json;
  double sample_rate{0.0};  // Hz, a gain file's loop rate; 0: the file's sample_rate, else 1000
  VerifyOptions options;
};

// Adds q_a* to `targets` unless it is there.
void AddTarget(std::vector<VerifyTarget>& targets, const Vec& qa) {
  for (const VerifyTarget& t : targets) {
    if (t.q.size() == 0 && t.q_a == qa) return;
  }
  targets.push_back({qa, Vec()});
}

int RunVerify(const VerifyArgs& args) {
  Plant plant;
  Controller controller;
  std::vector<VerifyTarget> targets;
  std::vector<Scenario> scenarios;
  ExpectedFailures expected;
  std::string plant_path, loop;
  VerifyOptions options = args.options;
  if (IsSimulateConfig(args.file)) {
    const SimulateConfig cfg = LoadSimulateConfig(args.file, GainRules::kReport);
    plant = args.plant.empty() ? cfg.plant : LoadPlantFile(args.plant);
    plant_path = args.plant.empty() ? cfg.plant_path : args.plant;
    controller = cfg.controller;
    scenarios = cfg.scenarios;
    for (const Scenario& s : cfg.scenarios) {
      for (const auto& [time, qa] : s.set_points) AddTarget(targets, qa);
      AddTarget(targets, s.target);
    }
    expected = cfg.expected_failures;
    options.mode = cfg.options.mode;
    options.sample_rate = cfg.options.sample_rate;
    loop = "the config's";
  } else {
    if (!args.plant.empty()) {
      plant_path = args.plant;
      plant = LoadPlantFile(plant_path);
    } else if (!LoadGainFilePlant(args.file, plant, plant_path)) {
      throw InputError(args.file + ": a gain file that names no plant needs --plant PLANT");
    }
    const GainFile g = LoadGainFile(args.file, plant, GainRules::kReport);
    controller = g.controller;
    // Without a target in the file: 1 rad (or m) on every actuated joint. A whole q* (n entries)
    // is checked as given.
    VerifyTarget t{Vec::Ones(plant.m()), Vec()};
    if (g.target.size() == plant.n() && plant.n() != plant.m()) {
      t = {g.target.tail(plant.m()), g.target};
    } else if (g.target.size()) {
      t.q_a = g.target;
    }
    targets.push_back(t);
    Scenario step;
    step.name = "step";
    step.target = t.q_a;
    scenarios.push_back(step);
    expected = g.expected_failures;
    // The rate: --sample-rate, else the gain file's sample_rate, else the rig's usual 1 kHz.
    options.sample_rate = args.sample_rate > 0.0 ? args.sample_rate
                          : g.sample_rate > 0.0  ? g.sample_rate
                                                 : 1000.0;
    loop = args.sample_rate > 0.0 ? "--sample-rate"
           : g.sample_rate > 0.0  ? "the gain file's"
                                  : "default";
  }
  std::vector<OutputPath> outputs;
  if (!args.junit.empty()) outputs.push_back({"--junit", args.junit});
  if (!args.json.empty()) outputs.push_back({"--json", args.json});
  CheckOutputPaths(outputs);
  std::cout << "verify " << args.file << " on " << plant.name << " (" << plant_path << "), "
            << ToString(controller.type) << ", loop ";
  if (options.mode == SimMode::kSampled) {
    std::cout << "sampled at " << options.sample_rate << " Hz";
  } else {
    std::cout << "continuous";
  }
  std::cout << " (" << loop << ")\n";
  const VerifyReport report = Verify(plant, controller, targets, scenarios, options);
  std::cout << VerifyTable(report, expected);
  std::cout << (report.passed() ? "all checks hold"
                                : std::to_string(report.failures()) + " check(s) fail")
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
      "verify",
      "Check a gain file or simulate config against the theory's conditions (exit 1 if any fails)");
  cmd->add_option("FILE", args->file, "gain file or simulate config (YAML)")->required();
  cmd->add_option("--plant", args->plant, "plant file (required for a gain file that names none)")
      ->check(NonEmptyPath());
  cmd->add_option("--junit", args->junit, "write JUnit XML (one testcase per check and joint)")
      ->check(NonEmptyPath());
  cmd->add_option("--json", args->json, "write the checks as JSON")->check(NonEmptyPath());
  cmd->add_option("--sample-rate", args->sample_rate,
                  "Hz, controller rate of a gain file's loop (default: the file's sample_rate, "
                  "else 1000; a simulate config states its own)")
      ->check(FiniteNumber() & RuleOf(&VerifyOptions::sample_rate));
  cmd->add_option("--seed", args->options.seed, "seed of energy_decrease's random initial states");
  cmd->add_option("--random-states", args->options.random_states,
                  "random initial states of energy_decrease (at most 10000; each is a simulation)")
      ->check(RuleOf(&VerifyOptions::random_states));
  cmd->callback([args, &action] { action = [args] { return RunVerify(*args); }; });
}

}  // namespace pbtune::cli
