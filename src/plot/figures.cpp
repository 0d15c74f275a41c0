#include "pbtune/plot/figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace pbtune::plot {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;
constexpr int kReference = 7;  // palette grey: targets, limits, -180 deg

std::string Fmt(double x, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << x;
  return s.str();
}

// Design k's colour: the palette without its grey.
int RunColour(std::size_t k) { return static_cast<int>(k % 9 < 7 ? k % 9 : k % 9 + 1); }

std::vector<double> Scaled(const std::vector<double>& v, double f) {
  std::vector<double> o(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) o[k] = v[k] * f;
  return o;
}

// A broken loop's |L| and arg L, two decades either side of its crossovers (the whole grid
// spans six more), with the phase and gain margins marked.
void AddBrokenLoop(const LoopMargins& l, const std::string& label, int c, Axes& lmag, Axes& lph) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (double w : l.gain_crossovers) lo = std::min(lo, w), hi = std::max(hi, w);
  for (double w : l.phase_crossovers) lo = std::min(lo, w), hi = std::max(hi, w);
  if (!(lo <= hi)) lo = l.omega.front() * 1e2, hi = l.omega.back() * 1e-2;  // modes and corners
  Series sm{label, {}, {}, c}, sp{label, {}, {}, c};
  double phase = 0.0;
  for (std::size_t k = 0; k < l.omega.size(); ++k) {
    phase = k == 0 ? std::arg(l.response[0]) : phase + std::arg(l.response[k] / l.response[k - 1]);
    if (l.omega[k] < lo / 100 || l.omega[k] > hi * 100) continue;
    sm.x.push_back(l.omega[k]), sm.y.push_back(20.0 * std::log10(std::abs(l.response[k])));
    sp.x.push_back(l.omega[k]), sp.y.push_back(phase * kDeg);
  }
  lmag.series.push_back(sm);
  lph.series.push_back(sp);
  if (l.has_gain_crossover) {
    lmag.markers.push_back({"PM " + Fmt(l.phase_margin * kDeg) + " deg", l.gain_crossover, 0.0, c});
  }
  if (l.has_phase_crossover) {
    // The phase of the crossover as plotted: the -180 + 360 k the unwrapped curve passes.
    double at = -180.0;
    for (std::size_t k = 0; k + 1 < sp.x.size(); ++k) {
      if (sp.x[k] <= l.phase_crossover && l.phase_crossover <= sp.x[k + 1]) {
        at = -180.0 + 360.0 * std::round((sp.y[k] + 180.0) / 360.0);
      }
    }
    lph.markers.push_back(
        {"GM " + Fmt(20.0 * std::log10(l.gain_margin)) + " dB", l.phase_crossover, at, c});
  }
}

}  // namespace

