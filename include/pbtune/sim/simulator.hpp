// Closed-loop simulation of a Plant with a Controller.
//
// Integration: fixed-step classical Runge-Kutta (RK4) on (q, qdot, x_c).
// * Continuous mode: the controller reads q(t) at every RK4 stage; step `step` (default 0.5 ms,
//   position error about 1e-9 rad over Experiment 1's 10 s, see docs/simulate.md).
// * Sampled mode (the rig): at t_k = k / sample_rate the controller reads the measured angles
//   (quantised to the encoder resolution), computes u_k (zero-order hold), and its state
//   advances over the period with that measurement held (Controller::Advance, exact where a
//   closed form exists); the plant takes `substeps` RK4 steps per period.
// Dry friction is resolved exactly as a hybrid system, not smoothed: a coordinate at rest stays
// at rest (qdot_i = 0, qddot_i = 0) while its stick force is inside [offset - F_s, offset + F_s];
// a sliding coordinate keeps its friction direction for a whole step, and when its velocity
// reaches zero inside a step the step is cut at the crossing (located by linear interpolation
// of qdot_i), qdot_i is set to exactly 0 and the stick test decides between sticking and
// reversing. Breakaway is tested at every step start (resolution: one step).
// The actuator clamps u to |u_i| <= limit_i. H_d = H + Hbar is recorded for the passive laws
// (unless SimOptions::record_energy is off).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "pbtune/control/controller.hpp"
#include "pbtune/enum_names.hpp"
#include "pbtune/model/plant.hpp"

namespace pbtune {

enum class ScenarioType { kStep, kClamp, kForceStep, kSetPoints };
// The scenario types' names in files and messages (enum_names.hpp).
inline constexpr EnumName<ScenarioType> kScenarioTypeNames[] = {
    {ScenarioType::kStep, "step"},
    {ScenarioType::kClamp, "clamp"},
    {ScenarioType::kForceStep, "force_step"},
    {ScenarioType::kSetPoints, "set_points"}};
const char* ToString(ScenarioType type);
bool ParseScenarioType(const std::string& name, ScenarioType& type);  // false for an unknown name

struct Scenario {
  std::string name{"step"};
  ScenarioType type{ScenarioType::kStep};
  Vec target;             // q_a*, rad (m), m entries
  Vec initial_q;          // q(0), rad (m), n entries; empty = zeros
  Vec initial_v;          // qdot(0), rad/s (m/s), n entries; empty = zeros
  double duration{10.0};  // s
  // Clamp-and-release (Experiment 2, Fig. 6): every coordinate held at q(0), qdot = 0 for
  // t <= release_time while the controller runs on the held measurements.
  double release_time{0.0};  // s
  // External force step: tau_ext = force on coordinate force_coordinate for t >= force_time.
  int force_coordinate{0};
  double force{0.0};       // N m (N)
  double force_time{0.0};  // s
  // Set-point schedule (an excitation run for identification): q_a* = set_points[j].second from
  // t = set_points[j].first s on; times strictly increasing from 0; `target` is the last one.
  std::vector<std::pair<double, Vec>> set_points;

