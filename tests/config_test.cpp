// Loading of YAML files: every validation rule fires, and its one-line message names the file,
// the line and column, the key path and what was expected. Shipped configs all load.
// A rule about a whole mapping points at the mapping's first key (yaml-cpp's mark for it).
#include "pbtune/io/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "pbtune/model/equilibrium.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;

const char* kPlant = R"(name: test plant
family: quanser_2dsfj
parameters:
  a1: 0.068
  a2: 0.013
  b: 0.018
  motor_inertia: [0.042, 0.0070]
  spring_stiffness: [9.4, 4.2]
damping: [0.38, 0.30, 0.30, 0.14]
friction:
  motor1: {coulomb: 0.004, breakaway: 0.005, stribeck_velocity: 0.05}
actuator:
  limit: [1.0, 1.0]
encoder:
  counts_per_rev: [4096, 4096, 4096, 4096]
)";

const char* kSimulate = R"(plant: plant.yaml
controller:
  type: lag
  K: [0.4, 0.6]
  T: [0.4, 0.2]
  alpha: [1.7, 1.01]
simulation:
  mode: sampled
  sample_rate: 1000
  quantisation: true
metrics:
  final_window: 1.0
scenarios:
  step:
    type: step
    target: [1.0, -1.0]
    duration: 10.0
  clamp:
    type: clamp
    target: [1.0, -1.0]
    release_time: 2.0
    duration: 10.0
)";

struct Case {
  std::string what;  // the rule
  std::string from;  // text replaced in the base file ("" = append `to`)
  std::string to;
  std::string key;      // expected key path in the message
  std::string message;  // expected fragment
  std::string marker;   // text on the line the message must point at ("" = no line check)
};

std::string Replace(std::string text, const Case& c) {
  if (c.from.empty()) return text + c.to;
  const auto at = text.find(c.from);
  EXPECT_NE(at, std::string::npos) << c.what << ": base text lacks '" << c.from << "'";
  if (at != std::string::npos) text.replace(at, c.from.size(), c.to);
  return text;
}

