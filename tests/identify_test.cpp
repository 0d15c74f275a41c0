// Identification: known-truth recovery by both methods on logs made by the simulator (2DSFJ
// motor friction under the lag compensator, a single axis under a PD loop) with encoder
// quantisation and input noise; agreement with ordinary least squares; rank deficiency; every
// validation rule of logs and configs; the plant file round trip.
#include "pbtune/identify/identify.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <regex>

#include "pbtune/error.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/identify_config.hpp"
#include "pbtune/io/identify_output.hpp"
#include "pbtune/io/log_reader.hpp"
#include "pbtune/sim/simulator.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;
using test::SourcePath;
using test::V1;

// A folder of the test program's temporary folder (removed when the program ends).
fs::path TempDir(const std::string& name) {
  const fs::path dir = test::ProgramTempFolder().path() / name;
  fs::create_directories(dir);
  return dir;
}

// Writes a simulated run as a rig would log it: comment lines, columns in another order than
// the plant's, positions in degrees quantised to the encoder, inputs with Gaussian noise
// (sd `noise`), an extra column. Returns the log spec that maps it back to SI.
LogSpec WriteRigLog(const Plant& plant, const Trajectory& tr, const std::string& path, double noise,
                    unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double deg = M_PI / 180.0;
  std::ofstream out(path);
  out << "# rig log written by identify_test\n# positions in degrees, inputs in N m\n";
  LogSpec spec;
  spec.file = path;
  spec.time = {"time_ms", 1e-3};
  out << "temperature_C";
  for (int j = plant.m() - 1; j >= 0; --j) {
    out << ",u" << j;
    spec.inputs.insert(spec.inputs.begin(), Column{"u" + std::to_string(j), 1.0});
  }
  out << ",time_ms";
  for (int i = 0; i < plant.n(); ++i) {
    out << ",pos_" << plant.coordinates[i];
    spec.positions.push_back({"pos_" + plant.coordinates[i], deg});
  }
  out << "\n";
  out.precision(17);
  for (std::size_t k = 0; k < tr.size(); ++k) {
    out << 21.5;
    for (int j = plant.m() - 1; j >= 0; --j) out << "," << tr.U(k, j) + noise * gauss(rng);
    out << "," << tr.t[k] * 1e3;
    for (int i = 0; i < plant.n(); ++i) {
      const double r = plant.encoder.resolution[i];
      const double q = r > 0.0 ? r * std::round(tr.Q(k, i) / r) : tr.Q(k, i);
      out << "," << q / deg;
    }
    out << "\n";
  }
  return spec;
}

FreeParameter Free(const Plant& plant, const std::string& coordinate, ParamKind kind,
                   double initial, double lower, double upper) {
  FreeParameter f;
  for (int i = 0; i < plant.n(); ++i) {
    if (plant.coordinates[i] == coordinate) f.id.coordinate = i;
  }
  f.id.kind = kind;
  f.initial = initial, f.lower = lower, f.upper = upper;
  return f;
}

double Truth(const Plant& plant, const ParameterId& id) {
  PlantParams<double> p = plant.params;
  return ParameterOf(p, id);
}

// ---- 2DSFJ motor friction under the lag compensator ----------------------------------------

struct QuanserCase {
  Plant truth;
  IdentifyConfig cfg;
  std::vector<LogData> logs, validation;
};

QuanserCase MakeQuanserCase(const std::string& dir_name) {
  // The shipped excitation run: the tuned lag compensator between eight set points, 24 s.
  const SimulateConfig sim =
      LoadSimulateConfig(SourcePath("configs/identify/quanser_2dsfj_excitation.yaml"));
  QuanserCase c;
  c.truth = sim.plant;
  const fs::path dir = TempDir(dir_name);
  const SimResult run = Simulate(sim.plant, sim.controller, sim.scenarios.front(), sim.options);
  EXPECT_TRUE(run.summary.usable());
  c.cfg.plant = sim.plant;
  c.cfg.label = (dir / "identify.yaml").string();
  // A nominal model that is wrong: friction 2.5x too high, viscous 1.5x.
  for (const char* motor : {"motor1", "motor2"}) {
    const int i = motor[5] == '1' ? 2 : 3;
    DryFriction<double>& f = c.cfg.plant.params.friction[i];
    f.coulomb *= 2.5, f.breakaway *= 2.5;
    c.cfg.plant.params.damping(i, i) *= 1.5;
    c.cfg.free.push_back(Free(c.cfg.plant, motor, ParamKind::kCoulomb, f.coulomb, 0.0, 0.1));
    c.cfg.free.push_back(
        Free(c.cfg.plant, motor, ParamKind::kViscous, c.cfg.plant.params.damping(i, i), 0.0, 2.0));
    c.cfg.free.push_back(Free(c.cfg.plant, motor, ParamKind::kOffset, 0.0, -0.05, 0.05));
  }
  const LogSpec spec =
      WriteRigLog(sim.plant, run.trajectory, (dir / "excite.csv").string(), 0.002, 7);
  c.logs.push_back(ReadLog(spec, c.cfg.plant));
  return c;
}

void ExpectRecovered(const QuanserCase& c, const IdentifyResult& r, double coulomb_tol,
                     double viscous_tol, double sigmas) {
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    const ParameterId& id = r.free[j].id;
    const double truth = Truth(c.truth, id), est = r.estimate[j], sd = r.std_dev[j];
    SCOPED_TRACE(c.truth.ParameterName(id) + ": truth " + std::to_string(truth) + ", estimate " +
                 std::to_string(est) + " +- " + std::to_string(sd));
    EXPECT_GT(sd, 0.0);
    EXPECT_LE(std::abs(est - truth), sigmas * sd);
    if (id.kind == ParamKind::kCoulomb) {
      EXPECT_LE(std::abs(est - truth), coulomb_tol * truth);
    } else if (id.kind == ParamKind::kViscous) {
      EXPECT_LE(std::abs(est - truth), viscous_tol * truth);
    } else if (id.kind == ParamKind::kOffset) {
      EXPECT_LE(std::abs(est), 3e-4);  // N m; truth 0
    }
  }
}

TEST(KnownTruth, InverseDynamicsRecoversQuanserMotorFriction) {
  // Tolerances: Coulomb levels within 10%, viscous within 1%, offsets within 0.3 mN m, and
  // every truth within 3 standard deviations. (Measured: -4.6% and +2.1% on Coulomb.)
  QuanserCase c = MakeQuanserCase("quanser_id");
  const IdentifyResult r = Identify(c.cfg, c.logs, {});
  ExpectRecovered(c, r, 0.10, 0.01, 3.0);
  ASSERT_EQ(r.fits.size(), 1u);
  EXPECT_EQ(r.fits[0].quantity, "force");
  EXPECT_LT(r.fits[0].relative_error, 2.0);  // %
  EXPECT_GT(r.condition, 1.0);
  EXPECT_NEAR(r.sigma2, 1.0, 0.1);  // the weighting whitens the residuals
}

TEST(KnownTruth, OutputErrorRecoversQuanserMotorFriction) {
  // Multiple shooting over 1 s segments. Tolerances: Coulomb within 5%, viscous within 1%,
  // every truth within 3 standard deviations. (Measured: -1.7% and -0.8% on Coulomb.)
  QuanserCase c = MakeQuanserCase("quanser_oe");
  c.cfg.method = IdMethod::kOutputError;
  const IdentifyResult r = Identify(c.cfg, c.logs, {});
  ExpectRecovered(c, r, 0.05, 0.01, 3.0);
  EXPECT_EQ(r.fits[0].quantity, "position");
  EXPECT_LT(r.fits[0].rms, 1e-3);  // rad: the quantisation (1.5 mrad steps) dominates
}

// ---- single axis under a PD loop -------------------------------------------------------------

Plant AxisTruth() {
  Plant p = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.05);  // kg m^2, N m s/rad
  p.params.friction[0] = {0.03, 0.04, 0.1, 0.005};             // N m, N m, rad/s, N m
  p.actuator.limit = V1(2.0);                                  // N m
  p.encoder.resolution = V1(2.0 * M_PI / 4096.0);              // rad
  return p;
}

// A PD loop (PID without integral) between set points, sampled at 1 kHz.
LogData AxisLog(const Plant& truth, const std::string& dir_name, double noise, unsigned seed,
                double duration = 20.0) {
  const Controller pd = MakePid(V1(2.0), V1(0.08), V1(0.0), V1(300.0), truth.actuator.limit);
  Scenario sc;
  sc.type = ScenarioType::kSetPoints;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> target(-1.5, 1.5);
  for (double t = 0.0; t < duration; t += 1.25) sc.set_points.push_back({t, V1(target(rng))});
  sc.target = sc.set_points.back().second;
  sc.duration = duration;
  const SimResult run = Simulate(truth, pd, sc, SimOptions{});
  EXPECT_TRUE(run.summary.usable());
  const fs::path dir = TempDir(dir_name);
  const LogSpec spec = WriteRigLog(truth, run.trajectory, (dir / "axis.csv").string(), noise, seed);
  return ReadLog(spec, truth);
}

IdentifyConfig AxisConfig(const Plant& truth) {
  IdentifyConfig cfg;
  cfg.label = "axis.yaml";
  cfg.plant = truth;
  cfg.plant.params.inertia = 0.03;
  cfg.plant.params.damping(0, 0) = 0.1;
  cfg.plant.params.friction[0] = {0.01, 0.04 / 0.03 * 0.01, 0.1, 0.0};  // the true F_s / F_c ratio
  cfg.free = {Free(cfg.plant, "axis", ParamKind::kInertia, 0.03, 1e-3, 1.0),
              Free(cfg.plant, "axis", ParamKind::kViscous, 0.1, 0.0, 2.0),
              Free(cfg.plant, "axis", ParamKind::kCoulomb, 0.01, 0.0, 1.0),
              Free(cfg.plant, "axis", ParamKind::kOffset, 0.0, -0.5, 0.5)};
  return cfg;
}

