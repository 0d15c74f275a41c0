#include "pbtune/analyze/analyze.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "pbtune/control/compensation.hpp"
#include "pbtune/error.hpp"

namespace pbtune {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

// pi wrapped into (-pi, pi].
double Wrap(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// The phase of b continued from the phase `ref` of a nearby value a (|arg(b/a)| < pi).
double ContinuePhase(double ref, std::complex<double> a, std::complex<double> b) {
  return ref + std::arg(b / a);
}

// The compensator's response from its linearised gains: U = -C E (see the header).
std::complex<double> LagFromGains(double KP, double KI, double Rc, double omega) {
  const std::complex<double> s(0.0, omega);
  return (KP * Rc * KI + (KP - KI) * s) / (Rc * KI + s);
}

CompensatorBode BodeOf(const std::string& joint, const std::string& law,
                       const std::function<std::complex<double>(double)>& response,
                       const std::vector<double>& grid) {
  CompensatorBode b;
  b.joint = joint, b.law = law, b.omega = grid;
  std::complex<double> prev;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const std::complex<double> g = response(grid[k]);
    const double mag = std::abs(g);
    b.magnitude.push_back(mag);
    b.magnitude_db.push_back(20.0 * std::log10(mag));
    b.phase.push_back(k == 0 ? std::arg(g) : ContinuePhase(b.phase.back(), prev, g));
    prev = g;
  }
  return b;
}

// Corner frequencies of a joint's compensator, rad/s (for the grid).
void Corners(const Controller& c, int i, double& lo, double& hi) {
  if (c.type == ControllerType::kPid) {
    lo = c.G_P[i] > 0 && c.G_I[i] > 0 ? c.G_I[i] / c.G_P[i] : c.derivative_cutoff[i];
    hi = c.derivative_cutoff[i];
    if (c.G_P[i] > 0 && c.G_D[i] > 0) hi = std::max(hi, c.G_P[i] / c.G_D[i]);
    lo = std::min(lo, hi);
    return;
  }
  const LagGains g = c.type == ControllerType::kSaturatedLag ? c.Linearised() : c.lag;
  const double pole = g.R_c[i] * g.K_I[i];  // 1/(alpha T)
  const double zero = g.K_P[i] * g.R_c[i] * g.K_I[i] / std::abs(g.K_P[i] - g.K_I[i]);  // 1/T
  lo = std::min(pole, zero), hi = std::max(pole, zero);
  if (c.type == ControllerType::kSaturatedLag) {
    const double p0 = c.lag.R_c[i] * c.lag.K_I[i];
    const double z0 = c.lag.K_P[i] * c.lag.R_c[i] * c.lag.K_I[i] / (c.lag.K_P[i] - c.lag.K_I[i]);
    lo = std::min({lo, p0, z0}), hi = std::max({hi, p0, z0});
  }
}

Mode ModeOf(std::complex<double> s) {
  Mode m;
  m.s = s;
  m.natural_frequency = std::abs(s);
  m.damping = m.natural_frequency > 0.0 ? -s.real() / m.natural_frequency : 1.0;
  return m;
}

void SortModes(std::vector<Mode>& modes) {
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) {
    if (a.natural_frequency != b.natural_frequency)
      return a.natural_frequency < b.natural_frequency;
    return a.s.imag() < b.s.imag();
  });
}

// Bisection on a sign change of f between a and b (f(a), f(b) of opposite signs), in log omega.
double Bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 200 && b - a > 4 * std::numeric_limits<double>::epsilon() * b; ++it) {
    const double mid = std::sqrt(a * b);
    if (mid <= a || mid >= b) break;
    const double fm = f(mid);
    if ((fm < 0) == (fa < 0)) {
      a = mid, fa = fm;
    } else {
      b = mid;
    }
  }
  return std::sqrt(a * b);
}

