// The stored-reference format of tests/chain_reference_test.cpp and tests/sim_reference_test.cpp:
// one "config scenario counts steps friction_events samples" line per run and one
// "config scenario k t q(n) v(n) u(m) xc(nc) [Hd]" line for every `every`-th recorded sample,
// each number with 17 significant digits (it reads back as the same double).
#pragma once

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pbtune/sim/simulator.hpp"

namespace pbtune::test {

// The lines of one run; `with_energy` appends H_d (J; 0 where the law has none) to every row.
inline std::vector<std::string> ReferenceLines(const std::string& config,
                                               const std::string& scenario, const SimResult& r,
                                               std::size_t every, bool with_energy) {
  std::vector<std::string> lines;
  const Trajectory& tr = r.trajectory;
  char buf[64];
  auto put = [&](std::ostringstream& s, double x) {
    std::snprintf(buf, sizeof buf, " %.17g", x);
    s << buf;
  };
  {
    std::ostringstream s;
    s << config << ' ' << scenario << " counts " << r.summary.steps << ' '
      << r.summary.friction_events << ' ' << tr.size();
    lines.push_back(s.str());
  }
  for (std::size_t k = 0; k < tr.size(); k += every) {
    std::ostringstream s;
    s << config << ' ' << scenario << ' ' << k;
    put(s, tr.t[k]);
    for (int i = 0; i < tr.n; ++i) put(s, tr.Q(k, i));
    for (int i = 0; i < tr.n; ++i) put(s, tr.V(k, i));
    for (int j = 0; j < tr.m; ++j) put(s, tr.U(k, j));
    for (int j = 0; j < tr.nc; ++j) put(s, tr.xc[k * tr.nc + j]);
    if (with_energy) put(s, tr.has_energy ? tr.Hd[k] : 0.0);
    lines.push_back(s.str());
  }
  return lines;
}

// A line split into its key "config scenario k" (k a sample index or "counts") and its numbers.
struct ReferenceRow {
  std::string key;
  std::string k;
  std::vector<double> numbers;
};

inline ReferenceRow SplitReferenceLine(const std::string& line) {
  std::istringstream s(line);
  std::string config, scenario;
  ReferenceRow row;
  s >> config >> scenario >> row.k;
  row.key = config + ' ' + scenario + ' ' + row.k;
  double x;
  while (s >> x) row.numbers.push_back(x);
  return row;
}

// The stored rows of a reference file by key; '#' lines are comments. Empty when unreadable.
inline std::map<std::string, std::vector<double>> ReadReference(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, std::vector<double>> stored;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ReferenceRow row = SplitReferenceLine(line);
    stored[row.key] = std::move(row.numbers);
  }
  return stored;
}

}  // namespace pbtune::test