// The series of a fit are its residuals: one entry each, e = measured - predicted with the
// reported rms, at the log's sample times; output error's measured values are the logged
// positions themselves.
void ExpectSeriesAreTheResiduals(const LogFit& fit, const LogData& log) {
  ASSERT_EQ(fit.t.size(), fit.residuals);
  ASSERT_EQ(fit.coordinate.size(), fit.residuals);
  ASSERT_EQ(fit.measured.size(), fit.residuals);
  ASSERT_EQ(fit.predicted.size(), fit.residuals);
  ASSERT_GT(fit.residuals, 100u);
  double sum2 = 0.0, y2 = 0.0;
  for (std::size_t i = 0; i < fit.residuals; ++i) {
    const double e = fit.measured[i] - fit.predicted[i];
    sum2 += e * e, y2 += fit.measured[i] * fit.measured[i];
    const auto k = static_cast<std::size_t>(std::lower_bound(log.t.begin(), log.t.end(), fit.t[i]) -
                                            log.t.begin());
    ASSERT_LT(k, log.size());
    ASSERT_EQ(log.t[k], fit.t[i]) << "a sample time of the log";
    ASSERT_GE(fit.coordinate[i], 0);
    ASSERT_LT(fit.coordinate[i], log.n);
    if (fit.quantity == "position") {
      EXPECT_EQ(fit.measured[i], log.q[k * log.n + fit.coordinate[i]]);
    }
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(fit.residuals));
  EXPECT_NEAR(rms, fit.rms, 1e-9 * fit.rms);
  EXPECT_NEAR(100.0 * std::sqrt(sum2 / y2), fit.relative_error, 1e-9 * fit.relative_error);
}

TEST(KnownTruth, BothMethodsRecoverASingleAxisUnderPd) {
  // Tolerances: inertia and Coulomb within 5%, viscous within 10% (0.05 N m s/rad, small
  // against the PD's 0.08), offset within 1 mN m; each truth within 3 standard deviations.
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_known", 0.005, 3);
  for (IdMethod method : {IdMethod::kInverseDynamics, IdMethod::kOutputError}) {
    SCOPED_TRACE(ToString(method));
    IdentifyConfig cfg = AxisConfig(truth);
    cfg.method = method;
    const IdentifyResult r = Identify(cfg, {log}, {});
    ASSERT_EQ(r.fits.size(), 1u);
    ExpectSeriesAreTheResiduals(r.fits[0], log);
    const double tol[] = {0.05, 0.10, 0.05};
    for (std::size_t j = 0; j < r.free.size(); ++j) {
      const double t = Truth(truth, r.free[j].id);
      SCOPED_TRACE(truth.ParameterName(r.free[j].id) + ": truth " + std::to_string(t) +
                   ", estimate " + std::to_string(r.estimate[j]) + " +- " +
                   std::to_string(r.std_dev[j]));
      EXPECT_LE(std::abs(r.estimate[j] - t), 3.0 * r.std_dev[j]);
      EXPECT_LE(std::abs(r.estimate[j] - t), j < 3 ? tol[j] * t : 1e-3);
    }
  }
}

TEST(Identify, ProgressSeesEveryIterationOfEverySolveAndChangesNothing) {
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_progress", 0.005, 3, 8.0);
  IdentifyConfig cfg = AxisConfig(truth);
  cfg.method = IdMethod::kOutputError;  // starts from inverse dynamics: four solves in all
  const IdentifyResult plain = Identify(cfg, {log}, {});
  const IdentifyResult again = Identify(cfg, {log}, {});
  EXPECT_EQ(again.estimate, plain.estimate);  // the same in one process (no heap-order effect)
  std::vector<IdentifyIteration> seen;
  const IdentifyResult watched =
      Identify(cfg, {log}, {}, [&seen](const IdentifyIteration& it) { seen.push_back(it); });
  EXPECT_EQ(watched.estimate, plain.estimate);  // bit-identical: watching is not steering
  ASSERT_EQ(plain.solves.size(), 4u);
  for (const SolveRecord& solve : plain.solves) {
    SCOPED_TRACE(solve.stage);
    std::vector<const IdentifyIteration*> of;
    for (const IdentifyIteration& it : seen) {
      if (it.stage == solve.stage) of.push_back(&it);
    }
    // Ceres reports iteration 0 (the start) and each step after it; the step that ends the
    // solve on a tolerance is counted in the summary but not reported.
    ASSERT_GE(of.size(), static_cast<std::size_t>(solve.iterations));
    ASSERT_LE(of.size(), static_cast<std::size_t>(solve.iterations) + 1);
    for (std::size_t k = 0; k < of.size(); ++k) {
      EXPECT_EQ(of[k]->iteration, static_cast<int>(k));
      if (k > 0) { EXPECT_GE(of[k]->elapsed, of[k - 1]->elapsed); }
      EXPECT_TRUE(std::isfinite(of[k]->cost));
    }
  }
}

TEST(InverseDynamics, AgreesWithOrdinaryLeastSquaresForALinearModel) {
  // Without a Stribeck term the model is linear in (J, d, F_c, offset):
  //   u_f = J a + d v + F_c sgn_f + offset,
  // so the Ceres estimate is the OLS solution on the same prepared samples, and its covariance
  // is SSR / (N - p) tau (X^T X)^-1.
  Plant truth = AxisTruth();
  truth.params.friction[0].stribeck_velocity = 0.0;
  truth.params.friction[0].breakaway = truth.params.friction[0].coulomb;
  const LogData log = AxisLog(truth, "axis_ols", 0.005, 11);
  IdentifyConfig cfg = AxisConfig(truth);
  cfg.plant.params.friction[0] = {0.01, 0.01, 0.0, 0.0};
  cfg.inverse_dynamics.min_speed = 0.05;      // rad/s, so that the test selects the same samples
  cfg.inverse_dynamics.sliding_margin = 0.0;  // s: each sample by its own speed
  const IdentifyResult r = Identify(cfg, {log}, {});

  const PreparedLog p = PrepareLog(log, cfg.inverse_dynamics, cfg.plant);
  std::vector<std::size_t> used;
  for (std::size_t k = p.first; k <= p.last; ++k) {
    if (std::abs(p.v[k]) >= 0.05) used.push_back(k);
  }
  ASSERT_EQ(used.size(), r.residuals);
  Eigen::MatrixXd X(static_cast<long>(used.size()), 4);
  Eigen::VectorXd y(static_cast<long>(used.size()));
  for (std::size_t i = 0; i < used.size(); ++i) {
    const std::size_t k = used[i];
    X.row(static_cast<long>(i)) << p.a[k], p.v[k], p.sgn[k], 1.0;
    y[static_cast<long>(i)] = p.u[k];
  }
  const Eigen::VectorXd theta = X.colPivHouseholderQr().solve(y);
  const double ssr = (y - X * theta).squaredNorm();
  const Eigen::MatrixXd cov = ssr / static_cast<double>(used.size() - 4) * r.correlation_time *
                              (X.transpose() * X).inverse();
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(r.estimate[j], theta[j], 1e-7 * std::abs(theta[j]) + 1e-12) << j;
    EXPECT_NEAR(r.std_dev[j], std::sqrt(cov(j, j)), 1e-5 * std::sqrt(cov(j, j))) << j;
  }
}

TEST(InverseDynamics, ARobustLossResistsDisturbedStretchesOfTheLog) {
  // Ten 50 ms stretches of the log where an unmodelled 0.3 N m acts (a cable snagging): the
  // filter cannot smear them away, plain least squares moves the bias by about
  // 0.3 N m x 0.5 s / 20 s; the Cauchy loss on the weighted residuals sees outliers instead.
  const Plant truth = AxisTruth();
  LogData log = AxisLog(truth, "axis_bursts", 0.005, 13);
  for (int b = 0; b < 10; ++b) {
    for (std::size_t k = 0; k < 50; ++k) log.u[1000 + 1900 * b + k] += 0.3;
  }
  double error[2];
  for (int robust = 0; robust < 2; ++robust) {
    IdentifyConfig cfg = AxisConfig(truth);
    cfg.inverse_dynamics.loss = robust ? Loss::kCauchy : Loss::kNone;
    const IdentifyResult r = Identify(cfg, {log}, {});
    error[robust] = std::abs(r.estimate[3] - truth.params.friction[0].offset);
  }
  EXPECT_GT(error[0], 3e-3) << error[0];  // N m
  EXPECT_LT(error[1], 0.3 * error[0]) << error[1];
}

// ---- rank deficiency ------------------------------------------------------------------------

LogData ConstantVelocityLog() {
  // An axis driven at exactly 0.5 rad/s by a constant 0.3 N m: a(t) = 0, sign(v) = +1.
  LogData log;
  log.file = "constant_velocity.csv";
  log.n = log.m = 1;
  log.dt = 1e-3;
  for (int k = 0; k < 5000; ++k) {
    log.t.push_back(k * 1e-3);
    log.q.push_back(0.5 * k * 1e-3);
    log.u.push_back(0.3 + 1e-4 * std::sin(0.37 * k));
  }
  return log;
}

