// A yaml-cpp node that knows its file and key path, so that every error can say where it is:
//   <file>:<line>:<column>: <key.path>: <what was expected>
// Internal to the library (src/), used by the loaders.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pbtune/model/plant.hpp"

namespace pbtune {

class YamlNode {
 public:
  // Parses a file; throws InputError naming the file (and line for syntax errors).
  static YamlNode LoadFile(const std::string& path);
  // Parses `text` as the content of the file `path` (names in messages; the fuzz targets).
  // Rejects duplicate keys and keys that are not plain scalars; drops a leading BOM.
  static YamlNode LoadString(std::string text, const std::string& path);

  YamlNode(const YamlNode&) = default;
  // Rebinds to `other`'s node. (YAML::Node's own assignment writes `other`'s content into the
  // node this one refers to, that is into the parsed tree.)
  YamlNode& operator=(const YamlNode& other) {
    node_.reset(other.node_);
    file_ = other.file_;
    path_ = other.path_;
    return *this;
  }

  const std::string& file() const { return *file_; }
  const std::string& key_path() const { return path_; }
  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  std::size_t size() const { return node_.size(); }

  // Required child; missing -> "<parent>: missing key 'x' (<expected>)".
  YamlNode Child(const std::string& key, const std::string& expected = "") const;
  std::optional<YamlNode> Find(const std::string& key) const;
  bool Has(const std::string& key) const { return Find(key).has_value(); }
  YamlNode Element(std::size_t i) const;
  // Children of a map in file order.
  std::vector<std::pair<std::string, YamlNode>> Items() const;
  // Every key of this map must be one of `allowed`.
  void CheckKeys(std::initializer_list<const char*> allowed) const;
  void CheckKeys(const std::vector<std::string>& allowed) const;

  double Number() const;  // a finite number
  long Integer() const;
  int Int() const;  // a whole number that fits an int (no wrap-around)
  bool Bool() const;
  std::string String() const;
  // A list of `expected` finite numbers (any length when expected < 0).
  Vec Vector(int expected, const std::string& unit = "") const;
  // A list of lists (expected x expected).
  Mat Matrix(int expected) const;

  double NumberOr(const std::string& key, double fallback) const;

  // The node of a dotted key path below this one ("friction.motor1.coulomb"), with an index
  // into a sequence when index >= 0; this node itself when the path is not present.
  YamlNode Locate(const std::string& dotted, int index) const;

  [[noreturn]] void Fail(const std::string& message) const;

 private:
  YamlNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}
  std::string Where() const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

// Runs fn(); an InvalidParameter it throws is re-thrown as an InputError located at the key
// (and index) it names, below `section`.
template <typename Fn>
auto WithLocation(const YamlNode& section, Fn&& fn) -> decltype(fn());

}  // namespace pbtune

#include "pbtune/error.hpp"

namespace pbtune {
template <typename Fn>
auto WithLocation(const YamlNode& section, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const InvalidParameter& e) { section.Locate(e.key(), e.index()).Fail(e.what()); }
}
}  // namespace pbtune
