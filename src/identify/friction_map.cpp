// Friction maps (friction_map.hpp): steady points from constant-velocity runs, and the fit of the
// friction law to the points of each coordinate.
#include "pbtune/identify/friction_map.hpp"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "ceres_options.hpp"
#include "format_internal.hpp"
#include "pbtune/error.hpp"

namespace pbtune {

using detail::Num;

FrictionPoint SteadyFriction(const LogData& log, const Plant& plant, const SteadyRun& run) {
  const int n = log.n, m = log.m, l = n - m, c = run.coordinate;
  if (c < l || c >= n) {
    throw InputError(run.label + ": coordinate " + plant.coordinates[static_cast<std::size_t>(c)] +
                     " has no input; a constant-velocity run needs an actuated coordinate");
  }
  double st = 0.0, sq = 0.0, sf = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    if (log.t[k] < run.t0 || log.t[k] > run.t1) continue;
    st += log.t[k], sq += log.q[k * n + c], ++count;
  }
  if (count < 3) {
    throw InputError(run.label + ": " + std::to_string(count) + " samples of " + log.file +
                     " lie in [" + Num(run.t0) + ", " + Num(run.t1) +
                     "] s; the steady part of a run needs at least 3");
  }
  const double tm = st / static_cast<double>(count), qm = sq / static_cast<double>(count);
  double stt = 0.0, stq = 0.0;
  double zero[kMaxDof] = {0.0, 0.0, 0.0, 0.0}, M[kMaxDof * kMaxDof], F[kMaxDof];
  for (std::size_t k = 0; k < log.size(); ++k) {
    if (log.t[k] < run.t0 || log.t[k] > run.t1) continue;
    const double dt = log.t[k] - tm;
    stt += dt * dt, stq += dt * (log.q[k * n + c] - qm);
    // F = -grad V(q) at rest: the input minus the position forces is what friction takes.
    DynamicsInto(plant.params, log.q.data() + k * n, zero, zero, M, F);
    sf += log.u[k * m + (c - l)] + F[c];
  }
  FrictionPoint p;
  p.velocity = stq / stt;
  p.friction = sf / static_cast<double>(count);
  p.label = run.label;
  return p;
}

void FrictionMapOptions::Validate() const {
  try {
    identifiability.Validate();
  } catch (const InvalidParameter& e) {
    throw InvalidParameter("identifiability." + e.key(), e.index(), e.what());
  }
  try {
    solver.Validate();
  } catch (const InvalidParameter& e) {
    throw InvalidParameter("solver." + e.key(), e.index(), e.what());
  }
  if (max_iterations < 1) {
    throw InvalidParameter("max_iterations", -1,
                           "max_iterations must be >= 1, got " + std::to_string(max_iterations));
  }
}

std::string FrictionMapParameterName(const Plant& plant, const FrictionMapParameter& p) {
  const std::string name = plant.ParameterName(p.free.id);
  if (p.direction > 0) return name + " (positive)";
  if (p.direction < 0) return name + " (negative)";
  return name;
}

namespace {

bool IsLevel(ParamKind k) {
  return k == ParamKind::kCoulomb || k == ParamKind::kBreakaway ||
         k == ParamKind::kStribeckVelocity;
}

// The level of kind k of one side.
template <typename T>
T& LevelOf(FrictionSide<T>& side, ParamKind k) {
  if (k == ParamKind::kCoulomb) return side.coulomb;
  if (k == ParamKind::kBreakaway) return side.breakaway;
  return side.stribeck_velocity;
}

// One coordinate's steady force law at theta (the parameters of `params`).
class MapModel {
 public:
  MapModel(const Plant& plant, int c, const std::vector<FrictionMapParameter>& params,
           bool per_direction)
      : nominal_(plant.params.friction[static_cast<std::size_t>(c)]),
        damping_(plant.params.damping(c, c)), params_(params), per_direction_(per_direction) {}

