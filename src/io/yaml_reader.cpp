#include "yaml_reader.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "pbtune/error.hpp"
#include "pbtune/io/files.hpp"

namespace pbtune {

YamlNode YamlNode::LoadFile(const std::string& path) {
  return LoadString(ReadInputFile(path), path);
}

namespace {

// yaml-cpp keeps the first of two equal keys and accepts any node as a key; pbtune's files
// allow neither. Visits at most `budget` nodes (aliases can make a small file a huge tree).
void CheckTree(const YAML::Node& node, const std::string& file, long& budget) {
  auto fail = [&](const YAML::Mark& mark, const std::string& what) {
    std::ostringstream s;
    s << file << ":" << mark.line + 1 << ":" << mark.column + 1 << ": " << what;
    throw InputError(s.str());
  };
  if (--budget < 0)
    fail(node.Mark(), "too many YAML nodes (more than 1000000; aliases expanding?)");
  if (node.IsSequence()) {
    for (const auto& child : node) CheckTree(child, file, budget);
  } else if (node.IsMap()) {
    std::vector<std::string> keys;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())
        fail(kv.first.Mark(), "a key must be a plain name, not a list or mapping");
      const std::string& key = kv.first.Scalar();
      for (const std::string& k : keys) {
        if (k == key)
          fail(kv.first.Mark(), "duplicate key '" + key + "' (each key may appear once)");
      }
      keys.push_back(key);
      CheckTree(kv.second, file, budget);
    }
  }
}

}  // namespace

YamlNode YamlNode::LoadString(std::string text, const std::string& path) {
  StripByteOrderMark(text);
  auto file = std::make_shared<const std::string>(path);
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) {
      throw InputError(path + ":1:1: expected a mapping of keys at the top level");
    }
    long budget = 1000000;
    CheckTree(root, path, budget);
    return YamlNode(root, file, "");
  } catch (const YAML::Exception& e) {
    std::ostringstream s;
    s << path << ":" << e.mark.line + 1 << ":" << e.mark.column + 1
      << ": YAML syntax error: " << e.msg;
    throw InputError(s.str());
  }
}

std::string YamlNode::Where() const {
  std::ostringstream s;
  const YAML::Mark mark = node_.Mark();
  s << *file_;
  if (mark.line >= 0) s << ":" << mark.line + 1 << ":" << mark.column + 1;
  s << ": " << (path_.empty() ? "(top level)" : path_);
  return s.str();
}

void YamlNode::Fail(const std::string& message) const {
  throw InputError(Where() + ": " + message);
}

std::optional<YamlNode> YamlNode::Find(const std::string& key) const {
  if (!node_.IsMap()) return std::nullopt;
  YAML::Node child = node_[key];
  if (!child.IsDefined() || child.IsNull()) return std::nullopt;
  return YamlNode(child, file_, path_.empty() ? key : path_ + "." + key);
}

YamlNode YamlNode::Child(const std::string& key, const std::string& expected) const {
  if (!node_.IsMap()) Fail("expected a mapping with key '" + key + "'");
  auto c = Find(key);
  if (!c) Fail("missing key '" + key + "'" + (expected.empty() ? "" : " (" + expected + ")"));
  return *c;
}

YamlNode YamlNode::Element(std::size_t i) const {
  return YamlNode(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

std::vector<std::pair<std::string, YamlNode>> YamlNode::Items() const {
  std::vector<std::pair<std::string, YamlNode>> out;
  if (!node_.IsMap()) Fail("expected a mapping");
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    out.emplace_back(key, YamlNode(kv.second, file_, path_.empty() ? key : path_ + "." + key));
  }
  return out;
}

void YamlNode::CheckKeys(std::initializer_list<const char*> allowed) const {
  CheckKeys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void YamlNode::CheckKeys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) Fail("expected a mapping");
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || key == a;
    if (ok) continue;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    YamlNode(kv.first, file_, path_.empty() ? key : path_ + "." + key)
        .Fail("unknown key '" + key + "' (allowed: " + list + ")");
  }
}

double YamlNode::Number() const {
  if (!node_.IsScalar()) Fail("expected a number");
  double x = 0.0;
  try {
    x = node_.as<double>();
  } catch (const YAML::Exception&) { Fail("expected a number, got '" + node_.Scalar() + "'"); }
  if (!std::isfinite(x)) Fail("expected a finite number, got '" + node_.Scalar() + "'");
  return x;
}

long YamlNode::Integer() const {
  const double x = Number();
  if (x != std::floor(x) || std::abs(x) > 1e15)
    Fail("expected a whole number, got " + node_.Scalar());
  return static_cast<long>(x);
}

int YamlNode::Int() const {
  const long x = Integer();
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
    Fail("expected a whole number in [" + std::to_string(std::numeric_limits<int>::min()) + ", " +
         std::to_string(std::numeric_limits<int>::max()) + "], got " + node_.Scalar());
  }
  return static_cast<int>(x);
}

bool YamlNode::Bool() const {
  if (!node_.IsScalar()) Fail("expected true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) { Fail("expected true or false, got '" + node_.Scalar() + "'"); }
}

std::string YamlNode::String() const {
  if (!node_.IsScalar()) Fail("expected a string");
  return node_.Scalar();
}

Vec YamlNode::Vector(int expected, const std::string& unit) const {
  const std::string what =
      expected >= 0 ? "a list of " + std::to_string(expected) + " numbers" : "a list of numbers";
  const std::string suffix = unit.empty() ? "" : " (" + unit + ")";
  if (!node_.IsSequence()) Fail("expected " + what + suffix);
  if (expected >= 0 && static_cast<int>(node_.size()) != expected) {
    Fail("expected " + what + suffix + ", got " + std::to_string(node_.size()));
  }
  if (node_.size() > static_cast<std::size_t>(kMaxDof))
    Fail("at most " + std::to_string(kMaxDof) + " entries are supported");
  Vec v(static_cast<int>(node_.size()));
  for (std::size_t i = 0; i < node_.size(); ++i) v[static_cast<int>(i)] = Element(i).Number();
  return v;
}

Mat YamlNode::Matrix(int expected) const {
  if (!node_.IsSequence() || static_cast<int>(node_.size()) != expected) {
    Fail("expected a " + std::to_string(expected) + " x " + std::to_string(expected) +
         " matrix (list of lists)");
  }
  Mat M(expected, expected);
  for (int r = 0; r < expected; ++r) M.row(r) = Element(r).Vector(expected).transpose();
  return M;
}

double YamlNode::NumberOr(const std::string& key, double fallback) const {
  auto c = Find(key);
  return c ? c->Number() : fallback;
}

YamlNode YamlNode::Locate(const std::string& dotted, int index) const {
  YamlNode at = *this;
  std::stringstream parts(dotted);
  std::string part;
  while (std::getline(parts, part, '.')) {
    auto c = at.Find(part);
    if (!c) return at;
    at = *c;
  }
  if (index >= 0 && at.IsSequence() && static_cast<std::size_t>(index) < at.size()) {
    return at.Element(static_cast<std::size_t>(index));
  }
  return at;
}

}  // namespace pbtune
