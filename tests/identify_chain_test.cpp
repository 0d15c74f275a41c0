// Identification of a chain's links (identify/chain_parameters.hpp, the overlay's `inertial` key)
// and output error on a chain: the links' own values beside the payload, a derivative of M by a
// link's mass in closed form, known-truth recovery of link masses, centres and inertias from logs
// the simulator made (the shipped configs/identify/pelican_links_friction.yaml, and a Pelican whose
// links the overlay's `inertial` changes), the identifiability check naming what never acts, and
// output error recovering the Pelican's payload.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "pbtune/error.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/identify_config.hpp"
#include "pbtune/io/identify_output.hpp"
#include "pbtune/io/log_reader.hpp"
#include "pbtune/io/simulate_output.hpp"
#include "pbtune/sim/simulator.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;
using test::SourcePath;

fs::path TempDir(const std::string& name) {
  const fs::path dir = test::ProgramTempFolder().path() / name;
  fs::create_directories(dir);
  return dir;
}

// The Pelican's URDF values (configs/robots/pelican_2dof.urdf): the elbow link's mass (kg),
// centre along the link (m) and iyy (kg m^2); the payload of configs/identify/pelican_payload.yaml
// (kg, at z = -0.26 m in the elbow link's frame).
constexpr double kM2 = 2.0458, kC2 = -0.0229, kI2 = 0.0116;
constexpr double kPayload = 1.5;

ParameterId Id(const Plant& plant, const std::string& coordinate, ParamKind kind) {
  for (int c = 0; c < plant.n(); ++c) {
    if (plant.coordinates[c] == coordinate) return {c, kind, 0};
  }
  ADD_FAILURE() << "no coordinate " << coordinate;
  return {};
}

FreeParameter Free(const Plant& plant, const std::string& coordinate, ParamKind kind,
                   double initial, double lower, double upper) {
  FreeParameter f;
  f.id = Id(plant, coordinate, kind);
  f.initial = initial, f.lower = lower, f.upper = upper;
  return f;
}

// The excitation run of configs/identify/pelican_excitation.yaml on `truth` (its plant when
// null), written as `pbtune simulate` writes it and read with the config's estimation spec.
LogData ExcitationLog(const IdentifySetup& setup, const std::string& dir_name,
                      const Plant* truth = nullptr) {
  const SimulateConfig sim =
      LoadSimulateConfig(SourcePath("configs/identify/pelican_excitation.yaml"));
  const Plant& plant = truth ? *truth : sim.plant;
  const SimResult run = Simulate(plant, sim.controller, sim.scenarios.front(), sim.options);
  EXPECT_TRUE(run.summary.usable());
  const fs::path path = TempDir(dir_name) / "pelican.csv";
  std::ofstream(path) << TrajectoryCsv(plant, sim.controller, run.trajectory);
  LogSpec spec = setup.estimation.front();
  spec.file = path.string();
  return ReadLog(spec, setup.config.plant);
}

// The shipped example and its log, made once for the tests that use it.
struct LinksCase {
  IdentifySetup setup;
  std::vector<LogData> logs;
};
const LinksCase& Links() {
  static const LinksCase c = [] {
    LinksCase o;
    o.setup = LoadIdentifyConfig(SourcePath("configs/identify/pelican_links_friction.yaml"));
    o.logs.push_back(ExcitationLog(o.setup, "pelican_links"));
    return o;
  }();
  return c;
}

