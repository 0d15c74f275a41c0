// A log's preparation for the inverse dynamic model: zero-phase filtering, derivatives, decimation.
#include <algorithm>
#include <cmath>

#include "pbtune/identify/filter.hpp"
#include "pbtune/identify/identify.hpp"

namespace pbtune {

std::size_t Trim(const LogData& log, const InverseDynamicsOptions& options) {
  const double fs = 1.0 / log.dt;
  return static_cast<std::size_t>(std::ceil(2.0 * fs / options.CutoffFor(fs) * (1.0 - 1e-9)));
}

namespace {

// The Stribeck dip of one side at filtered velocity v: exp(-|v / v_s|^delta) (0 without a
// Stribeck term or beyond exp(-40)), as friction.hpp's Level.
double Dip(const FrictionSide<double>& side, double v) {
  if (!(side.stribeck_velocity > 0.0)) return 0.0;
  const double x = v / side.stribeck_velocity;
  const double r =
      side.stribeck_exponent == 2.0 ? x * x : std::pow(std::abs(x), side.stribeck_exponent);
  return r <= 40.0 ? std::exp(-r) : 0.0;
}

// Both sides' friction regressors of coordinate i (PreparedLog), filtered when `filter` is given,
// decimated into `out`.
void PrepareDirectional(const DryFriction<double>& f, const std::vector<double>& vf,
                        const LowPass* filter, int i, std::size_t D, PreparedLog& out) {
  const std::size_t N = vf.size();
  const FrictionSide<double> pos = f.Side(1), neg = f.Side(-1);
  std::vector<double> sp(N, 0.0), dp(N, 0.0), sn(N, 0.0), dn(N, 0.0), vp(N, 0.0), vn(N, 0.0);
  for (std::size_t k = 0; k < N; ++k) {
    const double v = vf[k];
    if (v > 0.0) sp[k] = 1.0, dp[k] = Dip(pos, v), vp[k] = v;
    if (v < 0.0) sn[k] = -1.0, dn[k] = -Dip(neg, v), vn[k] = v;
  }
  for (std::vector<double>* x : {&sp, &dp, &sn, &dn, &vp, &vn}) {
    if (filter != nullptr) *x = filter->FiltFilt(*x);
  }
  const int n = out.n;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t j = k * n + i;
    out.sgn[j] = sp[k * D], out.dip[j] = dp[k * D], out.sgn_neg[j] = sn[k * D];
    out.dip_neg[j] = dn[k * D], out.vis_pos[j] = vp[k * D], out.vis_neg[j] = vn[k * D];
  }
}

}  // namespace

PreparedLog PrepareLog(const LogData& log, const InverseDynamicsOptions& options,
                       const Plant& plant, bool keep_raw_inputs,
                       const std::vector<bool>& directional) {
  const double fs = 1.0 / log.dt;
  const LowPass filter(options.order, options.CutoffFor(fs), fs);
  const std::size_t N = log.size();
  const int n = log.n, m = log.m;
  const std::size_t D = static_cast<std::size_t>(options.DecimationFor(fs));
  PreparedLog out;
  out.n = n, out.m = m;
  out.dt = log.dt * static_cast<double>(D);
  out.raw_dt = log.dt;
  out.decimation = D;
  if (keep_raw_inputs) out.raw_u.resize(N * m);
  const std::size_t kept = (N + D - 1) / D;
  out.t.resize(kept);
  out.q.resize(kept * n), out.v.resize(kept * n), out.a.resize(kept * n), out.u.resize(kept * m);
  out.sgn.resize(kept * n), out.dip.resize(kept * n);
  out.filtered_friction = options.filter_inputs;
  const bool any_directional =
      std::find(directional.begin(), directional.end(), true) != directional.end();
  if (any_directional) {
    out.directional = directional;
    out.sgn_neg.assign(kept * n, 0.0), out.dip_neg.assign(kept * n, 0.0);
    out.vis_pos.assign(kept * n, 0.0), out.vis_neg.assign(kept * n, 0.0);
  }
  for (std::size_t k = 0; k < kept; ++k) out.t[k] = log.t[k * D];
  std::vector<double> x(N);
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < N; ++k) x[k] = log.q[k * n + i];
    const std::vector<double> qf = filter.FiltFilt(x);
    const std::vector<double> vf = FirstDerivative(qf, log.dt);
    const std::vector<double> af = SecondDerivative(qf, log.dt);
    if (any_directional && directional[static_cast<std::size_t>(i)]) {
      PrepareDirectional(plant.params.friction[i], vf, options.filter_inputs ? &filter : nullptr, i,
                         D, out);
      for (std::size_t k = 0; k < kept; ++k) {
        out.q[k * n + i] = qf[k * D], out.v[k * n + i] = vf[k * D], out.a[k * n + i] = af[k * D];
      }
      continue;
    }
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
    if (keep_raw_inputs) {
      for (std::size_t k = 0; k < N; ++k) out.raw_u[k * m + i] = uf[k];
    }
  }
  const std::size_t trim = (Trim(log, options) + D - 1) / D;
  out.first = std::min(trim, kept);
  out.last = kept > trim ? kept - 1 - trim : 0;
  return out;
}

}  // namespace pbtune
