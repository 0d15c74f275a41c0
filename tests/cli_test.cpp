// The pbtune command line: exit statuses, files written (atomically, never on failure), formats.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pbtune/io/config.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;

using test::CliRun;

class Cli : public test::TempFolderTest {
 protected:
  CliRun Pbtune(const std::string& args) { return test::RunPbtune(args, dir_); }
  static std::string Read(const fs::path& p) { return test::ReadFile(p); }
  std::string Paper(const std::string& name) const {
    return test::SourcePath("configs/paper/" + name + ".yaml");
  }
  // A copy of a shipped config with textual replacements (from, to).
  std::string WriteConfig(const std::string& name,
                          const std::vector<std::pair<std::string, std::string>>& edits,
                          const std::string& base = "exp1_red") {
    std::string text = Read(Paper(base));
    for (const auto& [from, to] : edits) text.replace(text.find(from), from.size(), to);
    text.replace(text.find("../plants/"), 10, test::SourcePath("configs/plants/"));
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
};

TEST_F(Cli, SimulateWritesTrajectoryAndMetrics) {
  const CliRun r = Pbtune("simulate " + Paper("exp1_red") + " -o " + Path("t.csv") +
                          " --metrics-json " + Path("m.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("K_P = (0.4, 0.6)"), std::string::npos) << "both gain forms reported";
  EXPECT_NE(r.out.find("K = (0.4, 0.6) N m/rad, T = (0.4, 0.2) s, alpha = (1.7, 1.01)"),
            std::string::npos)
      << r.out;
  std::ifstream csv(Path("t.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "t[s],q_link1[rad],q_link2[rad],q_motor1[rad],q_motor2[rad],v_link1[rad/s],"
            "v_link2[rad/s],v_motor1[rad/s],v_motor2[rad/s],u_motor1[N m],u_motor2[N m],"
            "xc1[rad],xc2[rad],H_d[J],y_link1[rad],y_link2[rad],y_motor1[rad],y_motor2[rad]");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(line.find("nan"), std::string::npos);
  }
  EXPECT_EQ(rows, 10001);  // 10 s at 1 kHz, both ends
  const nlohmann::json m = nlohmann::json::parse(Read(Path("m.json")));
  const auto& link1 = m["scenarios"]["step"]["coordinates"][0];
  EXPECT_EQ(link1["name"], "link1");
  EXPECT_GE(link1["steady_state_error_rad"].get<double>(), 0.0);
  EXPECT_EQ(m["controller"]["type"], "lag");
  EXPECT_NEAR(m["controller"]["R_c_rad_per_Nms"][0].get<double>(), 8.928571428571429, 1e-12);
}

TEST_F(Cli, SeveralScenariosGetOneTrajectoryEach) {
  ASSERT_EQ(Pbtune("simulate " + Paper("exp2_pid") + " -o " + Path("t.csv")).status, 0);
  EXPECT_TRUE(fs::exists(Path("t_step.csv")));
  EXPECT_TRUE(fs::exists(Path("t_clamp.csv")));
  ASSERT_EQ(
      Pbtune("simulate " + Paper("exp2_pid") + " --scenario clamp -o " + Path("c.csv")).status, 0);
  EXPECT_TRUE(fs::exists(Path("c.csv")));
}

TEST_F(Cli, BadInputExitsTwoWithOneLineAndWritesNothing) {
  const std::string bad = WriteConfig("bad.yaml", {{"alpha: [1.7, 1.01]", "alpha: [1.7, 0.9]"}});
  CliRun r =
      Pbtune("simulate " + bad + " -o " + Path("t.csv") + " --metrics-json " + Path("m.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "pbtune: " + bad +
                       ":10:16: controller.alpha[1]: alpha of joint 2 is 0.9; a lag compensator "
                       "needs alpha > 1\n");
  EXPECT_FALSE(fs::exists(Path("t.csv")));
  EXPECT_FALSE(fs::exists(Path("m.json")));

  r = Pbtune("simulate " + Path("missing.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "pbtune: " + Path("missing.yaml") + ": cannot open file\n");

  r = Pbtune("simulate " + Paper("exp1_red") + " --scenario walk");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no scenario named 'walk' (scenarios: step)"), std::string::npos);

  EXPECT_EQ(Pbtune("").status, 2);
  EXPECT_EQ(Pbtune("simulate").status, 2);
  EXPECT_EQ(Pbtune("--help").status, 0);
}

// A flag that sets a member of an options struct is checked by that struct's Validate(): the
// line names the flag, the struct's message says the rule (the same as in a file).
TEST_F(Cli, OptionFlagsObeyTheirStructsRules) {
  const std::string spec = test::SourcePath("configs/tune/quanser_2dsfj_lag.yaml");
  const std::string gains = test::SourcePath("configs/gains/tuned_lag.yaml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tune " + spec + " --threads 0", "--threads: threads must be >= 1 and <= 256, got 0"},
      {"tune " + spec + " --max-evaluations 5",
       "--max-evaluations: max_evaluations must be >= 10 and <= 100000000, got 5"},
      {"tune " + spec + " --max-time -1", "--max-time: max_time must be >= 0 s (0 = no limit)"},
      {"simulate " + Paper("exp1_red") + " --max-samples 0",
       "--max-samples: max_samples is 0; it must be positive and finite"},
      {"evaluate " + spec + " --gains " + gains + " --max-steps -5",
       "--max-steps: max_steps is -5; it must be positive and finite"},
      {"verify " + gains + " --random-states 10001",
       "--random-states: random_states is 10001; it must lie in [0, 10000]"},
      {"verify " + gains + " --sample-rate 0",
       "--sample-rate: sample_rate is 0 Hz; it must be positive"},
      {"analyze " + gains + " --sample-rate 0",
       "--sample-rate: sample_rate is 0 Hz; it must be positive"},
      {"analyze " + gains + " --decades 7", "--decades: decades is 7"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const CliRun r = Pbtune(args);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << "refused before any work: " << r.out;
  }
}

TEST_F(Cli, DivergenceExitsThreeAndWritesNothing) {
  // K = 1e4 N m/rad on the 0.007 kg m^2 motor, unclamped: w ~ 1.2e3 rad/s, beyond RK4 at 1 ms.
  const std::string cfg = WriteConfig(
      "stiff.yaml", {{"K: [0.4, 0.6]", "K: [0.4, 1.0e4]"},
                     {"plant: ../plants/quanser_2dsfj.yaml",
                      "plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [1e9, 1e9]}"}});
  const CliRun r =
      Pbtune("simulate " + cfg + " -o " + Path("t.csv") + " --metrics-json " + Path("m.json"));
  EXPECT_EQ(r.status, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("numerical failure"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("simulation diverged at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; if the plant is stiff, raise simulation.substeps (now 1)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Path("t.csv")));
  EXPECT_FALSE(fs::exists(Path("m.json")));
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "no temporary left";
  }
}

// The shipped identify config of the rotary-axis example, reading `log` (absolute paths).
std::string IdentifyConfigFor(const std::string& dir, const std::string& log) {
  std::ifstream in(test::SourcePath("configs/identify/rotary_axis_friction.yaml"));
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  replace("../plants/rotary_axis.yaml", test::SourcePath("configs/plants/rotary_axis.yaml"));
  replace("../../out/rotary_axis_excite.csv", log);
  replace("../../out/rotary_axis_check.csv", log);  // the same log validates: enough here
  const std::string path = dir + "/identify.yaml";
  std::ofstream(path) << text;
  return path;
}

TEST_F(Cli, IdentifyWritesAPlantFileWithStandardDeviationsAndAReport) {
  CliRun r = Pbtune("simulate " + test::SourcePath("configs/identify/rotary_axis_excitation.yaml") +
                    " --scenario excite -o " + Path("log.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string cfg = IdentifyConfigFor(dir_.string(), Path("log.csv"));
  r = Pbtune("identify " + cfg + " -o " + Path("plant.yaml") + " --report-json " +
             Path("report.json"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("axis.coulomb"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("condition number"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(Read(Path("report.json")));
  ASSERT_EQ(j["parameters"].size(), 4u);
  for (const auto& p : j["parameters"]) EXPECT_GT(p["std_dev"].get<double>(), 0.0) << p.dump();
  EXPECT_EQ(j["fits"][0]["quantity"], "force");
  EXPECT_EQ(j["method"], "inverse_dynamics");
  // The plant file is one every command reads, with the estimates and their sigmas.
  const Plant plant = LoadPlantFile(Path("plant.yaml"));
  ASSERT_EQ(plant.uncertainty.size(), 4u);
  EXPECT_NEAR(plant.params.friction[0].coulomb, j["parameters"][2]["estimate"].get<double>(),
              1e-15);
  EXPECT_NEAR(plant.params.friction[0].coulomb, 0.03, 0.003);  // the truth of the example, N m
  const std::string text = Read(Path("plant.yaml"));
  EXPECT_NE(text.find("# Identified by pbtune identify (inverse_dynamics)"), std::string::npos);
  EXPECT_NE(text.find("standard_deviation:"), std::string::npos);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["options"]["decimation"], 25);  // floor(1000 Hz / (4 x 10 Hz)), a value, not a rule
  EXPECT_EQ(j["options"]["edge_samples_dropped_each_end"], 200);
  // --validate: the written plant's figures on the same log, no fit, nothing written but the
  // report.
  r = Pbtune("identify " + cfg + " --validate " + Path("plant.yaml") + " --report-json " +
             Path("validate.json"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("no fit"), std::string::npos) << r.out;
  const nlohmann::json v = nlohmann::json::parse(Read(Path("validate.json")));
  EXPECT_EQ(v["fitted"], false);
  EXPECT_NEAR(v["fits"][0]["rms"].get<double>(), j["fits"][0]["rms"].get<double>(),
              1e-9 * j["fits"][0]["rms"].get<double>());
  r = Pbtune("identify " + cfg + " --validate " + Path("plant.yaml") + " -o " + Path("other.yaml"));
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("-o is not allowed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("other.yaml")));
}

TEST_F(Cli, IdentifyBadLogOrRankDeficiencyWritesNothing) {
  std::ofstream(Path("bad.csv")) << "t[s],y_axis[rad],u_axis[N m]\n0,0,0\n0.001,0,0\n0.001,0,0\n";
  CliRun r = Pbtune("identify " + IdentifyConfigFor(dir_.string(), Path("bad.csv")) + " -o " +
                    Path("plant.yaml") + " --report-json " + Path("report.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "pbtune: " + Path("bad.csv") +
                       ": row 4: column 't[s]': time 0.001 s does not increase "
                       "(previous row: 0.001 s); logs need strictly increasing, unique times\n");
  // Constant velocity: inertia, viscous, Coulomb and offset cannot be told apart.
  std::ofstream ramp(Path("ramp.csv"));
  ramp << "t[s],y_axis[rad],u_axis[N m]\n";
  for (int k = 0; k < 4000; ++k) ramp << k * 1e-3 << "," << 0.5 * k * 1e-3 << ",0.1\n";
  ramp.close();
  r = Pbtune("identify " + IdentifyConfigFor(dir_.string(), Path("ramp.csv")) + " -o " +
             Path("plant.yaml") + " --report-json " + Path("report.json"));
  EXPECT_EQ(r.status, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("numerical failure: identify: rank-deficient problem"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Path("plant.yaml")));
  EXPECT_FALSE(fs::exists(Path("report.json")));
}

}  // namespace
}  // namespace pbtune
