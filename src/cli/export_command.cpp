// pbtune export FILE --format c|ros2-control|matlab [--format ...] -o OUT [--plant PLANT] [--name
// NAME]
#include <filesystem>
#include <iostream>
#include <set>

#include "commands.hpp"
#include "pbtune/error.hpp"
#include "pbtune/export/export.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/robot_plant.hpp"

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

// One file the export writes: its path, the option and format that name it, and which part.
struct ExportFile {
  std::string format;  // c, ros2-control, matlab
  std::string part;    // c: "header" or "source"
  std::string path;
};

// Every file the formats write, from OUT alone (before anything is read or computed).
std::vector<ExportFile> FilesOf(const ExportArgs& args) {
  const fs::path out(args.output);
  const fs::path base = BaseOf(out);
  const bool single = args.formats.size() == 1;
  std::vector<ExportFile> files;
  std::set<std::string> seen;
  for (const std::string& format : args.formats) {
    if (!seen.insert(format).second) continue;
    if (format == "c") {
      files.push_back({format, "header", fs::path(base).concat(".h").string()});
      files.push_back({format, "source", fs::path(base).concat(".c").string()});
    } else if (format == "ros2-control") {
      const std::string ext = out.extension().string();
      const bool keep = single && (ext == ".yaml" || ext == ".yml");
      files.push_back({format, "", keep ? out.string() : fs::path(base).concat(".yaml").string()});
    } else {
      files.push_back({format, "", fs::path(base).concat(".m").string()});
    }
  }
  return files;
}

// The law of FILE (a gain file or a simulate config) with its provenance. Every file read is
// recorded (files.hpp), so that CheckOutputPaths can refuse to write over it.
DiscreteLaw LoadLaw(const ExportArgs& args) {
  Plant plant;
  Controller controller;
  SimOptions options;
  ExportProvenance provenance;
  Vec target;  // q_a* of a compensated controller's u*: the first scenario's, or the gain file's
  provenance.source = args.file;
  if (IsSimulateConfig(args.file)) {
    const SimulateConfig cfg = LoadSimulateConfig(args.file);
    plant = args.plant.empty() ? cfg.plant : LoadPlantFile(args.plant);
    provenance.plant = args.plant.empty() ? cfg.plant_path : args.plant;
    controller = cfg.controller;
    options = cfg.options;
    if (!cfg.scenarios.empty()) {
      const Scenario& first = cfg.scenarios.front();
      target =
          first.type == ScenarioType::kSetPoints ? first.set_points.front().second : first.target;
    }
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
    const GainFile g = LoadGainFile(args.file, plant);
    if (!(g.sample_rate > 0.0)) {
      throw InputError(args.file +
                       ": sample_rate: missing; an export needs the controller rate (Hz) the gains "
                       "were designed at (add e.g. `sample_rate: 1000  # Hz`)");
    }
    controller = g.controller;
    if (g.target.size() == plant.n() && plant.n() != plant.m()) {
      target = g.target.tail(plant.m());  // the whole q*: its actuated part
    } else {
      target = g.target;
    }
    options.sample_rate = g.sample_rate;  // sampled, 1 plant step per sample, quantised
    provenance.description = g.description;
  }
  provenance.source_sha256 = Sha256OfFile(args.file);
  provenance.plant_sha256 = PlantSha256(provenance.plant);  // an overlay with its URDF
  return MakeDiscreteLaw(controller, plant, options, provenance, target);
}

int RunExport(const ExportArgs& args) {
  const std::vector<ExportFile> files = FilesOf(args);
  const DiscreteLaw law = LoadLaw(args);
  // Before anything is written: no output replaces a file read above or another output.
  std::vector<OutputPath> outputs;
  for (const ExportFile& f : files) {
    outputs.push_back(
        {"-o (--format " + f.format + (f.part.empty() ? "" : " " + f.part) + ")", f.path});
  }
  CheckOutputPaths(outputs);
  const std::string name =
      args.name.empty() ? IdentifierFromStem(BaseOf(args.output).filename().string()) : args.name;
  std::vector<std::string> contents;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const ExportFile& f = files[i];
    if (f.format == "c") {
      const CExport c = ExportC(law, name, fs::path(files[i].path).filename().string());
      contents.push_back(c.header);
      contents.push_back(c.source);
      ++i;  // the source follows its header
    } else if (f.format == "ros2-control") {
      contents.push_back(ExportRos2Control(law, name));
    } else {
      contents.push_back(ExportMatlab(law, name));
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    WriteFileAtomic(files[i].path, contents[i]);
    std::cout << "wrote " << files[i].path << "\n";
  }
  return kExitOk;
}

}  // namespace

void AddExportCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write the discrete-time law the sampled simulator runs as C99, ros2_control "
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