int LineOf(const std::string& text, const std::string& marker) {
  const auto at = text.find(marker);
  if (at == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

class ConfigFiles : public test::TempFolderTest {
 protected:
  // Loads the modified file, expects an InputError that points at the right place.
  void Expect(const Case& c, bool simulate) {
    SCOPED_TRACE(c.what);
    if (simulate) Write("plant.yaml", kPlant);
    const std::string text = Replace(simulate ? kSimulate : kPlant, c);
    const std::string path = Write(simulate ? "sim.yaml" : "plant.yaml", text);
    const std::string msg = test::ErrorOf([&] {
      if (simulate) {
        LoadSimulateConfig(path);
      } else {
        LoadPlantFile(path);
      }
    });
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    const std::regex where("^" + path + ":([0-9]+):([0-9]+): " +
                           std::regex_replace(c.key, std::regex(R"([\[\]\.\(\)])"), R"(\$&)") +
                           ": ");
    std::smatch match;
    EXPECT_TRUE(std::regex_search(msg, match, where)) << msg;
    EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
    if (!c.marker.empty() && match.size() > 1) {
      EXPECT_EQ(std::stoi(match[1]), LineOf(text, c.marker)) << msg;
    }
  }
};

TEST_F(ConfigFiles, PlantRulesFireWithFileKeyAndLine) {
  const std::vector<Case> cases = {
      {"unknown family", "family: quanser_2dsfj", "family: quanser_3dsfj", "family",
       "unknown plant family 'quanser_3dsfj' (expected quanser_2dsfj or single_axis)", "family:"},
      {"chain family", "family: quanser_2dsfj", "family: chain", "family",
       "a chain plant is a URDF and its overlay: give the overlay's path", "family:"},
      {"unknown key", "", "colour: red\n", "colour", "unknown key 'colour'", "colour"},
      {"not a number", "  a1: 0.068", "  a1: heavy", "parameters.a1",
       "expected a number, got 'heavy'", "a1:"},
      {"missing parameter", "  a2: 0.013\n", "", "parameters", "missing key 'a2' (kg m^2)", "a1:"},
      {"negative inertia", "[0.042, 0.0070]", "[0.042, -0.0070]", "parameters.motor_inertia[1]",
       "motor inertia I_2 is -0.007; it must be positive", "motor_inertia"},
      {"indefinite link inertia", "b: 0.018", "b: 0.05", "parameters.b",
       "b is 0.05; the link inertia matrix needs a1 a2 > b^2", "b: 0.05"},
      {"damping length", "damping: [0.38, 0.30, 0.30, 0.14]", "damping: [0.38, 0.30, 0.30]",
       "damping", "expected a list of 4 numbers", "damping"},
      {"negative damping", "0.30, 0.14]", "0.30, -0.14]", "damping[3]",
       "damping of motor2 is -0.14; it must be >= 0", "damping"},
      {"unknown friction coordinate", "  motor1: {", "  motor3: {", "friction.motor3",
       "unknown coordinate 'motor3' (coordinates: link1, link2, motor1, motor2)", "motor3"},
      {"unknown friction key", "stribeck_velocity: 0.05}", "static: 0.05}",
       "friction.motor1.static", "unknown key 'static'", "motor1"},
      {"negative breakaway", "breakaway: 0.005", "breakaway: -0.003", "friction.motor1.breakaway",
       "breakaway level of motor1 is -0.003; it must be >= 0", "motor1"},
      {"negative breakaway of negative motion", "breakaway: 0.005",
       "breakaway: {positive: 0.005, negative: -0.002}", "friction.motor1.breakaway",
       "breakaway level of motor1 (negative motion) is -0.002; it must be >= 0", "motor1"},
      {"direction key misspelt", "breakaway: 0.005", "breakaway: {positive: 0.005, negativ: 0.004}",
       "friction.motor1.breakaway.negativ", "unknown key 'negativ'", "motor1"},
      {"zero Stribeck exponent", "stribeck_velocity: 0.05",
       "stribeck_velocity: 0.05, stribeck_exponent: 0", "friction.motor1.stribeck_exponent",
       "Stribeck exponent of motor1 is 0; it must be > 0", "motor1"},
      {"negative friction viscous", "stribeck_velocity: 0.05",
       "stribeck_velocity: 0.05, viscous: {positive: 0.1, negative: -1}", "friction.motor1.viscous",
       "viscous friction of motor1 (negative motion) is -1; it must be >= 0", "motor1"},
      {"negative Coulomb", "coulomb: 0.004, breakaway: 0.005", "coulomb: -0.001, breakaway: 0.005",
       "friction.motor1.coulomb", "Coulomb level of motor1 is -0.001", "motor1"},
      {"negative Stribeck velocity", "stribeck_velocity: 0.05", "stribeck_velocity: -1",
       "friction.motor1.stribeck_velocity", "Stribeck velocity of motor1 is -1", "motor1"},
      {"zero limit", "limit: [1.0, 1.0]", "limit: [1.0, 0.0]", "actuator.limit[1]",
       "actuator limit of motor2 is 0; it must be positive", "limit:"},
      {"amps without force per amp", "limit: [1.0, 1.0]", "limit: [1.0, 1.0]\n  unit: A",
       "actuator", "unit A needs force_per_amp", "limit:"},
      {"unknown actuator unit", "limit: [1.0, 1.0]", "limit: [1.0, 1.0]\n  unit: volts",
       "actuator.unit", "expected 'N m' or 'A', got 'volts'", "unit:"},
      {"zero force per amp", "limit: [1.0, 1.0]", "limit: [1.0, 1.0]\n  force_per_amp: [0, 1]",
       "actuator.force_per_amp[0]", "force per amp of motor1 is 0", "force_per_amp"},
      {"encoder given twice", "counts_per_rev: [4096, 4096, 4096, 4096]",
       "counts_per_rev: [4096, 4096, 4096, 4096]\n  resolution: [0, 0, 0, 0]", "encoder",
       "give exactly one of counts_per_rev or resolution", "counts_per_rev"},
      {"negative counts", "[4096, 4096, 4096, 4096]", "[-4096, 4096, 4096, 4096]",
       "encoder.counts_per_rev[0]", "counts_per_rev must be >= 0", "counts_per_rev"},
      {"coordinate names", "", "coordinates: [a, b]\n", "coordinates", "expected a list of 4 names",
       "coordinates"},
      {"single axis joint", "family: quanser_2dsfj", "family: single_axis\njoint: screw", "joint",
       "expected revolute or prismatic, got 'screw'", "joint:"},
      {"negative standard deviation", "", "standard_deviation:\n  motor1: {coulomb: -0.001}\n",
       "standard_deviation.motor1.coulomb", "a standard deviation must be >= 0", "coulomb: -0.001"},
      {"standard deviation of an unknown parameter", "",
       "standard_deviation:\n  motor1: {grip: 0.1}\n", "standard_deviation.motor1.grip",
       "unknown parameter 'grip' (expected coulomb, breakaway, stribeck_velocity, offset, viscous, "
       "inertia, spring_stiffness, spring_damping, payload_mass, payload_com_x, payload_com_y, "
       "payload_com_z, link_mass, link_com_x, link_com_y, link_com_z, link_ixx, link_ixy, "
       "link_ixz, "
       "link_iyy, link_iyz or link_izz)",
       "grip"},
      {"inertia of a link", "", "standard_deviation:\n  link1: {inertia: 0.1}\n",
       "standard_deviation.link1.inertia",
       "inertia is not a parameter of link1 in this plant family", "inertia: 0.1"},
      {"standard deviation of an unknown coordinate", "",
       "standard_deviation:\n  elbow: {coulomb: 0.1}\n", "standard_deviation.elbow",
       "unknown coordinate 'elbow'", "elbow"},
  };
  for (const Case& c : cases) Expect(c, false);
}

TEST_F(ConfigFiles, SimulateRulesFireWithFileKeyAndLine) {
  const std::string shape = "  K: [0.4, 0.6]\n  T: [0.4, 0.2]\n  alpha: [1.7, 1.01]\n";
  const std::vector<Case> cases = {
      {"alpha <= 1", "alpha: [1.7, 1.01]", "alpha: [1.7, 0.9]", "controller.alpha[1]",
       "alpha of joint 2 is 0.9; a lag compensator needs alpha > 1", "alpha:"},
      {"negative K", "K: [0.4, 0.6]", "K: [0.4, -0.6]", "controller.K[1]",
       "K of joint 2 is -0.6; it must be positive", "K:"},
      {"zero T", "T: [0.4, 0.2]", "T: [0, 0.2]", "controller.T[0]", "T of joint 1 is 0", "T:"},
      {"unknown type", "type: lag", "type: lead", "controller.type",
       "unknown controller type 'lead' (expected lag, saturated_lag or pid)", "type: lead"},
      {"both gain forms", "alpha: [1.7, 1.01]", "alpha: [1.7, 1.01]\n  K_P: [1, 1]", "controller",
       "give the gains as (K, T, alpha) or as (K_P, K_I, R_c), not both", "type: lag"},
      {"K_I >= K_P", shape, "  K_P: [0.4, 0.6]\n  K_I: [0.5, 0.1]\n  R_c: [1, 1]\n",
       "controller.K_I[0]", "K_I of joint 1 is 0.5; a lag compensator needs K_P > K_I", "K_I:"},
      {"saturated law needs alpha_1", "type: lag", "type: saturated_lag", "controller",
       "missing key 'alpha_1' (dimensionless)", "type: saturated"},
      {"negative beta_2", "type: lag\n" + shape,
       "type: saturated_lag\n" + shape +
           "  alpha_1: [1, 1]\n  alpha_2: [1, 1]\n  beta_1: [1, 1]\n  beta_2: [-1, 1]\n",
       "controller.beta_2[0]", "beta_2 of joint 1 is -1; it must be positive", "beta_2"},
      {"negative PID gain", "type: lag\n" + shape,
       "type: pid\n  G_P: [1, 1]\n  G_D: [-1, 1]\n  G_I: [1, 1]\n", "controller.G_D[0]",
       "G_D of joint 1 is -1; it must be >= 0", "G_D"},
      {"unknown anti-windup", "type: lag\n" + shape,
       "type: pid\n  G_P: [1, 1]\n  G_D: [1, 1]\n  G_I: [1, 1]\n  anti_windup: sometimes\n",
       "controller.anti_windup", "expected none, clamping or back_calculation", "anti_windup"},
      {"unknown mode", "mode: sampled", "mode: hybrid", "simulation.mode",
       "expected sampled or continuous, got 'hybrid'", "mode:"},
      {"negative sample rate", "sample_rate: 1000", "sample_rate: -5", "simulation.sample_rate",
       "sample_rate must be positive (Hz)", "sample_rate"},
      {"zero substeps", "sample_rate: 1000", "sample_rate: 1000\n  substeps: 0",
       "simulation.substeps", "substeps must be >= 1", "substeps"},
      {"step too large", "sample_rate: 1000", "sample_rate: 1000\n  step: 0.5", "simulation.step",
       "step must be in (0, 0.1] s", "step: 0.5"},
      {"not a boolean", "quantisation: true", "quantisation: maybe", "simulation.quantisation",
       "expected true or false, got 'maybe'", "quantisation"},
      {"unknown scenario type", "    type: step", "    type: ramp", "scenarios.step.type",
       "unknown scenario type 'ramp' (expected step, clamp, force_step or set_points)",
       "type: ramp"},
      {"target length", "target: [1.0, -1.0]\n    duration: 10.0\n  clamp",
       "target: [1.0]\n    duration: 10.0\n  clamp", "scenarios.step.target",
       "expected a list of 2 numbers (rad), got 1", "target: [1.0]"},
      {"initial state length", "    type: step\n", "    type: step\n    initial_q: [0, 0]\n",
       "scenarios.step.initial_q", "expected a list of 4 numbers (rad), got 2", "initial_q"},
      {"release after the end", "release_time: 2.0", "release_time: 12.0",
       "scenarios.clamp.release_time", "release_time must lie inside (0, duration) s",
       "release_time"},
      {"negative duration", "duration: 10.0\n  clamp", "duration: -1\n  clamp",
       "scenarios.step.duration", "duration must be positive (s)", "duration: -1"},
      {"window longer than the run", "final_window: 1.0", "final_window: 20.0", "scenarios.step",
       "duration is shorter than metrics.final_window", "type: step"},
      {"settling band", "final_window: 1.0", "final_window: 1.0\n  settling_band: 2",
       "metrics.settling_band", "settling_band must lie in (0, 1)", "settling_band"},
      {"unknown force coordinate", "",
       "  push:\n    type: force_step\n    target: [0, 0]\n    coordinate: elbow\n    force: 0.1\n",
       "scenarios.push.coordinate", "unknown coordinate 'elbow'", "elbow"},
      {"set points out of order", "",
       "  excite:\n    type: set_points\n    set_points: [{time: 0, target: [0, 0]}, {time: 0, "
       "target: [1, 1]}]\n",
       "scenarios.excite.set_points[1]", "set point times must start at 0 s, increase strictly",
       "time: 0"},
      {"set point target length", "",
       "  excite:\n    type: set_points\n    set_points: [{time: 0, target: [0]}]\n",
       "scenarios.excite.set_points[0].target", "expected a list of 2 numbers (rad), got 1",
       "target: [0]"},
      {"missing controller", "controller:\n  type: lag\n" + shape, "", "(top level)",
       "missing key 'controller'", ""},
      {"unknown top-level key", "", "colour: red\n", "colour", "unknown key 'colour'", "colour"},
      {"limit override length", "plant: plant.yaml",
       "plant: {file: plant.yaml, actuator_limit: [0.5]}", "plant.actuator_limit",
       "expected a list of 2 numbers (N m), got 1", "plant:"},
      {"limit override not positive", "plant: plant.yaml",
       "plant: {file: plant.yaml, actuator_limit: [0.5, 0]}", "plant.actuator_limit[1]",
       "actuator limit of motor2 is 0; it must be positive", "plant:"},
  };
  for (const Case& c : cases) Expect(c, true);
}

TEST_F(ConfigFiles, UnreadableAndMalformedFiles) {
  const std::string missing = (dir_ / "nope.yaml").string();
  EXPECT_EQ(test::ErrorOf([&] { LoadPlantFile(missing); }), missing + ": cannot open file");
  const std::string bad = Write("bad.yaml", "family: quanser_2dsfj\ndamping: [0.38, 0.30\n");
  const std::string msg = test::ErrorOf([&] { LoadPlantFile(bad); });
  EXPECT_EQ(msg.rfind(bad + ":", 0), 0u) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
  Write("plant.yaml", kPlant);
  const std::string sim = Write(
      "sim.yaml", Replace(kSimulate, {"", "plant: plant.yaml", "plant: gone.yaml", "", "", ""}));
  EXPECT_NE(test::ErrorOf([&] { LoadSimulateConfig(sim); }).find("gone.yaml: cannot open file"),
            std::string::npos);
  const SimulateConfig cfg = LoadSimulateConfig(Write("ok.yaml", kSimulate));
  EXPECT_EQ(test::ErrorOf([&] { cfg.FindScenario("walk"); }),
            cfg.path + ": no scenario named 'walk' (scenarios: step, clamp)");
}

TEST_F(ConfigFiles, AmpsAreConvertedAtTheBoundary) {
  // Limits and gains stated in A become N m through force_per_amp; R_c scales inversely so
  // that (K, T, alpha) are unchanged.
  Write("plant.yaml", Replace(kPlant, {"", "limit: [1.0, 1.0]",
                                       "limit: [2.0, 1.0]\n  unit: A\n  force_per_amp: [0.5, 0.25]",
                                       "", "", ""}));
  const SimulateConfig cfg = LoadSimulateConfig(Write(
      "sim.yaml", Replace(kSimulate, {"", "type: lag", "type: lag\n  units: A", "", "", ""})));
  EXPECT_DOUBLE_EQ(cfg.plant.actuator.limit[0], 1.0);
  EXPECT_DOUBLE_EQ(cfg.plant.actuator.limit[1], 0.25);
  EXPECT_DOUBLE_EQ(cfg.controller.lag.K_P[0], 0.2);
  EXPECT_DOUBLE_EQ(cfg.controller.lag.K_P[1], 0.15);
  const LagShape s = ShapeFromGains(cfg.controller.lag);
  EXPECT_NEAR(s.T[0], 0.4, 1e-12);
  EXPECT_NEAR(s.alpha[1], 1.01, 1e-12);
}

TEST(ShippedConfigs, AllLoadAndDescribeTheRig) {
  for (const auto& entry : fs::directory_iterator(test::SourcePath("configs/paper"))) {
    SCOPED_TRACE(entry.path().string());
    const SimulateConfig cfg = LoadSimulateConfig(entry.path().string());
    EXPECT_EQ(cfg.plant.n(), 4);
    EXPECT_FALSE(cfg.scenarios.empty());
    const bool ideal = entry.path().string().find("_ideal") != std::string::npos;
    EXPECT_EQ(cfg.plant.HasFriction(), !ideal);
    EXPECT_EQ(cfg.options.mode, ideal ? SimMode::kContinuous : SimMode::kSampled);
    if (entry.path().filename().string().rfind("exp2", 0) == 0) {
      EXPECT_DOUBLE_EQ(cfg.plant.actuator.limit[0], 0.5);
      EXPECT_DOUBLE_EQ(cfg.plant.actuator.limit[1], 0.35);
      EXPECT_NO_THROW(cfg.FindScenario("step"));
      EXPECT_NEAR(cfg.FindScenario("clamp").release_time, 2.0, 0);
    }
  }
  const Plant p = LoadPlantFile(test::SourcePath("configs/plants/quanser_2dsfj.yaml"));
  EXPECT_DOUBLE_EQ(p.params.a1, 0.068);
  EXPECT_DOUBLE_EQ(p.params.damping(3, 3), 0.14);
  EXPECT_NEAR(p.encoder.resolution[0], 2 * M_PI / 4096, 1e-15);
}

// Scenarios in link space: target_links gives the links' q_l* (one per joint); q_a* is the actuated
// part of EquilibriumFromLinks, theta* = q_l* + K^-1 g(q_l*) on a flexible joint.
TEST_F(ConfigFiles, LinkSpaceTargetsBecomeTheMotorsThatHoldTheLinks) {
  const std::string robot = test::SourcePath("configs/robots/puma560.yaml");
  const std::string links = "[0.5, -0.5, 0.5, 0.5, 0.5, 0.5]";
  const std::string base =
      "plant: " + robot +
      "\ncontroller:\n  type: saturated_lag\n  K: [300, 500, 200, 40, 40, 40]\n"
      "  T: [0.1, 0.1, 0.1, 0.03, 0.03, 0.03]\n  alpha: [1.1, 1.1, 1.1, 1.1, "
      "1.1, 1.1]\n  alpha_1: [1, 1, 1, 1, 1, 1]\n  alpha_2: [1, 1, 1, 1, 1, 1]\n"
      "  beta_1: [1, 1, 1, 1, 1, 1]\n  beta_2: [1, 1, 1, 1, 1, 1]\n"
      "  gravity_compensation: true\nscenarios:\n";
  const SimulateConfig cfg = LoadSimulateConfig(
      Write("sim.yaml", base + "  reach: {type: step, target_links: " + links +
                            ", duration: 1.0}\n  tour:\n    type: set_points\n    set_points:\n"
                            "      - {time: 0, target_links: [0, -1.0, 0.8, 0, 0, 0]}\n"
                            "      - {time: 0.5, target: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}\n"
                            "    duration: 1.0\n"));
  const Plant& plant = cfg.plant;
  Vec q_link(6);
  q_link << 0.5, -0.5, 0.5, 0.5, 0.5, 0.5;
  const Vec q_star = EquilibriumFromLinks(plant, q_link);
  const Scenario& reach = cfg.FindScenario("reach");
  EXPECT_EQ(reach.target, Vec(q_star.tail(6)));  // bit for bit: the same function
  // The physics: each flexible joint's spring holds its link's gravity torque, u* = g(q_l*) =
  // K (theta* - q_l*); the rigid wrist's target is its link's.
  const Vec u_star = StaticInput(plant, q_star);
  const double K[3] = {2.0e4, 2.0e4, 1.0e4};  // N m/rad, configs/robots/puma560.yaml
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(K[j] * (reach.target[j] - q_link[j]), u_star[j], 1e-9 * (1 + std::abs(u_star[j])));
  }
  EXPECT_GT(std::abs(reach.target[1] - q_link[1]), 1e-3);  // joint 2 carries the upper arm
  for (int j = 3; j < 6; ++j) EXPECT_EQ(reach.target[j], q_link[j]);
  // And back: the links that hold these motors are q_l* (the simulator's and metrics' q*).
  const Vec back = plant.Equilibrium(reach.target);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(back[j], q_link[j], 1e-12);
  // A set point may be in link space too, each point on its own.
  const Scenario& tour = cfg.FindScenario("tour");
  ASSERT_EQ(tour.set_points.size(), 2u);
  Vec first(6);
  first << 0, -1.0, 0.8, 0, 0, 0;
  EXPECT_EQ(tour.set_points[0].second, Vec(EquilibriumFromLinks(plant, first).tail(6)));
  EXPECT_EQ(tour.set_points[1].second[2], 0.3);
  EXPECT_EQ(tour.target, tour.set_points[1].second);

  // Each rule fires at target_links, naming it.
  const std::vector<Case> cases = {
      {"both keys", "",
       "  s: {type: step, target: [0, 0, 0, 0, 0, 0], target_links: " + links + "}\n",
       "scenarios.s.target_links", "give target (q_a*, the actuated coordinates) or target_links",
       "target_links"},
      {"size", "", "  s: {type: step, target_links: [0.5, -0.5, 0.5, 0.5, 0.5]}\n",
       "scenarios.s.target_links", "expected a list of 6 numbers", "target_links"},
      {"neither", "", "  s: {type: step, duration: 1.0}\n", "scenarios.s",
       "missing key 'target' (q_a*, one entry per actuated coordinate, or target_links: q_l*)",
       "type: step"},
      {"set point size", "",
       "  s:\n    type: set_points\n    set_points: [{time: 0, target_links: [1, 2]}]\n",
       "scenarios.s.set_points[0].target_links", "expected a list of 6 numbers", "target_links"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string text = base + c.to;
    const std::string path = Write("bad.yaml", text);
    const std::string msg = test::ErrorOf([&] { LoadSimulateConfig(path); });
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    const std::regex where("^" + path + ":([0-9]+):([0-9]+): " +
                           std::regex_replace(c.key, std::regex(R"([\[\]\.\(\)])"), R"(\$&)") +
                           ": ");
    std::smatch match;
    EXPECT_TRUE(std::regex_search(msg, match, where)) << msg;
    EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
    if (match.size() > 1) EXPECT_EQ(std::stoi(match[1]), LineOf(text, c.marker)) << msg;
  }
  // A family plant has no links to solve for: its target is q_a* itself.
  Expect({"target_links on a family plant", "target: [1.0, -1.0]\n    duration: 10.0\n  clamp",
          "target_links: [1.0, -1.0]\n    duration: 10.0\n  clamp", "scenarios.step.target_links",
          "target_links needs a chain plant (a URDF and its overlay); test plant is of the "
          "quanser_2dsfj family: give target (q_a*)",
          "target_links"},
         true);
}

}  // namespace
}  // namespace pbtune