  // The friction with theta's values (breakaway kept at its ratio where only coulomb is free).
  template <typename T>
  DryFriction<T> Friction(const T* theta, T& damping) const {
    DryFriction<T> f = nominal_.template Cast<T>();
    if (per_direction_ && !f.asymmetric) {
      f.asymmetric = true;
      f.negative = nominal_.Side(-1).template Cast<T>();
    }
    damping = T(damping_);
    for (int dir : {1, -1}) {
      bool coulomb = false, breakaway = false;
      for (std::size_t j = 0; j < params_.size(); ++j) {
        const FrictionMapParameter& p = params_[j];
        if (!IsLevel(p.free.id.kind) || (p.direction != 0 && p.direction != dir)) continue;
        if (!f.asymmetric && dir < 0) continue;
        FrictionSide<T> side = f.Side(dir);
        LevelOf(side, p.free.id.kind) = theta[j];
        Store(f, dir, side);
        coulomb |= p.free.id.kind == ParamKind::kCoulomb;
        breakaway |= p.free.id.kind == ParamKind::kBreakaway;
      }
      if (coulomb && !breakaway && (f.asymmetric || dir > 0)) {
        FrictionSide<T> side = f.Side(dir);
        const FrictionSide<double> nominal = nominal_.Side(dir);
        side.breakaway = nominal.coulomb > 0.0
                             ? side.coulomb * T(nominal.breakaway / nominal.coulomb)
                             : side.coulomb;
        Store(f, dir, side);
      }
    }
    for (std::size_t j = 0; j < params_.size(); ++j) {
      if (params_[j].free.id.kind == ParamKind::kOffset) f.offset = theta[j];
      if (params_[j].free.id.kind == ParamKind::kViscous) damping = theta[j];
    }
    return f;
  }

  template <typename T>
  T Force(const T* theta, double v) const {
    T damping;
    const DryFriction<T> f = Friction(theta, damping);
    const int dir = v > 0.0 ? 1 : -1;
    return f.SlidingForce(dir, T(v)) + damping * T(v);
  }

 private:
  template <typename T>
  static void Store(DryFriction<T>& f, int dir, const FrictionSide<T>& side) {
    if (f.asymmetric && dir < 0) {
      f.negative = side;
      return;
    }
    f.coulomb = side.coulomb, f.breakaway = side.breakaway;
    f.stribeck_velocity = side.stribeck_velocity;
  }

  DryFriction<double> nominal_;
  double damping_;
  const std::vector<FrictionMapParameter>& params_;
  bool per_direction_;
};

class MapResidual {
 public:
  MapResidual(const MapModel& model, const std::vector<FrictionPoint>& points)
      : model_(model), points_(points) {}
  template <typename T>
  bool operator()(T const* const* params, T* residuals) const {
    for (std::size_t i = 0; i < points_.size(); ++i)
      residuals[i] = model_.Force(params[0], points_[i].velocity) - T(points_[i].friction);
    return true;
  }