Figure AnalyzeFigure(const Plant& plant, const std::vector<AnalyzedDesign>& designs) {
  const int m = plant.m();
  const std::string gu = std::string(plant.ForceUnit()) + "/" + plant.PositionUnit();
  Figure f;
  f.rows = 4, f.cols = m;
  f.width = 700 * m, f.height = 1300;
  f.title = "Compensator (24) and broken loop";
  f.shared_legend = true;
  std::vector<Axes> mag(m), ph(m), lmag(m), lph(m);
  for (int j = 0; j < m; ++j) {
    const std::string joint = plant.coordinates[plant.l() + j];
    mag[j] = {"G(j#gw) of " + joint, "#gw [rad/s]", "|G| [dB re 1 " + gu + "]", true, false};
    ph[j] = {"", "#gw [rad/s]", "arg G [deg]", true, false};
    ph[j].legend = LegendPosition::kBottomRight;
    lmag[j] = {"loop broken at " + joint + " (others closed)", "#gw [rad/s]", "|L| [dB]", true,
               false};
    lph[j] = {"", "#gw [rad/s]", "arg L [deg]", true, false};
    lph[j].legend = LegendPosition::kBottomLeft;
    lmag[j].lines.push_back({"", 0.0, false, kReference, LineStyle::kDotted});
    lph[j].lines.push_back({"-180 deg", -180.0, false, kReference, LineStyle::kDashed});
  }
  for (std::size_t d = 0; d < designs.size(); ++d) {
    const Analysis& a = *designs[d].analysis;
    const int c = RunColour(d);
    // A saturated design is drawn by its linearisation (34), in every panel.
    bool saturated = false;
    for (const CompensatorBode& b : a.bode)
      saturated = saturated || b.law == "saturated lag: linearisation (34)";
    const std::string label = designs[d].label + (saturated ? " (34)" : "");
    for (const CompensatorBode& b : a.bode) {
      if (b.law == "saturated lag: nominal (24)") continue;  // the loop runs the linearisation
      int j = 0;
      while (j < m && plant.coordinates[plant.l() + j] != b.joint) ++j;
      if (j == m) continue;
      mag[j].series.push_back({label, b.omega, b.magnitude_db, c});
      ph[j].series.push_back({label, b.omega, Scaled(b.phase, kDeg), c});
      if (b.has_features) {
        ph[j].markers.push_back({Fmt(b.features.max_lag * kDeg) + " deg",
                                 b.features.max_lag_frequency, b.features.max_lag * kDeg, c});
      }
    }
    for (int j = 0; j < m && j < static_cast<int>(a.loops.size()); ++j)
      AddBrokenLoop(a.loops[j], label, c, lmag[j], lph[j]);
  }
  for (int j = 0; j < m; ++j) f.axes.push_back(mag[j]);
  for (int j = 0; j < m; ++j) f.axes.push_back(ph[j]);
  for (int j = 0; j < m; ++j) f.axes.push_back(lmag[j]);
  for (int j = 0; j < m; ++j) f.axes.push_back(lph[j]);
  return f;
}

Figure SimulateFigure(const Plant& plant, const Scenario& scenario,
                      const std::vector<SimulatedRun>& runs) {
  const int m = plant.m(), l = plant.l();
  const bool links = l > 0;
  const std::string pu = plant.PositionUnit(), fu = plant.ForceUnit();
  bool energy = false;
  for (const SimulatedRun& r : runs) energy = energy || !r.trajectory->Hd.empty();
  Figure f;
  f.cols = m;
  f.rows = (links ? 3 : 2) + (energy ? 1 : 0);
  f.width = 700 * m, f.height = 330 * f.rows;
  f.title = "Scenario " + scenario.name;
  f.shared_legend = true;
  // The target q*(t): q_a* and its set points, as steps.
  std::vector<std::pair<double, Vec>> steps = {{0.0, scenario.target}};
  for (const auto& [t, qa] : scenario.set_points) steps.emplace_back(t, qa);
  double t_end = scenario.duration;
  for (const SimulatedRun& r : runs) {
    if (!r.trajectory->t.empty()) t_end = std::max(t_end, r.trajectory->t.back());
  }
  auto target_series = [&](int coordinate) {
    Series s{"target", {}, {}, kReference, LineStyle::kDotted, 1.5};
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const Vec q = plant.Equilibrium(steps[k].second);
      const double t1 = k + 1 < steps.size() ? steps[k + 1].first : t_end;
      s.x.push_back(steps[k].first), s.y.push_back(q[coordinate]);
      s.x.push_back(t1), s.y.push_back(q[coordinate]);
    }
    return s;
  };
  std::vector<Axes> link(m), motor(m), input(m);
  for (int i = 0; i < m; ++i) {
    const std::string ln = links ? plant.coordinates[i] : "", mn = plant.coordinates[l + i];
    if (links) {
      link[i] = {"link angle " + ln, "t [s]", "q_" + ln + " [" + pu + "]"};
      link[i].legend = LegendPosition::kBottomRight;
      link[i].series.push_back(target_series(i));
    }
    motor[i] = {std::string(links ? "motor angle " : "position ") + mn, "t [s]",
                "q_" + mn + " [" + pu + "]"};
    motor[i].legend = LegendPosition::kBottomRight;
    motor[i].series.push_back(target_series(l + i));
    input[i] = {"input " + mn, "t [s]", "u_" + mn + " [" + fu + "]"};
    const double lim = plant.actuator.limit.size() > i ? plant.actuator.limit[i] : INFINITY;
    if (std::isfinite(lim)) {
      input[i].lines.push_back({"actuator limit", lim, false, kReference, LineStyle::kDashed});
      input[i].lines.push_back({"", -lim, false, kReference, LineStyle::kDashed});
    }
  }
  Axes hd{"closed-loop energy", "t [s]", "H_d [J]"};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Trajectory& tr = *runs[k].trajectory;
    const int c = RunColour(k);
    for (int i = 0; i < m; ++i) {
      Series ql{runs[k].label, tr.t, {}, c}, qm{runs[k].label, tr.t, {}, c},
          u{runs[k].label, tr.t, {}, c};
      for (std::size_t s = 0; s < tr.t.size(); ++s) {
        if (links) ql.y.push_back(tr.Q(s, i));
        qm.y.push_back(tr.Q(s, l + i));
        u.y.push_back(tr.U(s, i));
      }
      if (links) link[i].series.push_back(ql);
      motor[i].series.push_back(qm);
      input[i].series.push_back(u);
    }
    if (!tr.Hd.empty()) hd.series.push_back({runs[k].label, tr.t, tr.Hd, c});
  }
  for (auto* row : {&link, &motor, &input}) {
    for (Axes& a : *row) a.x_min = 0.0, a.x_max = t_end;
  }
  hd.x_min = 0.0, hd.x_max = t_end;
  if (links) f.axes.insert(f.axes.end(), link.begin(), link.end());
  f.axes.insert(f.axes.end(), motor.begin(), motor.end());
  f.axes.insert(f.axes.end(), input.begin(), input.end());
  if (energy) f.axes.push_back(hd);
  return f;
}

