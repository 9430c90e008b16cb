// The `vidx` command line as a library: main() is a one-line call, and tests
// run commands in-process with their own streams.
//
// Each subcommand lives in its own file (cmd_*.cc): it adds its CLI11
// subcommand with a typed options struct and returns the function that runs
// it. Adding a command is one file plus one row in kCommands (cli.cc).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "cli/output.h"
#include "core/options.h"
#include "core/status.h"

namespace vidx {

class IndexDb;

// Exit codes of every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // The command ran and something failed (a video, the index, ...).
inline constexpr int kExitUsage = 2;    // Bad arguments or options.
inline constexpr int kExitInterrupted = 130;

struct CliContext {
  std::ostream& out;  // Results (tables, JSON, CSV).
  std::ostream& err;  // Messages, progress.
  bool err_is_terminal = false;
};

using CommandFn = std::function<int()>;
using RegisterFn = CommandFn (*)(CLI::App& app, CliContext& ctx);

// Runs `vidx ARGS...`; returns the exit code.
int RunCli(const std::vector<std::string>& args, CliContext& ctx);
int RunCliMain(int argc, char** argv);

// Helpers shared by the commands.
// The per-pixel median of frames sampled evenly over the video at `path`:
// the scene without the people passing through it.
StatusOr<cv::Mat> MedianBackground(const std::string& path, int samples);

// Adds --db PATH (default "vidx.db") to a subcommand.
void AddDbOption(CLI::App* sub, std::string* db_path);
// Opens the index for a command that only reads it, with a note on `ctx.err`
// when it is read-only (opened immutable).
StatusOr<std::unique_ptr<IndexDb>> OpenQueryIndex(const std::string& db_path, CliContext& ctx);

// The ids of the indexed videos matching `query` (an id, a path or a file
// name: IndexDb::ResolveVideos); kNotFound naming the query when none does.
StatusOr<std::vector<int64_t>> ResolveVideoQuery(IndexDb* db, const std::string& query);

// Adds --force (replace an existing output file, write through a symbolic
// link or to a device) to a subcommand with an -o option.
void AddForceFlag(CLI::App* sub, bool* force);
// Checks an output path (cli/output.h) against the index at `db_path`: never
// the index itself or one of the videos it lists (read from the index when it
// exists); an existing file, a link or a device only with `force`.
StatusOr<OutputTarget> CheckOutputForIndex(const std::string& path, const std::string& db_path, bool force);
// Prints "vidx: <message>" (and a hint for some codes) and returns the exit
// code for a Status: kExitUsage for invalid arguments, else kExitFailure.
int ReportError(CliContext& ctx, const Status& status);

// While alive, the first SIGINT/SIGTERM sets flag() (long commands check it
// and stop cleanly, nothing half-written); a second one exits at once with
// kExitInterrupted. In the `vidx` binary the handler is installed for every
// command, and a command still running 1.5 s after the first signal is ended
// with kExitInterrupted. One at a time.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  const std::atomic<bool>* flag() const;
  bool interrupted() const { return flag()->load(); }
};

// Validators for option values: a finite number (CLI11 alone takes "nan" and
// "inf" for numbers, and NaN passes its range checks), a time the user types
// (ParseTimeMs), a label or name (core/limits.h CheckLabel).
const CLI::Validator& FiniteNumber();
const CLI::Validator& TimeValue();
const CLI::Validator& LabelValue();
// An existing regular file this process may read (core/files.h): FIFOs and
// devices are refused before anything opens them, with the reason.
const CLI::Validator& ReadableFile();

// An option's help: its doc, and its range when it has one ("... [0, 1]").
std::string OptionHelp(const char* doc, const Range* range);

// Adds every field of an options struct (core/options.h) as a flag
// --<prefix><dotted.name> with its doc and default, shown under `group` in
// --help (e.g. --tracker.background.training_period_s).
template <typename S>
void AddOptionFlags(CLI::App* app, S& options, const std::string& prefix, const std::string& group) {
  ForEachOption(
      options,
      [app, &group](const std::string& name, auto& value, const char* doc, const Range* range) {
        CLI::Option* option = app->add_option("--" + name, value, OptionHelp(doc, range))
                                  ->capture_default_str()
                                  ->group(group);
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_floating_point_v<T>) option->check(FiniteNumber());
      },
      prefix);
}

// The commands (one per cmd_*.cc).
CommandFn RegisterIndexCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterVideosCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterTracksCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterExportCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterEvalCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterSearchCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterLabelsCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterCountCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterPlotCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterTrainCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterClassifyCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterSamplesCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterClipCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterRescoreCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterReviewCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterModelsCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterCalibrateCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterZonesCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterLinesCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterHeatmapCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterRenderCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterReportCommand(CLI::App& app, CliContext& ctx);
CommandFn RegisterMergeCommand(CLI::App& app, CliContext& ctx);
// Adds `eval actions` under `eval` (cmd_eval_actions.cc); sets *run to its runner.
CLI::App* AddEvalActionsCommand(CLI::App* eval, CliContext& ctx, CommandFn* run);

}  // namespace vidx
