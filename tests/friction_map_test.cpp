// Friction maps: known-truth recovery from noisy synthetic maps (symmetric and per direction;
// estimates within 3 sigma over several seeds, the reported sigma consistent with the scatter
// over the seeds), the points derived from constant-velocity runs of a simulated axis against the
// table of the same runs, every validation rule of tables, configs and fits naming where it is.
#include "pbtune/identify/friction_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>

#include "pbtune/error.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/identify_config.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

const char* kPlant = R"(family: single_axis
joint: revolute
coordinates: [axis]
parameters: {inertia: 0.02}
damping: [0.05]
friction:
  axis: {coulomb: 0.03, breakaway: 0.04, stribeck_velocity: 0.1, offset: 0.005}
encoder: {counts_per_rev: [4096]}
)";

Plant AxisPlant() {
  test::TempFolder dir;
  return LoadPlantFile(dir.Write("plant.yaml", kPlant));
}

FreeParameter Free(ParamKind kind, double initial, double lower, double upper) {
  FreeParameter f;
  f.id = {0, kind};
  f.initial = initial, f.lower = lower, f.upper = upper;
  return f;
}

// Speeds of a map: both directions, from below the Stribeck velocity to fast sliding.
const double kSpeeds[] = {0.01, 0.02, 0.04, 0.07, 0.1, 0.15, 0.2, 0.3, 0.5, 0.8, 1.2, 2.0, 3.0};

// The true steady force of `truth` at every speed of kSpeeds in both directions, twice (two
// runs at each speed), plus Gaussian noise of sd `noise` N m.
std::vector<FrictionPoint> NoisyMap(const Plant& truth, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<FrictionPoint> points;
  for (double dir : {1.0, -1.0}) {
    for (int repeat = 0; repeat < 2; ++repeat) {
      for (double v : kSpeeds)
        points.push_back({dir * v, SteadyFrictionForce(truth, 0, dir * v) + gauss(rng), "map"});
    }
  }
  return points;
}

// Runs the fit over `seeds` noisy maps of `truth`: each estimate within 4 reported sigma of the
// truth, at most 3 of all beyond 3 sigma (about 0.5 expected with s^2 estimated from ~45 degrees
// of freedom), and the reported sigma within a factor 1.6 of the estimates' scatter over the
// seeds.
void CheckRecovery(const Plant& truth, const Plant& nominal, const std::vector<FreeParameter>& free,
                   bool per_direction, const std::vector<double>& truths) {
  const int seeds = 24;
  const double noise = 5e-4;  // N m
  FrictionMapOptions o;
  o.per_direction = per_direction;
  std::vector<std::vector<double>> estimates(truths.size());
  std::vector<double> mean_sd(truths.size(), 0.0);
  int outside = 0;
  for (int s = 0; s < seeds; ++s) {
    const FrictionMapResult r =
        FitFrictionMap(nominal, free, {NoisyMap(truth, noise, 100u + s)}, o, "map");
    ASSERT_EQ(r.fits.size(), 1u);
    ASSERT_EQ(r.fits[0].parameters.size(), truths.size());
    EXPECT_TRUE(r.usable()) << r.message;
    EXPECT_NEAR(std::sqrt(r.fits[0].sigma2), noise, 0.4 * noise);
    for (std::size_t j = 0; j < truths.size(); ++j) {
      const FrictionMapParameter& p = r.fits[0].parameters[j];
      estimates[j].push_back(p.estimate);
      mean_sd[j] += p.std_dev / seeds;
      if (std::abs(p.estimate - truths[j]) > 3.0 * p.std_dev) ++outside;
      EXPECT_LT(std::abs(p.estimate - truths[j]), 4.0 * p.std_dev)
          << FrictionMapParameterName(nominal, p) << " seed " << s;
    }
  }
  EXPECT_LE(outside, 3);
  for (std::size_t j = 0; j < truths.size(); ++j) {
    double mean = 0.0, var = 0.0;
    for (double x : estimates[j]) mean += x / seeds;
    for (double x : estimates[j]) var += (x - mean) * (x - mean) / (seeds - 1);
    const double scatter = std::sqrt(var);
    EXPECT_GT(mean_sd[j], scatter / 1.6) << j;
    EXPECT_LT(mean_sd[j], scatter * 1.6) << j;
    std::printf("parameter %zu: mean reported sd %.3g, scatter over %d seeds %.3g\n", j, mean_sd[j],
                seeds, scatter);
  }
}

