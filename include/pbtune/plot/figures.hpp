// The figures of the commands, built as plot::Figure (plot.hpp) from the library's results.
// Units on every axis come from the plant (rad or m, N m or N).
#pragma once

#include <string>
#include <vector>

#include "pbtune/analyze/analyze.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/model/plant.hpp"
#include "pbtune/plot/plot.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune::plot {

// One design of an analyze figure: its legend label and analysis.
struct AnalyzedDesign {
  std::string label;
  const Analysis* analysis{nullptr};
};

// The paper's Fig. 1 style Bode of the compensator of each design (magnitude in dB re 1 N m/rad
// and phase in deg against omega, one column per joint; the saturated law by its linearisation
// (34)), then the loop broken at each actuator input (|L| and arg L) with the gain crossover
// (phase margin) and the phase crossover (gain margin) marked. Designs share the plant's
// joints (same m).
Figure AnalyzeFigure(const Plant& plant, const std::vector<AnalyzedDesign>& designs);

// One run of a simulate figure: its label and trajectory.
struct SimulatedRun {
  std::string label;
  const Trajectory* trajectory{nullptr};
};

// Laid out like the paper's Figs. 3-6, one column per actuated joint: link angle (2DSFJ), motor
// angle (with the target q*(t), set points included), input u (with the actuator limits) against
// time; then H_d (passive laws). Runs share the plant and the scenario.
Figure SimulateFigure(const Plant& plant, const Scenario& scenario,
                      const std::vector<SimulatedRun>& runs);

// One constraint of a tuned design, as the tuner reports it (tuner.hpp Constraint).
struct ConstraintMargin {
  std::string name;      // "corollary1 motor1"
  double relative{0.0};  // RelativeMargin of its value and bound, 1; > 0 holds
};

// The margin of `value` `relation` `bound` ("<", "<=", ">", ">="; positive holds) over the larger
// of |bound| and |value| (the margin itself when both are 0): in (0, 2] when it holds, so a bound
// near 0 (loop_stability's 1e-10) reads beside the others instead of at 1e7.
double RelativeMargin(double value, const std::string& relation, double bound);

// tune --plot: the best feasible cost against the evaluation count (`best`: x evaluation index,
// y cost; NaN while no design is feasible), the tuned design's constraint margins, and the step
// responses of the initial and the tuned design (the SimulateFigure panels) on `scenario`.
// Colours: the runs as SimulateFigure's (0, 1, ...), the cost curve 4, margins that hold 2 and
// margins that do not 3.
Figure TuneFigure(const Plant& plant, const Scenario& scenario, const Series& best,
                  const std::vector<ConstraintMargin>& margins,
                  const std::vector<SimulatedRun>& runs);

// identify --plot: per coordinate with a free friction or damping parameter, the identified
// force against velocity while sliding, f(v) = DryFriction::SlidingForce(sgn v, v) + D_ii v
// (offset + sgn(v) (F_c + (F_s - F_c) exp(-(v/v_s)^2)) with each direction's levels), with its band
// of +-2 standard deviations, linearised: var f = g^T S g, g the central-difference gradient of f
// in the free parameters of that coordinate, S = diag(sd) C diag(sd) from the result's correlation
// C. Velocity from -v_max to v_max, v_max = max(4 v_s, 0.5) (rad/s or m/s); v = 0 is left out (f
// jumps there). Above them, one row per log (estimation logs first) and fitted coordinate: the
// measured and the predicted signal against time (inverse dynamics: the filtered input and the
// model's force on the sliding samples; output error: the position and its segment's simulation;
// LogFit), and the residual measured - predicted, its rms in the title (the report's). A line
// breaks where samples are left out (sticking, decimation gaps wider than 1.5 steps) and where a
// segment restarts. Colours: the friction curve 0, measured 7, predicted 1, residual 2.
Figure IdentifyFigure(const IdentifyResult& result);

}  // namespace pbtune::plot
