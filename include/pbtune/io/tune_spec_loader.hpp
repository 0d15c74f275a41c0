// Loading of a tune spec (configs/tune/*.yaml; schema in docs/formats.md) with the same checks
// as every pbtune file: an InputError naming file, line, key and what was expected.
#pragma once

#include <string>

#include "pbtune/tune/tune_spec.hpp"

namespace pbtune {

// A tune spec with the files it was read from: `spec` is the algorithm's input (no paths); the
// paths are for the tuned gain file's provenance and for messages.
struct TuneSpecFile {
  std::string path;        // the spec file, as the user named it
  std::string plant_path;  // the plant file the spec names, resolved against the spec's folder
  TuneSpec spec;
};
TuneSpecFile LoadTuneSpecFile(const std::string& path);
// The spec alone, for a caller that needs no provenance.
TuneSpec LoadTuneSpec(const std::string& path);

}  // namespace pbtune
