// Loading of an identify config (configs/identify/*.yaml): the algorithm's options
// (IdentifyConfig) with what only the loader knows, the files (the config's, the plant's, the
// logs' column specs) and, for method friction_map, the friction map's tables and runs.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pbtune/identify/friction_map.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/io/log_reader.hpp"

namespace pbtune {

// A friction map table: a CSV of steady (velocity, friction) points of one coordinate.
struct FrictionTableSpec {
  std::string file;
  int coordinate{0};
  Column velocity;  // to rad/s (m/s)
  Column friction;  // to N m (N)
};

// A log with constant-velocity runs of one coordinate: each steady part [t0, t1] gives a point
// (SteadyFriction).
struct FrictionRunSpec {
  LogSpec log;
  int coordinate{0};
  std::vector<std::pair<double, double>> steady;  // s
  std::string key;  // the config's key of the entry ("friction_map.runs[0]"), for messages
};

struct FrictionMapSpec {
  FrictionMapOptions options;
  std::vector<FrictionTableSpec> tables;
  std::vector<FrictionRunSpec> runs;
};

struct IdentifySetup {
  std::string path;          // the config file
  std::string plant_path;    // the nominal plant's file; empty when the plant is inline
  std::string plant_sha256;  // inline plant: the SHA-256 of the config file (hex)
  // IdentifyConfig::label is the config's path, plant_label PlantProvenance().
  IdentifyConfig config;
  std::vector<LogSpec> estimation, validation;  // methods inverse_dynamics and output_error
  bool friction_map{false};                     // method friction_map
  FrictionMapSpec map;
  bool PlantInline() const { return plant_path.empty(); }
  // The plant file's path, or "inline in <config path>".
  std::string PlantProvenance() const;
};

// Loads an identify config (schema in docs/formats.md); InputError naming file, line and key.
// The plant may be a path, {file, ideal, actuator_limit} or a plant file's mapping inline (then
// its messages name the config file's line and the key below `plant`).
IdentifySetup LoadIdentifyConfig(const std::string& path);

// The friction map's points per coordinate (plant.n() lists): each table's rows and each run's
// steady parts. InputError naming file, row and column (a table) or the config's key (a run).
std::vector<std::vector<FrictionPoint>> ReadFrictionMapPoints(const IdentifySetup& setup);
// One table from its content `text` (spec.file names it in messages).
std::vector<FrictionPoint> ReadFrictionTableText(std::string text, const FrictionTableSpec& spec,
                                                 const Plant& plant);

}  // namespace pbtune
