// Helpers shared by the tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include "pbtune/error.hpp"
#include "pbtune/model/plant.hpp"

namespace pbtune::test {

inline Vec V2(double a, double b) {
  Vec v(2);
  v << a, b;
  return v;
}
inline Vec V1(double a) { return Vec::Constant(1, a); }

inline std::string SourcePath(const std::string& relative) {
  return std::string(PBTUNE_SOURCE_DIR) + "/" + relative;
}

// Runs fn, expects it to throw E, returns the message (empty and a failure otherwise).
template <typename E = InputError>
std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

}  // namespace pbtune::test