TEST(FrictionMapKnownTruth, SymmetricLawFromANoisyMap) {
  const Plant truth = AxisPlant();
  Plant nominal = truth;  // a wrong start: every level off
  nominal.params.friction[0] = {0.02, 0.03, 0.2, 0.0};
  nominal.params.damping(0, 0) = 0.2;
  const std::vector<FreeParameter> free = {
      Free(ParamKind::kCoulomb, 0.02, 0.0, 1.0), Free(ParamKind::kBreakaway, 0.03, 0.0, 1.0),
      Free(ParamKind::kStribeckVelocity, 0.2, 1e-3, 2.0), Free(ParamKind::kOffset, 0.0, -0.1, 0.1),
      Free(ParamKind::kViscous, 0.2, 0.0, 1.0)};
  CheckRecovery(truth, nominal, free, false, {0.03, 0.04, 0.1, 0.005, 0.05});
}

TEST(FrictionMapKnownTruth, LevelsPerDirection) {
  Plant truth = AxisPlant();
  DryFriction<double>& f = truth.params.friction[0];
  f.offset = 0.0;
  f.asymmetric = true;
  f.negative = {0.02, 0.03, 0.15, 2.0, 0.0};
  Plant nominal = AxisPlant();
  nominal.params.friction[0] = {0.025, 0.03, 0.12, 0.0};
  const std::vector<FreeParameter> free = {Free(ParamKind::kCoulomb, 0.025, 0.0, 1.0),
                                           Free(ParamKind::kBreakaway, 0.03, 0.0, 1.0),
                                           Free(ParamKind::kStribeckVelocity, 0.12, 1e-3, 2.0),
                                           Free(ParamKind::kViscous, 0.08, 0.0, 1.0)};
  // Parameters in order: coulomb +, coulomb -, breakaway +, breakaway -, v_s +, v_s -, viscous.
  CheckRecovery(truth, nominal, free, true, {0.03, 0.02, 0.04, 0.03, 0.1, 0.15, 0.05});
  // The fitted plant has the levels per direction and reads back from its plant file's form.
  FrictionMapOptions o;
  o.per_direction = true;
  const FrictionMapResult r = FitFrictionMap(nominal, free, {NoisyMap(truth, 1e-6, 7)}, o, "map");
  const DryFriction<double>& g = r.plant.params.friction[0];
  ASSERT_TRUE(g.asymmetric);
  EXPECT_NEAR(g.coulomb, 0.03, 1e-5);
  EXPECT_NEAR(g.negative.coulomb, 0.02, 1e-5);
  EXPECT_NEAR(g.negative.stribeck_velocity, 0.15, 1e-4);
  EXPECT_NEAR(r.plant.params.damping(0, 0), 0.05, 1e-5);
}

TEST(FrictionMapKnownTruth, ABreakawayNotFreeKeepsItsRatio) {
  const Plant truth = AxisPlant();  // F_s / F_c = 4/3
  Plant nominal = truth;
  nominal.params.friction[0].coulomb = 0.015, nominal.params.friction[0].breakaway = 0.02;
  const FrictionMapResult r =
      FitFrictionMap(nominal, {Free(ParamKind::kCoulomb, 0.015, 0.0, 1.0)},
                     {NoisyMap(truth, 1e-7, 3)}, FrictionMapOptions{}, "map");
  EXPECT_NEAR(r.plant.params.friction[0].coulomb, 0.03, 1e-6);
  EXPECT_NEAR(r.plant.params.friction[0].breakaway, 0.04, 1e-6);
}

// ---- constant-velocity runs --------------------------------------------------------------------

