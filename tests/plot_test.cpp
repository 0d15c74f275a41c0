// Plots (plot/plot.hpp, plot/figures.hpp) and the commands' --plot: valid PNG and SVG files with
// the expected series, the same bytes twice, and a clear exit-2 error when PLplot's driver is
// missing (with every other output still working).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tinyxml2.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "pbtune/io/files.hpp"
#include "pbtune/plot/figures.hpp"
#include "pbtune/plot/plot.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::uint32_t BigEndian(const std::string& b, std::size_t at) {
  return (std::uint32_t(static_cast<unsigned char>(b[at])) << 24) |
         (std::uint32_t(static_cast<unsigned char>(b[at + 1])) << 16) |
         (std::uint32_t(static_cast<unsigned char>(b[at + 2])) << 8) |
         std::uint32_t(static_cast<unsigned char>(b[at + 3]));
}

// Lines per stroke colour ("#1F77B4" -> count) of an SVG, which must parse. PLplot's svg driver
// splits a long line into polylines of a few hundred points, each starting where the last one
// ended: such a chain counts once.
void CountChains(const tinyxml2::XMLElement* e, std::map<std::string, int>& count,
                 std::map<std::string, std::string>& last_end) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    const std::string name = e->Name();
    if (name == "polyline" && e->Attribute("stroke") && e->Attribute("points")) {
      std::string c = e->Attribute("stroke");
      for (char& ch : c) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      std::istringstream pts(e->Attribute("points"));
      std::string first, p, end;
      pts >> first;
      end = first;
      while (pts >> p) end = p;
      if (last_end[c] != first) ++count[c];
      last_end[c] = end;
    }
    CountChains(e->FirstChildElement(), count, last_end);
  }
}

std::map<std::string, int> StrokesOf(const std::string& svg) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(svg.c_str(), svg.size()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  std::map<std::string, int> count;
  std::map<std::string, std::string> last_end;
  CountChains(doc.RootElement(), count, last_end);
  return count;
}

int Count(const std::map<std::string, int>& strokes, int colour) {
  const auto it = strokes.find(plot::PaletteColour(colour));
  return it == strokes.end() ? 0 : it->second;
}

class Plot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("pbtune_plot_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  struct Run {
    int status;
    std::string out, err;
  };
  Run Pbtune(const std::string& args, const std::string& env = "") {
    const std::string out = Path("stdout"), err = Path("stderr");
    const std::string cmd =
        env + " " + std::string(PBTUNE_CLI) + " " + args + " >" + out + " 2>" + err;
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, Read(out), Read(err)};
  }
  fs::path dir_;
};

// Three series of known colours in two axes, one log axis, limits and a band.
plot::Figure Sample() {
  plot::Figure f;
  f.rows = 2, f.cols = 1, f.width = 640, f.height = 480;
  f.title = "sample";
  plot::Axes a{"sine", "t [s]", "q [rad]"};
  plot::Series s1{"sin", {}, {}, 0}, s2{"cos", {}, {}, 1};
  for (int k = 0; k <= 2000; ++k) {
    const double t = 0.005 * k;
    s1.x.push_back(t), s1.y.push_back(std::sin(t));
    s2.x.push_back(t), s2.y.push_back(std::cos(t));
  }
  a.series = {s1, s2};
  a.lines.push_back({"limit", 0.8, false, 7});
  plot::Axes b{"power law", "#gw [rad/s]", "|G| [N m/rad]", true, true};
  plot::Series s3{"1/w", {}, {}, 2};
  plot::Band band{"band", {}, {}, {}, 3};
  for (int k = 0; k <= 100; ++k) {
    const double w = std::pow(10.0, -2.0 + 0.04 * k);
    s3.x.push_back(w), s3.y.push_back(1.0 / w);
    band.x.push_back(w), band.lo.push_back(0.5 / w), band.hi.push_back(2.0 / w);
  }
  b.series = {s3};
  b.bands = {band};
  b.markers.push_back({"here", 1.0, 1.0, 2});
  f.axes = {a, b};
  return f;
}

