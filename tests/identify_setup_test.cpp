// An identify config's setup: the plant inline against the same plant as a file (identical
// results, provenance with the config's hash, errors at the config's line), the options' rules
// from the structs themselves, the loss names, a result's usable() and message.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "pbtune/error.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/identify_config.hpp"
#include "pbtune/io/identify_output.hpp"
#include "pbtune/io/log_reader.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

const char* kPlantBody = R"(family: single_axis
joint: revolute
coordinates: [axis]
parameters: {inertia: 0.02}
damping: [0.05]
friction:
  axis: {coulomb: 0.004, breakaway: 0.005, stribeck_velocity: 0.05}
)";

// The plant file's text indented under `plant:` (the inline form).
std::string Inline(const std::string& body) {
  std::string out = "plant:\n";
  std::istringstream in(body);
  std::string line;
  while (std::getline(in, line)) out += "  " + line + "\n";
  return out;
}

const char* kRest = R"(method: inverse_dynamics
free:
  axis:
    inertia: {initial: 0.03, bounds: [0.001, 1.0]}
    viscous: [0, 1]
    coulomb: [0, 1]
estimation:
  - {file: log.csv, time: "t[s]", positions: {axis: "q[rad]"}, inputs: {axis: "u[N m]"}}
)";

// A sliding motion with its exact inverse dynamics (the plant above): u = J a + D v + f(v).
std::string Log() {
  std::ostringstream s;
  s.precision(17);
  s << "t[s],q[rad],u[N m]\n";
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 1e-3, q = 0.3 * std::sin(2.0 * t), v = 0.6 * std::cos(2.0 * t),
                 a = -1.2 * std::sin(2.0 * t);
    const double sign = v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0);
    const double friction = sign * (0.004 + 0.001 * std::exp(-(v / 0.05) * (v / 0.05)));
    s << t << "," << q << "," << 0.02 * a + 0.05 * v + friction << "\n";
  }
  return s.str();
}

TEST(InlinePlant, GivesTheResultsOfThePlantFileAndStatesItsProvenance) {
  test::TempFolder dir;
  dir.Write("plant.yaml", kPlantBody);
  dir.Write("log.csv", Log());
  const std::string by_file = dir.Write("file.yaml", std::string("plant: plant.yaml\n") + kRest);
  const std::string by_inline = dir.Write("inline.yaml", Inline(kPlantBody) + kRest);
  const IdentifySetup a = LoadIdentifyConfig(by_file);
  const IdentifySetup b = LoadIdentifyConfig(by_inline);
  EXPECT_FALSE(a.PlantInline());
  EXPECT_TRUE(b.PlantInline());
  EXPECT_EQ(b.PlantProvenance(), "inline in " + by_inline);
  EXPECT_EQ(b.plant_sha256, Sha256OfFile(by_inline));
  EXPECT_EQ(b.config.plant_label, b.PlantProvenance());
  const IdentifyResult ra = Identify(a.config, {ReadLog(a.estimation[0], a.config.plant)}, {});
  const IdentifyResult rb = Identify(b.config, {ReadLog(b.estimation[0], b.config.plant)}, {});
  ASSERT_EQ(ra.estimate.size(), 3u);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(ra.estimate[j], rb.estimate[j]) << j;  // bit for bit: the same plant
    EXPECT_EQ(ra.std_dev[j], rb.std_dev[j]) << j;
  }
  EXPECT_NEAR(ra.estimate[0], 0.02, 2e-4);  // kg m^2
  const nlohmann::json ja = IdentifyJson(a, ra), jb = IdentifyJson(b, rb);
  EXPECT_EQ(ja["parameters"], jb["parameters"]);
  EXPECT_EQ(ja["plant"], dir.Path("plant.yaml"));
  EXPECT_FALSE(ja.contains("config_sha256"));
  EXPECT_EQ(jb["plant"], "inline in " + by_inline);
  EXPECT_EQ(jb["config_sha256"], Sha256OfFile(by_inline));
  const std::string report = IdentifyReport(b, rb);
  EXPECT_NE(report.find("  plant: inline in " + by_inline + " (config sha256 " +
                        Sha256OfFile(by_inline) + ")\n"),
            std::string::npos)
      << report;
  EXPECT_EQ(IdentifyReport(a, ra).find("plant: inline"), std::string::npos);
  const std::string plant_file = IdentifiedPlantFile(b, rb, dir.Path("out.yaml"));
  EXPECT_NE(plant_file.find("nominal plant: inline in the config (sha256 " +
                            Sha256OfFile(by_inline) + ")"),
            std::string::npos);
}