// The single axis driven by constant torque levels (6 s each, no controller), simulated by RK4 at
// 0.1 ms and logged at 1 kHz with the encoder's quantisation and input noise (sd 2 mN m).
// `true_speed` gets the mean true velocity over the last 2 s of each level (the steady part).
std::string ConstantTorqueLog(const Plant& plant, const std::vector<double>& levels,
                              std::vector<double>& true_speed) {
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss(0.0, 2e-3);
  const double J = plant.params.inertia, D = plant.params.damping(0, 0);
  const DryFriction<double>& f = plant.params.friction[0];
  const auto accel = [&](double v, double u) {
    const double fr = v == 0.0 ? 0.0 : f.SlidingForce(v > 0.0 ? 1 : -1, v);
    return (u - D * v - fr) / J;
  };
  const double res = plant.encoder.resolution[0], h = 1e-4;
  double q = 0.0, v = 0.0;
  std::ostringstream log;
  log << "# constant-torque runs\nt,y,u\n";
  for (std::size_t j = 0; j < levels.size(); ++j) {
    const double u = levels[j];
    double vsum = 0.0;
    int vcount = 0;
    for (int k = 0; k < 6000; ++k) {
      const double t = 6.0 * static_cast<double>(j) + 1e-3 * k;
      log << t << "," << res * std::round(q / res) << "," << u + gauss(rng) << "\n";
      if (k >= 4000) vsum += v, ++vcount;
      for (int s = 0; s < 10; ++s) {
        const double k1 = accel(v, u), k2 = accel(v + 0.5 * h * k1, u),
                     k3 = accel(v + 0.5 * h * k2, u), k4 = accel(v + h * k3, u);
        q += h * (v + h / 6.0 * (k1 + k2 + k3));
        v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
    }
    true_speed.push_back(vsum / vcount);
  }
  return log.str();
}

TEST(FrictionMapRuns, DerivedPointsAgreeWithTheTableOfTheSameRuns) {
  const Plant truth = AxisPlant();
  // Levels that keep the axis sliding (above the minimum of D v + f(v), 0.0383 N m), slowing
  // down in each direction.
  const std::vector<double> levels = {0.2,  0.13,  0.09,  0.06,  0.045,
                                      -0.2, -0.13, -0.09, -0.06, -0.045};
  std::vector<double> speed;
  const std::string csv = ConstantTorqueLog(truth, levels, speed);
  test::TempFolder dir;
  dir.Write("plant.yaml", kPlant);
  dir.Write("runs.csv", csv);
  std::ostringstream table;
  table << "v,f\n";
  std::string steady;
  for (std::size_t j = 0; j < levels.size(); ++j) {
    table << speed[j] << "," << SteadyFrictionForce(truth, 0, speed[j]) << "\n";
    steady += (j ? ", [" : "[") + std::to_string(6.0 * static_cast<double>(j) + 4.0) + ", " +
              std::to_string(6.0 * static_cast<double>(j) + 5.999) + "]";
  }
  dir.Write("table.csv", table.str());
  const std::string head = R"(plant: plant.yaml
method: friction_map
free:
  axis: {coulomb: [0, 1], viscous: [0, 1], offset: [-0.1, 0.1]}
)";
  const std::string runs = dir.Write(
      "runs.yaml", head +
                       "friction_map:\n  runs:\n    - {file: runs.csv, time: t, positions: "
                       "{axis: y}, inputs: {axis: u}, coordinate: axis, steady: [" +
                       steady + "]}\n");
  const std::string tables = dir.Write(
      "tables.yaml", head +
                         "friction_map:\n  tables:\n    - {file: table.csv, coordinate: axis, "
                         "velocity: v, friction: f}\n");
  const IdentifySetup from_runs = LoadIdentifyConfig(runs);
  const IdentifySetup from_table = LoadIdentifyConfig(tables);
  const auto run_points = ReadFrictionMapPoints(from_runs);
  const auto table_points = ReadFrictionMapPoints(from_table);
  ASSERT_EQ(run_points[0].size(), levels.size());
  ASSERT_EQ(table_points[0].size(), levels.size());
  for (std::size_t j = 0; j < levels.size(); ++j) {
    SCOPED_TRACE(j);
    // The position slope gives the true speed to the encoder's resolution over 2 s; the mean
    // input the true friction to the noise's sd / sqrt(2000).
    EXPECT_NEAR(run_points[0][j].velocity, table_points[0][j].velocity,
                2e-4 * std::abs(speed[j]) + 1e-4);
    EXPECT_NEAR(run_points[0][j].friction, table_points[0][j].friction, 3e-4);
    EXPECT_NE(run_points[0][j].label.find("runs.yaml: friction_map.runs[0].steady[" +
                                          std::to_string(j) + "]"),
              std::string::npos);
    EXPECT_NE(table_points[0][j].label.find("table.csv: row " + std::to_string(j + 2)),
              std::string::npos);
  }
  const FrictionMapResult a = FitFrictionMap(from_runs.config.plant, from_runs.config.free,
                                             run_points, from_runs.map.options, runs);
  const FrictionMapResult b = FitFrictionMap(from_table.config.plant, from_table.config.free,
                                             table_points, from_table.map.options, tables);
  const double want[] = {0.03, 0.05, 0.005};  // coulomb, viscous, offset
  for (std::size_t j = 0; j < 3; ++j) {
    const FrictionMapParameter& pa = a.fits[0].parameters[j];
    const FrictionMapParameter& pb = b.fits[0].parameters[j];
    EXPECT_NEAR(pb.estimate, want[j], 1e-6);  // the table is exact
    EXPECT_NEAR(pa.estimate, want[j], 3.0 * pa.std_dev + 1e-9) << j;
    EXPECT_GT(pa.std_dev, 0.0);
  }
}

