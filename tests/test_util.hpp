// Helpers shared by the tests.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <system_error>

#include "pbtune/enum_names.hpp"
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

// Every enumerator's name reads back as itself; an unknown name is refused (value untouched);
// the names for a message list the table in order.
template <typename E, std::size_t N>
void ExpectRoundTrip(const EnumName<E> (&table)[N], const char* (*to_string)(E),
                     bool (*parse)(const std::string&, E&)) {
  for (std::size_t i = 0; i < N; ++i) {
    SCOPED_TRACE(table[i].name);
    EXPECT_STREQ(to_string(table[i].value), table[i].name);
    E back = table[(i + 1) % N].value;
    ASSERT_TRUE(parse(table[i].name, back));
    EXPECT_EQ(back, table[i].value);
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(table[j].value, table[i].value);
  }
  E untouched = table[0].value;
  EXPECT_FALSE(parse("no_such_name", untouched));
  EXPECT_EQ(untouched, table[0].value);
}

// Runs fn, expects it to throw E, returns the message (empty and a failure otherwise).
template <typename E = InputError>
std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const E& e) { return e.what(); }
  ADD_FAILURE() << "expected an exception";
  return "";
}

// Runs fn, expects an InvalidParameter, returns its "key[index]" (empty and a failure otherwise).
inline std::string KeyOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InvalidParameter& e) { return e.key() + "[" + std::to_string(e.index()) + "]"; }
  ADD_FAILURE() << "expected InvalidParameter";
  return "";
}

// The whole content of a file ("" when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A folder of its own (mkdtemp under ::testing::TempDir(), so no two tests or runs share one),
// removed with everything in it when the object goes.
class TempFolder {
 public:
  TempFolder() {
    std::string pattern = (std::filesystem::path(::testing::TempDir()) / "pbtune_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed for " << pattern;
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }
  // Writes `text` (bytes as given) to `name` in the folder; returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = Path(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

// One folder for the whole test program, for helpers that write files outside a fixture; removed
// when the program ends.
inline const TempFolder& ProgramTempFolder() {
  static const TempFolder folder;
  return folder;
}

// A test with a temporary folder: dir_ exists during the test and is removed after it.
class TempFolderTest : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return folder_.Path(name); }
  std::string Write(const std::string& name, const std::string& text) const {
    return folder_.Write(name, text);
  }

  TempFolder folder_;
  const std::filesystem::path dir_{folder_.path()};
};

// What a command run through the shell left: its exit status (-1 when it did not exit) and what
// it printed.
struct CliRun {
  int status{-1};
  std::string out, err;
};

// Runs `command` through the shell, its standard output and error sent to files in `dir`.
inline CliRun RunCommand(const std::string& command, const std::filesystem::path& dir) {
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  const int raw = std::system((command + " >" + out + " 2>" + err).c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ReadFile(out), ReadFile(err)};
}

#ifdef PBTUNE_CLI
// `pbtune <args>` (the program built with the tests).
inline CliRun RunPbtune(const std::string& args, const std::filesystem::path& dir) {
  return RunCommand(std::string(PBTUNE_CLI) + " " + args, dir);
}
#endif

}  // namespace pbtune::test
