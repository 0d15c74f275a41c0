#include "pbtune/model/gravity_bound.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "format_internal.hpp"
#include "pbtune/error.hpp"

namespace pbtune {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

GravityBound BoundGravityStiffness(const SerialChain<double>& chain,
                                   const std::vector<double>& travel) {
  const int n = chain.dof();
  if (!travel.empty() && static_cast<int>(travel.size()) != n) {
    throw InvalidParameter("travel", -1,
                           "travel has " + std::to_string(travel.size()) +
                               " entries; the chain has " + std::to_string(n) + " joints");
  }
  for (std::size_t j = 0; j < travel.size(); ++j) {
    if (!(travel[j] >= 0.0)) {
      throw InvalidParameter("travel", static_cast<int>(j),
                             "travel of joint " + chain.bodies[j].joint + " is " +
                                 detail::Num(travel[j]) + " m; it must be >= 0");
    }
  }
  const double g = chain.gravity.norm();
  const auto revolute = [&](int j) { return chain.bodies[j].type == ChainJointType::kRevolute; };
  // The length from o_{p-1} to o_p, bounded over the joint's travel when p is prismatic.
  const auto link_length = [&](int p) {
    double len = chain.bodies[p].origin_translation.norm();
    if (!revolute(p)) len += travel.empty() ? kInf : travel[p];
    return len;
  };
  // d[j][k] >= |c_k - o_j| for k >= j (triangle inequality along the chain).
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    double path = 0.0;  // sum_{p = j+1..k} |o_p - o_{p-1}|
    for (int k = j; k < n; ++k) {
      if (k > j) path += link_length(k);
      d(j, k) = path + chain.bodies[k].com.norm();
    }
  }
  GravityBound out;
  out.B = Eigen::MatrixXd::Zero(n, n);
  out.aligned.assign(n, false);
  // The leading run of revolute joints whose axes at q = 0 are parallel to gravity (prismatic
  // joints in it turn nothing).
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // body frame axes in the base frame at q = 0
  bool run = g > 0.0;
  for (int j = 0; j < n && run; ++j) {
    R = R * chain.bodies[j].origin_rotation;
    if (!revolute(j)) continue;
    const Eigen::Vector3d a = R * chain.bodies[j].axis.normalized();
    run = a.cross(chain.gravity).norm() <= 1e-12 * g;
    out.aligned[j] = run;
  }
  for (int i = 0; i < n; ++i) {
    if (!revolute(i) || out.aligned[i]) continue;  // prismatic or gravity-aligned: row 0
    for (int j = i; j < n; ++j) {
      if (out.aligned[j]) continue;
      double s = 0.0;
      for (int k = j; k < n; ++k) s += chain.bodies[k].mass * (revolute(j) ? d(j, k) : 1.0);
      out.B(i, j) = out.B(j, i) = g > 0.0 ? g * s : 0.0;
    }
  }
  if (!out.B.allFinite()) {
    out.k_g_bar = kInf;
    return out;
  }
  const double lmax =
      n > 0 ? Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(out.B).eigenvalues().maxCoeff() : 0.0;
  out.k_g_bar = std::max(0.0, lmax) * (1.0 + 1e-12);
  return out;
}

double ConvexityMargin(const ChainPlantParams<double>& p, const GravityBound& bound,
                       const Eigen::VectorXd& k, double& least_series, int& joint) {
  const int nj = p.joints();
  if (k.size() != nj) {
    throw InvalidParameter("stiffness", -1,
                           "the stiffness has " + std::to_string(k.size()) +
                               " entries; the chain has " + std::to_string(nj) + " joints");
  }
  Eigen::MatrixXd S = -bound.B;
  least_series = kInf, joint = -1;
  for (int j = 0; j < nj; ++j) {
    if (!(k[j] >= 0.0)) {
      throw InvalidParameter("stiffness", j,
                             "the stiffness of joint " + p.chain.bodies[j].joint + " is " +
                                 detail::Num(k[j]) + "; it must be >= 0");
    }
    const double K = p.drives[j].stiffness;
    const double s = p.drives[j].flexible ? (std::isinf(k[j]) ? K : K * k[j] / (K + k[j])) : k[j];
    S(j, j) += s;
    if (!(s >= least_series)) least_series = s, joint = j;
  }
  if (!S.allFinite()) return -kInf;
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().minCoeff();
}

double SampledGravityStiffness(const SerialChain<double>& chain, int poses, unsigned seed) {
  const int n = chain.dof();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double h = 1e-5;
  double largest = 0.0;
  Eigen::VectorXd q(n), a(n), b(n), ga(n), gb(n);
  Eigen::MatrixXd H(n, n);
  for (int k = 0; k < poses; ++k) {
    for (int j = 0; j < n; ++j) {
      q[j] = unit(rng) * (chain.bodies[j].type == ChainJointType::kRevolute ? M_PI : 1.0);
    }
    for (int j = 0; j < n; ++j) {
      a = q, b = q;
      a[j] += h, b[j] -= h;
      GravityInto(chain, a.data(), ga.data());
      GravityInto(chain, b.data(), gb.data());
      H.col(j) = (ga - gb) / (2.0 * h);
    }
    const Eigen::MatrixXd S = 0.5 * (H + H.transpose());
    largest = std::max(
        largest,
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().cwiseAbs().maxCoeff());
  }
  return largest;
}

}  // namespace pbtune