TEST(ChainParameters, ALinksValuesAreItsOwnBesideThePayload) {
  Plant p = LoadPlantFile(SourcePath("configs/identify/pelican_payload.yaml"));
  const ParameterId mass = Id(p, "elbow", ParamKind::kLinkMass);
  const ParameterId com = Id(p, "elbow", ParamKind::kLinkComZ);
  const ParameterId iyy = Id(p, "elbow", ParamKind::kLinkIyy);
  EXPECT_NEAR(ParameterValue(p.params, mass), kM2, 1e-12);
  EXPECT_NEAR(ParameterValue(p.params, com), kC2, 1e-12);
  EXPECT_NEAR(ParameterValue(p.params, iyy), kI2, 1e-12);
  EXPECT_TRUE(ChainHasParameter(p.params, mass));
  EXPECT_EQ(p.ParameterName(mass), "elbow.link_mass");
  EXPECT_EQ(p.ParameterUnit(iyy), "kg m^2");
  // Setting the link's mass leaves the payload where it is: the tip body is the sum.
  SetParameter(p.params, mass, 3.0);
  EXPECT_NEAR(p.params.chain.chain.bodies.back().mass, 3.0 + kPayload, 1e-12);
  EXPECT_NEAR(ParameterValue(p.params, mass), 3.0, 1e-12);
  EXPECT_NEAR(ParameterValue(p.params, com), kC2, 1e-12);
  // A product of inertia is symmetric.
  const ParameterId ixz = Id(p, "elbow", ParamKind::kLinkIxz);
  SetParameter(p.params, ixz, 0.001);
  const ChainBody<double> own = OwnBody(p.params.chain, 1);
  EXPECT_NEAR(own.inertia(0, 2), 0.001, 1e-14);
  EXPECT_NEAR(own.inertia(2, 0), 0.001, 1e-14);
  // The families without links have none.
  EXPECT_FALSE(ParameterExists(PlantFamily::kQuanser2Dsfj, {2, ParamKind::kLinkMass, 0}));
  EXPECT_FALSE(ParameterExists(PlantFamily::kChain, {1, ParamKind::kLinkMass, 1}));
}

TEST(ChainParameters, TheDerivativeOfTheInertiaByALinksMassIsItsClosedForm) {
  // The Pelican's M22 = I2 + m2 lc2^2 (+ the payload's), so dM22/dm2 = lc2^2 with I2 and lc2 held;
  // dM11/dm2 = l1^2 + lc2^2 + 2 l1 lc2 cos q2 (Kelly et al., the URDF's comment). The Jet's
  // derivative through SetParameter and the chain's CRBA.
  using J = ceres::Jet<double, 1>;
  const Plant p = LoadPlantFile(SourcePath("configs/identify/pelican_payload.yaml"));
  const ParameterId mass = Id(p, "elbow", ParamKind::kLinkMass);
  PlantParams<J> pj = p.params.Cast<J>();
  SetParameter(pj, mass, J(kM2, 0));
  const double q2 = 0.7;
  const J q[2] = {J(0.3), J(q2)};
  J M[4];
  MassMatrixInto(pj.chain.chain, q, M);
  const double l1 = 0.26, lc2 = -kC2;
  EXPECT_NEAR(M[3].v[0], lc2 * lc2, 1e-12);
  EXPECT_NEAR(M[0].v[0], l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * std::cos(q2), 1e-12);
}