// A SISO state space evaluated at many points: A reduced once to upper Hessenberg form,
// A = Q H Q^T, so that C (x I - A)^{-1} B + D = (C Q) (x I - H)^{-1} (Q^T B) + D, and each point
// costs one O(n^2) elimination of the Hessenberg matrix (pivoting between neighbouring rows)
// instead of an O(n^3) LU: the margins' grids and bisections evaluate each loop ~10^3 times.
class HessenbergTransfer {
 public:
  explicit HessenbergTransfer(const StateSpace& sys) : n_(sys.A.rows()), d_(sys.D(0, 0)) {
    const Eigen::HessenbergDecomposition<Eigen::MatrixXd> hd(sys.A);
    const Eigen::MatrixXd Q = hd.matrixQ();
    H_ = hd.matrixH();
    b_ = Q.transpose() * sys.B.col(0);
    c_ = sys.C.row(0) * Q;
  }
  std::complex<double> operator()(std::complex<double> x) const {
    using C = std::complex<double>;
    constexpr int kMax = 16;
    if (n_ > kMax) {
      const StateSpace big{H_, b_, c_, Eigen::MatrixXd::Constant(1, 1, d_)};
      return TransferAt(big, x);
    }
    C M[kMax][kMax], y[kMax];
    const int n = static_cast<int>(n_);
    for (int r = 0; r < n; ++r) {
      for (int k = 0; k < n; ++k) M[r][k] = k >= r - 1 ? C(-H_(r, k)) : C(0.0);
      M[r][r] += x;
      y[r] = b_[r];
    }
    // Elimination of the subdiagonal, column by column, the larger of rows k and k+1 the pivot.
    for (int k = 0; k + 1 < n; ++k) {
      if (std::abs(M[k + 1][k]) > std::abs(M[k][k])) {
        for (int j = k; j < n; ++j) std::swap(M[k][j], M[k + 1][j]);
        std::swap(y[k], y[k + 1]);
      }
      if (M[k + 1][k] == C(0.0)) continue;
      const C f = M[k + 1][k] / M[k][k];
      for (int j = k; j < n; ++j) M[k + 1][j] -= f * M[k][j];
      y[k + 1] -= f * y[k];
    }
    for (int r = n - 1; r >= 0; --r) {
      for (int j = r + 1; j < n; ++j) y[r] -= M[r][j] * y[j];
      y[r] /= M[r][r];
    }
    C out = d_;
    for (int r = 0; r < n; ++r) out += c_[r] * y[r];
    return out;
  }

 private:
  Eigen::Index n_;
  double d_;
  Eigen::MatrixXd H_;
  Eigen::VectorXd b_;
  Eigen::RowVectorXd c_;
};

}  // namespace

std::complex<double> LagResponse(double K, double T, double alpha, double omega) {
  // (1 + j w T) / (1 + j alpha w T) with the numerator multiplied out: the imaginary part holds
  // alpha - 1 (exact in floating point near 1), not the difference w T - alpha w T, which loses
  // digits for alpha close to 1 (a tuned design's 1.0002).
  const double wT = omega * T, awT = alpha * wT;
  const double den = 1.0 + awT * awT;
  return {K * (1.0 + awT * wT) / den, -K * (alpha - 1.0) * wT / den};
}

LagFeatures LagFeaturesOf(double K, double T, double alpha) {
  if (!(K > 0.0) || !std::isfinite(K)) {
    throw InvalidParameter("K", -1, "K is " + Num(K) + " N m/rad; (24) needs K > 0");
  }
  if (!(T > 0.0) || !std::isfinite(T)) {
    throw InvalidParameter("T", -1, "T is " + Num(T) + " s; (24) needs T > 0");
  }
  if (!(alpha > 0.0) || !std::isfinite(alpha)) {
    throw InvalidParameter("alpha", -1, "alpha is " + Num(alpha) + "; (24) needs alpha > 0");
  }
  LagFeatures f;
  f.K = K, f.T = T, f.alpha = alpha;
  f.dc_gain = K;
  f.hf_gain = K / alpha;
  f.zero_frequency = 1.0 / T;
  f.pole_frequency = 1.0 / (alpha * T);
  f.max_lag_frequency = 1.0 / (T * std::sqrt(alpha));
  f.max_lag = -std::asin((alpha - 1.0) / (alpha + 1.0));
  f.gain_at_max_lag = K / std::sqrt(alpha);
  return f;
}