TEST(Identifiability, ConstantVelocityWithInertiaFreeIsRefused) {
  const Plant plant = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.1);
  IdentifyConfig cfg;
  cfg.plant = plant;
  cfg.free = {Free(plant, "axis", ParamKind::kInertia, 0.02, 1e-3, 1.0),
              Free(plant, "axis", ParamKind::kViscous, 0.1, 0.0, 2.0)};
  const std::string msg =
      test::ErrorOf<NumericalError>([&] { Identify(cfg, {ConstantVelocityLog()}, {}); });
  EXPECT_NE(msg.find("rank-deficient"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis.inertia"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("axis.viscous"), std::string::npos) << msg;  // determined: v is known
}

TEST(Identifiability, CollinearFrictionTermsAreRefusedNamingThem) {
  // At one constant velocity viscous, Coulomb and offset forces are the same constant.
  const Plant plant = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.1);
  IdentifyConfig cfg;
  cfg.plant = plant;
  cfg.free = {Free(plant, "axis", ParamKind::kCoulomb, 0.05, 0.0, 1.0),
              Free(plant, "axis", ParamKind::kOffset, 0.0, -0.5, 0.5)};
  const std::string msg =
      test::ErrorOf<NumericalError>([&] { Identify(cfg, {ConstantVelocityLog()}, {}); });
  EXPECT_NE(msg.find("rank-deficient"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis.coulomb"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis.offset"), std::string::npos) << msg;
  EXPECT_NE(msg.find("condition number"), std::string::npos) << msg;
}

// ---- logs: validation rules -----------------------------------------------------------------

struct CsvCase {
  std::string what, text, fragment;  // fragment: what the message must contain
};

