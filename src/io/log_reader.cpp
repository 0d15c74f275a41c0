// CSV logs for identification (ReadLog) and their preparation for the inverse dynamic model.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "format_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/identify/filter.hpp"
#include "pbtune/identify/identify.hpp"

namespace pbtune {
namespace {

using detail::Num;

std::string Trimmed(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  std::string out = s.substr(b, e - b);
  if (out.size() >= 2 && out.front() == '"' && out.back() == '"') out = out.substr(1, out.size() - 2);
  return out;
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream s(line);
  while (std::getline(s, field, ',')) fields.push_back(Trimmed(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

LogData ReadLog(const LogSpec& spec, const Plant& plant) {
  return ReadLogText(ReadInputFile(spec.file), spec, plant);
}

LogData ReadLogText(std::string text, const LogSpec& spec, const Plant& plant) {
  StripByteOrderMark(text);
  const std::string& file = spec.file;
  std::istringstream in(text);
  auto fail = [&](long row, const std::string& column, const std::string& what) {
    std::string msg = file + ": row " + std::to_string(row) + ": ";
    if (!column.empty()) msg += "column '" + column + "': ";
    throw InputError(msg + what);
  };

  std::string line;
  long row = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = Trimmed(line);
    if (t.empty() || t.front() == '#') continue;
    header = SplitFields(line);
    break;
  }
  if (header.empty()) throw InputError(file + ": no header row (expected the names of the columns)");

  // Column index of every mapped column: time, positions, inputs.
  std::vector<const Column*> wanted = {&spec.time};
  for (const Column& c : spec.positions) wanted.push_back(&c);
  for (const Column& c : spec.inputs) wanted.push_back(&c);
  std::vector<std::size_t> index;
  for (const Column* c : wanted) {
    const auto at = std::find(header.begin(), header.end(), c->name);
    if (at == header.end()) {
      std::string list;
      for (const auto& h : header) list += (list.empty() ? "" : ", ") + h;
      throw InputError(file + ": row " + std::to_string(row) + ": no column '" + c->name +
                       "' in the header (columns: " + list + ")");
    }
    index.push_back(static_cast<std::size_t>(at - header.begin()));
  }

  LogData log;
  log.file = file;
  log.n = plant.n(), log.m = plant.m();
  const std::size_t n = spec.positions.size(), m = spec.inputs.size();
  std::vector<long> rows;
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = Trimmed(line);
    if (t.empty() || t.front() == '#') continue;
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.size() != header.size()) {
      fail(row, "", "has " + std::to_string(fields.size()) + " fields; the header has " +
                        std::to_string(header.size()));
    }
    double values[1 + 2 * kMaxDof] = {};
    for (std::size_t j = 0; j < wanted.size(); ++j) {
      const std::string& field = fields[index[j]];
      char* end = nullptr;
      const double x = std::strtod(field.c_str(), &end);
      if (field.empty() || end != field.c_str() + field.size()) {
        fail(row, wanted[j]->name, "expected a number, got '" + field + "'");
      }
      if (!std::isfinite(x)) fail(row, wanted[j]->name, "expected a finite number, got '" + field + "'");
      values[j] = x * wanted[j]->scale;
    }
    if (!log.t.empty() && !(values[0] > log.t.back())) {
      fail(row, spec.time.name,
           "time " + Num(values[0]) + " s does not increase (previous row: " + Num(log.t.back()) +
               " s); logs need strictly increasing, unique times");
    }
    log.t.push_back(values[0]);
    for (std::size_t i = 0; i < n; ++i) log.q.push_back(values[1 + i]);
    for (std::size_t i = 0; i < m; ++i) log.u.push_back(values[1 + n + i]);
    rows.push_back(row);
  }
  if (log.size() < 3) {
    throw InputError(file + ": " + std::to_string(log.size()) +
                     " samples; a log needs at least 3 (and more for the free parameters)");
  }
  std::vector<double> intervals(log.size() - 1);
  for (std::size_t k = 0; k + 1 < log.size(); ++k) intervals[k] = log.t[k + 1] - log.t[k];
  std::vector<double> sorted = intervals;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  log.dt = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    if (std::abs(intervals[k] - log.dt) > 0.25 * log.dt) {
      fail(rows[k + 1], spec.time.name,
           "sample interval " + Num(intervals[k]) + " s is more than 25% away from the median " +
               Num(log.dt) + " s; identify needs uniformly sampled logs (resample, or split the log)");
    }
  }
  return log;
}

std::size_t Trim(const LogData& log, const InverseDynamicsOptions& options) {
  const double fs = 1.0 / log.dt;
  return static_cast<std::size_t>(std::ceil(2.0 * fs / options.CutoffFor(fs) * (1.0 - 1e-9)));
}

PreparedLog PrepareLog(const LogData& log, const InverseDynamicsOptions& options, const Plant& plant) {
  const double fs = 1.0 / log.dt;
  const LowPass filter(options.order, options.CutoffFor(fs), fs);
  const std::size_t N = log.size();
  const int n = log.n, m = log.m;
  const std::size_t D = static_cast<std::size_t>(options.DecimationFor(fs));
  PreparedLog out;
  out.n = n, out.m = m;
  out.dt = log.dt * static_cast<double>(D);
  out.raw_dt = log.dt;
  const std::size_t kept = (N + D - 1) / D;
  out.t.resize(kept);
  out.q.resize(kept * n), out.v.resize(kept * n), out.a.resize(kept * n), out.u.resize(kept * m);
  out.sgn.resize(kept * n), out.dip.resize(kept * n);
  out.filtered_friction = options.filter_inputs;
  for (std::size_t k = 0; k < kept; ++k) out.t[k] = log.t[k * D];
  std::vector<double> x(N);
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < N; ++k) x[k] = log.q[k * n + i];
    const std::vector<double> qf = filter.FiltFilt(x);
    const std::vector<double> vf = FirstDerivative(qf, log.dt);
    const std::vector<double> af = SecondDerivative(qf, log.dt);
    // The friction regressors, filtered like the inputs (see PreparedLog).
    const double vs = plant.params.friction[i].stribeck_velocity;
    std::vector<double> sgn(N), dip(N);
    for (std::size_t k = 0; k < N; ++k) {
      const double sign = vf[k] > 0.0 ? 1.0 : (vf[k] < 0.0 ? -1.0 : 0.0);
      const double r = vs > 0.0 ? vf[k] / vs : 0.0;
      sgn[k] = sign;
      dip[k] = vs > 0.0 && r * r <= 40.0 ? sign * std::exp(-r * r) : 0.0;
    }
    if (options.filter_inputs) sgn = filter.FiltFilt(sgn), dip = filter.FiltFilt(dip);
    for (std::size_t k = 0; k < kept; ++k) {
      out.q[k * n + i] = qf[k * D], out.v[k * n + i] = vf[k * D], out.a[k * n + i] = af[k * D];
      out.sgn[k * n + i] = sgn[k * D], out.dip[k * n + i] = dip[k * D];
    }
  }
  for (int i = 0; i < m; ++i) {
    for (std::size_t k = 0; k < N; ++k) x[k] = log.u[k * m + i];
    std::vector<double> uf = options.filter_inputs ? filter.FiltFilt(x) : x;
    if (options.zero_order_hold) {
      // u_k acts over [t_k, t_k+1): seen from the central differences at t_k it is the input
      // half a sample earlier, (u_k-1 + u_k) / 2.
      for (std::size_t k = N - 1; k >= 1; --k) uf[k] = 0.5 * (uf[k] + uf[k - 1]);
    }
    for (std::size_t k = 0; k < kept; ++k) out.u[k * m + i] = uf[k * D];
  }
  const std::size_t trim = (Trim(log, options) + D - 1) / D;
  out.first = std::min(trim, kept);
  out.last = kept > trim ? kept - 1 - trim : 0;
  return out;
}

}  // namespace pbtune