void AnalyzeOptions::Validate() const {
  if (points_per_decade < 2 || points_per_decade > 10000) {
    throw InvalidParameter("points_per_decade", -1,
                           "points_per_decade is " + std::to_string(points_per_decade) +
                               "; the Bode grid needs 2 to 10000 points per decade");
  }
  if (!(decades > 0.0) || !(decades <= 6.0)) {
    throw InvalidParameter(
        "decades", -1,
        "decades is " + Num(decades) +
            "; the Bode grid extends 0 < decades <= 6 beyond the corner frequencies");
  }
  if (!(sample_rate > 0.0) || !std::isfinite(sample_rate)) {
    throw InvalidParameter("sample_rate", -1,
                           "sample_rate is " + Num(sample_rate) + " Hz; it must be positive");
  }
}

std::vector<double> LogGrid(double lo, double hi, int points_per_decade) {
  if (!(lo > 0.0) || !(hi > lo) || !std::isfinite(hi)) {
    throw InvalidParameter("omega", -1,
                           "frequency grid from " + Num(lo) + " to " + Num(hi) +
                               " rad/s; it needs 0 < omega_lo < omega_hi < inf");
  }
  if (points_per_decade < 2) {
    throw InvalidParameter(
        "points_per_decade", -1,
        "points_per_decade is " + std::to_string(points_per_decade) + "; it must be >= 2");
  }
  const double span = std::log10(hi / lo);
  const int n = std::max(2, static_cast<int>(std::ceil(span * points_per_decade)) + 1);
  std::vector<double> g(n);
  for (int k = 0; k < n; ++k) g[k] = lo * std::pow(10.0, span * k / (n - 1));
  g.back() = hi;
  return g;
}

std::complex<double> FrequencyResponse(const StateSpace& sys, double omega) {
  return TransferAt(sys, std::complex<double>(0.0, omega));
}

std::complex<double> SampledFrequencyResponse(const StateSpace& sys, double omega, double period) {
  return TransferAt(sys, std::polar(1.0, omega * period));
}

std::complex<double> TransferAt(const StateSpace& sys, std::complex<double> at) {
  const Eigen::Index n = sys.A.rows();
  // Stack storage up to 16 states (2n + 2m <= 16 for every plant and law pbtune has): no
  // allocation per frequency.
  using Square = Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, 0, 16, 16>;
  using Column = Eigen::Matrix<std::complex<double>, Eigen::Dynamic, 1, 0, 16, 1>;
  if (n > 16) {
    Eigen::MatrixXcd M = -sys.A.cast<std::complex<double>>();
    M.diagonal().array() += at;
    const Eigen::VectorXcd x = M.partialPivLu().solve(sys.B.col(0).cast<std::complex<double>>());
    std::complex<double> y = sys.D(0, 0);
    for (Eigen::Index i = 0; i < n; ++i) y += sys.C(0, i) * x[i];
    return y;
  }
  Square M = -sys.A.cast<std::complex<double>>();
  M.diagonal().array() += at;
  const Column b = sys.B.col(0).cast<std::complex<double>>();
  const Column x = Eigen::PartialPivLU<Square>(M).solve(b);
  std::complex<double> y = sys.D(0, 0);
  for (Eigen::Index i = 0; i < n; ++i) y += sys.C(0, i) * x[i];
  return y;
}