TEST(ReadLog, EveryRuleFiresNamingFileRowAndColumn) {
  const Plant plant = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.1);
  LogSpec spec;
  spec.time = {"t", 1.0};
  spec.positions = {{"q", 1.0}};
  spec.inputs = {{"u", 1.0}};
  const std::string head = "# comment\nt,q,u\n";
  const std::vector<CsvCase> cases = {
      {"missing column", "t,q,current\n0,0,0\n",
       "row 1: no column 'u' in the header (columns: t, q, current)"},
      {"not a number", head + "0,0,0\n0.001,abc,0\n",
       "row 4: column 'q': expected a number, got 'abc'"},
      {"not finite", head + "0,0,0\n0.001,0,nan\n",
       "row 4: column 'u': expected a finite number, got 'nan'"},
      {"short row", head + "0,0,0\n0.001,0\n", "row 4: has 2 fields; the header has 3"},
      {"duplicated time", head + "0,0,0\n0.001,0,0\n0.001,0,0\n",
       "row 5: column 't': time 0.001 s does not increase"},
      {"time going back", head + "0,0,0\n0.002,0,0\n0.001,0,0\n",
       "row 5: column 't': time 0.001 s does not increase"},
      {"irregular sampling", head + "0,0,0\n0.001,0,0\n0.002,0,0\n0.003,0,0\n0.0045,0,0\n",
       "row 7: column 't': sample interval 0.0015 s is more than 25% away from the median 0.001 s"},
      {"too few samples", head + "0,0,0\n0.001,0,0\n", "2 samples; a log needs at least 3"},
      {"no header", "# only a comment\n", "no header row"},
  };
  const fs::path dir = TempDir("csv_rules");
  for (const CsvCase& c : cases) {
    SCOPED_TRACE(c.what);
    spec.file = (dir / "log.csv").string();
    std::ofstream(spec.file) << c.text;
    const std::string msg = test::ErrorOf([&] { ReadLog(spec, plant); });
    EXPECT_EQ(msg.rfind(spec.file + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  spec.file = (dir / "absent.csv").string();
  EXPECT_EQ(test::ErrorOf([&] { ReadLog(spec, plant); }), spec.file + ": cannot open file");
}

TEST(ReadLog, ScalesColumnsAndIgnoresOthers) {
  const Plant plant = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.1);
  const fs::path dir = TempDir("csv_scale");
  LogSpec spec;
  spec.file = (dir / "log.csv").string();
  spec.time = {"ms", 1e-3};
  spec.positions = {{"deg", M_PI / 180.0}};
  spec.inputs = {{"amps", 0.5}};
  std::ofstream(spec.file)
      << "# header comment\n\nextra, amps ,ms,deg\r\n9,2,0,180\r\n9,4,1,90\r\n9,6,2,0\r\n";
  const LogData log = ReadLog(spec, plant);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_DOUBLE_EQ(log.t[1], 1e-3);
  EXPECT_DOUBLE_EQ(log.q[0], M_PI);
  EXPECT_DOUBLE_EQ(log.u[2], 3.0);
  EXPECT_DOUBLE_EQ(log.dt, 1e-3);
}

TEST(Identify, TooFewSamplesForTheFreeParametersIsAnInputError) {
  Plant truth = AxisTruth();
  LogData log = AxisLog(truth, "axis_short", 0.005, 5, 0.3);  // 0.3 s: the filter edges take it all
  const IdentifyConfig cfg = AxisConfig(truth);
  const std::string msg = test::ErrorOf([&] { Identify(cfg, {log}, {}); });
  EXPECT_NE(msg.find("usable residuals"), std::string::npos) << msg;
  EXPECT_NE(msg.find("4 free parameters"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis.csv"), std::string::npos) << msg;
  // It says what the filter edges took and which setting to change: 2 periods of the default
  // 10 Hz cut-off at 1 kHz are 200 samples at each end of the 301.
  EXPECT_NE(msg.find("301 samples"), std::string::npos) << msg;
  EXPECT_NE(msg.find("200 dropped at each edge"), std::string::npos) << msg;
  EXPECT_NE(msg.find("raise inverse_dynamics.cutoff"), std::string::npos) << msg;
}

TEST(Identify, ReportsTheResolvedSettingsAsValues) {
  // Defaults at 1 kHz: cut-off f_s / 100 = 10 Hz, decimation floor(f_s / (4 f_c)) = 25, edges
  // ceil(2 f_s / f_c) = 200 samples; the minimum speed at least 2 pi f_c x encoder resolution.
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_settings", 0.005, 3);
  IdentifyConfig cfg = AxisConfig(truth);
  const IdentifyResult r = Identify(cfg, {log}, {log});
  ASSERT_EQ(r.settings.size(), 2u);
  for (const LogSettings& st : r.settings) {
    EXPECT_NEAR(st.sample_rate, 1000.0, 1e-6);
    EXPECT_NEAR(st.cutoff, 10.0, 1e-9);
    EXPECT_EQ(st.decimation, 25);
    EXPECT_EQ(st.edge_samples, 200u);
    ASSERT_EQ(st.rows.size(), 1u);
    EXPECT_GE(st.min_speed[0], 2.0 * M_PI * 10.0 * truth.encoder.resolution[0] * (1.0 - 1e-12));
    EXPECT_EQ(st.sliding[0], st.residuals);
  }
  EXPECT_EQ(r.settings.front().residuals, r.residuals);
  EXPECT_TRUE(r.settings.back().validation);
  // The iteration count is the sum over every solve (first and final pass).
  ASSERT_EQ(r.solves.size(), 2u);
  EXPECT_EQ(r.iterations, r.solves[0].iterations + r.solves[1].iterations);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Validate, GivesTheFiguresOfAPlantWithoutFitting) {
  // The identified plant validated on the same logs reproduces Identify's fits exactly (same
  // parameters, same settings); the true plant fits the force better than the wrong nominal one.
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_validate", 0.005, 3);
  const LogData check = AxisLog(truth, "axis_validate_check", 0.005, 4, 10.0);
  const IdentifyConfig cfg = AxisConfig(truth);
  const IdentifyResult fit = Identify(cfg, {log}, {check});
  const IdentifyResult same = Validate(cfg, fit.plant, {log}, {check});
  EXPECT_FALSE(same.fitted);
  ASSERT_EQ(same.fits.size(), fit.fits.size());
  for (std::size_t k = 0; k < fit.fits.size(); ++k) {
    EXPECT_EQ(same.fits[k].residuals, fit.fits[k].residuals);
    EXPECT_NEAR(same.fits[k].rms, fit.fits[k].rms, 1e-12 * fit.fits[k].rms);
  }
  for (std::size_t j = 0; j < fit.free.size(); ++j) {
    EXPECT_DOUBLE_EQ(same.estimate[j], fit.estimate[j]);
    EXPECT_DOUBLE_EQ(same.std_dev[j], fit.std_dev[j]);  // the plant's standard_deviation entries
  }
  const IdentifyResult nominal = Validate(cfg, cfg.plant, {log}, {check});
  EXPECT_GT(nominal.fits[1].rms, 2.0 * fit.fits[1].rms);
  Plant other = AxisTruth();
  other.coordinates = {"x"};
  const std::string msg = test::ErrorOf([&] { Validate(cfg, other, {log}, {}); });
  EXPECT_NE(msg.find("coordinates"), std::string::npos) << msg;
}

TEST(Identify, AConfiguredInputDelayUndoesTheShiftOfTheLoggedInput) {
  // The logged u_k is the force that acts from sample k + 1 on (a one-sample delay): unmodelled,
  // inverse dynamics' viscous estimate moves by several standard deviations; with input_delay =
  // one sample, both methods recover every truth within 3 standard deviations again.
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_delay", 0.005, 3);
  LogData lead = log;
  for (std::size_t k = 0; k + 1 < log.size(); ++k) lead.u[k] = log.u[k + 1];
  EXPECT_EQ(DelayInputs(lead, log.dt).u[100], log.u[100]);
  IdentifyConfig cfg = AxisConfig(truth);
  const IdentifyResult off = Identify(cfg, {lead}, {});
  EXPECT_GT(std::abs(off.estimate[1] - 0.05), 3.0 * off.std_dev[1])
      << off.estimate[1] << " +- " << off.std_dev[1];
  cfg.input_delay = log.dt;
  for (IdMethod method : {IdMethod::kInverseDynamics, IdMethod::kOutputError}) {
    SCOPED_TRACE(ToString(method));
    cfg.method = method;
    const IdentifyResult r = Identify(cfg, {lead}, {});
    for (std::size_t j = 0; j < r.free.size(); ++j) {
      const double t = Truth(truth, r.free[j].id);
      SCOPED_TRACE(truth.ParameterName(r.free[j].id) + ": truth " + std::to_string(t) +
                   ", estimate " + std::to_string(r.estimate[j]) + " +- " +
                   std::to_string(r.std_dev[j]));
      EXPECT_LE(std::abs(r.estimate[j] - t), 3.0 * r.std_dev[j]);
    }
  }
}

// The largest |estimate - truth| / std dev over the free parameters of r, and the largest
// |a - b| / sqrt(sd_a^2 + sd_b^2) between two fits of the same parameters.
double WorstSigmas(const Plant& truth, const IdentifyResult& r) {
  double worst = 0.0;
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    worst = std::max(worst, std::abs(r.estimate[j] - Truth(truth, r.free[j].id)) / r.std_dev[j]);
  }
  return worst;
}
double WorstDisagreement(const IdentifyResult& a, const IdentifyResult& b) {
  double worst = 0.0;
  for (std::size_t j = 0; j < a.free.size(); ++j) {
    worst = std::max(
        worst, std::abs(a.estimate[j] - b.estimate[j]) / std::hypot(a.std_dev[j], b.std_dev[j]));
  }
  return worst;
}
std::string Estimates(const Plant& truth, const IdentifyResult& r) {
  std::string s = ToString(r.method);
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    s += "; " + truth.ParameterName(r.free[j].id) + " " + std::to_string(r.estimate[j]) + " +- " +
         std::to_string(r.std_dev[j]) + " (truth " + std::to_string(Truth(truth, r.free[j].id)) +
         ")";
  }
  return s;
}

TEST(KnownTruth, BothMethodsAgreeOnAClosedLoopLogWithQuantisationInputNoiseAndADelay) {
  // A lab's log: a PD loop at 1 kHz, the 4096-count encoder's reading, the input with noise
  // (sd 5 mN m) and a one-sample delay (the logged u_k acts from sample k + 1 on), stated as
  // input_delay. Both methods recover every truth within 3 standard deviations and agree with
  // each other within their combined standard deviation, parameter by parameter. With the cause of
  // the disagreement put back (inverse dynamics using samples whose filter window reaches a stop:
  // sliding_margin 0), the Coulomb levels disagree by more than that.
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_lab", 0.005, 3, 25.0);
  LogData lab = log;
  for (std::size_t k = 0; k + 1 < log.size(); ++k) lab.u[k] = log.u[k + 1];
  IdentifyConfig cfg = AxisConfig(truth);
  cfg.input_delay = log.dt;
  const IdentifyResult id = Identify(cfg, {lab}, {});
  cfg.method = IdMethod::kOutputError;
  const IdentifyResult oe = Identify(cfg, {lab}, {});
  SCOPED_TRACE(Estimates(truth, id));
  SCOPED_TRACE(Estimates(truth, oe));
  EXPECT_LE(WorstSigmas(truth, id), 3.0);
  EXPECT_LE(WorstSigmas(truth, oe), 3.0);
  EXPECT_LE(WorstDisagreement(id, oe), 1.0);

  cfg.method = IdMethod::kInverseDynamics;
  cfg.inverse_dynamics.sliding_margin = 0.0;
  const IdentifyResult near_stops = Identify(cfg, {lab}, {});
  SCOPED_TRACE(Estimates(truth, near_stops));
  EXPECT_GT(WorstDisagreement(near_stops, oe), 1.0);
}

TEST(OutputError, FitsAnInputDelayOfOneSampleAndOfAFraction) {
  // The delay as a free parameter (input_delay {initial, bounds}). One sample: the logged u_k is
  // the force that acts from sample k + 1 on. A fraction s = 0.4 of a sample: the logged sequence
  // l is made so that the force acting over each interval is the mean of l delayed by s samples,
  // (1 - s) l_k + s l_k-1 = u_k (the model's rule, DelayInputs). Each is recovered within 3 of its
  // standard deviations and within 0.1 ms, and so is every plant parameter.
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_free_delay", 0.005, 3);
  LogData one = log, part = log;
  for (std::size_t k = 0; k + 1 < log.size(); ++k) one.u[k] = log.u[k + 1];
  const double s = 0.4;
  for (std::size_t k = 1; k < log.size(); ++k) part.u[k] = (log.u[k] - s * part.u[k - 1]) / (1 - s);
  EXPECT_NEAR(DelayInputs(part, s * log.dt).u[500], log.u[500], 1e-12);
  for (const auto& [lab, delay] : {std::pair<const LogData&, double>{one, log.dt},
                                   std::pair<const LogData&, double>{part, s * log.dt}}) {
    IdentifyConfig cfg = AxisConfig(truth);
    cfg.method = IdMethod::kOutputError;
    cfg.input_delay_free = true;
    cfg.input_delay = 0.0005, cfg.input_delay_lower = 0.0, cfg.input_delay_upper = 0.003;  // s
    const IdentifyResult r = Identify(cfg, {lab}, {});
    SCOPED_TRACE(Estimates(truth, r) + "; input_delay " + std::to_string(r.input_delay) + " +- " +
                 std::to_string(r.input_delay_std) + " s (truth " + std::to_string(delay) + ")");
    ASSERT_TRUE(r.input_delay_fitted);
    EXPECT_GT(r.input_delay_std, 0.0);
    EXPECT_LE(std::abs(r.input_delay - delay), 3.0 * r.input_delay_std);
    EXPECT_LE(std::abs(r.input_delay - delay), 1e-4);
    EXPECT_LE(WorstSigmas(truth, r), 3.0);
    ASSERT_EQ(r.estimate.size(), cfg.free.size());
    // Inverse dynamics with the same free delay: the truth within 3 of its standard deviations,
    // and output error's estimate within 3 of their combined standard deviation.
    cfg.method = IdMethod::kInverseDynamics;
    const IdentifyResult id = Identify(cfg, {lab}, {});
    SCOPED_TRACE(Estimates(truth, id) + "; input_delay " + std::to_string(id.input_delay) + " +- " +
                 std::to_string(id.input_delay_std) + " s");
    ASSERT_TRUE(id.input_delay_fitted);
    EXPECT_GT(id.input_delay_std, 0.0);
    EXPECT_LE(std::abs(id.input_delay - delay), 3.0 * id.input_delay_std);
    EXPECT_LE(std::abs(id.input_delay - r.input_delay),
              3.0 * std::hypot(id.input_delay_std, r.input_delay_std));
    EXPECT_LE(WorstSigmas(truth, id), 3.0);
    EXPECT_LE(WorstDisagreement(id, r), 3.0);
    ASSERT_EQ(id.estimate.size(), cfg.free.size());
  }
}

TEST(OutputError, ProblemSizeIsLinearInTheLogLength) {
  // What output error's solve holds grows with the log at a constant rate per sample: one
  // residual block and one segment state per second (the default 1 s segments), n residuals per
  // sample (and segment), p + 2n Jacobian values per residual (here p = 4 parameters and a free
  // delay, n = 1), and no residual block larger than one segment, for a log of 10 s and one of 20
  // s.
  const Plant truth = AxisTruth();
  IdentifyConfig cfg = AxisConfig(truth);
  cfg.method = IdMethod::kOutputError;
  cfg.input_delay_free = true;
  cfg.input_delay = 0.001, cfg.input_delay_upper = 0.003;  // s
  const LogData a = AxisLog(truth, "axis_size_10", 0.005, 5, 10.0);
  const LogData b = AxisLog(truth, "axis_size_20", 0.005, 5, 20.0);
  const ProblemSize sa = OutputErrorProblemSize(cfg, {a});
  const ProblemSize sb = OutputErrorProblemSize(cfg, {b});
  for (const auto& [size, seconds] :
       {std::pair<const ProblemSize&, std::size_t>{sa, 10}, {sb, std::size_t{20}}}) {
    EXPECT_EQ(size.samples, seconds * 1000 + 1);
    EXPECT_EQ(size.residual_blocks, seconds);
    EXPECT_EQ(size.parameter_blocks, seconds + 1);
    // One coordinate; each segment's end sample is the next one's first, fitted by both.
    EXPECT_EQ(size.residuals, size.samples + seconds - 1);
    EXPECT_EQ(size.jacobian_values, size.residuals * (cfg.free.size() + 1 + 2));
    EXPECT_LE(size.largest_block, 1001u);  // one segment: 1 s and its end sample
  }
  EXPECT_EQ(sa.largest_block, sb.largest_block);
}

TEST(InverseDynamics, FitsAFreeInputDelayOfTwoSamples) {
  // The logged u_k acts from sample k + 2 on. Fitted from a start of half a sample (the fit
  // crosses whole samples, where the delay's derivative jumps), the delay comes out within 3 of
  // its standard deviations of 2 ms, and the plant parameters too. The joint optimum is the fit
  // with the delay fixed at its estimate (which delays the logged inputs before the filter, not
  // the filtered ones): the same parameters within a hundredth of their standard deviations.
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_free_delay_id", 0.005, 4);
  LogData two = log;
  for (std::size_t k = 0; k + 2 < log.size(); ++k) two.u[k] = log.u[k + 2];
  IdentifyConfig cfg = AxisConfig(truth);
  cfg.input_delay_free = true;
  cfg.input_delay = 0.0005, cfg.input_delay_lower = 0.0, cfg.input_delay_upper = 0.005;  // s
  const IdentifyResult r = Identify(cfg, {two}, {});
  SCOPED_TRACE(Estimates(truth, r) + "; input_delay " + std::to_string(r.input_delay) + " +- " +
               std::to_string(r.input_delay_std) + " s");
  ASSERT_TRUE(r.input_delay_fitted);
  EXPECT_GT(r.input_delay_std, 0.0);
  EXPECT_LE(std::abs(r.input_delay - 2.0 * log.dt), 3.0 * r.input_delay_std);
  EXPECT_LE(WorstSigmas(truth, r), 3.0);
  IdentifyConfig fixed = cfg;
  fixed.input_delay_free = false, fixed.input_delay = r.input_delay;
  const IdentifyResult f = Identify(fixed, {two}, {});
  EXPECT_FALSE(f.input_delay_fitted);
  for (std::size_t j = 0; j < cfg.free.size(); ++j)
    EXPECT_LE(std::abs(r.estimate[j] - f.estimate[j]), 0.01 * r.std_dev[j]) << j;
  // The delay's uncertainty widens the others' standard deviations (never narrows them).
  for (std::size_t j = 0; j < cfg.free.size(); ++j)
    EXPECT_GE(r.std_dev[j], f.std_dev[j] * (1.0 - 1e-9)) << j;
}

TEST(Identify, ASolveStoppedAtTheIterationLimitIsAWarningOrAnError) {
  // Output error is nonlinear: one iteration from the config's values (inertia 1.5x, Coulomb
  // 3x off) cannot converge.
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_limit", 0.005, 3, 5.0);
  IdentifyConfig cfg = AxisConfig(truth);
  cfg.method = IdMethod::kOutputError;
  cfg.output_error.start_from_inverse_dynamics = false;
  cfg.max_iterations = 1;
  const IdentifyResult r = Identify(cfg, {log}, {});
  EXPECT_FALSE(r.converged);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("without converging"), std::string::npos) << r.warnings.front();
  EXPECT_NE(r.warnings.front().find("max_iterations 1"), std::string::npos) << r.warnings.front();
  cfg.require_convergence = true;
  const std::string msg = test::ErrorOf<NumericalError>([&] { Identify(cfg, {log}, {}); });
  EXPECT_NE(msg.find("require_convergence"), std::string::npos) << msg;
}