double RelativeMargin(double value, const std::string& relation, double bound) {
  const double m = !relation.empty() && relation[0] == '<' ? bound - value : value - bound;
  const double scale = std::max(std::abs(bound), std::abs(value));
  return scale > 0.0 ? m / scale : m;
}

Figure TuneFigure(const Plant& plant, const Scenario& scenario, const Series& best,
                  const std::vector<ConstraintMargin>& margins,
                  const std::vector<SimulatedRun>& runs) {
  Figure f = SimulateFigure(plant, scenario, runs);
  f.title = "Tune: convergence, constraint margins, scenario " + scenario.name;
  Axes cost{"best feasible cost", "evaluation [1]", "cost [1]"};
  cost.series.push_back(best);
  cost.series.back().colour = 4;  // not a run's colour
  cost.series.back().label = "best feasible";
  Axes margin{"tuned design's constraint margins", "constraint [1]", "relative margin [1]", false,
              false};
  margin.lines.push_back({"", 0.0, false, kReference, LineStyle::kSolid});
  for (std::size_t k = 0; k < margins.size(); ++k) {
    const double x = static_cast<double>(k + 1);
    margin.series.push_back({"",
                             {x, x},
                             {0.0, margins[k].relative},
                             margins[k].relative > 0 ? 2 : 3,
                             LineStyle::kSolid,
                             8.0});
    margin.markers.push_back({margins[k].name, x, margins[k].relative, kReference});
  }
  margin.x_min = 0.0, margin.x_max = static_cast<double>(margins.size() + 1);
  const int cols = f.cols;
  std::vector<Axes> top = {cost, margin};
  while (static_cast<int>(top.size()) < cols) top.emplace_back();
  if (cols == 1) {
    f.axes.insert(f.axes.begin(), top.begin(), top.end());
    f.rows += 2;
  } else {
    f.axes.insert(f.axes.begin(), top.begin(), top.begin() + cols);
    f.rows += 1;
  }
  f.height += 330 * (cols == 1 ? 2 : 1);
  return f;
}

