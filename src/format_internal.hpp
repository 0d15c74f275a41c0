// Number and date formatting shared by the file writers. Internal to the library.
#pragma once

#include <charconv>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iterator>
#include <sstream>
#include <string>

namespace pbtune::detail {

// A number for a message or a table: `precision` significant digits (%g style).
inline std::string Num(double x, int precision = 6) {
  std::ostringstream s;
  s.precision(precision);
  s << x;
  return s.str();
}

// Shortest text that reads back as the same double.
inline std::string Exact(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// `path` as a file at `file` should name it: relative to the file's folder when both sit in one
// tree (the same first folder below the root, e.g. a repository), absolute otherwise.
inline std::string PathFromFile(const std::string& path, const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(fs::path(file)).parent_path().lexically_normal();
  const fs::path target = fs::absolute(fs::path(path)).lexically_normal();
  const bool same_tree = *std::next(dir.begin()) == *std::next(target.begin());
  return same_tree ? target.lexically_relative(dir).generic_string() : target.generic_string();
}

// Today's date (UTC), or SOURCE_DATE_EPOCH's when set (reproducible files), YYYY-MM-DD.
inline std::string Today() {
  std::time_t t = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"))
    t = static_cast<std::time_t>(std::atoll(epoch));
  char buf[16];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

}  // namespace pbtune::detail