// ---- identify configs: validation rules -----------------------------------------------------

const char* kConfig = R"(plant: plant.yaml
method: inverse_dynamics
free:
  axis: {coulomb: [0, 1], viscous: [0, 2]}
estimation:
  - file: log.csv
    time: t
    positions: {axis: {column: q, scale: 0.0174533}}
    inputs: {axis: u}
inverse_dynamics: {cutoff: 10, order: 4}
)";

const char* kAxisPlant = R"(family: single_axis
joint: revolute
coordinates: [axis]
parameters: {inertia: 0.02}
damping: [0.1]
friction:
  axis: {coulomb: 0.03, breakaway: 0.04, stribeck_velocity: 0.1}
)";

TEST(IdentifyConfig, EveryRuleFiresNamingFileKeyAndLine) {
  struct Case {
    std::string what, from, to, key, fragment;
  };
  const std::vector<Case> cases = {
      {"unknown method", "method: inverse_dynamics", "method: guess", "method",
       "expected inverse_dynamics, output_error or friction_map"},
      {"unknown parameter", "coulomb: [0, 1]", "stiction: [0, 1]", "free.axis.stiction",
       "unknown parameter 'stiction'"},
      {"spring on a single axis", "coulomb: [0, 1]", "spring_stiffness: [0, 1]",
       "free.axis.spring_stiffness", "spring_stiffness is not a parameter of axis"},
      {"unknown coordinate", "  axis: {coulomb", "  elbow: {coulomb", "free.elbow",
       "unknown coordinate 'elbow'"},
      {"bounds reversed", "coulomb: [0, 1]", "coulomb: [1, 0]", "free.axis.coulomb",
       "bounds must satisfy lower < upper"},
      {"initial outside", "coulomb: [0, 1]", "coulomb: {initial: 2, bounds: [0, 1]}",
       "free.axis.coulomb", "initial value 2.000000 N m lies outside the bounds"},
      {"missing position", "positions: {axis: {column: q, scale: 0.0174533}}", "positions: {}",
       "estimation[0].positions", "missing column of coordinate 'axis'"},
      {"input of a wrong coordinate", "inputs: {axis: u}", "inputs: {arm: u}",
       "estimation[0].inputs.arm", "'arm' is not one of axis"},
      {"zero scale", "scale: 0.0174533", "scale: 0", "estimation[0].positions.axis.scale",
       "scale must be non-zero"},
      {"no logs", "estimation:\n  - file: log.csv",
       "estimation: []\nvalidation:\n  - file: log.csv", "estimation", "expected a list of logs"},
      {"negative cutoff", "cutoff: 10", "cutoff: -1", "inverse_dynamics.cutoff",
       "cutoff must be positive (Hz)"},
      {"order", "order: 4", "order: 0", "inverse_dynamics.order", "order must be in 1..16"},
      {"unknown loss", "order: 4", "order: 4, loss: l3", "inverse_dynamics.loss",
       "expected none, huber, cauchy or soft_l1"},
      {"unknown option", "order: 4", "order: 4, colour: red", "inverse_dynamics.colour",
       "unknown key 'colour'"},
      {"segment", "inverse_dynamics:", "output_error: {segment_duration: 0}\ninverse_dynamics:",
       "output_error.segment_duration", "segment_duration must be positive (s)"},
      {"smoothing",
       "inverse_dynamics:", "output_error: {smoothing_velocity: -1}\ninverse_dynamics:",
       "output_error.smoothing_velocity", "smoothing_velocity must be positive (rad/s)"},
      {"condition limit", "inverse_dynamics:",
       "identifiability: {max_condition: 0.5}\ninverse_dynamics:", "identifiability.max_condition",
       "max_condition must be > 1"},
      {"negative input delay", "inverse_dynamics:", "input_delay: -0.001\ninverse_dynamics:",
       "input_delay", "input_delay must be >= 0 (s)"},
      {"zero function tolerance", "inverse_dynamics:",
       "solver: {function_tolerance: 0}\ninverse_dynamics:", "solver.function_tolerance",
       "function_tolerance must be positive and finite, got 0"},
      {"negative parameter tolerance", "inverse_dynamics:",
       "solver: {parameter_tolerance: -1e-9}\ninverse_dynamics:", "solver.parameter_tolerance",
       "parameter_tolerance must be positive and finite, got -1e-09"},
      {"zero gradient tolerance", "inverse_dynamics:",
       "solver: {gradient_tolerance: 0}\ninverse_dynamics:", "solver.gradient_tolerance",
       "gradient_tolerance must be positive and finite, got 0"},
      {"infinite gradient tolerance", "inverse_dynamics:",
       "solver: {gradient_tolerance: .inf}\ninverse_dynamics:", "solver.gradient_tolerance",
       "expected a finite number"},
      {"unknown solver option", "inverse_dynamics:", "solver: {max_time: 1}\ninverse_dynamics:",
       "solver.max_time", "unknown key 'max_time'"},
  };
  const fs::path dir = TempDir("config_rules");
  std::ofstream(dir / "plant.yaml") << kAxisPlant;
  const std::string path = (dir / "identify.yaml").string();
  {
    std::ofstream(path) << kConfig;
    const IdentifySetup setup = LoadIdentifyConfig(path);
    EXPECT_EQ(setup.config.free.size(), 2u);
    EXPECT_NEAR(setup.estimation[0].positions[0].scale, 0.0174533, 0.0);
    EXPECT_EQ(setup.estimation[0].file, (dir / "log.csv").string());
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    std::string text = kConfig;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, c.from.size(), c.to);
    std::ofstream(path) << text;
    const std::string msg = test::ErrorOf([&] { LoadIdentifyConfig(path); });
    EXPECT_TRUE(std::regex_search(msg, std::regex("^" + path + ":[0-9]+:[0-9]+: "))) << msg;
    EXPECT_NE(msg.find(c.key + ": "), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
  }
}

TEST(IdentifyConfig, SolverTolerancesAreReadAndValidated) {
  // Defaults are Ceres' stopping rules pbtune has always used; the config's solver section
  // overrides each; a tolerance that is not positive and finite is an InvalidParameter naming it.
  const SolverOptions defaults;
  EXPECT_EQ(defaults.function_tolerance, 1e-12);
  EXPECT_EQ(defaults.parameter_tolerance, 1e-12);
  EXPECT_EQ(defaults.gradient_tolerance, 1e-14);
  EXPECT_NO_THROW(defaults.Validate());
  for (const double bad : {0.0, -1e-3, std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    SolverOptions o;
    o.parameter_tolerance = bad;
    try {
      o.Validate();
      ADD_FAILURE() << "parameter_tolerance " << bad << " accepted";
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.key(), "parameter_tolerance");
      EXPECT_NE(std::string(e.what()).find("parameter_tolerance must be positive and finite"),
                std::string::npos)
          << e.what();
    }
  }
  const fs::path dir = TempDir("solver_options");
  std::ofstream(dir / "plant.yaml") << kAxisPlant;
  const std::string path = (dir / "identify.yaml").string();
  std::string text = kConfig;
  text.replace(
      text.find("inverse_dynamics:"), 17,
      "solver: {function_tolerance: 1e-6, parameter_tolerance: 2e-8, gradient_tolerance: 3e-10}\n"
      "inverse_dynamics:");
  std::ofstream(path) << text;
  const IdentifyConfig cfg = LoadIdentifyConfig(path).config;
  EXPECT_EQ(cfg.solver.function_tolerance, 1e-6);
  EXPECT_EQ(cfg.solver.parameter_tolerance, 2e-8);
  EXPECT_EQ(cfg.solver.gradient_tolerance, 3e-10);
}