TEST(FrictionMapRuns, TheSteadyPointIsTheSlopeAndTheMeanInputMinusThePositionForces) {
  // q = 0.1 + 0.4 t exactly and u = 0.07 + 0.01 sin(50 t) + load: the slope is 0.4 rad/s, the
  // friction the mean of u minus the load force (grad V = -load_force).
  Plant plant = AxisPlant();
  plant.params.load_force = 0.02;
  LogData log;
  log.file = "run.csv";
  log.n = 1, log.m = 1, log.dt = 1e-3;
  for (int k = 0; k <= 2000; ++k) {
    const double t = 1e-3 * k;
    log.t.push_back(t);
    log.q.push_back(0.1 + 0.4 * t);
    log.u.push_back(0.07 + 0.01 * std::sin(2.0 * M_PI * 5.0 * t) - 0.02);
  }
  const FrictionPoint p = SteadyFriction(log, plant, {0, 0.5, 1.5, "cfg: runs[0].steady[0]"});
  EXPECT_NEAR(p.velocity, 0.4, 1e-12);
  EXPECT_NEAR(p.friction, 0.07 - 0.02 + 0.02, 1e-6);  // 5 whole periods of the sine
  EXPECT_EQ(p.label, "cfg: runs[0].steady[0]");
  const std::string msg = test::ErrorOf([&] {
    SteadyFriction(log, plant, {0, 3.0, 4.0, "cfg: runs[0].steady[1]"});
  });
  EXPECT_EQ(msg,
            "cfg: runs[0].steady[1]: 0 samples of run.csv lie in [3, 4] s; the steady part "
            "of a run needs at least 3");
}

// ---- validation rules --------------------------------------------------------------------------

TEST(FrictionMapTable, EveryRuleFiresNamingFileRowAndColumn) {
  const Plant plant = AxisPlant();
  FrictionTableSpec spec;
  spec.file = "map.csv";
  spec.velocity = {"v", 1.0};
  spec.friction = {"f", 1.0};
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"v,g\n1,2\n", "map.csv: row 1: no column 'f' in the header (columns: v, g)"},
      {"v,f\n1,x\n", "map.csv: row 2: column 'f': expected a finite number (N m), got 'x'"},
      {"# c\nv,f\n\n1,2\nnan,2\n",
       "map.csv: row 5: column 'v': expected a finite number (rad/s), got 'nan'"},
      {"v,f\n0,0.03\n", "map.csv: row 2: column 'v': velocity 0: a steady friction point needs"},
      {"v,f\n1,2,3\n", "map.csv: row 2: has 3 fields; the header has 2"},
      {"v,f\n", "map.csv: no rows of (velocity, friction) points"},
      {"", "map.csv: no header row"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string msg = test::ErrorOf([&] { ReadFrictionTableText(c.text, spec, plant); });
    EXPECT_EQ(msg.find(c.message), 0u) << msg;
  }
  spec.velocity.scale = 0.001;  // mrad/s
  const auto points = ReadFrictionTableText("v,f\n500,0.04\n-250,-0.035\n", spec, plant);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_DOUBLE_EQ(points[1].velocity, -0.25);
  EXPECT_DOUBLE_EQ(points[1].friction, -0.035);
  EXPECT_EQ(points[1].label, "map.csv: row 3");
}

