// CSV logs for identification (ReadLog).
#include "pbtune/io/log_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "csv_fields.hpp"
#include "format_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/io/files.hpp"

namespace pbtune {
namespace {

using detail::Num;

using detail::SplitFields;
using detail::Trimmed;

// Skips comments and blank lines up to the header row (counting rows) and splits it.
std::vector<std::string> ReadHeader(std::istream& in, const std::string& file, long& row) {
  std::string line;
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = Trimmed(line);
    if (t.empty() || t.front() == '#') continue;
    return SplitFields(line);
  }
  throw InputError(file + ": no header row (expected the names of the columns)");
}

// The header's index of every wanted column; an InputError listing the header when one is missing.
std::vector<std::size_t> ColumnIndices(const std::vector<std::string>& header,
                                       const std::vector<const Column*>& wanted,
                                       const std::string& file, long row) {
  std::vector<std::size_t> index;
  for (const Column* c : wanted) {
    const auto at = std::find(header.begin(), header.end(), c->name);
    if (at == header.end()) {
      std::string list;
      for (const auto& h : header) list += (list.empty() ? "" : ", ") + h;
      throw InputError(file + ": row " + std::to_string(row) + ": no column '" + c->name +
                       "' in the header (columns: " + list + ")");
    }
    index.push_back(static_cast<std::size_t>(at - header.begin()));
  }
  return index;
}

// The median sample interval (s) of times t read from `rows`; an InputError at the first row
// whose interval is more than 25 % away from it.
double UniformInterval(const std::vector<double>& t, const std::vector<long>& rows,
                       const std::string& file, const std::string& time_column) {
  std::vector<double> intervals(t.size() - 1);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) intervals[k] = t[k + 1] - t[k];
  std::vector<double> sorted = intervals;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                   sorted.end());
  const double dt = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    if (std::abs(intervals[k] - dt) > 0.25 * dt) {
      throw InputError(file + ": row " + std::to_string(rows[k + 1]) + ": column '" + time_column +
                       "': " + "sample interval " + Num(intervals[k]) +
                       " s is more than 25% away from the median " + Num(dt) +
                       " s; identify needs uniformly sampled logs (resample, or split the log)");
    }
  }
  return dt;
}

LogData ReadLogStream(std::istream& in, std::size_t lines, const LogSpec& spec, const Plant& plant);

}  // namespace

// The file is parsed as a stream, not read into memory first: a long log's text is 3-4 times its
// values in memory, and it was held twice (the file's text and the stream over it), which set
// identify's peak memory. A first pass counts the lines so that the series are allocated once.
LogData ReadLog(const LogSpec& spec, const Plant& plant) {
  const std::string& path = spec.file;
  std::error_code ec;
  if (path.empty()) throw InputError("(empty path): expected the path of a file");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  NoteInputFile(path);
  const auto lines = static_cast<std::size_t>(
      std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n'));
  if (in.bad()) throw InputError(path + ": read failed");
  in.clear();
  in.seekg(0);
  char bom[3] = {};
  in.read(bom, 3);
  if (!(in.gcount() == 3 && bom[0] == '\xEF' && bom[1] == '\xBB' && bom[2] == '\xBF')) {
    in.clear();
    in.seekg(0);
  }
  LogData log = ReadLogStream(in, lines + 1, spec, plant);
  if (in.bad()) throw InputError(path + ": read failed");
  return log;
}

LogData ReadLogText(std::string text, const LogSpec& spec, const Plant& plant) {
  StripByteOrderMark(text);
  std::istringstream in(std::move(text));
  return ReadLogStream(in, 0, spec, plant);
}

namespace {

// The log's rows from `in` (after any byte-order mark); `lines`, when known, bounds the number of
// rows (the series are reserved for it).
LogData ReadLogStream(std::istream& in, std::size_t lines, const LogSpec& spec,
                      const Plant& plant) {
  const std::string& file = spec.file;
  auto fail = [&](long row, const std::string& column, const std::string& what) {
    std::string msg = file + ": row " + std::to_string(row) + ": ";
    if (!column.empty()) msg += "column '" + column + "': ";
    throw InputError(msg + what);
  };

  std::string line;
  long row = 0;
  const std::vector<std::string> header = ReadHeader(in, file, row);
  // Column index of every mapped column: time, positions, inputs.
  std::vector<const Column*> wanted = {&spec.time};
  for (const Column& c : spec.positions) wanted.push_back(&c);
  for (const Column& c : spec.inputs) wanted.push_back(&c);
  const std::vector<std::size_t> index = ColumnIndices(header, wanted, file, row);

  LogData log;
  log.file = file;
  log.n = plant.n(), log.m = plant.m();
  const std::size_t n = spec.positions.size(), m = spec.inputs.size();
  std::vector<long> rows;
  if (lines > 0) {
    log.t.reserve(lines), log.q.reserve(lines * n), log.u.reserve(lines * m);
    rows.reserve(lines);
  }
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = Trimmed(line);
    if (t.empty() || t.front() == '#') continue;
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.size() != header.size()) {
      fail(row, "",
           "has " + std::to_string(fields.size()) + " fields; the header has " +
               std::to_string(header.size()));
    }
    double values[1 + 2 * kMaxDof] = {};
    for (std::size_t j = 0; j < wanted.size(); ++j) {
      const std::string& field = fields[index[j]];
      char* end = nullptr;
      const double x = std::strtod(field.c_str(), &end);
      if (field.empty() || end != field.c_str() + field.size()) {
        fail(row, wanted[j]->name, "expected a number, got '" + field + "'");
      }
      if (!std::isfinite(x))
        fail(row, wanted[j]->name, "expected a finite number, got '" + field + "'");
      values[j] = x * wanted[j]->scale;
    }
    if (!log.t.empty() && !(values[0] > log.t.back())) {
      fail(row, spec.time.name,
           "time " + Num(values[0]) + " s does not increase (previous row: " + Num(log.t.back()) +
               " s); logs need strictly increasing, unique times");
    }
    log.t.push_back(values[0]);
    for (std::size_t i = 0; i < n; ++i) log.q.push_back(values[1 + i]);
    for (std::size_t i = 0; i < m; ++i) log.u.push_back(values[1 + n + i]);
    rows.push_back(row);
  }
  if (log.size() < 3) {
    throw InputError(file + ": " + std::to_string(log.size()) +
                     " samples; a log needs at least 3 (and more for the free parameters)");
  }
  log.dt = UniformInterval(log.t, rows, file, spec.time.name);
  return log;
}

}  // namespace

}  // namespace pbtune