TEST(EnumNames, IdMethodRoundTrips) {
  ASSERT_EQ(std::size(kIdMethodNames), 2u);
  for (const auto& e : kIdMethodNames) {
    EXPECT_STREQ(ToString(e.value), e.name);
    IdMethod back =
        e.value == IdMethod::kOutputError ? IdMethod::kInverseDynamics : IdMethod::kOutputError;
    ASSERT_TRUE(ParseIdMethod(e.name, back)) << e.name;
    EXPECT_EQ(back, e.value);
  }
  EXPECT_NE(kIdMethodNames[0].value, kIdMethodNames[1].value);
  IdMethod untouched = IdMethod::kOutputError;
  EXPECT_FALSE(ParseIdMethod("least_squares", untouched));
  EXPECT_EQ(untouched, IdMethod::kOutputError);
  EXPECT_EQ(NamesIn(kIdMethodNames), "inverse_dynamics or output_error");
}

TEST(IdentifyConfig, APrismaticAxisHasAMassUnderOneName) {
  // The plant file's parameters.mass is the free parameter `mass`, reported as axis.mass and
  // written back as such; `inertia` there, `mass` on a revolute axis and counts_per_rev on a
  // prismatic encoder are input errors naming the key.
  const fs::path dir = TempDir("prismatic");
  std::string plant = kAxisPlant;
  plant.replace(plant.find("joint: revolute"), 15, "joint: prismatic");
  plant.replace(plant.find("{inertia: 0.02}"), 15, "{mass: 2.5}");
  std::ofstream(dir / "plant.yaml") << plant << "encoder: {resolution: [1e-6]}\n";
  const std::string path = (dir / "identify.yaml").string();
  std::string text = kConfig;
  text.replace(text.find("{coulomb: [0, 1]"), 16, "{mass: [0.1, 10], coulomb: [0, 1]");
  std::ofstream(path) << text;
  const IdentifyConfig cfg = LoadIdentifyConfig(path).config;
  ASSERT_EQ(cfg.free.size(), 3u);
  EXPECT_EQ(cfg.plant.ParameterName(cfg.free[0].id), "axis.mass");
  EXPECT_EQ(cfg.plant.ParameterUnit(cfg.free[0].id), "kg");
  EXPECT_DOUBLE_EQ(cfg.free[0].initial, 2.5);
  Plant identified = cfg.plant;
  identified.uncertainty = {{cfg.free[0].id, 0.01}};
  const std::string file = PlantFile(identified, "# test\n");
  EXPECT_NE(file.find("axis: {mass: 0.01"), std::string::npos) << file;
  text.replace(text.find("{mass:"), 6, "{inertia:");
  std::ofstream(path) << text;
  std::string msg = test::ErrorOf([&] { LoadIdentifyConfig(path); });
  EXPECT_NE(msg.find("free.axis.inertia: on a prismatic axis this parameter is 'mass'"),
            std::string::npos)
      << msg;
  std::ofstream(dir / "plant.yaml") << plant << "encoder: {counts_per_rev: [4096]}\n";
  msg = test::ErrorOf([&] { LoadPlantFile((dir / "plant.yaml").string()); });
  EXPECT_NE(msg.find("encoder.counts_per_rev: counts_per_rev applies to revolute joints"),
            std::string::npos)
      << msg;
  std::ofstream(dir / "plant.yaml") << kAxisPlant;
  text.replace(text.find("{inertia:"), 9, "{mass:");
  std::ofstream(path) << text;
  msg = test::ErrorOf([&] { LoadIdentifyConfig(path); });
  EXPECT_NE(msg.find("free.axis.mass: mass is the parameter of a prismatic axis"),
            std::string::npos)
      << msg;
}

TEST(IdentifyConfig, ShippedConfigsLoad) {
  for (const char* name : {"rotary_axis_friction.yaml", "quanser_2dsfj_motor_friction.yaml",
                           "rotary_axis_lab_friction.yaml"}) {
    SCOPED_TRACE(name);
    const IdentifySetup setup =
        LoadIdentifyConfig(SourcePath(std::string("configs/identify/") + name));
    EXPECT_FALSE(setup.config.free.empty());
    EXPECT_EQ(setup.estimation.size(), 1u);
    EXPECT_EQ(setup.validation.size(), 1u);
    EXPECT_FALSE(setup.PlantInline());
    EXPECT_EQ(setup.config.label, setup.path);
    EXPECT_EQ(setup.config.plant_label, setup.plant_path);
  }
  // Every entry of every coordinate is read, in file order, with its own bounds.
  const IdentifyConfig q =
      LoadIdentifyConfig(SourcePath("configs/identify/quanser_2dsfj_motor_friction.yaml")).config;
  ASSERT_EQ(q.free.size(), 6u);
  const ParamKind kinds[] = {ParamKind::kCoulomb, ParamKind::kViscous, ParamKind::kOffset};
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_EQ(q.free[j].id.coordinate, j < 3 ? 2 : 3) << j;
    EXPECT_TRUE(q.free[j].id.kind == kinds[j % 3]) << j;
  }
  EXPECT_EQ(q.free[4].upper, 2.0);
  EXPECT_EQ(q.free[5].lower, -0.05);
  const IdentifyConfig a =
      LoadIdentifyConfig(SourcePath("configs/identify/rotary_axis_friction.yaml")).config;
  ASSERT_EQ(a.free.size(), 4u);
  EXPECT_EQ(a.free[0].initial, 0.03);  // {initial, bounds} form
  EXPECT_EQ(a.free[0].lower, 0.001);
  EXPECT_EQ(a.free[3].upper, 0.5);
}

// ---- the plant file ---------------------------------------------------------------------------

TEST(PlantFile, IdentifiedPlantReadsBackWithItsStandardDeviations) {
  const Plant truth = AxisTruth();
  const LogData log = AxisLog(truth, "axis_file", 0.005, 9);
  IdentifySetup setup;
  setup.config = AxisConfig(truth);
  setup.path = setup.config.label;
  setup.plant_path = SourcePath("configs/plants/quanser_2dsfj.yaml");  // only named in a comment
  const IdentifyResult r = Identify(setup.config, {log}, {});
  const fs::path path = TempDir("plant_file") / "identified.yaml";
  WriteFileAtomic(path.string(), IdentifiedPlantFile(setup, r, path.string()));
  const Plant back = LoadPlantFile(path.string());
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    PlantParams<double> p = back.params;
    EXPECT_EQ(ParameterOf(p, r.free[j].id), r.estimate[j]);  // exact: shortest round-trip text
  }
  ASSERT_EQ(back.uncertainty.size(), r.free.size());
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    EXPECT_TRUE(back.uncertainty[j].id == r.free[j].id);
    EXPECT_EQ(back.uncertainty[j].std_dev, r.std_dev[j]);
  }
  EXPECT_EQ(back.actuator.limit[0], truth.actuator.limit[0]);
  EXPECT_EQ(back.encoder.resolution[0], truth.encoder.resolution[0]);
  // The breakaway level (not free) kept its ratio to the identified Coulomb level.
  EXPECT_NEAR(back.params.friction[0].breakaway / back.params.friction[0].coulomb, 0.04 / 0.03,
              1e-12);
}

// ---- friction per direction ------------------------------------------------------------------

// The axis with direction-dependent friction: Coulomb 0.03 / 0.02 N m, breakaway 0.04 / 0.026 N m
// (positive / negative motion), Stribeck 0.1 rad/s, and a viscous coefficient 0.05 N m s/rad in D
// plus 0.02 N m s/rad of friction's own in negative motion (totals 0.05 / 0.07).
Plant AsymmetricAxisTruth() {
  Plant p = AxisTruth();
  DryFriction<double>& f = p.params.friction[0];
  f = {0.03, 0.04, 0.1, 0.0};
  f.asymmetric = true;
  f.negative = f.Side(1);
  f.negative.coulomb = 0.02, f.negative.breakaway = 0.026, f.negative.viscous = 0.02;
  return p;
}

FreeParameter FreeSide(const Plant& plant, ParamKind kind, int dir, double initial, double lower,
                       double upper) {
  FreeParameter f = Free(plant, "axis", kind, initial, lower, upper);
  f.id.direction = dir;
  return f;
}

// A symmetric nominal model, off on every free parameter, with the true breakaway ratios.
IdentifyConfig AsymmetricAxisConfig(const Plant& truth) {
  IdentifyConfig cfg;
  cfg.label = "axis.yaml";
  cfg.plant = truth;
  cfg.plant.params.inertia = 0.03;
  cfg.plant.params.damping(0, 0) = 0.1;
  DryFriction<double>& f = cfg.plant.params.friction[0];
  f.coulomb = 0.01, f.breakaway = 0.01 * 0.04 / 0.03;
  f.negative.coulomb = 0.01, f.negative.breakaway = 0.01 * 0.026 / 0.02, f.negative.viscous = 0.0;
  cfg.free = {Free(cfg.plant, "axis", ParamKind::kInertia, 0.03, 1e-3, 1.0),
              FreeSide(cfg.plant, ParamKind::kViscous, 1, 0.1, 0.0, 2.0),
              FreeSide(cfg.plant, ParamKind::kViscous, -1, 0.1, 0.0, 2.0),
              FreeSide(cfg.plant, ParamKind::kCoulomb, 1, 0.01, 0.0, 1.0),
              FreeSide(cfg.plant, ParamKind::kCoulomb, -1, 0.01, 0.0, 1.0)};
  return cfg;
}

