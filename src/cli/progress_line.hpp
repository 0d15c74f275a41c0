// The live progress line of long commands (tune, simulate, identify), on stderr: rewritten in
// place at most every 0.1 s on a terminal, a plain line every 5 s otherwise (a CI log).
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

namespace pbtune::cli {

// "%.*g" of x: the short numbers of progress lines and summaries.
inline std::string Fmt(double x, int prec = 5) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", prec, x);
  return buf;
}

class ProgressLine {
 public:
  // quiet: print nothing. first_after: seconds of work before the first line (short runs print
  // none).
  explicit ProgressLine(bool quiet, double first_after = 0.0)
      : quiet_(quiet), tty_(::isatty(2) != 0), next_(first_after), start_(Clock::now()) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { Finish(); }

  // Seconds since construction.
  double Elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  // Whether a line given now would be printed (lets a caller skip formatting it).
  bool Due(double elapsed, bool last = false) const {
    return !quiet_ && (elapsed >= next_ || (last && shown_));
  }
  // Prints `line` if due. `last`: the final state, printed whenever an earlier line was.
  void Show(const std::string& line, double elapsed, bool last = false) {
    if (!Due(elapsed, last)) return;
    if (tty_) {
      std::cerr << "\r\033[K" << line << std::flush;
      next_ = elapsed + 0.1;
      dirty_ = true;
    } else {
      std::cerr << line << "\n";
      next_ = elapsed + 5.0;
    }
    shown_ = true;
  }
  // Ends a rewritten line, so that what follows starts on its own line.
  void Finish() {
    if (dirty_) std::cerr << "\n";
    dirty_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_, tty_;
  double next_;
  Clock::time_point start_;
  bool dirty_{false}, shown_{false};
};

}  // namespace pbtune::cli
