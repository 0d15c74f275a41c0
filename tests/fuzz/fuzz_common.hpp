// The loaders under fuzzing, shared by the libFuzzer targets (tests/fuzz/fuzz_loader.cpp) and
// by the replay of the committed corpus and regression inputs in reliability_test.
// A loader may accept an input or throw pbtune::Error (exit 2 or 3 in the CLI); anything else
// (another exception, a crash, a sanitizer report) is a bug.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "pbtune/error.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/identify_config.hpp"
#include "pbtune/io/log_reader.hpp"
#include "pbtune/io/tune_spec_loader.hpp"
#include "pbtune/tune/tune_spec.hpp"

namespace pbtune::fuzz {

// The targets: the YAML loaders (simulate config, plant, tune spec, identify config, gain file)
// and the CSV log reader.
inline const char* const kTargets[] = {"simulate_config", "plant",     "tune_spec",
                                       "identify_config", "gain_file", "csv_log"};

// A folder with a valid plant file (plant.yaml) that fuzzed configs may reference; removed at
// exit.
struct ScratchFolder {
  std::string path;
  ScratchFolder() {
    const char* tmp = std::getenv("TMPDIR");
    path = std::string(tmp && *tmp ? tmp : "/tmp") + "/pbtune_fuzz_" + std::to_string(::getpid());
    std::filesystem::create_directories(path);
    std::ofstream(path + "/plant.yaml")
        << "family: single_axis\njoint: revolute\ncoordinates: [axis]\n"
           "parameters: {inertia: 0.01}\ndamping: [0.05]\n"
           "actuator: {limit: [0.5], force_per_amp: [0.1]}\n";
  }
  ~ScratchFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};
inline const std::string& Scratch() {
  static const ScratchFolder folder;
  return folder.path;
}

// The columns of a log of that axis: t[s], q[rad], u[N m].
inline LogSpec AxisLogSpec(const std::string& file) {
  LogSpec spec;
  spec.file = file;
  spec.time.name = "t[s]";
  spec.positions.resize(1);
  spec.positions[0].name = "q[rad]";
  spec.inputs.resize(1);
  spec.inputs[0].name = "u[N m]";
  return spec;
}

inline const Plant& AxisPlant() {
  static const Plant plant = LoadPlantFile(Scratch() + "/plant.yaml");
  return plant;
}

// Runs one input through `target`: "" when accepted, the message of a pbtune::Error otherwise.
// Any other exception escapes (libFuzzer reports it as a crash).
inline std::string RunOne(const std::string& target, const std::string& data) {
  try {
    if (target == "csv_log") {
      ReadLogText(data, AxisLogSpec("input.csv"), AxisPlant());
      return "";
    }
    const std::string path = Scratch() + "/input.yaml";
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out << data;
    }
    if (target == "simulate_config") {
      LoadSimulateConfig(path);
    } else if (target == "plant") {
      LoadPlantFile(path);
    } else if (target == "tune_spec") {
      LoadTuneSpec(path);
    } else if (target == "identify_config") {
      LoadIdentifyConfig(path);
    } else if (target == "gain_file") {
      LoadGainFile(path, AxisPlant());
    } else {
      throw std::logic_error("unknown fuzz target " + target);
    }
  } catch (const Error& e) {
    return e.what();  // an input error or numerical failure: the answer pbtune is meant to give
  }
  return "";
}

}  // namespace pbtune::fuzz
