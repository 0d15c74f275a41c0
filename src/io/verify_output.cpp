#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "format_internal.hpp"
#include "pbtune/io/verify_output.hpp"

namespace pbtune {
namespace {

using detail::Num;

const std::string* Expectation(const ExpectedFailures& expected, const std::string& id) {
  for (const auto& [check, reason] : expected) {
    if (check == id) return &reason;
  }
  return nullptr;
}

// "R_c = 8.92857 rad/(N m s) > 1/D_a = 3.33333 rad/(N m s), margin 5.59524 rad/(N m s)";
// a failure reads "R_c = 1.25 rad/(N m s) is not > 1/D_a = 3.33333 rad/(N m s), margin ...".
std::string Statement(const Check& c) {
  if (c.status == CheckStatus::kSkipped) return c.quantity + ": " + c.note;
  const std::string u = c.unit.empty() || c.unit == "1" || c.unit == "mixed" ? "" : " " + c.unit;
  const std::string relation = c.status == CheckStatus::kFail ? "is not " + c.relation : c.relation;
  // Enough digits that a value just inside or outside its bound does not print as the bound.
  int digits = 6;
  while (digits < 17 && c.value != c.bound && Num(c.value, digits) == Num(c.bound, digits))
    ++digits;
  const std::string bound =
      c.bound_name.empty() ? Num(c.bound, digits) : c.bound_name + " = " + Num(c.bound, digits);
  std::string s = c.quantity + " = " + Num(c.value, digits) + u + " " + relation + " " + bound + u;
  if (std::isfinite(c.margin)) s += ", margin " + Num(c.margin) + u;
  if (!c.note.empty()) s += " (" + c.note + ")";
  return s;
}

}  // namespace

std::string VerifyTable(const VerifyReport& report, const ExpectedFailures& expected) {
  std::size_t id_width = 0, joint_width = 0;
  for (const Check& c : report.checks) {
    id_width = std::max(id_width, c.id.size());
    joint_width = std::max(joint_width, c.joint.size());
  }
  std::ostringstream s;
  for (const Check& c : report.checks) {
    s << ToString(c.status) << "  " << std::left << std::setw(static_cast<int>(id_width + 1))
      << c.id << std::setw(static_cast<int>(joint_width + 1)) << c.joint << Statement(c);
    if (c.status == CheckStatus::kFail) {
      if (const std::string* why = Expectation(expected, c.id)) s << "  (expected: " << *why << ")";
    }
    s << "\n";
  }
  return s.str();
}

nlohmann::json VerifyJson(const VerifyReport& report, const std::string& file,
                          const ExpectedFailures& expected) {
  nlohmann::json checks = nlohmann::json::array();
  for (const Check& c : report.checks) {
    nlohmann::json j = {{"id", c.id},
                        {"joint", c.joint},
                        {"quantity", c.quantity},
                        {"status", ToString(c.status)},
                        {"relation", c.relation},
                        {"bound_name", c.bound_name},
                        {"unit", c.unit},
                        {"statement", Statement(c)},
                        {"note", c.note}};
    // Values only when finite: JSON has no NaN or infinity.
    for (const auto& [key, x] :
         {std::pair{"value", c.value}, {"bound", c.bound}, {"margin", c.margin}}) {
      j[key] = c.status != CheckStatus::kSkipped && std::isfinite(x) ? nlohmann::json(x) : nullptr;
    }
    checks.push_back(j);
  }
  nlohmann::json exp = nlohmann::json::object();
  for (const auto& [check, reason] : expected) exp[check] = reason;
  return {{"file", file},
          {"passed", report.passed()},
          {"failures", report.failures()},
          {"expected_failures", exp},
          {"checks", checks}};
}

std::string VerifyJunit(const VerifyReport& report, const std::string& file) {
  tinyxml2::XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  tinyxml2::XMLElement* suites = doc.NewElement("testsuites");
  doc.InsertEndChild(suites);
  tinyxml2::XMLElement* suite = doc.NewElement("testsuite");
  suites->InsertEndChild(suite);
  int skipped = 0;
  for (const Check& c : report.checks) {
    tinyxml2::XMLElement* tc = doc.NewElement("testcase");
    tc->SetAttribute("classname", ("pbtune.verify." + c.id).c_str());
    tc->SetAttribute("name", (c.id + " " + c.joint + ": " + c.quantity).c_str());
    tc->SetAttribute("time", "0");
    if (c.status == CheckStatus::kFail) {
      tinyxml2::XMLElement* f = doc.NewElement("failure");
      f->SetAttribute("message", Statement(c).c_str());
      f->SetAttribute("type", c.id.c_str());
      tc->InsertEndChild(f);
    } else if (c.status == CheckStatus::kSkipped) {
      tinyxml2::XMLElement* sk = doc.NewElement("skipped");
      sk->SetAttribute("message", c.note.c_str());
      tc->InsertEndChild(sk);
      ++skipped;
    }
    suite->InsertEndChild(tc);
  }
  const int tests = static_cast<int>(report.checks.size());
  for (tinyxml2::XMLElement* e : {suites, suite}) {
    e->SetAttribute("name", ("pbtune verify " + file).c_str());
    e->SetAttribute("tests", tests);
    e->SetAttribute("failures", report.failures());
    e->SetAttribute("errors", 0);
    e->SetAttribute("skipped", skipped);
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

}  // namespace pbtune
