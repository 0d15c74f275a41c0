// One function per subcommand: it registers its options on the CLI11 app and returns the action
// to run when that subcommand is chosen. Actions return the exit status.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace pbtune::cli {

using Action = std::function<int()>;

// Exit statuses shared by every subcommand.
constexpr int kExitOk = 0;
constexpr int kExitCheckFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNumerical = 3;

void AddSimulateCommand(CLI::App& app, Action& action);
void AddVerifyCommand(CLI::App& app, Action& action);
void AddTuneCommand(CLI::App& app, Action& action);  // tune and evaluate
void AddIdentifyCommand(CLI::App& app, Action& action);
void AddExportCommand(CLI::App& app, Action& action);
void AddAnalyzeCommand(CLI::App& app, Action& action);
void AddReportCommand(CLI::App& app, Action& action);

}  // namespace pbtune::cli