const char* kMapConfig = R"(plant: plant.yaml
method: friction_map
free:
  axis: {coulomb: [0, 1], viscous: [0, 1]}
friction_map:
  per_direction: false
  tables:
    - {file: map.csv, coordinate: axis, velocity: v, friction: f}
  runs:
    - {file: log.csv, time: t, positions: {axis: q}, inputs: {axis: u}, coordinate: axis, steady: [[1, 2]]}
max_iterations: 50
)";

TEST(FrictionMapConfig, EveryRuleFiresNamingFileLineAndKey) {
  struct Case {
    std::string what, from, to, key, fragment;
  };
  const std::vector<Case> cases = {
      {"inertia is not a friction parameter", "coulomb: [0, 1]", "inertia: [0.01, 1]",
       "free.axis.inertia", "a friction map determines coulomb, breakaway"},
      {"offset with per_direction", "viscous: [0, 1]}\nfriction_map:\n  per_direction: false",
       "offset: [-1, 1]}\nfriction_map:\n  per_direction: true", "free.axis.offset",
       "the offset is not separable from the two Coulomb levels"},
      {"per_direction not a bool", "per_direction: false", "per_direction: sometimes",
       "friction_map.per_direction", "expected true or false"},
      {"unknown friction_map key", "per_direction: false", "per_direction: false\n  colour: red",
       "friction_map.colour", "unknown key 'colour'"},
      {"no data",
       "  tables:\n    - {file: map.csv, coordinate: axis, velocity: v, friction: f}\n  "
       "runs:\n    - {file: log.csv, time: t, positions: {axis: q}, inputs: {axis: u}, "
       "coordinate: axis, steady: [[1, 2]]}\n",
       "", "friction_map", "expected tables (CSV of steady points) or runs"},
      {"unknown coordinate of a table", "coordinate: axis, velocity", "coordinate: elbow, velocity",
       "friction_map.tables[0].coordinate", "unknown coordinate 'elbow'"},
      {"missing friction column", ", friction: f}", "}", "friction_map.tables[0]",
       "missing key 'friction'"},
      {"reversed steady part", "steady: [[1, 2]]", "steady: [[2, 1]]",
       "friction_map.runs[0].steady[0]", "a steady part [t0, t1] needs t0 < t1 (s)"},
      {"no steady part", "steady: [[1, 2]]", "steady: []", "friction_map.runs[0].steady",
       "expected a list of [t0, t1] (s)"},
      {"estimation is not a key here", "max_iterations: 50", "max_iterations: 50\nestimation: []",
       "estimation", "unknown key 'estimation'"},
      {"max_iterations", "max_iterations: 50", "max_iterations: 0", "max_iterations",
       "max_iterations must be >= 1"},
      {"identifiability", "max_iterations: 50",
       "max_iterations: 50\nidentifiability: {max_condition: 1}", "identifiability.max_condition",
       "max_condition must be > 1"},
      {"solver", "max_iterations: 50", "max_iterations: 50\nsolver: {gradient_tolerance: 0}",
       "solver.gradient_tolerance", "gradient_tolerance must be positive and finite"},
  };
  test::TempFolder dir;
  dir.Write("plant.yaml", kPlant);
  const std::string path = dir.Path("map.yaml");
  {
    dir.Write("map.yaml", kMapConfig);
    const IdentifySetup s = LoadIdentifyConfig(path);
    EXPECT_TRUE(s.friction_map);
    ASSERT_EQ(s.map.tables.size(), 1u);
    ASSERT_EQ(s.map.runs.size(), 1u);
    EXPECT_EQ(s.map.tables[0].file, dir.Path("map.csv"));
    EXPECT_EQ(s.map.runs[0].steady[0].second, 2.0);
    EXPECT_EQ(s.map.options.max_iterations, 50);
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    std::string text = kMapConfig;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, c.from.size(), c.to);
    dir.Write("map.yaml", text);
    const std::string msg = test::ErrorOf([&] { LoadIdentifyConfig(path); });
    EXPECT_TRUE(std::regex_search(msg, std::regex("^" + path + ":[0-9]+:[0-9]+: "))) << msg;
    EXPECT_NE(msg.find(c.key + ": "), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
  }
}