TEST(KnownTruth, BothMethodsRecoverFrictionPerDirection) {
  // Each direction's Coulomb level and total viscous coefficient, and the inertia, within 3 of
  // their standard deviations; the two Coulomb levels told apart (they differ by 10 mN m, many
  // standard deviations) and each within 5 % of its truth.
  const Plant truth = AsymmetricAxisTruth();
  const LogData log = AxisLog(truth, "axis_directions", 0.005, 3, 12.0);
  const double totals[] = {0.05, 0.07};
  for (IdMethod method : {IdMethod::kInverseDynamics, IdMethod::kOutputError}) {
    SCOPED_TRACE(ToString(method));
    IdentifyConfig cfg = AsymmetricAxisConfig(truth);
    cfg.method = method;
    const IdentifyResult r = Identify(cfg, {log}, {});
    const double expected[] = {0.02, totals[0], totals[1], 0.03, 0.02};
    for (std::size_t j = 0; j < r.free.size(); ++j) {
      SCOPED_TRACE(truth.ParameterName(r.free[j].id) + ": truth " + std::to_string(expected[j]) +
                   ", estimate " + std::to_string(r.estimate[j]) + " +- " +
                   std::to_string(r.std_dev[j]));
      EXPECT_GT(r.std_dev[j], 0.0);
      EXPECT_LE(std::abs(r.estimate[j] - expected[j]), 3.0 * r.std_dev[j]);
      if (r.free[j].id.kind == ParamKind::kCoulomb) {
        EXPECT_LE(std::abs(r.estimate[j] - expected[j]), 0.05 * expected[j]);
      }
    }
    EXPECT_GT(r.estimate[3] - r.estimate[4], 5.0 * std::hypot(r.std_dev[3], r.std_dev[4]));
    // The identified plant: per-direction levels, each breakaway at its direction's nominal
    // ratio, D the smaller total and friction's viscous term the excess of the other direction.
    const DryFriction<double>& f = r.plant.params.friction[0];
    ASSERT_TRUE(f.asymmetric);
    EXPECT_EQ(f.coulomb, r.estimate[3]);
    EXPECT_EQ(f.negative.coulomb, r.estimate[4]);
    EXPECT_NEAR(f.breakaway / f.coulomb, 0.04 / 0.03, 1e-12);
    EXPECT_NEAR(f.negative.breakaway / f.negative.coulomb, 0.026 / 0.02, 1e-12);
    const double d = r.plant.params.damping(0, 0);
    EXPECT_DOUBLE_EQ(d, std::min(r.estimate[1], r.estimate[2]));
    EXPECT_DOUBLE_EQ(d + f.viscous, r.estimate[1]);
    EXPECT_DOUBLE_EQ(d + f.negative.viscous, r.estimate[2]);
    EXPECT_EQ(std::min(f.viscous, f.negative.viscous), 0.0);
  }
}

TEST(Identifiability, AnOffsetWithBothCoulombLevelsIsRefusedNamingThem) {
  // Sliding one way at a time, offset + F_c+ and -offset + F_c- are all a log shows: the three
  // are one direction short, and the message names them. (The names are the components of the
  // weakest direction of the SCALED information, each parameter by its initial value: an offset
  // started at 0 has the scale of its bounds, 0.5 N m, and its share of that direction, 2 % of the
  // Coulomb levels', falls below the naming threshold of 5 %; started at 5 mN m it is named.)
  const Plant truth = AsymmetricAxisTruth();
  const LogData log = AxisLog(truth, "axis_directions_offset", 0.005, 3, 8.0);
  IdentifyConfig cfg = AsymmetricAxisConfig(truth);
  cfg.free.push_back(Free(cfg.plant, "axis", ParamKind::kOffset, 0.005, -0.5, 0.5));
  const std::string msg = test::ErrorOf<NumericalError>([&] { Identify(cfg, {log}, {}); });
  EXPECT_NE(msg.find("rank-deficient"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis.coulomb.positive"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis.coulomb.negative"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis.offset"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("axis.inertia"), std::string::npos) << msg;
}

TEST(PlantFile, PerDirectionEstimatesReadBackWithTheirStandardDeviations) {
  const Plant truth = AsymmetricAxisTruth();
  const LogData log = AxisLog(truth, "axis_directions_file", 0.005, 3, 8.0);
  IdentifySetup setup;
  setup.config = AsymmetricAxisConfig(truth);
  setup.path = setup.config.label;
  setup.plant_path = SourcePath("configs/plants/rotary_axis.yaml");  // only named in a comment
  const IdentifyResult r = Identify(setup.config, {log}, {});
  const fs::path path = TempDir("plant_file_directions") / "identified.yaml";
  WriteFileAtomic(path.string(), IdentifiedPlantFile(setup, r, path.string()));
  const Plant back = LoadPlantFile(path.string());
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    SCOPED_TRACE(back.ParameterName(r.free[j].id));
    EXPECT_DOUBLE_EQ(ParameterValue(back.params, r.free[j].id), r.estimate[j]);
  }
  ASSERT_EQ(back.uncertainty.size(), r.free.size());
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    bool found = false;
    for (const ParameterUncertainty& u : back.uncertainty) {
      if (u.id == r.free[j].id) {
        found = true;
        EXPECT_EQ(u.std_dev, r.std_dev[j]);
      }
    }
    EXPECT_TRUE(found) << back.ParameterName(r.free[j].id);
  }
}

TEST(IdentifyConfig, LevelsPerDirectionAreReadAndTheirRulesFire) {
  const fs::path dir = TempDir("config_directions");
  const std::string plant = SourcePath("configs/plants/rotary_axis.yaml");
  const auto config = [&](const std::string& free) {
    const fs::path path = dir / "identify.yaml";
    std::ofstream(path) << "plant: " << plant << "\nmethod: inverse_dynamics\nfree:\n  axis:\n"
                        << free
                        << "estimation:\n  - {file: log.csv, time: t, positions: {axis: q}, "
                           "inputs: {axis: u}}\n";
    return path.string();
  };
  const IdentifySetup ok = LoadIdentifyConfig(
      config("    coulomb: {positive: {initial: 0.02, bounds: [0, 1]}, negative: [0, 1]}\n"
             "    viscous: {positive: [0, 2], negative: [0, 2]}\n"));
  ASSERT_EQ(ok.config.free.size(), 4u);
  EXPECT_EQ(ok.config.free[0].id.direction, 1);
  EXPECT_EQ(ok.config.free[0].initial, 0.02);
  EXPECT_EQ(ok.config.free[1].id.direction, -1);
  EXPECT_EQ(ok.config.free[1].initial, 0.03);  // the plant's (symmetric) level
  EXPECT_EQ(ok.config.free[2].initial, 0.05);  // D's, the plant has no viscous friction term
  EXPECT_EQ(ok.config.plant.ParameterName(ok.config.free[3].id), "axis.viscous.negative");
  const std::pair<const char*, const char*> bad[] = {
      {"    coulomb: {positive: [0, 1]}\n", "negative"},
      {"    offset: {positive: [0, 1], negative: [0, 1]}\n", "no value per direction"},
      {"    coulomb: {positive: [0, 1], negative: [0, 1], both: [0, 1]}\n", "both"},
      {"    coulomb: {positive: [0, 1], negative: [-1, 1]}\n", "lower bound"},
  };
  for (const auto& [free, fragment] : bad) {
    SCOPED_TRACE(free);
    const std::string msg = test::ErrorOf<InputError>([&] { LoadIdentifyConfig(config(free)); });
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    EXPECT_NE(msg.find("identify.yaml"), std::string::npos) << msg;
  }
}

// ---- chain plants: the shipped Pelican with a payload -----------------------------------------

struct PelicanCase {
  Plant truth;
  IdentifySetup setup;
  std::vector<LogData> logs;
};

// A shipped example: the log of configs/identify/<robot>_excitation.yaml (simulated here,
// quantised as `pbtune simulate` writes it), the config <robot>_friction.yaml.
PelicanCase MakeChainCase(const std::string& robot, const std::string& dir_name) {
  const SimulateConfig sim =
      LoadSimulateConfig(SourcePath("configs/identify/" + robot + "_excitation.yaml"));
  PelicanCase c;
  c.truth = sim.plant;
  const SimResult run = Simulate(sim.plant, sim.controller, sim.scenarios.front(), sim.options);
  EXPECT_TRUE(run.summary.usable());
  c.setup = LoadIdentifyConfig(SourcePath("configs/identify/" + robot + "_friction.yaml"));
  const fs::path dir = TempDir(dir_name);
  const LogSpec spec =
      WriteRigLog(sim.plant, run.trajectory, (dir / "excite.csv").string(), 0.0, 1);
  c.logs.push_back(ReadLog(spec, c.setup.config.plant));
  return c;
}

PelicanCase MakePelicanCase(const std::string& dir_name) {
  return MakeChainCase("pelican", dir_name);
}

