#include <Eigen/Core>
// AutoDiff after Eigen/Core: the unsupported module relies on Core's internals being declared.
#include <cmath>
#include <unsupported/Eigen/AutoDiff>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

// Eigen's AutoDiffScalar has no asinh; the saturated lag's exact update (controller_law.hpp)
// needs one, found by argument-dependent lookup: d/dx asinh(x) = 1 / sqrt(1 + x^2).
namespace Eigen {
template <typename DerType>
inline AutoDiffScalar<typename internal::remove_all<DerType>::type::PlainObject> asinh(
    const AutoDiffScalar<DerType>& x) {
  const double v = x.value();
  return MakeAutoDiffScalar(std::asinh(v), x.derivatives() * (1.0 / std::sqrt(1.0 + v * v)));
}
}  // namespace Eigen

#include "pbtune/control/controller_law.hpp"
#include "pbtune/sim/linearise.hpp"

namespace pbtune {

namespace {
// Fixed-size derivatives (at most 2n + m = 30 seeds: n = kMaxDof, m = kMaxDof / 2): constants get
// zero derivatives of the same size, which Eigen's AutoDiffScalar needs for mixed expressions.
constexpr int kSeeds = 3 * kMaxDof;
using Derivatives = Eigen::Matrix<double, kSeeds, 1>;
using Dual = Eigen::AutoDiffScalar<Derivatives>;
}  // namespace

StateSpace LinearisePlant(const Plant& plant, const Vec& q_star, const Vec& u0) {
  const int n = plant.n(), m = plant.m();
  const PlantParams<Dual> params = plant.Ideal().params.Cast<Dual>();
  VecN<Dual> q(n), v(n), tau(n);
  for (int i = 0; i < n; ++i) {
    q[i] = Dual(q_star[i], kSeeds, i);
    v[i] = Dual(0.0, kSeeds, n + i);
    tau[i] = Dual(0.0);
  }
  for (int i = 0; i < m; ++i) {
    tau[n - m + i] = Dual(u0.size() == m ? u0[i] : 0.0, kSeeds, 2 * n + i);
  }
  const VecN<Dual> a = ForwardDynamics(params, q, v, tau);
  StateSpace p{Eigen::MatrixXd::Zero(2 * n, 2 * n), Eigen::MatrixXd::Zero(2 * n, m),
               Eigen::MatrixXd::Zero(m, 2 * n), Eigen::MatrixXd::Zero(m, m)};
  p.A.topRightCorner(n, n).setIdentity();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 2 * n; ++j) p.A(n + i, j) = a[i].derivatives()[j];
    for (int j = 0; j < m; ++j) p.B(n + i, j) = a[i].derivatives()[2 * n + j];
  }
  for (int i = 0; i < m; ++i) p.C(i, plant.l() + i) = 1.0;
  return p;
}

StateSpace LineariseController(const Controller& c, bool sampled, double period) {
  const int m = c.m(), nc = c.StateSize();
  // Seeds: x_c (nc), then e (m); nc + m <= 3 m <= kSeeds.
  Dual xc[2 * kMaxDof], e[kMaxDof], next[2 * kMaxDof], u[kMaxDof];
  for (int j = 0; j < nc; ++j) xc[j] = next[j] = Dual(0.0, kSeeds, j);
  for (int j = 0; j < m; ++j) e[j] = Dual(0.0, kSeeds, nc + j);
  if (sampled) {
    LawAdvance(c, next, static_cast<const Dual*>(e), period, Controller::kAdvanceSubsteps);
  } else {
    LawDerivative(c, static_cast<const Dual*>(xc), static_cast<const Dual*>(e), next);
  }
  LawOutput(c, static_cast<const Dual*>(xc), static_cast<const Dual*>(e), u);
  StateSpace k{Eigen::MatrixXd(nc, nc), Eigen::MatrixXd(nc, m), Eigen::MatrixXd(m, nc),
               Eigen::MatrixXd(m, m)};
  auto d = [](const Dual& x, int j) { return x.derivatives()[j]; };
  for (int r = 0; r < nc; ++r) {
    for (int j = 0; j < nc; ++j) k.A(r, j) = d(next[r], j);
    for (int j = 0; j < m; ++j) k.B(r, j) = d(next[r], nc + j);
  }
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < nc; ++j) k.C(r, j) = d(u[r], j);
    for (int j = 0; j < m; ++j) k.D(r, j) = d(u[r], nc + j);
  }
  std::vector<int> keep;
  for (int j = 0; j < nc; ++j) {
    bool used = k.C.col(j).cwiseAbs().maxCoeff() > 0.0;
    for (int r = 0; r < nc; ++r) used = used || (r != j && k.A(r, j) != 0.0);
    if (used) keep.push_back(j);
  }
  const int nk = static_cast<int>(keep.size());
  StateSpace out{Eigen::MatrixXd(nk, nk), Eigen::MatrixXd(nk, m), Eigen::MatrixXd(m, nk), k.D};
  for (int a = 0; a < nk; ++a) {
    for (int b = 0; b < nk; ++b) out.A(a, b) = k.A(keep[a], keep[b]);
    out.B.row(a) = k.B.row(keep[a]);
    out.C.col(a) = k.C.col(keep[a]);
  }
  return out;
}

StateSpace DiscretiseZoh(const StateSpace& plant, double period) {
  const int ns = static_cast<int>(plant.A.rows()), m = static_cast<int>(plant.B.cols());
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(ns + m, ns + m);
  aug.topLeftCorner(ns, ns) = plant.A * period;
  aug.topRightCorner(ns, m) = plant.B * period;
  const Eigen::MatrixXd E = aug.exp();
  return {E.topLeftCorner(ns, ns), E.topRightCorner(ns, m), plant.C, plant.D};
}

Eigen::MatrixXd ClosedLoopMatrix(const StateSpace& p, const StateSpace& k) {
  const Eigen::Index N = p.A.rows() + k.A.rows();
  Eigen::MatrixXd L(N, N);
  L << p.A + p.B * k.D * p.C, p.B * k.C, k.B * p.C, k.A;
  return L;
}

}  // namespace pbtune