  // Throws InvalidParameter (keys as in the config) for sizes, signs and times.
  void Validate(const Plant& plant) const;
  // Time at which the coordinates are free to move toward the target: release_time or 0.
  double MotionStart() const { return type == ScenarioType::kClamp ? release_time : 0.0; }
};

enum class SimMode { kSampled, kContinuous };
// The modes' names in files and messages (enum_names.hpp).
inline constexpr EnumName<SimMode> kSimModeNames[] = {{SimMode::kSampled, "sampled"},
                                                      {SimMode::kContinuous, "continuous"}};
const char* ToString(SimMode mode);
bool ParseSimMode(const std::string& name, SimMode& mode);  // false for an unknown name

struct SimOptions {
  SimMode mode{SimMode::kSampled};  // sampled (rig) or continuous (theory)
  double sample_rate{1000.0};       // Hz, controller rate in sampled mode
  int substeps{1};                  // RK4 plant steps per controller period (sampled mode)
  double step{5e-4};                // s, RK4 step in continuous mode
  bool quantise{true};              // apply the plant's encoder resolution (sampled mode)
  double record_interval{1e-3};     // s, spacing of recorded samples (rounded to steps)
  double runaway{1e3};              // rad (m), |q| or |qdot| beyond this is divergence
  bool record_energy{true};         // record H_d (passive laws); the tuner, whose cost never
                                    // reads it, turns it off
  // Called with the simulated time t (s) every kProgressSteps RK4 steps, from the simulating
  // thread; empty (the default) costs nothing. The CLI draws its progress line with it.
  std::function<void(double t)> progress;
  static constexpr long kProgressSteps = 1L << 16;

  // Throws InvalidParameter (keys as in the config's `simulation` section).
  void Validate() const;
  double Step() const;  // the RK4 step in force for the mode, s
};

// A recorded run. Row k holds sample k; matrices are row-major per sample.
struct Trajectory {
  int n{0}, m{0}, nc{0};
  bool has_energy{false};
  std::vector<double> t;   // s
  std::vector<double> q;   // n per sample, rad (m)
  std::vector<double> v;   // n per sample, rad/s (m/s)
  std::vector<double> u;   // m per sample, applied (clamped) input, N m (N)
  std::vector<double> xc;  // nc per sample, controller state
  std::vector<double> Hd;  // J, closed-loop energy H + Hbar (passive laws only)

  std::size_t size() const { return t.size(); }
  double Q(std::size_t k, int i) const { return q[k * n + i]; }
  double V(std::size_t k, int i) const { return v[k * n + i]; }
  double U(std::size_t k, int i) const { return u[k * m + i]; }
};

enum class SimStatus { kOk, kDiverged };

struct SimSummary {
  SimStatus status{SimStatus::kOk};
  std::string message;      // empty when ok; otherwise what diverged, where and when
  double t_end{0.0};        // s, time reached
  long steps{0};            // RK4 steps taken (including cut steps)
  long friction_events{0};  // stick/slip transitions resolved
  bool usable() const { return status == SimStatus::kOk; }
};

struct SimResult {
  Trajectory trajectory;
  SimSummary summary;
  Vec q_star;  // the desired configuration q* (n)
};

// Runs one scenario. Preconditions: plant, controller (of size m), scenario and options valid
// (Validate them first; loaders do). Never throws on divergence: the summary says it.
SimResult Simulate(const Plant& plant, const Controller& controller, const Scenario& scenario,
                   const SimOptions& options);
// The same into `result`, reusing its buffers (a tuner's loop: no allocation after the first run).
void Simulate(const Plant& plant, const Controller& controller, const Scenario& scenario,
              const SimOptions& options, SimResult& result);

// The work of one run, known before it starts: RK4 steps and recorded samples (rows).
struct SimWork {
  double steps{0.0};
  double samples{0.0};
};
SimWork EstimateWork(const Scenario& scenario, const SimOptions& options);

// Bounds on one run's work, so that a typo in a duration or a rate is an error before the run,
// not gigabytes of memory or hours later. The CLI's --max-samples / --max-steps set them.
struct WorkLimits {
  double max_samples{1e6};  // recorded rows per run (a row of the trajectory CSV each)
  double max_steps{1e8};    // RK4 steps per run
  // Throws InvalidParameter (keys max_samples, max_steps) unless both are positive and finite.
  void Validate() const;
};
// Throws InputError "<where>: scenario <name>: ... exceed the limit of ..." naming the option
// that raises the limit and the settings that cause the work. `where` is only a label for the
// message (the caller's file name, say); nothing is opened by it.
void CheckWork(const Scenario& scenario, const SimOptions& options, const WorkLimits& limits,
               const std::string& where);

}  // namespace pbtune