 private:
  const MapModel& model_;
  const std::vector<FrictionPoint>& points_;
};

// The map parameters of coordinate c: its free parameters, the levels twice with per_direction.
std::vector<FrictionMapParameter> MapParameters(const Plant& plant,
                                                const std::vector<FreeParameter>& free, int c,
                                                bool per_direction, const std::string& label) {
  std::vector<FrictionMapParameter> out;
  for (const FreeParameter& f : free) {
    if (f.id.coordinate != c) continue;
    const ParamKind k = f.id.kind;
    if (k == ParamKind::kInertia || k == ParamKind::kSpringStiffness) {
      throw InputError(label + ": free." + plant.ParameterName(f.id) +
                       ": a friction map determines friction and viscous damping only (coulomb, "
                       "breakaway, stribeck_velocity, offset, viscous)");
    }
    if (k == ParamKind::kOffset && per_direction) {
      throw InputError(label + ": free." + plant.ParameterName(f.id) +
                       ": with per_direction the offset is not separable from the two Coulomb "
                       "levels (offset + F_c+ and -offset + F_c- are what the map shows); fix it");
    }
    if (per_direction && IsLevel(k)) {
      out.push_back({f, 1});
      out.push_back({f, -1});
    } else {
      out.push_back({f, 0});
    }
  }
  return out;
}

// The rows of the checks on a coordinate's points; throws InputError naming the point.
void CheckPoints(const Plant& plant, int c, const std::vector<FrictionPoint>& points,
                 const std::vector<FrictionMapParameter>& params, const std::string& label,
                 FrictionMapFit& fit) {
  const std::string coord = plant.coordinates[static_cast<std::size_t>(c)];
  for (const FrictionPoint& p : points) {
    if (!(p.velocity != 0.0) || !std::isfinite(p.velocity) || !std::isfinite(p.friction)) {
      throw InputError(p.label + ": velocity " + Num(p.velocity) + " " + plant.VelocityUnit() +
                       ", friction " + Num(p.friction) + " " + plant.ForceUnit() +
                       ": a steady friction point needs a finite, non-zero velocity (at rest the "
                       "friction is not a function of the velocity)");
    }
    (p.velocity > 0.0 ? fit.positive : fit.negative) += 1;
  }
  fit.points = points.size();
  for (const FrictionMapParameter& p : params) {
    const std::size_t have = p.direction > 0 ? fit.positive : (p.direction < 0 ? fit.negative : 1);
    if (have == 0) {
      throw InputError(label +
                       ": friction_map.per_direction: " + FrictionMapParameterName(plant, p) +
                       " has no point of " + coord + " moving in that direction");
    }
  }
  if (points.size() <= params.size()) {
    throw InputError(label + ": friction_map: " + std::to_string(points.size()) + " point(s) of " +
                     coord + " for " + std::to_string(params.size()) +
                     " free parameter(s); at least " + std::to_string(params.size() + 1) +
                     " are needed (more speeds, or fewer free parameters)");
  }
}

// The condition number of the scaled information A; NumericalError naming the weakest direction's
// parameters when it or that direction's relative standard deviation exceeds its limit.
double Identifiable(const Eigen::MatrixXd& A, double s2, const Plant& plant,
                    const std::vector<FrictionMapParameter>& params,
                    const IdentifiabilityOptions& o) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double lmin = std::max(lambda.minCoeff(), 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  const double condition = lmin > 0.0 ? lambda.maxCoeff() / lmin : inf;
  const double worst = lmin > 0.0 ? std::sqrt(s2 / lmin) : inf;
  if (condition <= o.max_condition && worst <= o.max_relative_std) return condition;
  const Eigen::VectorXd v = eig.eigenvectors().col(0);
  std::string names;
  for (int j = 0; j < v.size(); ++j) {
    if (std::abs(v[j]) >= 0.05 * v.cwiseAbs().maxCoeff()) {
      names += (names.empty() ? "" : ", ") + FrictionMapParameterName(plant, params[j]) + " (" +
               Num(v[j], 2) + ")";
    }
  }
  throw NumericalError(
      "friction map: rank-deficient problem: the points do not determine the "
      "combination of " +
      names + " (condition number " + Num(condition, 3) + ", limit " + Num(o.max_condition, 3) +
      "; relative standard deviation along it " + Num(worst, 3) + ", limit " +
      Num(o.max_relative_std, 3) +
      "); add points at other speeds (both directions, low speeds for the "
      "Stribeck dip) or fix some of them");
}

ceres::Solver::Summary SolveMap(ceres::Problem& problem, const FrictionMapOptions& o) {
  ceres::Solver::Options so;
  so.max_num_iterations = o.max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;
  detail::ApplySolverOptions(o.solver, so);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw NumericalError("friction map: the least-squares solve failed: " + summary.message);
  return summary;
}

// Standard deviations and correlation from s^2 (J^T J)^-1, J the Jacobian at theta (N x p).
void Covariance(const Eigen::MatrixXd& J, double s2, FrictionMapFit& fit) {
  const long p = J.cols();
  const Eigen::MatrixXd C = s2 * (J.transpose() * J).inverse();
  fit.correlation = Eigen::MatrixXd(p, p);
  for (long j = 0; j < p; ++j)
    fit.parameters[static_cast<std::size_t>(j)].std_dev = std::sqrt(std::max(C(j, j), 0.0));
  for (long i = 0; i < p; ++i) {
    for (long j = 0; j < p; ++j)
      fit.correlation(i, j) = C(i, j) / std::sqrt(std::max(C(i, i) * C(j, j), 1e-300));
  }
}

// One coordinate's fit; the fitted friction and damping go into `plant`.
FrictionMapFit FitCoordinate(Plant& plant, const std::vector<FreeParameter>& free, int c,
                             const std::vector<FrictionPoint>& points, const FrictionMapOptions& o,
                             const std::string& label) {
  FrictionMapFit fit;
  fit.coordinate = c;
  fit.parameters = MapParameters(plant, free, c, o.per_direction, label);
  CheckPoints(plant, c, points, fit.parameters, label, fit);
  const int p = static_cast<int>(fit.parameters.size());
  std::vector<double> theta(static_cast<std::size_t>(p));
  for (int j = 0; j < p; ++j) {
    const FreeParameter& f = fit.parameters[j].free;
    theta[j] = std::clamp(f.initial, f.lower, f.upper);
  }
  const MapModel model(plant, c, fit.parameters, o.per_direction);
  ceres::Problem problem;
  auto* cost =
      new ceres::DynamicAutoDiffCostFunction<MapResidual, 8>(new MapResidual(model, points));
  cost->AddParameterBlock(p);
  cost->SetNumResiduals(static_cast<int>(points.size()));
  problem.AddResidualBlock(cost, nullptr, theta.data());
  for (int j = 0; j < p; ++j) {
    const FreeParameter& f = fit.parameters[j].free;
    if (f.lower > -1e299) problem.SetParameterLowerBound(theta.data(), j, f.lower);
    if (f.upper < 1e299) problem.SetParameterUpperBound(theta.data(), j, f.upper);
  }
  const ceres::Solver::Summary summary = SolveMap(problem, o);
  fit.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.termination = summary.message;
  // The Jacobian at the estimate (dense: N x p, a map has few points).
  const double* blocks[] = {theta.data()};
  std::vector<double> r(points.size());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(points.size(), p);
  double* jac[] = {J.data()};
  cost->Evaluate(blocks, r.data(), jac);
  double ssr = 0.0;
  for (double x : r) ssr += x * x;
  fit.sigma2 = ssr / static_cast<double>(static_cast<int>(points.size()) - p);
  fit.rms = std::sqrt(ssr / static_cast<double>(points.size()));
  Eigen::MatrixXd Js = J;
  for (int j = 0; j < p; ++j) Js.col(j) *= fit.parameters[j].free.Scale();
  fit.condition =
      Identifiable(Js.transpose() * Js, fit.sigma2, plant, fit.parameters, o.identifiability);
  for (int j = 0; j < p; ++j) fit.parameters[j].estimate = theta[j];
  Covariance(J, fit.sigma2, fit);
  double damping = 0.0;
  plant.params.friction[static_cast<std::size_t>(c)] = model.Friction(theta.data(), damping);
  plant.params.damping(c, c) = damping;
  return fit;
}

// A note per estimate at one of its bounds.
void BoundNotes(const Plant& plant, const FrictionMapFit& fit, std::vector<std::string>& notes) {
  for (const FrictionMapParameter& p : fit.parameters) {
    const double tol = 1e-12 * p.free.Scale();
    const bool low = p.estimate <= p.free.lower + tol, high = p.estimate >= p.free.upper - tol;
    if (!low && !high) continue;
    notes.push_back(FrictionMapParameterName(plant, p) + " is at its " + (low ? "lower" : "upper") +
                    " bound " + Num(p.estimate, 6) + " " + plant.ParameterUnit(p.free.id) +
                    ": the optimum may lie beyond it and its standard deviation is not "
                    "meaningful");
  }
}

}  // namespace