TEST(FrictionMapFit, EveryRuleFiresNamingTheQuantity) {
  const Plant plant = AxisPlant();
  const std::vector<FreeParameter> cv = {Free(ParamKind::kCoulomb, 0.03, 0.0, 1.0),
                                         Free(ParamKind::kViscous, 0.05, 0.0, 1.0)};
  const std::vector<FrictionPoint> map = NoisyMap(plant, 1e-4, 1);
  FrictionMapOptions o;
  const auto error = [&](const std::vector<FreeParameter>& free,
                         const std::vector<FrictionPoint>& points, const FrictionMapOptions& opt) {
    return test::ErrorOf([&] { FitFrictionMap(plant, free, {points}, opt, "cfg.yaml"); });
  };
  std::vector<FrictionPoint> zero = map;
  zero[3] = {0.0, 0.03, "map.csv: row 5"};
  EXPECT_EQ(error(cv, zero, o)
                .find("map.csv: row 5: velocity 0 rad/s, friction 0.03 N m: a "
                      "steady friction point needs a finite, non-zero velocity"),
            0u);
  EXPECT_EQ(error(cv, {map[0], map[1]}, o),
            "cfg.yaml: friction_map: 2 point(s) of axis for 2 free parameter(s); at least 3 are "
            "needed (more speeds, or fewer free parameters)");
  EXPECT_EQ(error({}, map, o), "cfg.yaml: free: no free parameters");
  EXPECT_EQ(error(cv, {}, o),
            "cfg.yaml: free.axis: no friction map point of axis (give a table or a run of it)");
  const std::vector<FrictionPoint> positive(map.begin(), map.begin() + 13);
  FrictionMapOptions per = o;
  per.per_direction = true;
  EXPECT_EQ(error(cv, positive, per),
            "cfg.yaml: friction_map.per_direction: axis.coulomb (negative) has no point of axis "
            "moving in that direction");
  EXPECT_EQ(error({Free(ParamKind::kOffset, 0.0, -1.0, 1.0)}, map, per)
                .find("cfg.yaml: free.axis.offset: with per_direction the offset is not separable"),
            0u);
  EXPECT_EQ(error({Free(ParamKind::kInertia, 0.02, 0.01, 1.0)}, map, o)
                .find("cfg.yaml: free.axis.inertia: a friction map determines friction"),
            0u);
  // One direction only and no Stribeck dip: the offset and the Coulomb level are the same force.
  Plant flat = plant;
  flat.params.friction[0].breakaway = flat.params.friction[0].coulomb;
  const std::string rank = test::ErrorOf<NumericalError>([&] {
    FitFrictionMap(flat, {cv[0], Free(ParamKind::kOffset, 0.0, -0.05, 0.05)}, {positive}, o, "c");
  });
  EXPECT_NE(rank.find("rank-deficient problem: the points do not determine the combination of "
                      "axis.coulomb"),
            std::string::npos)
      << rank;
  EXPECT_NE(rank.find("axis.offset"), std::string::npos) << rank;
  // The options' own rules, from the struct.
  FrictionMapOptions bad;
  bad.max_iterations = 0;
  try {
    bad.Validate();
    ADD_FAILURE() << "max_iterations 0 accepted";
  } catch (const InvalidParameter& e) { EXPECT_EQ(e.key(), "max_iterations"); }
  bad = FrictionMapOptions{};
  bad.identifiability.max_relative_std = 0.0;
  try {
    bad.Validate();
    ADD_FAILURE() << "max_relative_std 0 accepted";
  } catch (const InvalidParameter& e) { EXPECT_EQ(e.key(), "identifiability.max_relative_std"); }
  bad = FrictionMapOptions{};
  bad.solver.function_tolerance = -1.0;
  try {
    bad.Validate();
    ADD_FAILURE() << "function_tolerance -1 accepted";
  } catch (const InvalidParameter& e) { EXPECT_EQ(e.key(), "solver.function_tolerance"); }
}

