// pbtune report GAINS... -o REPORT.html [--plant PLANT] [--tune-log LOG.jsonl] [--identify-report
// R.json] One self-contained HTML page (inline SVG, no network, no other file) per set of designs:
// the plant and its file, each gain file as written (its provenance), verify's table, the analysis
// (compensator, modes, margins) with the Bode figure, and a step response from rest to the
// target on the plant as given, overlaid for every design.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.hpp"
#include "commands.hpp"
#include "pbtune/analyze/analyze.hpp"
#include "pbtune/error.hpp"
#include "pbtune/io/analyze_output.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/simulate_output.hpp"
#include "pbtune/plot/figures.hpp"
#include "pbtune/verify/verify.hpp"

namespace pbtune::cli {
namespace {

struct ReportArgs {
  std::vector<std::string> files;
  std::string plant;
  std::string output;
  double duration{10.0};        // s, the step response
  std::string tune_log;         // tune --log JSONL: a convergence summary and figure
  std::string identify_report;  // identify --report-json: the estimates table
};

std::string Escape(const std::string& s);

// The tune log's summary and its best-feasible-cost curve. Throws InputError naming the file and
// line of a line that is not a tune record.
std::string TuneSection(const std::string& path) {
  std::istringstream in(ReadInputFile(path));
  int line_no = 0, evaluations = 0, feasible = 0;
  plot::Series best{"best feasible", {}, {}, 4};
  double best_cost = INFINITY;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
      const int k = j.at("evaluation").get<int>();
      const bool ok = j.at("feasible").get<bool>();
      ++evaluations;
      if (ok && !j.at("cost").is_null()) {
        ++feasible;
        const double c = j.at("cost").get<double>();
        if (c < best_cost) {
          if (std::isfinite(best_cost)) best.x.push_back(k), best.y.push_back(best_cost);
          best_cost = c;
          best.x.push_back(k), best.y.push_back(c);
        }
      }
    } catch (const std::exception&) {
      throw InputError(path + ":" + std::to_string(line_no) +
                       ": expected a tune log record (JSON with evaluation, cost, feasible), as "
                       "tune --log writes");
    }
  }
  std::ostringstream h;
  h << "<h2>Tune</h2>\n<p><code>" << Escape(path) << "</code>: " << evaluations << " evaluations, "
    << feasible << " feasible; best feasible cost "
    << (std::isfinite(best_cost) ? std::to_string(best_cost) : std::string("none"))
    << " (dimensionless).</p>\n";
  if (!best.x.empty()) {
    best.x.push_back(evaluations), best.y.push_back(best_cost);
    plot::Figure f;
    f.width = 1000, f.height = 420;
    plot::Axes a{"best feasible cost", "evaluation [1]", "cost [1]"};
    a.series.push_back(best);
    f.axes.push_back(a);
    h << plot::RenderSvgElement(f) << "\n";
  }
  return h.str();
}

// The identify report's estimates. Throws InputError naming the file when it is not one.
std::string IdentifySection(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadInputFile(path));
    std::ostringstream h;
    h << "<h2>Identification</h2>\n<p><code>" << Escape(path)
      << "</code>: " << Escape(j.at("method").get<std::string>())
      << "</p>\n<table>\n<tr><th>parameter</th><th>estimate</th><th>standard "
         "deviation</th><th>unit</th></tr>\n";
    for (const auto& p : j.at("parameters")) {
      h << "<tr><td>" << Escape(p.at("name").get<std::string>()) << "</td><td>"
        << p.at("estimate").get<double>() << "</td><td>" << p.at("std_dev").get<double>()
        << "</td><td>" << Escape(p.at("unit").get<std::string>()) << "</td></tr>\n";
    }
    h << "</table>\n";
    return h.str();
  } catch (const InputError&) { throw; } catch (const std::exception&) {
    throw InputError(path + ": parameters: expected an identify report (identify --report-json)");
  }
}

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string Pre(const std::string& s) { return "<pre>" + Escape(s) + "</pre>\n"; }

struct Design {
  std::string file, plant_path, name;
  Plant plant;
  GainFile gains;
  Vec target;
  double sample_rate{1000.0};
  Analysis analysis;
  VerifyReport verify;
  SimResult step;
};

