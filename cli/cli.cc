#include "cli/cli.h"

#include <semaphore.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "cli/config_file.h"
#include "core/check.h"
#include "core/files.h"
#include "core/limits.h"
#include "core/version.h"
#include "db/index_db.h"

namespace vidx {
namespace {

constexpr RegisterFn kCommands[] = {
    RegisterIndexCommand,     RegisterVideosCommand,  RegisterTracksCommand,   RegisterCountCommand,
    RegisterPlotCommand,      RegisterTrainCommand,   RegisterClassifyCommand, RegisterSamplesCommand,
    RegisterExportCommand,    RegisterEvalCommand,    RegisterSearchCommand,   RegisterLabelsCommand,
    RegisterClipCommand,      RegisterRescoreCommand, RegisterReviewCommand,   RegisterModelsCommand,
    RegisterCalibrateCommand, RegisterZonesCommand,   RegisterLinesCommand,    RegisterHeatmapCommand,
    RegisterRenderCommand,    RegisterReportCommand,  RegisterMergeCommand,
};

std::atomic<bool> g_interrupted{false};
// Posted by the first signal; the watchdog thread waits on it (sem_post is
// async-signal-safe).
sem_t g_signalled;
bool g_watchdog_started = false;

extern "C" void HandleInterrupt(int) {
  // First SIGINT/SIGTERM: commands stop cleanly (nothing half-written); a
  // second one exits at once.
  if (g_interrupted.exchange(true)) _exit(kExitInterrupted);
  if (g_watchdog_started) sem_post(&g_signalled);
}

void InstallInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = HandleInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// A command that does not reach a cancellation point within the grace period
// after the first signal (a long training, a slow decode) is ended here with
// the interrupted exit code. That is safe: outputs go through temporary
// files and the index through transactions.
constexpr auto kInterruptGrace = std::chrono::milliseconds(1500);

void StartWatchdog() {
  sem_init(&g_signalled, 0, 0);
  g_watchdog_started = true;
  std::thread([] {
    while (sem_wait(&g_signalled) != 0) {
    }
    std::this_thread::sleep_for(kInterruptGrace);
    static const char kMessage[] = "\nvidx: interrupted\n";
    [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
    _exit(kExitInterrupted);
  }).detach();
}

}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted.store(false);
  InstallInterruptHandler();
}

InterruptScope::~InterruptScope() = default;

const std::atomic<bool>* InterruptScope::flag() const { return &g_interrupted; }

void AddDbOption(CLI::App* sub, std::string* db_path) {
  sub->add_option("--db", *db_path, "the index file (SQLite)")->capture_default_str();
}

void AddVideoOption(CLI::App* sub, std::string* video) {
  sub->add_option("--video", *video, "only this video: its id, path or file name");
}

void AddJsonCsvFlags(CLI::App* sub, bool* json, bool* csv) {
  sub->add_flag("--json", *json, "print JSON");
  sub->add_flag("--csv", *csv, "print CSV");
}

std::string OptionHelp(const char* doc, const Range* range) {
  if (range == nullptr) return doc;
  std::ostringstream help;
  help << doc << " [" << range->lo << ", " << range->hi << "]";
  return help.str();
}

const CLI::Validator& FiniteNumber() {
  static const CLI::Validator validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end == nullptr || *end != '\0') return "'" + text + "' is not a number";
        if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
        return "";
      },
      "NUMBER");
  return validator;
}

const CLI::Validator& TimeValue() {
  static const CLI::Validator validator(
      [](std::string& text) -> std::string {
        auto ms = ParseTimeMs(text);
        return ms.ok() ? "" : ms.status().message();
      },
      "TIME");
  return validator;
}

const CLI::Validator& LabelValue() {
  static const CLI::Validator validator(
      [](std::string& text) -> std::string {
        Status s = CheckLabel(text, "the value");
        return s.ok() ? "" : s.message();
      },
      "TEXT");
  return validator;
}

StatusOr<std::unique_ptr<IndexDb>> OpenQueryIndex(const std::string& db_path, CliContext& ctx) {
  VIDX_ASSIGN_OR_RETURN(auto db, IndexDb::Open(db_path, IndexDb::Mode::kReadOnly));
  if (db->immutable()) {
    ctx.err << "note: " << db_path << " is on a read-only folder; it is read as it is and cannot be changed\n";
  }
  return db;
}

Status ResolveVideoQuery(IndexDb* db, const std::string& query, std::vector<int64_t>* ids) {
  if (query.empty()) return Status::Ok();
  VIDX_ASSIGN_OR_RETURN(std::vector<int64_t> found, db->ResolveVideos(query));
  if (found.empty()) return Status::NotFound("no indexed video matches '" + query + "'");
  *ids = std::move(found);
  return Status::Ok();
}