StateSpace BrokenLoop(const StateSpace& p, const StateSpace& k, int j) {
  const Eigen::Index np = p.A.rows(), nk = k.A.rows(), m = p.B.cols();
  Eigen::MatrixXd E = Eigen::MatrixXd::Identity(m, m);
  E(j, j) = 0.0;  // the broken input: u_j = w, the others u = controller output
  StateSpace L;
  L.A.resize(np + nk, np + nk);
  L.A << p.A + p.B * E * k.D * p.C, p.B * E * k.C, k.B * p.C, k.A;
  L.B = Eigen::MatrixXd::Zero(np + nk, 1);
  L.B.topRows(np) = p.B.col(j);
  L.C.resize(1, np + nk);
  L.C << -(k.D.row(j) * p.C), -k.C.row(j);  // L = -Y/W
  L.D = Eigen::MatrixXd::Zero(1, 1);
  return L;
}

LoopMargins MarginsOf(const std::function<std::complex<double>(double)>& loop,
                      const std::vector<double>& grid, bool closed_loop_stable) {
  LoopMargins out;
  out.omega = grid;
  std::vector<double> phase(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    out.response.push_back(loop(grid[k]));
    phase[k] = k == 0 ? std::arg(out.response[0])
                      : ContinuePhase(phase[k - 1], out.response[k - 1], out.response[k]);
  }
  double best_gm = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    const double a = grid[k], b = grid[k + 1];
    const std::complex<double> La = out.response[k];
    // Gain crossover: log|L| changes sign.
    const double ga = std::log(std::abs(La)), gb = std::log(std::abs(out.response[k + 1]));
    if ((ga < 0) != (gb < 0)) {
      const double wc = Bisect([&](double w) { return std::log(std::abs(loop(w))); }, a, b);
      const double ph = ContinuePhase(phase[k], La, loop(wc));
      const double pm = Wrap(ph + kPi);
      out.gain_crossovers.push_back(wc);
      if (!out.has_gain_crossover || std::abs(pm) < std::abs(out.phase_margin)) {
        out.has_gain_crossover = true;
        out.gain_crossover = wc, out.phase_margin = pm;
      }
      // The lag a delay adds, e^{-j w tau}, turns L clockwise: it reaches -1 after
      // (arg L + pi) mod 2 pi.
      double lag = std::fmod(ph + kPi, 2.0 * kPi);
      if (lag < 0.0) lag += 2.0 * kPi;
      const double dm = closed_loop_stable ? lag / wc : 0.0;
      if (out.gain_crossovers.size() == 1 || dm < out.delay_margin) out.delay_margin = dm;
    }
    // Phase crossover: the unwrapped phase passes an odd multiple of pi.
    const double na = std::floor((phase[k] + kPi) / (2.0 * kPi));
    const double nb = std::floor((phase[k + 1] + kPi) / (2.0 * kPi));
    if (na != nb) {
      // The multiple crossed: -pi + 2 pi max(na, nb) lies between the two phases.
      const double target = -kPi + 2.0 * kPi * std::max(na, nb);
      const double wp =
          Bisect([&](double w) { return ContinuePhase(phase[k], La, loop(w)) - target; }, a, b);
      const double gm = 1.0 / std::abs(loop(wp));
      out.phase_crossovers.push_back(wp);
      if (std::abs(std::log(gm)) < std::abs(std::log(best_gm))) {
        best_gm = gm;
        out.has_phase_crossover = true;
        out.phase_crossover = wp, out.gain_margin = gm;
      }
    }
  }
  return out;
}

LoopMargins SampledMarginsOf(const std::function<std::complex<double>(double)>& loop,
                             const std::vector<double>& grid, bool closed_loop_stable,
                             double period) {
  LoopMargins out = MarginsOf(loop, grid, closed_loop_stable);
  // At Nyquist z = -1 and L is real: on the negative real axis when negative. The unwrapped
  // phase may only touch -pi there (an integrator's -pi/2 - w h/2), which MarginsOf need not see.
  const double nyquist = grid.back();
  const std::complex<double> Ln = out.response.back();
  const bool seen =
      !out.phase_crossovers.empty() && out.phase_crossovers.back() >= grid[grid.size() - 2];
  if (Ln.real() < 0.0 && !seen) {
    out.phase_crossovers.push_back(nyquist);
    const double gm = 1.0 / std::abs(Ln.real());
    if (!out.has_phase_crossover || std::abs(std::log(gm)) < std::abs(std::log(out.gain_margin))) {
      out.has_phase_crossover = true;
      out.phase_crossover = nyquist, out.gain_margin = gm;
    }
  }
  out.delay_margin_samples = out.delay_margin / period;
  return out;
}

