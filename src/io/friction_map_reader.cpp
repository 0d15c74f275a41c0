// The points of a friction map: CSV tables of steady (velocity, friction) points and the steady
// parts of constant-velocity logs.
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "csv_fields.hpp"
#include "format_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/identify_config.hpp"
#include "pbtune/io/log_reader.hpp"

namespace pbtune {
namespace {

using detail::SplitFields;
using detail::Trimmed;

// The next row that is not blank or a comment ('#'); false at the end. Counts rows from 1.
bool NextRow(std::istream& in, std::string& line, long& row) {
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = Trimmed(line);
    if (!t.empty() && t.front() != '#') return true;
  }
  return false;
}

std::size_t IndexOf(const std::vector<std::string>& header, const Column& c,
                    const std::string& file, long row) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == c.name) return i;
  }
  std::string list;
  for (const auto& h : header) list += (list.empty() ? "" : ", ") + h;
  throw InputError(file + ": row " + std::to_string(row) + ": no column '" + c.name +
                   "' in the header (columns: " + list + ")");
}

}  // namespace

std::vector<FrictionPoint> ReadFrictionTableText(std::string text, const FrictionTableSpec& spec,
                                                 const Plant& plant) {
  StripByteOrderMark(text);
  const std::string& file = spec.file;
  std::istringstream in(text);
  std::string line;
  long row = 0;
  if (!NextRow(in, line, row))
    throw InputError(file + ": no header row (expected the names of the columns)");
  const std::vector<std::string> header = SplitFields(line);
  const Column* columns[] = {&spec.velocity, &spec.friction};
  const std::size_t index[] = {IndexOf(header, spec.velocity, file, row),
                               IndexOf(header, spec.friction, file, row)};
  const char* units[] = {plant.VelocityUnit(), plant.ForceUnit()};
  std::vector<FrictionPoint> points;
  while (NextRow(in, line, row)) {
    const std::vector<std::string> fields = SplitFields(line);
    const std::string where = file + ": row " + std::to_string(row);
    if (fields.size() != header.size()) {
      throw InputError(where + ": has " + std::to_string(fields.size()) +
                       " fields; the header has " + std::to_string(header.size()));
    }
    double values[2];
    for (int j = 0; j < 2; ++j) {
      const std::string& field = fields[index[j]];
      char* end = nullptr;
      const double x = std::strtod(field.c_str(), &end);
      const std::string at = where + ": column '" + columns[j]->name + "': ";
      if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(x))
        throw InputError(at + "expected a finite number (" + units[j] + "), got '" + field + "'");
      values[j] = x * columns[j]->scale;
    }
    if (values[0] == 0.0) {
      throw InputError(where + ": column '" + spec.velocity.name +
                       "': velocity 0: a steady friction point needs a non-zero velocity (at "
                       "rest the friction is not a function of the velocity)");
    }
    points.push_back({values[0], values[1], where});
  }
  if (points.empty()) throw InputError(file + ": no rows of (velocity, friction) points");
  return points;
}

std::vector<std::vector<FrictionPoint>> ReadFrictionMapPoints(const IdentifySetup& setup) {
  const Plant& plant = setup.config.plant;
  std::vector<std::vector<FrictionPoint>> points(static_cast<std::size_t>(plant.n()));
  for (const FrictionTableSpec& t : setup.map.tables) {
    const std::vector<FrictionPoint> table = ReadFrictionTableText(ReadInputFile(t.file), t, plant);
    auto& into = points[static_cast<std::size_t>(t.coordinate)];
    into.insert(into.end(), table.begin(), table.end());
  }
  for (const FrictionRunSpec& r : setup.map.runs) {
    const LogData log = ReadLog(r.log, plant);
    for (std::size_t i = 0; i < r.steady.size(); ++i) {
      SteadyRun run{r.coordinate, r.steady[i].first, r.steady[i].second,
                    setup.path + ": " + r.key + ".steady[" + std::to_string(i) + "]"};
      FrictionPoint p = SteadyFriction(log, plant, run);
      if (p.velocity == 0.0) {
        throw InputError(run.label + ": the position does not move over [" + detail::Num(run.t0) +
                         ", " + detail::Num(run.t1) + "] s of " + log.file +
                         "; a steady friction point needs a non-zero velocity");
      }
      points[static_cast<std::size_t>(r.coordinate)].push_back(p);
    }
  }
  return points;
}

}  // namespace pbtune