TEST(PlotMargins, RelativeMarginIsTheMarginOverTheLargerOfBoundAndValue) {
  // loop_stability: 1 - rho = 1.2e-7 > 1e-10 holds by almost all of its value (not by 1200x).
  EXPECT_NEAR(plot::RelativeMargin(1.2e-7, ">", 1e-10), (1.2e-7 - 1e-10) / 1.2e-7, 1e-15);
  // input_bound: 0.3 <= 0.35 holds by 1/7 of the bound; 0.4 <= 0.35 fails by 1/8 of the value.
  EXPECT_NEAR(plot::RelativeMargin(0.3, "<=", 0.35), 0.05 / 0.35, 1e-15);
  EXPECT_NEAR(plot::RelativeMargin(0.4, "<=", 0.35), -0.05 / 0.4, 1e-15);
  // A negative value against a positive bound: the largest that holds is 2.
  EXPECT_DOUBLE_EQ(plot::RelativeMargin(-1.0, "<", 1.0), 2.0);
  EXPECT_DOUBLE_EQ(plot::RelativeMargin(2.0, ">", 0.0), 1.0);  // bound 0: the sign, scaled 1
  EXPECT_DOUBLE_EQ(plot::RelativeMargin(0.0, ">=", 0.0), 0.0);
}

TEST_F(Plot, PngHasItsSignatureAndSizeAndIsDeterministic) {
  plot::WritePlot(Sample(), Path("a.png"));
  plot::WritePlot(Sample(), Path("b.png"));
  const std::string png = Read(Path("a.png"));
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian(png, 16), 640u);
  EXPECT_EQ(BigEndian(png, 20), 480u);
  EXPECT_EQ(png, Read(Path("b.png"))) << "the same figure gives the same bytes";
  EXPECT_FALSE(fs::exists(TemporaryPath(Path("a.png"))));
}

TEST_F(Plot, SvgParsesWithOneLinePerSeriesAndIsDeterministic) {
  plot::WritePlot(Sample(), Path("a.svg"));
  plot::WritePlot(Sample(), Path("b.svg"));
  const std::string svg = Read(Path("a.svg"));
  EXPECT_EQ(svg, Read(Path("b.svg")));
  const auto strokes = StrokesOf(svg);
  // Each series: its line and its legend sample (the marker is a text glyph, not a line).
  EXPECT_EQ(Count(strokes, 0), 2);
  EXPECT_EQ(Count(strokes, 1), 2);
  EXPECT_EQ(Count(strokes, 2), 2);
  // The dashed limit line (drawn dash by dash) and nothing in the unused colours.
  EXPECT_GT(Count(strokes, 7), 1);
  for (int c : {4, 5, 6, 8, 9}) EXPECT_EQ(Count(strokes, c), 0) << c;
}

TEST_F(Plot, BadInputsNameTheProblem) {
  EXPECT_NE(test::ErrorOf([&] {
              plot::WritePlot(Sample(), Path("a.pdf"));
            }).find("ends in .png or .svg, not '.pdf'"),
            std::string::npos);
  plot::Figure f = Sample();
  f.axes[0].series[0].y.pop_back();
  EXPECT_NE(test::ErrorOf([&] {
              plot::WritePlot(f, Path("a.svg"));
            }).find("series 'sin' has 2001 x and 2000 y values"),
            std::string::npos);
  f = Sample();
  f.rows = 1;
  EXPECT_NE(test::ErrorOf([&] {
              plot::WritePlot(f, Path("a.svg"));
            }).find("2 axes do not fit a 1 x 1 grid"),
            std::string::npos);
  EXPECT_NE(test::ErrorOf([&] { plot::CheckPlotDevice("--plot", Path("a.jpg")); }).find("--plot: "),
            std::string::npos);
}