// A gain file with its plant (the file's, or --plant) and target (q_a*, default all ones).
Design LoadDesign(const std::string& f, const ReportArgs& args) {
  Design d;
  d.file = f;
  d.name = std::filesystem::path(f).stem().string();
  if (IsSimulateConfig(f))
    throw InputError(f + ": is a simulate config; report takes gain files (configs/gains/*.yaml)");
  if (!args.plant.empty()) {
    d.plant_path = args.plant;
    d.plant = LoadPlantFile(args.plant);
  } else if (!LoadGainFilePlant(f, d.plant, d.plant_path)) {
    throw InputError(f + ": a gain file that names no plant needs --plant PLANT");
  }
  d.gains = LoadGainFile(f, d.plant, GainRules::kReport);
  d.target = Vec::Ones(d.plant.m());
  if (d.gains.target.size() == d.plant.n() && d.plant.n() != d.plant.m()) {
    d.target = d.gains.target.tail(d.plant.m());
  } else if (d.gains.target.size()) {
    d.target = d.gains.target;
  }
  d.sample_rate = d.gains.sample_rate > 0 ? d.gains.sample_rate : 1000.0;
  return d;
}

// Verify, analyze and the step response of one design, at its rate.
void Evaluate(Design& d, const Scenario& step) {
  VerifyOptions vo;
  vo.sample_rate = d.sample_rate;
  d.verify = Verify(d.plant, d.gains.controller, {VerifyTarget{d.target, Vec()}}, {step}, vo);
  AnalyzeOptions ao;
  ao.sample_rate = d.sample_rate;
  d.analysis = Analyze(d.plant, d.gains.controller, d.target, ao);
  SimOptions so;
  so.sample_rate = d.sample_rate;
  d.step = Simulate(d.plant, d.gains.controller, step, so);
  if (!d.step.summary.usable()) {
    throw NumericalError(d.file + ": the step response failed: " + d.step.summary.message);
  }
}

// The page's head, title and introduction, with the step response and Bode figures.
void WriteIntroduction(std::ostringstream& h, const std::vector<Design>& designs,
                       const ReportArgs& args, const std::string& response,
                       const std::string& bode) {
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>pbtune "
       "report: "
    << Escape(designs[0].name)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1450px;margin:1em auto;}"
       "pre{background:#f4f4f4;padding:0.5em;overflow-x:auto;font-size:85%;}svg{max-width:100%;"
       "height:auto;}"
       "table{border-collapse:collapse;}td,th{border:1px solid #ccc;padding:2px 6px;font-size:85%;}"
       ".FAIL{background:#fdd;}.SKIP{color:#777;}</style>\n</head>\n<body>\n";
  h << "<h1>pbtune report</h1>\n<p>pbtune " << PBTUNE_VERSION << "; designs:";
  for (const Design& d : designs) h << " <code>" << Escape(d.file) << "</code>";
  h << "; target q_a* = (";
  for (int i = 0; i < designs[0].target.size(); ++i) h << (i ? ", " : "") << designs[0].target[i];
  h << ") " << designs[0].plant.PositionUnit() << ". SI units throughout: angles in rad, forces in "
    << designs[0].plant.ForceUnit() << ", times in s, frequencies in rad/s unless stated.</p>\n";
  h << "<h2>Step response</h2>\n<p>From rest at q = 0 to the target, " << args.duration
    << " s, on each design's plant as its file gives it (friction, limits, encoders), sampled at "
       "its rate.</p>\n"
    << response << "\n";
  h << "<h2>Compensator and margins</h2>\n" << bode << "\n";
}