TEST(KnownTruth, InverseDynamicsRecoversThePumasWristFrictionPerDirection) {
  // The shipped PUMA 560 (Coulomb per direction 0.8516 / 1.285, 0.6660 / 1.043, 0.3037 / 0.8052
  // N m and viscous 0.4116, 0.4273, 0.2158 N m s/rad on joints 4-6; joint 2's motor 13.58 / 7.655
  // N m and 9.497 + 15 N m s/rad): every estimate within 3 of its standard deviations of the
  // plant the log was made with, each Coulomb level within 5 %.
  PelicanCase c = MakeChainCase("puma560", "puma560");
  const IdentifyResult r = Identify(c.setup.config, c.logs, {});
  ASSERT_EQ(r.free.size(), 12u);
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    const ParameterId& id = r.free[j].id;
    const double truth = ParameterValue(c.truth.params, id);
    SCOPED_TRACE(c.truth.ParameterName(id) + ": truth " + std::to_string(truth) + ", estimate " +
                 std::to_string(r.estimate[j]) + " +- " + std::to_string(r.std_dev[j]));
    EXPECT_NE(r.free[j].initial, truth);
    EXPECT_GT(r.std_dev[j], 0.0);
    EXPECT_LE(std::abs(r.estimate[j] - truth), 3.0 * r.std_dev[j]);
    if (id.kind == ParamKind::kCoulomb) EXPECT_LE(std::abs(r.estimate[j] - truth), 0.05 * truth);
  }
}

TEST(KnownTruth, InverseDynamicsRecoversThePelicansFrictionPerDirectionAndPayload) {
  // The shipped plant (1.5 kg payload; Coulomb 7.2 / 5.6 and 1.3 / 1.75 N m, total viscous
  // 2.3 / 1.95 and 0.175 / 0.21 N m s/rad) within 3 standard deviations of every estimate, the
  // payload within 5 % and the Coulomb levels within 3 %, from a start off on every parameter.
  PelicanCase c = MakePelicanCase("pelican");
  const IdentifyConfig& cfg = c.setup.config;
  const IdentifyResult r = Identify(cfg, c.logs, {});
  ASSERT_EQ(r.free.size(), 9u);
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    const ParameterId& id = r.free[j].id;
    const double truth = ParameterValue(c.truth.params, id);
    SCOPED_TRACE(c.truth.ParameterName(id) + ": truth " + std::to_string(truth) + ", estimate " +
                 std::to_string(r.estimate[j]) + " +- " + std::to_string(r.std_dev[j]));
    EXPECT_NE(r.free[j].initial, truth);
    EXPECT_GT(r.std_dev[j], 0.0);
    EXPECT_LE(std::abs(r.estimate[j] - truth), 3.0 * r.std_dev[j]);
    if (id.kind == ParamKind::kCoulomb) EXPECT_LE(std::abs(r.estimate[j] - truth), 0.03 * truth);
    if (id.kind == ParamKind::kPayloadMass) {
      EXPECT_EQ(truth, 1.5);
      EXPECT_LE(std::abs(r.estimate[j] - truth), 0.05 * truth);
    }
  }
  // The tip body holds the estimated payload: the URDF's elbow link plus the point mass.
  const ChainBody<double>& tip = r.plant.params.chain.chain.bodies.back();
  EXPECT_NEAR(tip.mass, 2.0458 + r.plant.params.chain.payload_mass, 1e-12);
  // The identified overlay loads as the identified plant: same dynamics, friction and damping.
  const fs::path out = TempDir("pelican_overlay") / "pelican_identified.yaml";
  const std::string text = IdentifiedPlantFile(c.setup, r, out.string());
  EXPECT_NE(text.find("urdf: "), std::string::npos);
  EXPECT_EQ(text.find("<robot"), std::string::npos);  // the URDF is named, not copied
  WriteFileAtomic(out.string(), text);
  const Plant back = LoadPlantFile(out.string());
  ASSERT_EQ(back.params.family, PlantFamily::kChain);
  EXPECT_EQ(back.coordinates, c.truth.coordinates);
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    SCOPED_TRACE(back.ParameterName(r.free[j].id));
    EXPECT_NEAR(ParameterValue(back.params, r.free[j].id), r.estimate[j],
                1e-12 * std::abs(r.estimate[j]));
  }
  const Vec q = (Vec(2) << 0.4, -0.7).finished(), v = (Vec(2) << 0.3, -1.1).finished();
  const Vec a = (Vec(2) << 2.0, 0.5).finished();
  const Vec tau_back = InverseDynamics(back.params, q, v, a);
  const Vec tau_fit = InverseDynamics(r.plant.params, q, v, a);
  EXPECT_LE((tau_back - tau_fit).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LE((back.params.damping - r.plant.params.damping).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(back.actuator.limit, c.truth.actuator.limit);
  EXPECT_EQ(back.encoder.resolution, c.truth.encoder.resolution);
}

TEST(Identifiability, AMotorThatDoesNotSlideBothWaysIsRefusedNamingIt) {
  // The PUMA example's log holds the motors of joints 1-3; joint 1's never slides positively.
  PelicanCase c = MakeChainCase("puma560", "puma560_motor1");
  IdentifyConfig cfg = c.setup.config;
  for (const int dir : {1, -1}) {
    FreeParameter f;
    f.id = {3, ParamKind::kCoulomb, dir};  // joint1_motor
    f.initial = 10.0, f.lower = 0.0, f.upper = 100.0;
    cfg.free.push_back(f);
  }
  const std::string msg = test::ErrorOf<NumericalError>([&] { Identify(cfg, c.logs, {}); });
  EXPECT_NE(msg.find("rank-deficient"), std::string::npos) << msg;
  EXPECT_NE(msg.find("joint1_motor.coulomb.positive"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("joint4"), std::string::npos) << msg;
}

TEST(Identifiability, APayloadCentreAlongTheJointAxesIsRefusedNamingIt) {
  // Both Pelican joints turn about y: a point mass moved along y changes neither M nor gravity's
  // torque, so no log determines payload_com_y.
  PelicanCase c = MakePelicanCase("pelican_com");
  IdentifyConfig cfg = c.setup.config;
  FreeParameter com;
  com.id = {1, ParamKind::kPayloadComY};
  com.initial = 0.01, com.lower = -0.5, com.upper = 0.5;
  cfg.free.push_back(com);
  const std::string msg = test::ErrorOf<NumericalError>([&] { Identify(cfg, c.logs, {}); });
  EXPECT_NE(msg.find("rank-deficient"), std::string::npos) << msg;
  EXPECT_NE(msg.find("elbow.payload_com_y"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("payload_mass"), std::string::npos) << msg;
}

TEST(IdentifyConfig, AChainsParametersAreNamedOnTheirCoordinates) {
  const fs::path dir = TempDir("config_chain");
  const auto config = [&](const std::string& plant, const std::string& free) {
    const fs::path path = dir / "identify.yaml";
    std::ofstream(path) << "plant: " << SourcePath(plant) << "\nmethod: inverse_dynamics\nfree:\n"
                        << free
                        << "estimation:\n  - {file: log.csv, time: t, positions: {}, inputs: {}}\n";
    return path.string();
  };
  const std::pair<const char*, const char*> bad[] = {
      {"  shoulder:\n    payload_mass: [0.1, 5]\n", "payload on the last joint"},
      {"  elbow:\n    spring_stiffness: [1, 5]\n", "spring_stiffness"},
      {"  elbow:\n    payload_mass: [-1, 5]\n", "must be positive"},
  };
  for (const auto& [free, fragment] : bad) {
    SCOPED_TRACE(free);
    const std::string msg = test::ErrorOf<InputError>(
        [&] { LoadIdentifyConfig(config("configs/identify/pelican_payload.yaml", free)); });
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    EXPECT_NE(msg.find("identify.yaml:"), std::string::npos) << msg;
  }
}

TEST(PlantFile, EveryFieldOfTheShippedPlantsRoundTrips) {
  // Diagonal damping (written as a list) and coupled damping (a matrix) on the 2DSFJ, and the axis.
  for (const auto& [name, coupled] : {std::pair{"quanser_2dsfj.yaml", false},
                                      {"quanser_2dsfj.yaml", true},
                                      {"rotary_axis.yaml", false}}) {
    SCOPED_TRACE(std::string(name) + (coupled ? " coupled" : ""));
    Plant plant = LoadPlantFile(SourcePath(std::string("configs/plants/") + name));
    plant.params.damping(0, 0) = 0.123456789012345;  // digits beyond any shipped value
    if (coupled) plant.params.damping(1, 2) = plant.params.damping(2, 1) = 0.01;
    const fs::path path = TempDir("plant_round_trip") / name;
    WriteFileAtomic(path.string(), PlantFile(plant, "# test\n"));
    const Plant back = LoadPlantFile(path.string());
    EXPECT_EQ(back.name, plant.name);
    EXPECT_EQ(back.coordinates, plant.coordinates);
    EXPECT_EQ(back.params.damping, plant.params.damping);
    EXPECT_EQ(back.params.a1, plant.params.a1);
    EXPECT_EQ(back.params.b, plant.params.b);
    EXPECT_EQ(back.params.inertia, plant.params.inertia);
    EXPECT_EQ(back.params.motor_inertia, plant.params.motor_inertia);
    EXPECT_EQ(back.params.spring, plant.params.spring);
    for (int i = 0; i < plant.n(); ++i) {
      EXPECT_EQ(back.params.friction[i].coulomb, plant.params.friction[i].coulomb);
      EXPECT_EQ(back.params.friction[i].breakaway, plant.params.friction[i].breakaway);
      EXPECT_EQ(back.params.friction[i].stribeck_velocity,
                plant.params.friction[i].stribeck_velocity);
      EXPECT_EQ(back.params.friction[i].offset, plant.params.friction[i].offset);
    }
    EXPECT_EQ(back.actuator.limit, plant.actuator.limit);
    EXPECT_EQ(back.encoder.resolution, plant.encoder.resolution);
  }
}

}  // namespace
}  // namespace pbtune
