// The `vidx` command line as a library: main() is a one-line call, and tests
// run commands in-process with their own streams.
//
// Each subcommand lives in its own file (cmd_*.cc): it adds its CLI11
// subcommand with a typed options struct and returns the function that runs
// it. Adding a command is one file plus one row in kCommands (cli.cc).
#pragma once

#include <atomic>
#include <functional>
#include <map>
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
// InvalidArgument "cannot write PATH: use a .png or .jpg name" unless `path`
// ends in .png, .jpg or .jpeg.
Status CheckPictureName(const std::string& path);
// Encodes `picture` in the format `path`'s extension names and writes it to
// `target` (WriteFileAtomically); Internal when it cannot be encoded.
Status WritePicture(const OutputTarget& target, const std::string& path, const cv::Mat& picture);

// Adds --db PATH (default "vidx.db") to a subcommand.
void AddDbOption(CLI::App* sub, std::string* db_path);
// Adds --video (only this indexed video: an id, a path or a file name, as
// ResolveVideoQuery reads it) to a subcommand.
void AddVideoOption(CLI::App* sub, std::string* video);
// Adds --json and --csv (output for scripts) to a subcommand.
void AddJsonCsvFlags(CLI::App* sub, bool* json, bool* csv);
// Opens the index for a command that only reads it, with a note on `ctx.err`
// when it is read-only (opened immutable).
StatusOr<std::unique_ptr<IndexDb>> OpenQueryIndex(const std::string& db_path, CliContext& ctx);

// Sets *ids to the ids of the indexed videos matching `query` (an id, a path
// or a file name: IndexDb::ResolveVideos); kNotFound naming the query when
// none does. An empty query (no --video) leaves *ids as it is.
Status ResolveVideoQuery(IndexDb* db, const std::string& query, std::vector<int64_t>* ids);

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

// The names of a named enum (core/enum_names.h), in table order.
template <typename E>
std::vector<std::string> EnumNameVector() {
  std::vector<std::string> names;
  for (const EnumName<E>& entry : EnumNames<E>::kTable) names.push_back(entry.name);
  return names;
}

// An option's help: its doc, and its range when it has one ("... [0, 1]").
std::string OptionHelp(const char* doc, const Range* range);

// Adds one field of an options struct as the flag --name. A named enum is
// given, shown and written to config files by its names.
template <typename T>
CLI::Option* AddOptionFlag(CLI::App* app, const std::string& name, T& value, const std::string& help) {
  if constexpr (kHasEnumNames<T>) {
    return app
        ->add_option_function<std::string>(
            "--" + name, [&value](const std::string& text) { EnumFromName(text, &value); }, help)
        ->check(CLI::IsMember(EnumNameVector<T>()))
        ->default_str(NameOf(value));
  } else {
    CLI::Option* option = app->add_option("--" + name, value, help)->capture_default_str();
    if constexpr (std::is_floating_point_v<T>) option->check(FiniteNumber());
    return option;
  }
}

// Adds every field of an options struct (core/options.h) as a flag
// --<prefix><dotted.name> with its doc, range and default, shown under
// `group` in --help (e.g. --tracker.background.training_period_s).
template <typename S>
void AddOptionFlags(CLI::App* app, S& options, const std::string& prefix, const std::string& group) {
  ForEachOption(
      options,
      [app, &group](const std::string& name, auto& value, const char* doc, const Range* range) {
        AddOptionFlag(app, name, value, OptionHelp(doc, range))->group(group);
      },
      prefix);
}

// A field's value as the command line and config files write it.
template <typename T>
std::string OptionValueText(const T& value) {
  if constexpr (kHasEnumNames<T>) {
    return NameOf(value);
  } else {
    return CLI::detail::to_string(value);
  }
}

// Makes *options the preset `preset` except for the fields whose flag
// (--<prefix><dotted.name>) was given on the command line or in a config
// file: those keep the value given, whatever the order of the flags. The
// other flags' defaults become the preset's, so that --help and
// --print-config show the options in effect.
template <typename S>
void ApplyPresetKeepingGivenFlags(CLI::App& app, const S& preset, const std::string& prefix, S* options) {
  S given = *options;
  *options = preset;
  ForEachOption(
      *options,
      [&](const std::string& name, auto& target, const char*) {
        CLI::Option* flag = app.get_option_no_throw("--" + name);
        if (flag == nullptr) return;
        if (flag->count() == 0) {
          flag->default_str(OptionValueText(target));
          return;
        }
        ForEachOption(
            given,
            [&](const std::string& other, auto& value, const char*) {
              if constexpr (std::is_same_v<std::decay_t<decltype(value)>, std::decay_t<decltype(target)>>) {
                if (other == name) target = value;
              }
            },
            prefix);
      },
      prefix);
}

// Adds --preset NAME, NAME one of the named enum P, to `app`; `make(P)` gives
// the preset's options. The returned function, called after parsing, applies
// the preset given to *options, keeping the flags given (for
// --<prefix><dotted.name>); without --preset it does nothing.
template <typename P, typename S, typename Make>
std::function<void()> AddPresetFlag(CLI::App* app, S* options, const std::string& prefix, Make make,
                                    const std::string& help) {
  auto preset = std::make_shared<std::string>();
  app->add_option("--preset", *preset, help + ": " + EnumNameList<P>())->check(CLI::IsMember(EnumNameVector<P>()));
  return [app, options, prefix, make, preset]() {
    P value{};
    if (!preset->empty() && EnumFromName(*preset, &value)) {
      ApplyPresetKeepingGivenFlags(*app, make(value), prefix, options);
    }
  };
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
