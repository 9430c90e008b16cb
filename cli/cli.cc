#include "cli/cli.h"

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "core/check.h"
#include "core/version.h"

namespace vidx {
namespace {

constexpr RegisterFn kCommands[] = {
    RegisterIndexCommand,
    RegisterVideosCommand,
    RegisterTracksCommand,
    RegisterCountCommand,
    RegisterPlotCommand,
    RegisterTrainCommand,
    RegisterClassifyCommand,
    RegisterSamplesCommand,
    RegisterExportCommand,
    RegisterEvalCommand,
    RegisterSearchCommand,
    RegisterLabelsCommand,
    RegisterClipCommand,
    RegisterRescoreCommand,
    RegisterReviewCommand,
    RegisterModelsCommand,
    RegisterCalibrateCommand,
};

std::atomic<bool> g_interrupted{false};

extern "C" void HandleInterrupt(int) {
  // First Ctrl-C: finish cleanly (nothing half-written); a second one kills.
  g_interrupted.store(true);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
}

}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted.store(false);
  signal(SIGINT, HandleInterrupt);
  signal(SIGTERM, HandleInterrupt);
}

InterruptScope::~InterruptScope() {
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
}

const std::atomic<bool>* InterruptScope::flag() const { return &g_interrupted; }

void AddDbOption(CLI::App* sub, std::string* db_path) {
  sub->add_option("--db", *db_path, "the index file (SQLite)")->capture_default_str();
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
  app.footer("Run `vidx COMMAND --help` for a command's options. Exit codes: 0 ok, 1 failure, 2 usage error.");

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
    ctx.err << "vidx: " << e.what() << "\n";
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
  std::vector<std::string> args(argv + 1, argv + argc);
  const int code = RunCli(args, ctx);
  std::cout.flush();
  return code;
}

}  // namespace vidx
