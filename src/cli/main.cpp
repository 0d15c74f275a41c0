// pbtune: tune, check and deploy passivity-based lag compensators. Thin main: parses the
// command line, runs one subcommand, maps library errors to one line and an exit status.
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pbtune/error.hpp"

namespace {

// A command-line error as one line: the command, what is wrong, and where to read on. CLI11
// reports a missing positional before an unknown option, and "a subcommand is required" for a
// misspelt one; the first thing the user typed wrong is named instead.
std::string ParseErrorLine(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  std::string command = "pbtune";
  std::vector<std::string> extra = app.remaining();
  for (const CLI::App* sub : app.get_subcommands()) {
    command += " " + sub->get_name();
    for (const std::string& r : sub->remaining()) extra.push_back(r);
  }
  std::string what = e.what();
  if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    what = std::string("unknown command '") + argv[1] + "'; expected one of " + names;
  } else if (!extra.empty()) {
    what = "unexpected argument '" + extra.front() + "'";
  }
  return command + ": " + what + " (see " + command + " --help)";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pbtune::cli;
  CLI::App app{"pbtune " PBTUNE_VERSION
               ": passivity-based lag compensators for flexible-joint robots with dry friction"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pbtune ") + PBTUNE_VERSION);
  Action action;
  AddSimulateCommand(app, action);
  AddVerifyCommand(app, action);
  AddTuneCommand(app, action);
  AddIdentifyCommand(app, action);
  AddExportCommand(app, action);
  AddAnalyzeCommand(app, action);
  AddReportCommand(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) { return app.exit(e); } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << ParseErrorLine(app, e, argc, argv) << "\n";
    return kExitBadInput;
  }
  try {
    return action();
  } catch (const pbtune::NumericalError& e) {
    std::cerr << "pbtune: numerical failure: " << e.what() << "\n";
    return kExitNumerical;
  } catch (const pbtune::InputError& e) {
    std::cerr << "pbtune: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    // The work limits (--max-samples, --max-steps) are meant to stop this before the run.
    std::cerr << "pbtune: out of memory; the inputs ask for more than this machine has (lower "
                 "durations, rates or the --max-samples / --max-steps limits)\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "pbtune: internal error: " << e.what() << "\n";
    return 4;
  }
}