namespace {

// Joint i's compensator Bode data (two for the saturated law: nominal and linearised).
void AppendBode(const Controller& c, int i, const std::string& joint, const AnalyzeOptions& options,
                std::vector<CompensatorBode>& bode) {
  double lo = 0.0, hi = 0.0;
  Corners(c, i, lo, hi);
  const double widen = std::pow(10.0, options.decades);
  const std::vector<double> grid = LogGrid(lo / widen, hi * widen, options.points_per_decade);
  if (c.type == ControllerType::kPid) {
    const double GP = c.G_P[i], GD = c.G_D[i], GI = c.G_I[i], wc = c.derivative_cutoff[i];
    bode.push_back(BodeOf(
        joint, "PID",
        [&](double w) {
          const std::complex<double> s(0.0, w);
          return GP + GI / s + GD * wc * s / (s + wc);
        },
        grid));
    return;
  }
  if (c.type == ControllerType::kSaturatedLag) {
    const LagShape nominal = ShapeFromGainsUnchecked(c.lag);
    CompensatorBode b = BodeOf(
        joint, "saturated lag: nominal (24)",
        [&](double w) { return LagResponse(nominal.K[i], nominal.T[i], nominal.alpha[i], w); },
        grid);
    b.has_features = true;
    b.features = LagFeaturesOf(nominal.K[i], nominal.T[i], nominal.alpha[i]);
    bode.push_back(b);
  }
  const LagGains g = c.type == ControllerType::kSaturatedLag ? c.Linearised() : c.lag;
  const LagShape shape = ShapeFromGainsUnchecked(g);
  const bool lag_shape = shape.K[i] > 0 && shape.T[i] > 0 && shape.alpha[i] > 0;
  CompensatorBode b = BodeOf(
      joint,
      c.type == ControllerType::kSaturatedLag ? "saturated lag: linearisation (34)" : "lag (24)",
      [&](double w) {
        return lag_shape ? LagResponse(shape.K[i], shape.T[i], shape.alpha[i], w)
                         : LagFromGains(g.K_P[i], g.K_I[i], g.R_c[i], w);
      },
      grid);
  b.has_features = lag_shape;
  if (lag_shape) b.features = LagFeaturesOf(shape.K[i], shape.T[i], shape.alpha[i]);
  bode.push_back(b);
}

// The closed loop's modes, continuous (plant p, controller k) and sampled (pd, kd, period h).
void ComputeModes(const StateSpace& p, const StateSpace& k, const StateSpace& pd,
                  const StateSpace& kd, double h, Analysis& out) {
  const Eigen::MatrixXd L = ClosedLoopMatrix(p, k);
  const Eigen::MatrixXd Ld = ClosedLoopMatrix(pd, kd);
  if (!L.allFinite() || !Ld.allFinite())
    throw NumericalError("analyze: the linearisation at the target is not finite");
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(L, false).eigenvalues();
  for (Eigen::Index r = 0; r < ev.size(); ++r) out.continuous.push_back(ModeOf(ev[r]));
  const Eigen::VectorXcd evd = Eigen::EigenSolver<Eigen::MatrixXd>(Ld, false).eigenvalues();
  for (Eigen::Index r = 0; r < evd.size(); ++r) {
    Mode md = ModeOf(std::log(evd[r]) / h);
    md.z = evd[r];
    out.sampled.push_back(md);
  }
  SortModes(out.continuous);
  SortModes(out.sampled);
}

// The lowest frequency of interest (rad/s): the slowest continuous mode or compensator corner;
// `hi` is set to the fastest.
double SlowestFrequency(const Controller& c, int m, const std::vector<Mode>& continuous,
                        double& hi) {
  double lo = std::numeric_limits<double>::infinity();
  hi = 0.0;
  for (const Mode& md : continuous) {
    if (md.natural_frequency > 1e-9)
      lo = std::min(lo, md.natural_frequency), hi = std::max(hi, md.natural_frequency);
  }
  for (int i = 0; i < m; ++i) {
    double a = 0.0, b = 0.0;
    Corners(c, i, a, b);
    lo = std::min(lo, a), hi = std::max(hi, b);
  }
  return lo;
}

// The loops broken at each actuator input, continuous on a grid two decades beyond the slowest
// and fastest mode and corner; sampled on the unit circle from the same lower end (or three
// decades below Nyquist, for a rate slower than the loop) up to Nyquist.
void ComputeLoops(const Plant& plant, const Controller& c, const StateSpace& p, const StateSpace& k,
                  const StateSpace& pd, const StateSpace& kd, double h, Analysis& out) {
  const int m = plant.m();
  double hi = 0.0;
  const double lo = SlowestFrequency(c, m, out.continuous, hi);
  const std::vector<double> grid = LogGrid(lo * 1e-2, hi * 1e2, 50);
  bool stable = true;
  for (const Mode& md : out.continuous) stable = stable && md.s.real() < 0.0;
  for (int j = 0; j < m; ++j) {
    const HessenbergTransfer Lj(BrokenLoop(p, k, j));
    LoopMargins lm =
        MarginsOf([&](double w) { return Lj(std::complex<double>(0.0, w)); }, grid, stable);
    lm.joint = plant.coordinates[plant.l() + j];
    out.loops.push_back(std::move(lm));
  }
  const double nyquist = kPi / h;
  const std::vector<double> grid_d = LogGrid(std::min(lo * 1e-2, nyquist * 1e-3), nyquist, 50);
  bool stable_d = true;
  for (const Mode& md : out.sampled) stable_d = stable_d && std::abs(md.z) < 1.0;
  for (int j = 0; j < m; ++j) {
    const HessenbergTransfer Lj(BrokenLoop(pd, kd, j));
    LoopMargins lm =
        SampledMarginsOf([&](double w) { return Lj(std::polar(1.0, w * h)); }, grid_d, stable_d, h);
    lm.joint = plant.coordinates[plant.l() + j];
    out.sampled_loops.push_back(std::move(lm));
  }
}

}  // namespace