TEST_F(Plot, AnalyzePlotOverlaysDesignsWithMargins) {
  const std::string a = test::SourcePath("configs/gains/tuned_lag.yaml"),
                    b = test::SourcePath("configs/gains/paper_exp1_red.yaml");
  const Run r = Pbtune("analyze " + a + " " + b + " --plot " + Path("bode.svg"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto strokes = StrokesOf(Read(Path("bode.svg")));
  // Per design: 2 joints x 4 panels (|G|, arg G, |L|, arg L) of one line each and one sample
  // in the shared legend; nothing in a third colour.
  EXPECT_EQ(Count(strokes, 0), 8 + 1);
  EXPECT_EQ(Count(strokes, 1), 8 + 1);
  EXPECT_EQ(Count(strokes, 2), 0);
}

TEST_F(Plot, SimulatePlotOverlaysGainFiles) {
  const std::string cfg = test::SourcePath("configs/paper/exp2_satlag.yaml");
  const Run r =
      Pbtune("simulate " + cfg + " --scenario clamp --gains " +
             test::SourcePath("configs/gains/paper_exp2_pid.yaml") + " --plot " + Path("sim.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = Read(Path("sim.png"));
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(BigEndian(png, 16), 1400u) << "two joints, 700 px each";
  EXPECT_NE(r.out.find("design paper_exp2_pid (--gains)"), std::string::npos) << r.out;
}

TEST_F(Plot, MissingDriverIsAnExit2LineBeforeAnyWorkAndTheRestStillWorks) {
  fs::create_directories(Path("no_drivers"));
  const std::string env = "PLPLOT_DRV_DIR=" + Path("no_drivers");
  const std::string cfg = test::SourcePath("configs/paper/exp1_red.yaml");
  Run r = Pbtune("simulate " + cfg + " -o " + Path("t.csv") + " --plot " + Path("sim.png"), env);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(
      r.err.find("--plot: plotting to " + Path("sim.png") + " needs PLplot's pngcairo driver"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("Debian package plplot-driver-cairo"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "") << "nothing simulated";
  EXPECT_FALSE(fs::exists(Path("t.csv")));
  r = Pbtune(
      "analyze " + test::SourcePath("configs/gains/tuned_lag.yaml") + " --plot " + Path("a.svg"),
      env);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("needs PLplot's svg driver"), std::string::npos) << r.err;
  // Without --plot the same commands run.
  EXPECT_EQ(Pbtune("simulate " + cfg + " -o " + Path("t.csv"), env).status, 0);
  EXPECT_TRUE(fs::exists(Path("t.csv")));
  EXPECT_EQ(Pbtune("analyze " + test::SourcePath("configs/gains/tuned_lag.yaml"), env).status, 0);
}

// The libraries an ELF file needs (its DT_NEEDED entries, as readelf lists them).
std::string NeededLibraries(const std::string& file, const fs::path& dir) {
  const test::CliRun r = test::RunCommand("readelf -d " + file, dir);
  EXPECT_EQ(r.status, 0) << r.err;
  std::string needed;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("(NEEDED)") != std::string::npos) needed += line + "\n";
  }
  return needed;
}

// PLplot is a run-time module: the program does not need its libraries, the module does.
TEST_F(Plot, OnlyThePlotModuleNeedsPlplot) {
  const std::string cli = PBTUNE_CLI;
  const std::string program = NeededLibraries(cli, dir_);
  EXPECT_NE(program.find("libstdc++"), std::string::npos) << program;
  EXPECT_EQ(program.find("plplot"), std::string::npos) << program;
  const std::string module = (fs::path(cli).parent_path() / "pbtune_plot_plplot.so").string();
  ASSERT_TRUE(fs::exists(module));
  EXPECT_NE(NeededLibraries(module, dir_).find("libplplotcxx"), std::string::npos);
}

// Without the module (or with one that does not load, as when PLplot's libraries are missing), a
// plot is one exit-2 line naming the module and the Debian packages, before any work; every
// command without a plot runs.
TEST_F(Plot, MissingModuleIsAnExit2LineBeforeAnyWorkAndTheRestStillWorks) {
  std::ofstream(Path("broken.so")) << "not a shared object\n";
  const std::string cfg = test::SourcePath("configs/paper/exp1_red.yaml");
  const std::string gains = test::SourcePath("configs/gains/tuned_lag.yaml");
  for (const std::string& module : {Path("missing.so"), Path("broken.so")}) {
    const std::string env = "PBTUNE_PLOT_MODULE=" + module;
    Run r = Pbtune("simulate " + cfg + " -o " + Path("t.csv") + " --plot " + Path("s.png"), env);
    EXPECT_EQ(r.status, 2) << module;
    EXPECT_EQ(r.err.rfind("pbtune: --plot: plotting needs pbtune's plot module " + module, 0), 0)
        << r.err;
    EXPECT_NE(r.err.find("Debian packages libplplot17 and libplplotcxx15"), std::string::npos)
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out, "") << "nothing simulated";
    EXPECT_FALSE(fs::exists(Path("t.csv")));
    r = Pbtune("analyze " + gains + " --plot " + Path("a.svg"), env);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("plot module " + module), std::string::npos) << r.err;
    r = Pbtune("report " + gains + " -o " + Path("r.html"), env);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("report: plotting needs pbtune's plot module"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(Path("r.html")));
    EXPECT_EQ(Pbtune("simulate " + cfg + " -o " + Path("t.csv"), env).status, 0);
    EXPECT_TRUE(fs::exists(Path("t.csv")));
    fs::remove(Path("t.csv"));
    EXPECT_EQ(Pbtune("analyze " + gains, env).status, 0);
    EXPECT_EQ(Pbtune("export " + gains + " --format c -o " + Path("law.h"), env).status, 0);
    EXPECT_TRUE(fs::exists(Path("law.h")));
    fs::remove(Path("law.h")), fs::remove(Path("law.c"));
  }
}

TEST_F(Plot, TunePlotShowsConvergenceMarginsAndBothResponses) {
  const Run r = Pbtune("tune " + test::SourcePath("configs/tune/quanser_2dsfj_lag.yaml") +
                       " --max-evaluations 30 --seed 1 --quiet -o " + Path("g.yaml") + " --plot " +
                       Path("tune.svg"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto strokes = StrokesOf(Read(Path("tune.svg")));
  // The initial (colour 0) and the tuned design (1): 7 panels (2 links, 2 motors, 2 inputs,
  // H_d) and a legend sample each; the cost curve (4) and its sample; one bar per constraint
  // (2 holds, 3 does not: the tuned design is feasible): corollary1 per motor, loop_stability
  // per scenario (the spec's loop is sampled).
  EXPECT_EQ(Count(strokes, 0), 7 + 1);
  EXPECT_EQ(Count(strokes, 1), 7 + 1);
  EXPECT_EQ(Count(strokes, 4), 1 + 1);
  EXPECT_EQ(Count(strokes, 2), 2 + 2) << "corollary1 per motor, loop_stability per scenario";
  EXPECT_EQ(Count(strokes, 3), 0);
}

TEST_F(Plot, IdentifyPlotDrawsSignalsResidualsAndTheFrictionCurve) {
  // The shipped example: simulate the excitation log, identify from it (as cli_test does).
  Run r = Pbtune("simulate " + test::SourcePath("configs/identify/rotary_axis_excitation.yaml") +
                 " --scenario excite -o " + Path("log.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::string text = Read(test::SourcePath("configs/identify/rotary_axis_friction.yaml"));
  auto replace = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  replace("../plants/rotary_axis.yaml", test::SourcePath("configs/plants/rotary_axis.yaml"));
  replace("../../out/rotary_axis_excite.csv", Path("log.csv"));
  replace("../../out/rotary_axis_check.csv", Path("log.csv"));
  std::ofstream(Path("identify.yaml")) << text;
  r = Pbtune("identify " + Path("identify.yaml") + " --plot " + Path("friction.svg"));
  ASSERT_EQ(r.status, 0) << r.err;
  // One coordinate: the curve's two halves (v < 0, v > 0) and the legend sample in colour 0;
  // the measured (7) and predicted (1) inputs of both logs, each with its legend sample, and the
  // residuals (2) in the same runs of sliding samples.
  const std::map<std::string, int> strokes = StrokesOf(Read(Path("friction.svg")));
  EXPECT_EQ(Count(strokes, 0), 3);
  EXPECT_GT(Count(strokes, 2), 10) << "sticking breaks the sliding samples into runs";
  EXPECT_EQ(Count(strokes, 7), Count(strokes, 2) + 1);
  EXPECT_EQ(Count(strokes, 1), Count(strokes, 2) + 1);
  r = Pbtune("identify " + Path("identify.yaml") + " --plot " + Path("friction.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = Read(Path("friction.png"));
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(BigEndian(png, 16), 1700u) << "signals and residuals: two columns";
  EXPECT_EQ(BigEndian(png, 20), 430u * 3 + 110) << "two logs and the friction: three rows";
}

// The friction curve uses each direction's levels: an asymmetric friction's negative side is its
// own, and the band is zero where no free parameter acts.
TEST_F(Plot, IdentifyFrictionCurveHasEachDirectionsLevels) {
  IdentifyResult r;
  r.plant = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.05);
  DryFriction<double>& f = r.plant.params.friction[0];
  f = DryFriction<double>(0.03, 0.04, 0.1, 0.005);
  f.asymmetric = true;
  f.negative = f.Side(1);
  f.negative.coulomb = 0.06, f.negative.breakaway = 0.07;
  r.free = {{{0, ParamKind::kOffset}, 0.005, -1.0, 1.0}};
  r.estimate = {0.005}, r.std_dev = {0.001};
  r.correlation = Eigen::MatrixXd::Ones(1, 1);
  const plot::Figure fig = plot::IdentifyFigure(r);
  ASSERT_EQ(fig.axes.size(), 1u);
  const plot::Axes& ax = fig.axes[0];
  ASSERT_EQ(ax.series.size(), 2u);  // v < 0, v > 0
  for (const plot::Series& half : ax.series) {
    for (std::size_t k = 0; k < half.x.size(); ++k) {
      const double v = half.x[k];
      EXPECT_NEAR(half.y[k], f.SlidingForce(v > 0 ? 1 : -1, v) + 0.05 * v, 1e-15) << v;
    }
  }
  EXPECT_LT(ax.series[0].y.back(), -0.06) << "the negative side's Coulomb level";
  EXPECT_LT(ax.series[1].y.front(), 0.05);
  // The offset's band: +-2 sd, the same at every velocity.
  for (const plot::Band& b : ax.bands) {
    for (std::size_t k = 0; k < b.x.size(); ++k) EXPECT_NEAR(b.hi[k] - b.lo[k], 0.004, 1e-9);
  }
}

// The signals of a fit as IdentifyFigure draws them: measured and predicted, the residual their
// difference, a line broken where a segment restarts (time does not increase) and where samples
// are left out (a gap of more than 1.5 steps): three runs here, each drawn as one line.
TEST_F(Plot, IdentifyFigureDrawsEachFitsSignalsAndResidualsInRuns) {
  IdentifyResult r;
  r.plant = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.05);
  LogFit fit;
  fit.file = "dir/log.csv", fit.quantity = "position", fit.unit = "rad";
  auto add = [&](double t0, double t1) {
    for (double t = t0; t <= t1 + 1e-9; t += 0.01) {
      fit.t.push_back(t), fit.coordinate.push_back(0);
      fit.measured.push_back(std::sin(t)), fit.predicted.push_back(std::sin(t) + 0.01 * t);
    }
  };
  // A segment restarts at 0.45 s (time goes back); 1 to 2 s are left out. (A restart at the last
  // run's final point would continue its line: the SVG's chains could not tell them apart.)
  add(0.0, 0.5), add(0.45, 1.0), add(2.0, 2.5);
  r.fits = {fit};
  const plot::Figure f = plot::IdentifyFigure(r);
  ASSERT_EQ(f.axes.size(), 2u) << "no friction parameter: the signals only";
  ASSERT_EQ(f.axes[1].series.size(), 1u);
  const plot::Series& residual = f.axes[1].series[0];
  std::size_t k = 0;
  for (std::size_t i = 0; i < residual.y.size(); ++i) {
    if (!std::isfinite(residual.y[i])) continue;
    EXPECT_EQ(residual.x[i], fit.t[k]);
    EXPECT_EQ(residual.y[i], fit.measured[k] - fit.predicted[k]);
    ++k;
  }
  EXPECT_EQ(k, fit.t.size());
  EXPECT_NE(f.axes[0].title.find("log.csv (estimation)"), std::string::npos) << f.axes[0].title;
  EXPECT_NE(f.axes[1].title.find(" rad"), std::string::npos) << "the rms with its unit";
  plot::WritePlot(f, Path("signals.svg"));
  const std::map<std::string, int> strokes = StrokesOf(Read(Path("signals.svg")));
  EXPECT_EQ(Count(strokes, 7), 3 + 1) << "measured: three runs and the legend's sample";
  EXPECT_EQ(Count(strokes, 1), 3 + 1) << "predicted";
  EXPECT_EQ(Count(strokes, 2), 3) << "residual (no legend entry)";
}

TEST_F(Plot, ReportIsOneSelfContainedPageThatParses) {
  const std::string a = test::SourcePath("configs/gains/tuned_lag.yaml"),
                    b = test::SourcePath("configs/gains/tuned_satlag.yaml");
  const Run r = Pbtune("report " + a + " " + b + " --duration 4 -o " + Path("report.html"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = Read(Path("report.html"));
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(html.c_str(), html.size()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  ASSERT_NE(doc.RootElement(), nullptr);
  EXPECT_STREQ(doc.RootElement()->Name(), "html");
  // No external resource: no URL, no src or href, no script, no stylesheet link.
  for (const char* bad : {"http:", "https:", "src=", "href=", "<script", "<link", "@import"}) {
    EXPECT_EQ(html.find(bad), std::string::npos) << bad;
  }
  // The SVG's clip paths are fragments of the page itself (url(#...)).
  for (std::size_t at = html.find("url("); at != std::string::npos;
       at = html.find("url(", at + 1)) {
    EXPECT_EQ(html[at + 4], '#') << html.substr(at, 40);
  }
  // Two inline figures (step response, Bode) and, per design, its verify table and gain file.
  std::size_t svgs = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1))
    ++svgs;
  EXPECT_EQ(svgs, 2u);
  EXPECT_NE(html.find("tuned by pbtune tune configs/tune/quanser_2dsfj_lag.yaml"),
            std::string::npos)
      << "provenance";
  EXPECT_NE(html.find("tuned by pbtune tune configs/tune/quanser_2dsfj_satlag.yaml"),
            std::string::npos);
  EXPECT_NE(html.find("corollary1"), std::string::npos) << "verify's table";
  EXPECT_NE(html.find("phase margin [deg]"), std::string::npos) << "margins";
  // With a tune log and an identify report: their summaries (a third figure), and a bad log is
  // an exit-2 line naming its file and line.
  std::ofstream(Path("tune.jsonl")) << "{\"evaluation\": 1, \"cost\": 5.0, \"feasible\": true}\n"
                                    << "{\"evaluation\": 2, \"cost\": 4.0, \"feasible\": true}\n";
  std::ofstream(Path("id.json"))
      << "{\"method\": \"inverse_dynamics\", \"parameters\": [{\"name\": \"axis.coulomb\", "
         "\"estimate\": 0.03, \"std_dev\": 0.001, \"unit\": \"N m\"}]}\n";
  Run with = Pbtune("report " + a + " --duration 2 --tune-log " + Path("tune.jsonl") +
                    " --identify-report " + Path("id.json") + " -o " + Path("r3.html"));
  ASSERT_EQ(with.status, 0) << with.err;
  const std::string h3 = Read(Path("r3.html"));
  EXPECT_NE(h3.find("2 evaluations, 2 feasible; best feasible cost 4"), std::string::npos);
  EXPECT_NE(h3.find("<td>axis.coulomb</td><td>0.03</td><td>0.001</td><td>N m</td>"),
            std::string::npos);
  tinyxml2::XMLDocument d3;
  EXPECT_EQ(d3.Parse(h3.c_str(), h3.size()), tinyxml2::XML_SUCCESS) << d3.ErrorStr();
  std::ofstream(Path("bad.jsonl"))
      << "{\"evaluation\": 1, \"cost\": 5.0, \"feasible\": true}\nnot json\n";
  with = Pbtune("report " + a + " --tune-log " + Path("bad.jsonl") + " -o " + Path("r4.html"));
  EXPECT_EQ(with.status, 2);
  EXPECT_NE(with.err.find(Path("bad.jsonl") + ":2: expected a tune log record"), std::string::npos)
      << with.err;
  // A design whose target differs is refused with one line.
  const Run bad =
      Pbtune("report " + a + " " + test::SourcePath("configs/gains/paper_exp2_pid.yaml") + " -o " +
             Path("r2.html"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("target: a report's designs share"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(Path("r2.html")));
}

}  // namespace
}  // namespace pbtune