TEST(ChainParameters, ALinkEstimateNoBodyHasIsANumericalError) {
  Plant p = LoadPlantFile(SourcePath("configs/robots/pelican_2dof.yaml"));
  const ParameterId iyy = Id(p, "elbow", ParamKind::kLinkIyy);
  CheckLinkInertials(p, {iyy});
  // ixx = 0.0116, izz = 0.001: an iyy of 0.02 breaks iyy <= ixx + izz.
  SetParameter(p.params, iyy, 0.02);
  const std::string msg = test::ErrorOf<NumericalError>([&] { CheckLinkInertials(p, {iyy}); });
  EXPECT_NE(msg.find("link 'elbow'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("principal moments"), std::string::npos) << msg;
  CheckLinkInertials(p, {Id(p, "shoulder", ParamKind::kLinkIyy)});  // only the free links
}

TEST(KnownTruth, InverseDynamicsRecoversThePelicansLinksBesideItsPayload) {
  // The shipped example: the links' own values (the URDF's: elbow 2.0458 kg at -0.0229 m with
  // iyy 0.0116 kg m^2, shoulder iyy 0.1213 kg m^2) and the friction from starts off on every one,
  // the 1.5 kg payload in the plant. Every truth within 3 of its standard deviations (measured:
  // docs/identify.md), the elbow link's mass within 2 %.
  const LinksCase& c = Links();
  const IdentifyResult r = Identify(c.setup.config, c.logs, {});
  const Plant& truth = c.setup.config.plant;  // the log's plant (pelican_payload.yaml)
  ASSERT_EQ(r.free.size(), 12u);
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    const ParameterId& id = r.free[j].id;
    const double t = ParameterValue(truth.params, id);
    SCOPED_TRACE(truth.ParameterName(id) + ": truth " + std::to_string(t) + ", estimate " +
                 std::to_string(r.estimate[j]) + " +- " + std::to_string(r.std_dev[j]));
    EXPECT_NE(r.free[j].initial, t);
    EXPECT_GT(r.std_dev[j], 0.0);
    EXPECT_LE(std::abs(r.estimate[j] - t), 3.0 * r.std_dev[j]);
    if (id.kind == ParamKind::kLinkMass) {
      EXPECT_EQ(t, kM2);
      EXPECT_LE(std::abs(r.estimate[j] - t), 0.02 * t);
    }
  }
  // The overlay written loads as the identified plant, the elbow's link in its `inertial` key.
  const fs::path out = TempDir("pelican_links_overlay") / "pelican_links_identified.yaml";
  const std::string text = IdentifiedPlantFile(c.setup, r, out.string());
  EXPECT_NE(text.find("    inertial: {mass: "), std::string::npos) << text;
  WriteFileAtomic(out.string(), text);
  const Plant back = LoadPlantFile(out.string());
  for (std::size_t j = 0; j < r.free.size(); ++j) {
    SCOPED_TRACE(back.ParameterName(r.free[j].id));
    EXPECT_NEAR(ParameterValue(back.params, r.free[j].id), r.estimate[j],
                1e-12 * std::abs(r.estimate[j]));
  }
  const Vec q = (Vec(2) << 0.4, -0.7).finished(), v = (Vec(2) << 0.3, -1.1).finished();
  const Vec a = (Vec(2) << 2.0, 0.5).finished();
  EXPECT_LE((InverseDynamics(back.params, q, v, a) - InverseDynamics(r.plant.params, q, v, a))
                .cwiseAbs()
                .maxCoeff(),
            1e-10);
}

// The shipped Pelican overlay with `inertial` overrides of both links, in `dir` (the URDF named
// by its absolute path).
std::string OverlayWithLinks(const fs::path& dir, const std::string& shoulder,
                             const std::string& elbow) {
  std::string text = test::ReadFile(SourcePath("configs/robots/pelican_2dof.yaml"));
  text = std::regex_replace(text, std::regex("urdf: pelican_2dof.urdf"),
                            "urdf: " + SourcePath("configs/robots/pelican_2dof.urdf"));
  text = std::regex_replace(text, std::regex("  shoulder:\n    rigid: \\{\\}\n"),
                            "  shoulder:\n    rigid: {}\n    inertial: " + shoulder + "\n");
  text = std::regex_replace(text, std::regex("  elbow:\n    rigid: \\{\\}\n"),
                            "  elbow:\n    rigid: {}\n    inertial: " + elbow + "\n");
  const fs::path path = dir / "pelican_links_truth.yaml";
  std::ofstream(path) << text;
  return path.string();
}

TEST(KnownTruth, InverseDynamicsRecoversLinkMassesAndCentreTheOverlaySets) {
  // The log made with the overlay's `inertial` overrides (shoulder 7.2 kg instead of 6.5225, the
  // elbow 2.6 kg with its centre at -0.035 m instead of 2.0458 kg at -0.0229 m), identified
  // from the URDF's links with the friction known: every truth within 3 standard deviations and
  // 2 % (measured: the elbow's centre 1.3 % and 2.1 standard deviations off, the masses closer).
  const fs::path dir = TempDir("pelican_overlay_links");
  const Plant truth =
      LoadPlantFile(OverlayWithLinks(dir, "{mass: 7.2}", "{mass: 2.6, com: [0.0, 0.0, -0.035]}"));
  EXPECT_NEAR(truth.params.chain.chain.bodies[0].mass, 7.2, 1e-15);
  EXPECT_NEAR(truth.params.chain.chain.bodies[1].com[2], -0.035, 1e-15);
  EXPECT_NEAR(truth.params.chain.chain.bodies[1].inertia(1, 1), kI2, 1e-15);  // the URDF's
  IdentifySetup setup = Links().setup;
  IdentifyConfig& cfg = setup.config;
  cfg.plant = LoadPlantFile(SourcePath("configs/robots/pelican_2dof.yaml"));  // no payload
  cfg.free = {Free(cfg.plant, "shoulder", ParamKind::kLinkMass, 6.5225, 1.0, 20.0),
              Free(cfg.plant, "elbow", ParamKind::kLinkMass, kM2, 0.5, 10.0),
              Free(cfg.plant, "elbow", ParamKind::kLinkComZ, kC2, -0.3, 0.0)};
  const IdentifyResult r =
      Identify(cfg, {ExcitationLog(setup, "pelican_overlay_links", &truth)}, {});
  const double want[] = {7.2, 2.6, -0.035};
  for (std::size_t j = 0; j < 3; ++j) {
    SCOPED_TRACE(cfg.plant.ParameterName(r.free[j].id) + ": estimate " +
                 std::to_string(r.estimate[j]) + " +- " + std::to_string(r.std_dev[j]));
    EXPECT_LE(std::abs(r.estimate[j] - want[j]), 3.0 * r.std_dev[j]);
    EXPECT_LE(std::abs(r.estimate[j] - want[j]), 0.02 * std::abs(want[j]));
  }
}

TEST(Identifiability, ALinksMomentAboutAnAxisNoJointTurnsAboutIsRefusedNamingIt) {
  // Both axes are y: the shoulder link's ixx acts on no equation.
  const LinksCase& c = Links();
  IdentifyConfig cfg = c.setup.config;
  cfg.free.push_back(Free(cfg.plant, "shoulder", ParamKind::kLinkIxx, 0.1213, 0.001, 1.0));
  const std::string msg = test::ErrorOf<NumericalError>([&] { Identify(cfg, c.logs, {}); });
  EXPECT_NE(msg.find("rank-deficient"), std::string::npos) << msg;
  EXPECT_NE(msg.find("shoulder.link_ixx"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("elbow.link_mass"), std::string::npos) << msg;
}

TEST(Identifiability, TheFirstLinksMassCentreAndInertiaTogetherAreRefusedNamingThem) {
  // The shoulder link acts through m1 lc1 (gravity) and I1 + m1 lc1^2 (M11) only: its mass,
  // centre and iyy are three parameters of two base parameters. (The elbow link's are left
  // fixed here: its mass enters the same two through m2 l1 and m2 l1^2, which would widen the
  // undetermined set.)
  const LinksCase& c = Links();
  IdentifyConfig cfg = c.setup.config;
  std::vector<FreeParameter> free;
  for (const FreeParameter& f : cfg.free) {
    if (!(IsLinkInertial(f.id.kind) && f.id.coordinate == 1)) free.push_back(f);
  }
  cfg.free = free;
  cfg.free.push_back(Free(cfg.plant, "shoulder", ParamKind::kLinkMass, 6.5225, 1.0, 20.0));
  cfg.free.push_back(Free(cfg.plant, "shoulder", ParamKind::kLinkComZ, -0.0983, -0.3, 0.0));
  const std::string msg = test::ErrorOf<NumericalError>([&] { Identify(cfg, c.logs, {}); });
  EXPECT_NE(msg.find("rank-deficient"), std::string::npos) << msg;
  for (const char* name : {"shoulder.link_mass", "shoulder.link_com_z", "shoulder.link_iyy"})
    EXPECT_NE(msg.find(name), std::string::npos) << name << ": " << msg;
  EXPECT_EQ(msg.find("coulomb"), std::string::npos) << msg;
}

TEST(IdentifyConfig, ALinksParametersAreReadAndTheirRulesFire) {
  const fs::path dir = TempDir("config_links");
  const auto config = [&](const std::string& free) {
    const fs::path path = dir / "identify.yaml";
    std::ofstream(path) << "plant: " << SourcePath("configs/robots/pelican_2dof.yaml")
                        << "\nmethod: inverse_dynamics\nfree:\n"
                        << free
                        << "estimation:\n  - {file: log.csv, time: t, positions: {shoulder: a, "
                           "elbow: b}, inputs: {shoulder: c, elbow: d}}\n";
    return path.string();
  };
  const IdentifySetup ok = LoadIdentifyConfig(
      config("  shoulder:\n    link_com_x: [-0.1, 0.1]\n    link_ixy: [-0.01, 0.01]\n"));
  ASSERT_EQ(ok.config.free.size(), 2u);
  EXPECT_EQ(ok.config.free[0].initial, 0.0);  // the URDF's
  const std::pair<const char*, const char*> bad[] = {
      {"  elbow:\n    link_mass: [0, 5]\n", "must be positive"},
      {"  elbow:\n    link_iyy: [-1, 5]\n", "must be positive"},
      {"  elbow:\n    link_mass: {positive: [1, 5], negative: [1, 5]}\n", "no value per direction"},
      {"  elbow:\n    link_volume: [1, 5]\n", "unknown parameter 'link_volume'"},
  };
  for (const auto& [free, fragment] : bad) {
    SCOPED_TRACE(free);
    const std::string msg = test::ErrorOf<InputError>([&] { LoadIdentifyConfig(config(free)); });
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    EXPECT_NE(msg.find("identify.yaml:"), std::string::npos) << msg;
  }
}

TEST(KnownTruth, OutputErrorRecoversThePelicansPayloadOnTheChain) {
  // Multiple shooting through the chain's dynamics (RK4 on M(q)^-1, smooth friction), the
  // Pelican's payload log of pelican_friction.yaml cut to its first 2 s (two set-point steps);
  // the payload's mass alone free, from 0.5 kg (the inverse dynamic start is on by default);
  // smoothing velocity 0.01 rad/s, so that RK4 needs 2 steps per sample, not 16 (the default
  // 0.001 took more than 25 min on the loaded test machine): within 3 standard deviations and
  // 1 % of 1.5 kg, the positions' fit near the encoder's resolution.
  IdentifySetup setup = LoadIdentifyConfig(SourcePath("configs/identify/pelican_friction.yaml"));
  IdentifyConfig& cfg = setup.config;
  LogData log = ExcitationLog(setup, "pelican_oe");
  const std::size_t keep = 2001;  // 2 s at 1 kHz
  log.t.resize(keep), log.q.resize(keep * 2), log.u.resize(keep * 2);
  cfg.method = IdMethod::kOutputError;
  cfg.output_error.smoothing_velocity = 0.01;  // rad/s
  cfg.free = {Free(cfg.plant, "elbow", ParamKind::kPayloadMass, 0.5, 0.01, 10.0)};
  const IdentifyResult r = Identify(cfg, {log}, {});
  ASSERT_EQ(r.estimate.size(), 1u);
  SCOPED_TRACE("estimate " + std::to_string(r.estimate[0]) + " +- " + std::to_string(r.std_dev[0]));
  EXPECT_EQ(r.method, IdMethod::kOutputError);
  EXPECT_GT(r.std_dev[0], 0.0);
  EXPECT_LE(std::abs(r.estimate[0] - kPayload), 3.0 * r.std_dev[0]);
  EXPECT_LE(std::abs(r.estimate[0] - kPayload), 0.01 * kPayload);
  EXPECT_EQ(r.fits[0].quantity, "position");
  EXPECT_LT(r.fits[0].rms, 2e-3);  // rad
}

}  // namespace
}  // namespace pbtune
