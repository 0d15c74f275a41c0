// Loading of an identify config (configs/identify/*.yaml).
#pragma once

#include <string>

#include "pbtune/identify/identify.hpp"

namespace pbtune {

// Loads an identify config (schema in docs/formats.md); InputError naming file, line and key.
IdentifyConfig LoadIdentifyConfig(const std::string& path);

}  // namespace pbtune