TEST(InlinePlant, ErrorsNameTheConfigsLineAndTheKeyBelowPlant) {
  struct Case {
    std::string from, to;
    int line;  // of the config (the plant's line + 1, under `plant:`)
    std::string key, fragment;
  };
  const std::vector<Case> cases = {
      {"parameters: {inertia: 0.02}", "parameters: {inertia: -0.02}", 5, "plant.parameters.inertia",
       "inertia"},
      {"damping: [0.05]", "damping: [0.05]\ncolour: red", 7, "plant.colour",
       "unknown key 'colour'"},
      {"joint: revolute", "joint: hinge", 3, "plant.joint", "expected revolute or prismatic"},
      {"damping: [0.05]", "damping: [0.05, 1]", 6, "plant.damping", "expected a list of 1 numbers"},
  };
  test::TempFolder dir;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    std::string body = kPlantBody;
    body.replace(body.find(c.from), c.from.size(), c.to);
    const std::string path = dir.Write("inline.yaml", Inline(body) + kRest);
    const std::string msg = test::ErrorOf([&] { LoadIdentifyConfig(path); });
    EXPECT_TRUE(std::regex_search(
        msg, std::regex("^" + path + ":" + std::to_string(c.line) + ":[0-9]+: " + c.key + ": ")))
        << msg;
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
  }
}

// ---- the options' rules, from the structs -----------------------------------------------------

