// Error types of the pbtune library. The library never prints or exits: it throws these, and
// the CLI maps them to one line on stderr and an exit status (2 bad input, 3 numerical failure).
#pragma once

#include <stdexcept>
#include <string>

namespace pbtune {

// Base of every error pbtune throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The user's input (a file, a key, a value) is wrong. CLI exit status 2.
class InputError : public Error {
 public:
  using Error::Error;
};

// A parameter of a model or controller struct breaks a rule. `key` is the name the parameter
// has in the YAML schema (for example "alpha"), `index` the joint (0-based, -1 for a scalar),
// so that a loader can point at the line the value came from.
class InvalidParameter : public InputError {
 public:
  InvalidParameter(std::string key, int index, const std::string& message)
      : InputError(message), key_(std::move(key)), index_(index) {}
  const std::string& key() const { return key_; }
  int index() const { return index_; }

 private:
  std::string key_;
  int index_;
};

// A computation failed numerically (a diverging simulation, an infeasible search). Exit 3.
class NumericalError : public Error {
 public:
  using Error::Error;
};

}  // namespace pbtune