const CLI::Validator& ReadableFile() {
  static const CLI::Validator validator(
      [](std::string& path) -> std::string {
        Status s = CheckReadableFile(path, "file");
        return s.ok() ? "" : s.message();
      },
      "FILE");
  return validator;
}

void AddForceFlag(CLI::App* sub, bool* force) {
  sub->add_flag("--force", *force, "replace an existing output file (never the index or its videos)");
}

StatusOr<OutputTarget> CheckOutputForIndex(const std::string& path, const std::string& db_path, bool force) {
  OutputPolicy policy;
  policy.force = force;
  policy.index_path = db_path;
  std::error_code ec;
  if (std::filesystem::is_regular_file(db_path, ec)) {
    auto db = IndexDb::Open(db_path, IndexDb::Mode::kReadOnly);
    if (db.ok()) {
      auto videos = (*db)->ListVideos();
      if (videos.ok()) {
        for (const VideoRecord& v : *videos) policy.source_videos.push_back(v.info.path);
      }
      auto samples = (*db)->ListSamples();
      if (samples.ok()) {
        for (const SampleRecord& s : *samples) policy.source_videos.push_back(s.source_path);
      }
    }
  }
  return CheckOutputPath(path, policy);
}

int ReportError(CliContext& ctx, const Status& status) {
  ctx.err << "vidx: " << status.message() << std::endl;
  return status.code() == Status::Code::kInvalidArgument ? kExitUsage : kExitFailure;
}

int RunCli(const std::vector<std::string>& args, CliContext& ctx) {
  CLI::App app{"vidx: index video archives from static cameras — who walked where, and what they were doing."};
  app.name("vidx");
  app.set_version_flag("--version", std::string("vidx ") + kVersion);
  app.require_subcommand(1);
  app.footer(
      "Run `vidx COMMAND --help` for a command's options. Exit codes: 0 ok, 1 failure, 2 usage error.\n"
      "Every command reads --config vidx.toml (see `vidx index --print-config`).");
  AddConfigFileOption(&app);

  std::vector<std::pair<CLI::App*, CommandFn>> commands;
  for (RegisterFn reg : kCommands) {
    const size_t before = app.get_subcommands({}).size();
    CommandFn fn = reg(app, ctx);
    auto subs = app.get_subcommands({});
    VIDX_CHECK(subs.size() == before + 1) << "a command must add exactly one subcommand";
    commands.emplace_back(subs.back(), std::move(fn));
  }

  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a reversed vector.
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    ctx.out << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    ctx.out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion&) {
    ctx.out << "vidx " << kVersion << std::endl;
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // A subcommand's own --help arrives here as CallForHelp from the subcommand.
    if (e.get_exit_code() == 0) {
      for (auto& [sub, fn] : commands) {
        if (sub->parsed()) {
          ctx.out << sub->help();
          return kExitOk;
        }
      }
      ctx.out << app.help();
      return kExitOk;
    }
    if (app.get_subcommands().empty() && !args.empty() && !args[0].empty() && args[0][0] != '-') {
      // CLI11 takes an unknown first word for a missing subcommand.
      ctx.err << "vidx: unknown command '" << Printable(args[0]) << "'\n";
    } else {
      ctx.err << "vidx: " << e.what() << "\n";
    }
    if (app.get_subcommands().empty()) {
      ctx.err << "Commands:";
      for (auto& [sub, fn] : commands) ctx.err << " " << sub->get_name();
      ctx.err << "\nRun `vidx --help` for help.\n";
    } else {
      ctx.err << "Run `vidx " << app.get_subcommands().front()->get_name() << " --help` for its options.\n";
    }
    return kExitUsage;
  }
  for (auto& [sub, fn] : commands) {
    if (sub->parsed()) {
      try {
        return fn();
      } catch (const CheckError& e) {
        ctx.err << "vidx: internal error (please report): " << e.what() << std::endl;
        return kExitFailure;
      }
    }
  }
  ctx.err << app.help();
  return kExitUsage;
}

int RunCliMain(int argc, char** argv) {
  // FFmpeg's own messages about damaged streams ("ac-tex damaged at ...")
  // mean nothing to users; vidx reports what matters per video. Setting
  // OPENCV_FFMPEG_LOGLEVEL in the environment brings them back.
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);
  CliContext ctx{std::cout, std::cerr, isatty(STDERR_FILENO) == 1};
  // Every command, not only those with a cancellation point, ends soon after
  // SIGINT or SIGTERM, with exit code 130.
  StartWatchdog();
  InstallInterruptHandler();
  std::vector<std::string> args(argv + 1, argv + argc);
  const int code = RunCli(args, ctx);
  std::cout.flush();
  return g_interrupted.load() ? kExitInterrupted : code;
}

}  // namespace vidx