TEST(FrictionMapFit, AStoppedSolveIsNotUsableAndSaysWhy) {
  const Plant truth = AxisPlant();
  Plant nominal = truth;
  nominal.params.friction[0] = {0.02, 0.03, 0.2, 0.0};
  FrictionMapOptions o;
  o.max_iterations = 1;
  const FrictionMapResult r = FitFrictionMap(
      nominal,
      {Free(ParamKind::kCoulomb, 0.02, 0.0, 1.0), Free(ParamKind::kBreakaway, 0.03, 0.0, 1.0),
       Free(ParamKind::kStribeckVelocity, 0.2, 1e-3, 2.0)},
      {NoisyMap(truth, 1e-4, 2)}, o, "c");
  EXPECT_FALSE(r.usable());
  EXPECT_EQ(r.message.find("the fit of axis stopped without converging after "), 0u) << r.message;
  EXPECT_NE(r.message.find("(max_iterations 1)"), std::string::npos) << r.message;
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], r.message);
}

// ---- the command --------------------------------------------------------------------------------

class FrictionMapCli : public test::TempFolderTest {};

TEST_F(FrictionMapCli, TheShippedExampleFitsWritesItsFilesAndRefusesWhatDoesNotApply) {
  const std::string config = test::SourcePath("configs/identify/rotary_axis_friction_map.yaml");
  const std::string json = Path("map.json"), plant = Path("plant.yaml");
  const test::CliRun run =
      test::RunPbtune("identify " + config + " --report-json " + json + " -o " + plant, dir_);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("status: usable: converged"), std::string::npos) << run.out;
  const nlohmann::json j = nlohmann::json::parse(test::ReadFile(json));
  EXPECT_EQ(j["method"], "friction_map");
  EXPECT_EQ(j["usable"], true);
  EXPECT_EQ(j["coordinates"][0]["friction_unit"], "N m");
  EXPECT_EQ(j["coordinates"][0]["points"], 56);
  // The written plant reads back with the estimates (to the digits written) and their sigmas.
  const Plant back = LoadPlantFile(plant);
  const auto& params = j["coordinates"][0]["parameters"];
  EXPECT_EQ(back.params.friction[0].coulomb, params[0]["estimate"].get<double>());
  EXPECT_EQ(back.params.damping(0, 0), params[4]["estimate"].get<double>());
  ASSERT_EQ(back.uncertainty.size(), 5u);
  EXPECT_EQ(back.uncertainty[0].std_dev, params[0]["std_dev"].get<double>());
  // A solve stopped by max_iterations: a warning, exit 3 with --require-convergence.
  std::string text = test::ReadFile(config);
  text.replace(text.find("max_iterations: 100"), 19, "max_iterations: 1");
  text.replace(text.find("file: rotary_axis_friction_map.csv"), 34,
               "file: " + test::SourcePath("configs/identify/rotary_axis_friction_map.csv"));
  text.replace(text.find("../plants/"), 10, test::SourcePath("configs/plants/"));
  const std::string stopped = Write("stopped.yaml", text);
  const test::CliRun warned = test::RunPbtune("identify " + stopped, dir_);
  EXPECT_EQ(warned.status, 0) << warned.err;
  EXPECT_NE(
      warned.err.find("pbtune: warning: identify: the fit of axis stopped without converging"),
      std::string::npos)
      << warned.err;
  EXPECT_NE(warned.out.find("status: not usable: the fit of axis stopped"), std::string::npos);
  const test::CliRun refused =
      test::RunPbtune("identify " + stopped + " --require-convergence", dir_);
  EXPECT_EQ(refused.status, 3) << refused.err;
  for (const char* flag : {"--validate x.yaml", "--method output_error", "--plot x.png"}) {
    const test::CliRun bad = test::RunPbtune("identify " + config + " " + flag, dir_);
    EXPECT_EQ(bad.status, 2) << flag;
    EXPECT_NE(bad.err.find("not available for method friction_map"), std::string::npos) << bad.err;
  }
}

}  // namespace
}  // namespace pbtune
