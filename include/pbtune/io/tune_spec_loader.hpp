// Loading of a tune spec (configs/tune/*.yaml; schema in docs/formats.md) with the same checks
// as every pbtune file: an InputError naming file, line, key and what was expected.
#pragma once

#include <string>

#include "pbtune/tune/tune_spec.hpp"

namespace pbtune {

TuneSpec LoadTuneSpec(const std::string& path);

}  // namespace pbtune