// The key of the InvalidParameter that validate() throws ("" and a failure when it does not).
template <typename Fn>
std::string KeyOf(Fn&& validate) {
  try {
    validate();
  } catch (const InvalidParameter& e) { return e.key(); }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(IdentifyOptions, EveryRuleFiresFromTheStructNamingItsKey) {
  EXPECT_NO_THROW(InverseDynamicsOptions{}.Validate());
  EXPECT_NO_THROW(OutputErrorOptions{}.Validate());
  EXPECT_NO_THROW(IdentifiabilityOptions{}.Validate());
  const auto id = [](auto edit) {
    InverseDynamicsOptions o;
    edit(o);
    return KeyOf([&] { o.Validate(); });
  };
  EXPECT_EQ(id([](auto& o) { o.cutoff = -1.0; }), "cutoff");
  EXPECT_EQ(id([](auto& o) { o.cutoff = INFINITY; }), "cutoff");
  EXPECT_EQ(id([](auto& o) { o.order = 0; }), "order");
  EXPECT_EQ(id([](auto& o) { o.order = 17; }), "order");
  EXPECT_EQ(id([](auto& o) { o.decimation = -1; }), "decimation");
  EXPECT_EQ(id([](auto& o) { o.min_speed = NAN; }), "min_speed");
  EXPECT_EQ(id([](auto& o) { o.sliding_margin = INFINITY; }), "sliding_margin");
  EXPECT_EQ(id([](auto& o) { o.loss_scale = 0.0; }), "loss_scale");
  const auto oe = [](auto edit) {
    OutputErrorOptions o;
    edit(o);
    return KeyOf([&] { o.Validate(); });
  };
  EXPECT_EQ(oe([](auto& o) { o.segment_duration = 0.0; }), "segment_duration");
  EXPECT_EQ(oe([](auto& o) { o.smoothing_velocity = -1e-3; }), "smoothing_velocity");
  EXPECT_EQ(oe([](auto& o) { o.substeps = -1; }), "substeps");
  const auto ident = [](auto edit) {
    IdentifiabilityOptions o;
    edit(o);
    return KeyOf([&] { o.Validate(); });
  };
  EXPECT_EQ(ident([](auto& o) { o.max_condition = 1.0; }), "max_condition");
  EXPECT_EQ(ident([](auto& o) { o.max_relative_std = 0.0; }), "max_relative_std");
  // The whole config: each section's rule under its section's key, and the config's own.
  IdentifyConfig good;
  test::TempFolder dir;
  dir.Write("plant.yaml", kPlantBody);
  dir.Write("log.csv", Log());
  good = LoadIdentifyConfig(dir.Write("c.yaml", std::string("plant: plant.yaml\n") + kRest)).config;
  EXPECT_NO_THROW(good.Validate());
  const auto cfg = [&good](auto edit) {
    IdentifyConfig c = good;
    edit(c);
    return KeyOf([&] { c.Validate(); });
  };
  EXPECT_EQ(cfg([](auto& c) { c.inverse_dynamics.order = 0; }), "inverse_dynamics.order");
  EXPECT_EQ(cfg([](auto& c) { c.output_error.substeps = -2; }), "output_error.substeps");
  EXPECT_EQ(cfg([](auto& c) { c.identifiability.max_condition = 0.5; }),
            "identifiability.max_condition");
  EXPECT_EQ(cfg([](auto& c) { c.solver.gradient_tolerance = 0.0; }), "solver.gradient_tolerance");
  EXPECT_EQ(cfg([](auto& c) { c.free.clear(); }), "free");
  EXPECT_EQ(cfg([](auto& c) { c.free[2].lower = 2.0; }), "free.axis.coulomb");
  EXPECT_EQ(cfg([](auto& c) { c.free[0].initial = 5.0; }), "free.axis.inertia");
  EXPECT_EQ(cfg([](auto& c) { c.max_iterations = 0; }), "max_iterations");
  EXPECT_EQ(cfg([](auto& c) { c.input_delay = -1e-3; }), "input_delay");
  const auto free_delay = [](double lower, double initial, double upper) {
    return [=](auto& c) {
      c.input_delay_free = true;
      c.input_delay_lower = lower, c.input_delay = initial, c.input_delay_upper = upper;
    };
  };
  EXPECT_NO_THROW(IdentifyConfig(good).Validate());
  EXPECT_EQ(cfg(free_delay(2e-3, 2e-3, 1e-3)), "input_delay");  // lower >= upper
  EXPECT_EQ(cfg(free_delay(0.0, 3e-3, 2e-3)), "input_delay");   // initial outside the bounds
  EXPECT_EQ(cfg([](auto& c) { c.max_steps = 0.0; }), "max_steps");
  // Identify refuses an invalid config naming its label and the key (an input error, exit 2).
  IdentifyConfig bad = good;
  bad.inverse_dynamics.loss_scale = -1.0;
  const std::string msg = test::ErrorOf([&] {
    Identify(bad, {ReadLog(LoadIdentifyConfig(dir.Path("c.yaml")).estimation[0], bad.plant)}, {});
  });
  EXPECT_EQ(msg.find(dir.Path("c.yaml") + ": inverse_dynamics.loss_scale: loss_scale must be "
                                          "positive"),
            0u)
      << msg;
}

TEST(EnumNames, LossRoundTrips) {
  ASSERT_EQ(std::size(kLossNames), 4u);
  for (const auto& e : kLossNames) {
    EXPECT_STREQ(ToString(e.value), e.name);
    Loss back = e.value == Loss::kNone ? Loss::kHuber : Loss::kNone;
    ASSERT_TRUE(ParseLoss(e.name, back)) << e.name;
    EXPECT_EQ(back, e.value);
  }
  Loss untouched = Loss::kCauchy;
  EXPECT_FALSE(ParseLoss("l3", untouched));
  EXPECT_EQ(untouched, Loss::kCauchy);
  EXPECT_EQ(NamesIn(kLossNames), "none, huber, cauchy or soft_l1");
}

TEST(IdentifyResult, SaysWhetherItIsUsableAndWhy) {
  test::TempFolder dir;
  dir.Write("plant.yaml", kPlantBody);
  dir.Write("log.csv", Log());
  IdentifySetup s =
      LoadIdentifyConfig(dir.Write("c.yaml", std::string("plant: plant.yaml\n") + kRest));
  const LogData log = ReadLog(s.estimation[0], s.config.plant);
  const IdentifyResult ok = Identify(s.config, {log}, {});
  EXPECT_TRUE(ok.usable());
  EXPECT_EQ(ok.message, "converged");
  s.config.method = IdMethod::kOutputError;
  s.config.output_error.start_from_inverse_dynamics = false;
  s.config.max_iterations = 1;
  const IdentifyResult stopped = Identify(s.config, {log}, {});
  EXPECT_FALSE(stopped.usable());
  ASSERT_FALSE(stopped.warnings.empty());
  EXPECT_EQ(stopped.message, stopped.warnings.front());
  EXPECT_NE(stopped.message.find("stopped without converging"), std::string::npos);
  EXPECT_EQ(IdentifyJson(s, stopped)["status"], "not_converged");
}

}  // namespace
}  // namespace pbtune