namespace {

// Appends (x, y) to s, first a break (NaN) when x leaves the run: it does not increase (a new
// segment) or jumps by more than 1.5 of the run's step (samples left out).
void AppendRun(Series& s, double x, double y, double step) {
  if (!s.x.empty() && std::isfinite(s.x.back()) && (x <= s.x.back() || x - s.x.back() > 1.5 * step))
    s.x.push_back(std::nan("")), s.y.push_back(std::nan(""));
  s.x.push_back(x), s.y.push_back(y);
}

std::string FileName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Per log and coordinate: measured and predicted against time, and the residual.
std::vector<std::pair<Axes, Axes>> SignalAxes(const IdentifyResult& r) {
  std::vector<std::pair<Axes, Axes>> out;
  for (const LogFit& fit : r.fits) {
    if (fit.t.empty()) continue;
    std::vector<int> coords;
    for (int c : fit.coordinate)
      if (std::find(coords.begin(), coords.end(), c) == coords.end()) coords.push_back(c);
    for (int c : coords) {
      // The step between the coordinate's consecutive residual samples (the decimated period).
      double step = std::numeric_limits<double>::infinity(), prev = std::nan("");
      double sum2 = 0.0;
      std::size_t count = 0;
      for (std::size_t i = 0; i < fit.t.size(); ++i) {
        if (fit.coordinate[i] != c) continue;
        if (fit.t[i] > prev) step = std::min(step, fit.t[i] - prev);
        prev = fit.t[i];
        const double e = fit.measured[i] - fit.predicted[i];
        sum2 += e * e, ++count;
      }
      const bool force = fit.quantity == "force";
      const std::string coord = r.plant.coordinates[static_cast<std::size_t>(c)];
      const std::string where =
          FileName(fit.file) + (fit.validation ? " (validation)" : " (estimation)");
      const std::string sym = force ? "u_" + coord : "q_" + coord;
      Axes m{(force ? "input of " : "position of ") + coord + ", " + where, "t [s]",
             sym + " [" + fit.unit + "]"};
      Axes e{"residual " + sym + ", rms " + Fmt(std::sqrt(sum2 / static_cast<double>(count)), 4) +
                 " " + fit.unit,
             "t [s]", "measured - predicted [" + fit.unit + "]"};
      e.legend = LegendPosition::kNone;
      Series meas{force ? "measured (filtered)" : "measured", {}, {}, kReference};
      Series pred{force ? "model, sliding samples" : "simulated per segment", {}, {}, 1};
      Series res{"", {}, {}, 2, LineStyle::kSolid, 1.5};
      for (std::size_t i = 0; i < fit.t.size(); ++i) {
        if (fit.coordinate[i] != c) continue;
        AppendRun(meas, fit.t[i], fit.measured[i], step);
        AppendRun(pred, fit.t[i], fit.predicted[i], step);
        AppendRun(res, fit.t[i], fit.measured[i] - fit.predicted[i], step);
      }
      meas.width = 6.0, pred.width = 1.5;  // the measured signal a grey band under the model's
      m.series = {meas, pred};
      e.series = {res};
      out.push_back({m, e});
    }
  }
  return out;
}

// The coordinates with an identified friction or damping parameter, in the order first seen.
std::vector<int> FrictionCoordinates(const IdentifyResult& r) {
  std::vector<int> coords;
  for (const FreeParameter& f : r.free) {
    const ParamKind k = f.id.kind;
    const bool friction = k == ParamKind::kCoulomb || k == ParamKind::kBreakaway ||
                          k == ParamKind::kStribeckVelocity || k == ParamKind::kOffset ||
                          k == ParamKind::kViscous;
    if (friction && std::find(coords.begin(), coords.end(), f.id.coordinate) == coords.end())
      coords.push_back(f.id.coordinate);
  }
  return coords;
}

// Coordinate c's identified friction force against velocity, each direction with its own levels,
// and its +-2 sd band: the estimates' covariance propagated through the law's gradient (central
// differences in each free parameter of c).
Axes FrictionAxes(const IdentifyResult& r, int c) {
  const Plant& plant = r.plant;
  const std::size_t p = r.free.size();
  auto force = [&](const PlantParams<double>& pp, double v) {
    return pp.friction[c].SlidingForce(v > 0 ? 1 : -1, v) + pp.damping(c, c) * v;
  };
  const std::string vu = plant.VelocityUnit(), fu = plant.ForceUnit();
  Axes ax{"friction of " + plant.coordinates[c], "velocity [" + vu + "]", "force [" + fu + "]"};
  ax.legend = LegendPosition::kBottomRight;
  const double vs = std::max(plant.params.friction[c].Side(1).stribeck_velocity,
                             plant.params.friction[c].Side(-1).stribeck_velocity);
  const double vmax = std::max(4.0 * vs, 0.5);
  for (int side : {-1, 1}) {
    Series curve{side > 0 ? "identified" : "", {}, {}, 0};
    Band band{side > 0 ? "+-2 sd" : "", {}, {}, {}, 0};
    for (int k = 1; k <= 200; ++k) {
      const double v = side * vmax * k / 200.0;
      const double y = force(plant.params, v);
      std::vector<double> g(p, 0.0);
      for (std::size_t j = 0; j < p; ++j) {
        if (r.free[j].id.coordinate != c) continue;
        PlantParams<double> up = plant.params, dn = plant.params;
        const double h = 1e-6 * std::max(std::abs(r.estimate[j]), 1e-3);
        ParameterOf(up, r.free[j].id) += h;
        ParameterOf(dn, r.free[j].id) -= h;
        g[j] = (force(up, v) - force(dn, v)) / (2.0 * h);
      }
      double var = 0.0;
      for (std::size_t a = 0; a < p; ++a)
        for (std::size_t b = 0; b < p; ++b)
          var += g[a] * r.std_dev[a] *
                 r.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) *
                 r.std_dev[b] * g[b];
      const double sd = std::sqrt(std::max(var, 0.0));
      curve.x.push_back(v), curve.y.push_back(y);
      band.x.push_back(v), band.lo.push_back(y - 2 * sd), band.hi.push_back(y + 2 * sd);
    }
    if (side < 0) {
      std::reverse(curve.x.begin(), curve.x.end()), std::reverse(curve.y.begin(), curve.y.end());
      std::reverse(band.x.begin(), band.x.end()), std::reverse(band.lo.begin(), band.lo.end());
      std::reverse(band.hi.begin(), band.hi.end());
    }
    ax.bands.push_back(band);
    ax.series.push_back(curve);
  }
  return ax;
}

}  // namespace

