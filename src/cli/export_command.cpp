// pbtune export FILE --format c|ros2-control|matlab [--format ...] -o OUT [--plant PLANT] [--name NAME]
#include <filesystem>
#include <iostream>
#include <set>

#include "commands.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/error.hpp"
#include "pbtune/export/export.hpp"
#include "pbtune/io/files.hpp"

namespace pbtune::cli {
namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  std::string file;
  std::vector<std::string> formats;
  std::string output;
  std::string plant;
  std::string name;
};

// OUT without an extension an export writes (.h, .c, .yaml, .yml, .m).
fs::path BaseOf(const fs::path& out) {
  const std::string ext = out.extension().string();
  if (ext == ".h" || ext == ".c" || ext == ".yaml" || ext == ".yml" || ext == ".m") {
    return out.parent_path() / out.stem();
  }
  return out;
}

// Throws when `out` is (a link to) one of the files the export read.
void RefuseInputs(const std::string& out, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    const bool same = fs::exists(out, ec) && fs::equivalent(out, in, ec);
    if (same || fs::weakly_canonical(out, ec) == fs::weakly_canonical(in, ec)) {
      throw InputError(out + ": refusing to write over " + in + ", a file this export reads");
    }
  }
}

int RunExport(const ExportArgs& args) {
  Plant plant;
  Controller controller;
  SimOptions options;
  ExportProvenance provenance;
  provenance.source = args.file;
  std::vector<std::string> inputs{args.file, args.plant};
  if (IsSimulateConfig(args.file)) {
    const SimulateConfig cfg = LoadSimulateConfig(args.file);
    plant = args.plant.empty() ? cfg.plant : LoadPlantFile(args.plant);
    provenance.plant = args.plant.empty() ? cfg.plant_path : args.plant;
    controller = cfg.controller;
    options = cfg.options;
    inputs.push_back(cfg.plant_path);
    inputs.push_back(cfg.controller_path);
    if (!cfg.controller_path.empty()) {
      provenance.description = "controller from " + cfg.controller_path + " (SHA-256 " +
                               Sha256OfFile(cfg.controller_path) + ")";
    }
  } else {
    if (!args.plant.empty()) {
      provenance.plant = args.plant;
      plant = LoadPlantFile(args.plant);
    } else if (!LoadGainFilePlant(args.file, plant, provenance.plant)) {
      throw InputError(args.file + ": a gain file that names no plant needs --plant PLANT");
    }
    inputs.push_back(provenance.plant);
    const GainFile g = LoadGainFile(args.file, plant);
    if (!(g.sample_rate > 0.0)) {
      throw InputError(args.file +
                       ": sample_rate: missing; an export needs the controller rate (Hz) the gains "
                       "were designed at (add e.g. `sample_rate: 1000  # Hz`)");
    }
    controller = g.controller;
    options.sample_rate = g.sample_rate;  // sampled, 1 plant step per sample, quantised
    provenance.description = g.description;
  }
  provenance.source_sha256 = Sha256OfFile(args.file);
  provenance.plant_sha256 = Sha256OfFile(provenance.plant);
  const DiscreteLaw law = MakeDiscreteLaw(controller, plant, options, provenance);

  const fs::path out(args.output);
  const bool single = args.formats.size() == 1;
  const fs::path base = BaseOf(out);
  const std::string name = args.name.empty() ? IdentifierFromStem(base.filename().string()) : args.name;
  std::vector<std::pair<std::string, std::string>> files;
  std::set<std::string> seen;
  for (const std::string& format : args.formats) {
    if (!seen.insert(format).second) continue;
    if (format == "c") {
      const fs::path header = fs::path(base).concat(".h"), source = fs::path(base).concat(".c");
      const CExport c = ExportC(law, name, header.filename().string());
      files.emplace_back(header.string(), c.header);
      files.emplace_back(source.string(), c.source);
    } else if (format == "ros2-control") {
      const std::string ext = out.extension().string();
      const fs::path path = single && (ext == ".yaml" || ext == ".yml") ? out : fs::path(base).concat(".yaml");
      files.emplace_back(path.string(), ExportRos2Control(law, name));
    } else {
      files.emplace_back(fs::path(base).concat(".m").string(), ExportMatlab(law, name));
    }
  }
  for (const auto& [path, content] : files) RefuseInputs(path, inputs);
  for (const auto& [path, content] : files) {
    WriteFileAtomic(path, content);
    std::cout << "wrote " << path << "\n";
  }
  return kExitOk;
}

}  // namespace

void AddExportCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write the discrete-time law the sampled simulator runs as C99, ros2_control "
                "parameters or a MATLAB script");
  cmd->add_option("FILE", args->file, "gain file (with sample_rate) or sampled simulate config")
      ->required();
  cmd->add_option("-f,--format", args->formats, "c, ros2-control or matlab (repeatable)")
      ->required()
      ->check(CLI::IsMember({"c", "ros2-control", "matlab"}));
  cmd->add_option("-o,--output", args->output,
                  "output path: c writes OUT.h and OUT.c, ros2-control OUT.yaml, matlab OUT.m "
                  "(an extension .h/.c/.yaml/.m on OUT is replaced)")
      ->required();
  cmd->add_option("--plant", args->plant, "plant file (replaces the one FILE names)");
  cmd->add_option("--name", args->name,
                  "C symbol prefix, ros2 controller and MATLAB struct name (default: OUT's stem)");
  cmd->callback([args, &action] { action = [args] { return RunExport(*args); }; });
}

}  // namespace pbtune::cli