// One design's section: plant and gain files as read, verify's checks, the analysis table.
void WriteDesign(std::ostringstream& h, const Design& d) {
  h << "<h2>" << Escape(d.name) << "</h2>\n<h3>Plant: " << Escape(d.plant.name) << " (<code>"
    << Escape(d.plant_path) << "</code>)</h3>\n";
  const std::string plant_file = d.plant_path.substr(0, d.plant_path.find(" ("));
  if (std::filesystem::is_regular_file(plant_file)) h << Pre(ReadInputFile(plant_file));
  h << "<h3>Gains with provenance (<code>" << Escape(d.file) << "</code>, as written)</h3>\n"
    << Pre(ReadInputFile(d.file)) << Pre(ControllerSummary(d.plant, d.gains.controller));
  h << "<h3>Verify (sampled at " << d.sample_rate
    << " Hz)</h3>\n<table>\n<tr><th>status</th><th>check</th>"
       "<th>joint</th><th>statement</th><th>margin</th><th>unit</th><th>note</th></tr>\n";
  for (const Check& c : d.verify.checks) {
    h << "<tr class=\"" << ToString(c.status) << "\"><td>" << ToString(c.status) << "</td><td>"
      << Escape(c.id) << "</td><td>" << Escape(c.joint) << "</td><td>"
      << Escape(c.quantity + " " + c.relation + " " +
                (c.bound_name.empty() ? std::to_string(c.bound) : c.bound_name))
      << "</td><td>"
      << (c.status == CheckStatus::kSkipped || !std::isfinite(c.margin) ? "-"
                                                                        : std::to_string(c.margin))
      << "</td><td>" << Escape(c.unit) << "</td><td>" << Escape(c.note) << "</td></tr>\n";
  }
  h << "</table>\n<p>"
    << (d.verify.passed() ? "all checks hold"
                          : std::to_string(d.verify.failures()) + " check(s) fail")
    << "</p>\n<h3>Analysis</h3>\n"
    << Pre(AnalysisTable(d.plant, d.gains.controller, d.analysis));
}

int RunReport(const ReportArgs& args) {
  // The svg driver first: PLplot ends the process when it is missing.
  plot::CheckPlotDevice("report", "figure.svg");
  std::vector<Design> designs;
  for (const std::string& f : args.files) {
    Design d = LoadDesign(f, args);
    if (!designs.empty() &&
        (d.plant.m() != designs[0].plant.m() || d.target != designs[0].target)) {
      throw InputError(f + ": target: a report's designs share the joints and the target q_a* of " +
                       designs[0].file);
    }
    designs.push_back(std::move(d));
  }
  // The summaries first: a bad file is an input error before any work.
  const std::string tune = args.tune_log.empty() ? "" : TuneSection(args.tune_log);
  const std::string identify =
      args.identify_report.empty() ? "" : IdentifySection(args.identify_report);
  CheckOutputPaths({{"-o", args.output}});
  Scenario step;
  step.name = "step";
  step.target = designs[0].target;
  step.duration = args.duration;
  for (Design& d : designs) Evaluate(d, step);
  std::vector<plot::AnalyzedDesign> analysed;
  std::vector<plot::SimulatedRun> runs;
  for (const Design& d : designs) {
    analysed.push_back({d.name, &d.analysis});
    runs.push_back({d.name, &d.step.trajectory});
  }
  const std::string bode = plot::RenderSvgElement(plot::AnalyzeFigure(designs[0].plant, analysed));
  const std::string response =
      plot::RenderSvgElement(plot::SimulateFigure(designs[0].plant, step, runs));

  std::ostringstream h;
  WriteIntroduction(h, designs, args, response, bode);
  for (const Design& d : designs) WriteDesign(h, d);
  h << tune << identify << "</body>\n</html>\n";
  WriteFileAtomic(args.output, h.str());
  std::cout << "wrote " << args.output << "\n";
  return kExitOk;
}

}  // namespace

void AddReportCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report",
                                     "One self-contained HTML page of gain files: plant, gains, "
                                     "verify, margins, Bode and step response");
  cmd->add_option("GAINS", args->files, "gain file(s) (YAML)")->required();
  cmd->add_option("-o,--output", args->output, "the HTML page to write")
      ->required()
      ->check(NonEmptyPath());
  cmd->add_option("--plant", args->plant, "plant file (required for a gain file that names none)")
      ->check(NonEmptyPath());
  cmd->add_option("--tune-log", args->tune_log,
                  "a tune --log file: its convergence, summarised and drawn")
      ->check(NonEmptyPath());
  cmd->add_option("--identify-report", args->identify_report,
                  "an identify --report-json file: its estimates with standard deviations")
      ->check(NonEmptyPath());
  cmd->add_option("--duration", args->duration, "s, length of the step response (default 10)")
      ->check(FiniteNumber() & CLI::Range(0.01, 1000.0));
  cmd->callback([args, &action] { action = [args] { return RunReport(*args); }; });
}

}  // namespace pbtune::cli
