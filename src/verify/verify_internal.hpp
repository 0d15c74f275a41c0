// verify's pieces shared between its files (internal to src/verify/; the checks themselves are
// described in include/pbtune/verify/verify.hpp):
//   verify_energy.cpp      the line builders and the closed loop's energy H_d and its gradient
//   verify_conditions.cpp  positive, lag, corollary1, input_bound, linearised_lag, C1,
//                          assignable, C2, C3
//   verify_regime.cpp      input_regime
//   verify_loop.cpp        loop_stability, energy_decrease, the PID's checks
//   verify.cpp             the options, the report and Verify, which runs them in order
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "pbtune/model/gravity_bound.hpp"
#include "pbtune/sim/loop_stability.hpp"
#include "pbtune/verify/verify.hpp"

namespace pbtune {
namespace verify_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kGradientTolerance = 1e-9;  // force unit: |grad| below this is zero
inline constexpr double kOffsetTolerance = 1e-9;    // position unit
inline constexpr double kMarginal = kLoopMarginal;  // loop_stability: closer is marginal

// A comparison check; non-finite values fail. Strict relations stay strict at margin 0.
Check Compare(std::string id, std::string joint, std::string quantity, double value,
              const std::string& relation, double bound, std::string unit,
              std::string bound_name = "");
Check Skipped(std::string id, std::string joint, std::string quantity, std::string note);
std::string VecText(const Vec& v);  // "(1, -1)"
bool AllFinite(const Controller& c);
bool AnyFailed(const std::vector<Check>& checks, const std::string& id);

// ---- The closed loop's energy and its gradient (verify_energy.cpp) ----
Vec OffsetGradient(const Plant& plant);
Vec PotentialGradientF(const Plant& plant, const Vec& q);
Vec ShapedGradient(const Plant& plant, const Vec& q, const Vec& u_star);
std::string UnbalancedForces(const Plant& plant, const Controller& c, const Vec& qa_star,
                             const Vec& q_star, int count);
std::string MissingCompensation(const Plant& plant, const Controller& c, const Vec& q_star);
Eigen::VectorXd StaticGradient(const Plant& plant, const Controller& c, const Vec& qa_star,
                               const Eigen::VectorXd& z);
bool NewtonRoot(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                Eigen::VectorXd& z);
bool CriticalPoint(const Plant& plant, const Controller& c, const Vec& q_star, const Vec& qa_star,
                   Eigen::VectorXd& z);
double ClosedLoopEnergy(const Plant& plant, const Controller& c, const Vec& qa_star,
                        const Eigen::VectorXd& xi);
Eigen::MatrixXd EnergyHessian(const Plant& plant, const Controller& c, const Vec& q_star,
                              const Vec& qa_star);

// ---- The conditions (verify_conditions.cpp) ----
// A chain plant's bound on gravity's stiffness (model/gravity_bound.hpp), computed once per
// verify, with the largest ||Hess V_g|| of sampled poses to show its margin.
struct GravityInfo {
  bool chain{false};
  GravityBound bound;
  int poses{0};
  double sampled{0.0};
};

GravityInfo GravityInfoOf(const Plant& plant, int poses);
bool ChainPotentialConvex(const GravityInfo& g);
Vec FullTarget(const Plant& plant, const VerifyTarget& t);
void CheckGains(const Plant& plant, const Controller& c, const std::vector<VerifyTarget>& targets,
                std::vector<Check>& out);
void CheckC1(const Plant& plant, const Controller& c, std::vector<Check>& out);
void CheckAssignable(const Plant& plant, const Controller& c, const VerifyTarget& t,
                     const std::string& at, std::vector<Check>& out);
void CheckTarget(const Plant& plant, const Controller& c, const VerifyTarget& t,
                 const GravityInfo& gravity, std::vector<Check>& out);

// ---- input_regime (verify_regime.cpp) ----
void CheckLagRegime(const Plant& plant, const Controller& c, const std::vector<Scenario>& scenarios,
                    const GravityInfo& gravity, const std::vector<Check>& so_far,
                    std::vector<Check>& out);
void CheckPidRegime(const Plant& plant, const Controller& c, const std::vector<Scenario>& scenarios,
                    const VerifyOptions& opt, std::vector<Check>& out);

// ---- loop_stability, energy_decrease, PID (verify_loop.cpp) ----
Check LoopStability(const Plant& plant, const Controller& c, const Vec& qa_star,
                    const VerifyOptions& opt);
// A per-target check at every target: the line of the one with the least margin.
Check LeastMargin(const std::vector<VerifyTarget>& targets,
                  const std::function<Check(const VerifyTarget&)>& check);
void CheckEnergy(const Plant& plant, const Controller& c, const std::vector<Vec>& targets,
                 const VerifyOptions& opt, std::vector<Check>& out);
void CheckPidGains(const Plant& plant, const Controller& c, const VerifyOptions& opt,
                   std::vector<Check>& out);
Check PidEquilibrium(const Plant& plant, const Controller& c, const VerifyTarget& t);

}  // namespace verify_detail
}  // namespace pbtune
