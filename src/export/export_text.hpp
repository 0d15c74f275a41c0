// The export's shared text pieces (internal to src/export/): number formats, identifiers, the
// per-joint fields and the comment blocks every format writes.
#pragma once

#include <string>
#include <vector>

#include "pbtune/export/export.hpp"

namespace pbtune {
namespace export_detail {

std::vector<double> ToStd(const Vec& v);
bool IsIdentifier(const std::string& s);
// Throws InputError naming `what` when `s` is not a C identifier.
void RequireIdentifier(const std::string& s, const char* what);
std::string Upper(std::string s);
std::string CNum(double x);       // a C literal that reads back as the same value
std::string YamlNum(double x);    // a YAML scalar that ros2 reads as a double
std::string MatlabNum(double x);  // a MATLAB literal
std::string CommentSafe(std::string s);
std::string Quoted(const std::string& s);
const char* FamilyTitle(const DiscreteLaw& law);

// One per-joint coefficient of the export: its name in every format, unit and meaning.
struct Field {
  std::string name;
  std::string unit;
  std::string meaning;
  const std::vector<double>* values;
};

std::vector<Field> Fields(const DiscreteLaw& law);
// Comment lines (each starting with the prefix `p`) shared by every format.
std::string LawText(const DiscreteLaw& law, const std::string& p);
std::string JointsText(const DiscreteLaw& law, const std::string& p);
std::string ProvenanceText(const DiscreteLaw& law, const std::string& p);
std::string RateText(const DiscreteLaw& law, const std::string& p);

}  // namespace export_detail
}  // namespace pbtune
