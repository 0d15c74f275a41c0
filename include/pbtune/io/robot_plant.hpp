// A Plant (model/plant.hpp, family chain) from a URDF and its overlay (io/urdf_plant.hpp), and
// the files a plant is made of. Every loader that accepts a plant file (LoadPlantFile and the
// `plant:` entries of simulate configs, gain files, tune specs and identify configs) accepts an
// overlay too: a YAML file with a `urdf:` key is an overlay.
//
// The conversion keeps the name, the coordinates (a joint's link is named after the joint, a
// flexible joint's motor "<joint>_motor"), the actuator limits and force per amp, the encoder
// resolutions and the friction per coordinate (per direction, friction.hpp); it moves every
// viscous term into the plant's damping matrix D (plant.hpp: D_ll = d_l + d_s, D_mm = d_m + d_s,
// D_lm = D_ml = -d_s), so that D is the plant's whole damping structure. No uncertainty.
#pragma once

#include <string>
#include <vector>

#include "pbtune/io/urdf_plant.hpp"
#include "pbtune/model/plant.hpp"

namespace pbtune {

// The plant of a loaded overlay (not validated: LoadPlantFile validates at the overlay).
Plant PlantFromUrdf(const UrdfPlant& urdf);

// The plant of the overlay at `overlay_path` and its URDF, validated (Plant::Validate), the URDF
// recorded as a file read (files.hpp). Throws InputError naming the file, line and key or element.
Plant LoadRobotPlant(const std::string& overlay_path);

// The files a plant file is made of: the file itself, and for an overlay then its URDF (the path
// as resolved from the overlay). Throws InputError when the file is unreadable.
std::vector<std::string> PlantFiles(const std::string& plant_path);

// The plant's SHA-256 for provenance: of the plant file's bytes, or for an overlay of the
// overlay's bytes followed by the URDF's (`cat overlay.yaml robot.urdf | sha256sum`), so that an
// edit of either changes it.
std::string PlantSha256(const std::string& plant_path);

}  // namespace pbtune
