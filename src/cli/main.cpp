// pbtune: tune, check and deploy passivity-based lag compensators. Thin main: parses the
// command line, runs one subcommand, maps library errors to one line and an exit status.
#include <iostream>
#include <new>

#include "commands.hpp"
#include "pbtune/error.hpp"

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
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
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
