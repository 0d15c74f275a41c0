// The CSV field splitting that the log reader and the friction-map reader share (io internal).
#pragma once

#include <cctype>
#include <sstream>
#include <string>
#include <vector>

namespace pbtune::detail {

// The field without surrounding white space and one pair of enclosing double quotes.
inline std::string Trimmed(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  std::string out = s.substr(b, e - b);
  if (out.size() >= 2 && out.front() == '"' && out.back() == '"')
    out = out.substr(1, out.size() - 2);
  return out;
}

// The comma-separated fields of a line, trimmed (a trailing comma gives an empty last field).
inline std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream s(line);
  while (std::getline(s, field, ',')) fields.push_back(Trimmed(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace pbtune::detail