Analysis Analyze(const Plant& plant, const Controller& c, const Vec& qa_star,
                 const AnalyzeOptions& options) {
  options.Validate();
  const int m = plant.m();
  if (qa_star.size() != m) {
    throw InvalidParameter("target", -1,
                           "the target has " + std::to_string(qa_star.size()) + " entries; " +
                               plant.name + " has " + std::to_string(m) + " actuated joints");
  }
  if (c.m() != m) {
    throw InvalidParameter("controller", -1,
                           "the controller has " + std::to_string(c.m()) + " joints; " +
                               plant.name + " has " + std::to_string(m) + " actuated joints");
  }
  Analysis out;
  out.q_star = plant.Equilibrium(qa_star);
  out.sample_rate = options.sample_rate;
  for (int i = 0; i < m; ++i) AppendBode(c, i, plant.coordinates[plant.l() + i], options, out.bode);
  const double h = 1.0 / options.sample_rate;
  const StateSpace p = LinearisePlant(plant, out.q_star, CompensationAt(c, plant, qa_star));
  const StateSpace k = LineariseController(c, false, 0.0);
  const StateSpace pd = DiscretiseZoh(p, h);
  const StateSpace kd = LineariseController(c, true, h);
  ComputeModes(p, k, pd, kd, h, out);
  ComputeLoops(plant, c, p, k, pd, kd, h, out);
  return out;
}

}  // namespace pbtune