Figure IdentifyFigure(const IdentifyResult& r) {
  const std::vector<int> coords = FrictionCoordinates(r);
  Figure f;
  f.title = "Identified friction (+-2 standard deviations, linearised)";
  f.cols = std::max<int>(1, std::min<int>(2, static_cast<int>(coords.size())));
  f.rows = std::max<int>(1, (static_cast<int>(coords.size()) + f.cols - 1) / f.cols);
  f.width = 1000 * f.cols, f.height = 560 * f.rows + 60;
  const std::vector<std::pair<Axes, Axes>> signals = SignalAxes(r);
  if (!signals.empty()) {
    f.title = "Identification: friction (+-2 sd, linearised), measured vs predicted, residuals";
    f.cols = 2;
    const int friction_rows = coords.empty() ? 0 : (static_cast<int>(coords.size()) + 1) / 2;
    f.rows = friction_rows + static_cast<int>(signals.size());
    f.width = 1700, f.height = 430 * f.rows + 110;
    f.shared_legend = true;  // one legend under the title: the signals fill their axes
  }
  for (int c : coords) f.axes.push_back(FrictionAxes(r, c));
  if (f.axes.empty() && signals.empty()) {
    f.axes.push_back(
        {"no friction or damping parameter was identified", "velocity [-]", "force [-]"});
  }
  if (!signals.empty()) {  // the signals' rows first, the friction curves in the last row(s)
    std::vector<Axes> axes;
    for (const auto& [measured, residual] : signals)
      axes.push_back(measured), axes.push_back(residual);
    axes.insert(axes.end(), f.axes.begin(), f.axes.end());
    f.axes = std::move(axes);
  }
  return f;
}

}  // namespace pbtune::plot