FrictionMapResult FitFrictionMap(const Plant& plant, const std::vector<FreeParameter>& free,
                                 const std::vector<std::vector<FrictionPoint>>& points,
                                 const FrictionMapOptions& options, const std::string& label) {
  options.Validate();
  if (static_cast<int>(points.size()) != plant.n())
    throw InputError(label + ": friction_map: expected the points of " + std::to_string(plant.n()) +
                     " coordinates");
  if (free.empty()) throw InputError(label + ": free: no free parameters");
  FrictionMapResult res;
  res.plant = plant;
  res.plant.uncertainty.clear();
  for (int c = 0; c < plant.n(); ++c) {
    bool has_free = false;
    for (const FreeParameter& f : free) has_free |= f.id.coordinate == c;
    const std::string& coord = plant.coordinates[static_cast<std::size_t>(c)];
    if (points[c].empty() && has_free) {
      throw InputError(label + ": free." + coord + ": no friction map point of " + coord +
                       " (give a table or a run of it)");
    }
    if (points[c].empty()) continue;
    if (!has_free) {
      throw InputError(label + ": free: " + coord +
                       " has friction map points but no free parameter");
    }
    res.fits.push_back(FitCoordinate(res.plant, free, c, points[c], options, label));
    BoundNotes(plant, res.fits.back(), res.notes);
    const FrictionMapFit& fit = res.fits.back();
    if (!fit.converged) {
      res.warnings.push_back("the fit of " + coord + " stopped without converging after " +
                             std::to_string(fit.iterations) + " iterations (max_iterations " +
                             std::to_string(options.max_iterations) + "): " + fit.termination);
    }
    for (const FrictionMapParameter& p : fit.parameters) {
      if (p.direction == 0) res.plant.uncertainty.push_back({p.free.id, p.std_dev});
    }
  }
  res.message = res.usable() ? "converged" : res.warnings.front();
  return res;
}

double SteadyFrictionForce(const Plant& plant, int c, double v) {
  const DryFriction<double>& f = plant.params.friction[static_cast<std::size_t>(c)];
  return f.SlidingForce(v > 0.0 ? 1 : -1, v) + plant.params.damping(c, c) * v;
}

}  // namespace pbtune
