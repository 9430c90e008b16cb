// vidx merge OUT.db SHARD.db... : fold shard indexes (`vidx index --shard K/N`) into one.
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "db/index_db.h"
#include "db/merge.h"

namespace vidx {
namespace {

struct MergeCommandOptions {
  std::string out_path;
  std::vector<std::string> shards;
  MergeOptions merge;
  bool json = false;
  bool quiet = false;
};

nlohmann::json ReportJson(const ShardMergeReport& r) {
  return {{"shard", r.shard_path},
          {"videos_added", r.videos_added},
          {"videos_replaced", r.videos_replaced},
          {"videos_kept", r.videos_kept},
          {"videos_unchanged", r.videos_unchanged},
          {"runs", r.runs},
          {"tracks", r.tracks},
          {"points", r.points},
          {"segments", r.segments},
          {"models_added", r.models_added},
          {"cameras_added", r.cameras_added},
          {"samples_added", r.samples_added},
          {"notes", r.notes},
          {"seconds", r.seconds}};
}

void PrintShardLine(CliContext& ctx, size_t k, size_t n, const ShardMergeReport& r) {
  ctx.err << "[" << k << "/" << n << "] " << r.shard_path << ": " << r.videos_added << " videos added";
  if (r.videos_replaced) ctx.err << ", " << r.videos_replaced << " replaced";
  if (r.videos_kept) ctx.err << ", " << r.videos_kept << " kept from the output";
  if (r.videos_unchanged) ctx.err << ", " << r.videos_unchanged << " already merged";
  ctx.err << "; " << r.tracks << " tracks, " << r.segments << " segments in " << FormatFixed(r.seconds, 2) << " s\n";
  for (const std::string& note : r.notes) ctx.err << "  " << note << "\n";
}

int RunMergeCommand(const MergeCommandOptions& o, CliContext& ctx) {
  auto db = IndexDb::Open(o.out_path);
  if (!db.ok()) return ReportError(ctx, db.status());
  nlohmann::json shards = nlohmann::json::array();
  int failed = 0;
  bool interrupted = false;
  ShardMergeReport total;
  {
    InterruptScope interrupt;
    for (size_t i = 0; i < o.shards.size() && !interrupt.interrupted(); ++i) {
      auto report = MergeShard(db->get(), o.shards[i], o.merge, interrupt.flag());
      if (!report.ok()) {
        if (report.status().code() == Status::Code::kAborted) {
          interrupted = true;
          break;
        }
        ++failed;
        ctx.err << "[" << i + 1 << "/" << o.shards.size() << "] vidx: " << report.status().message() << "\n";
        shards.push_back({{"shard", o.shards[i]}, {"error", report.status().message()}});
        continue;
      }
      if (!o.quiet && !o.json) PrintShardLine(ctx, i + 1, o.shards.size(), *report);
      if (o.json) shards.push_back(ReportJson(*report));
      total.videos_added += report->videos_added;
      total.videos_replaced += report->videos_replaced;
      total.tracks += report->tracks;
      total.segments += report->segments;
    }
    interrupted = interrupted || interrupt.interrupted();
  }
  // Fresh statistics for the query planner over the merged tables.
  (*db)->database()->Exec("PRAGMA optimize");
  if (o.json) {
    ctx.out << nlohmann::json{{"db", o.out_path}, {"shards", shards}, {"failed", failed}, {"interrupted", interrupted}}
                   .dump(2)
            << std::endl;
  } else {
    ctx.out << (interrupted ? "Interrupted: " : "Done: ") << total.videos_added << " videos added, "
            << total.videos_replaced << " replaced, " << total.tracks << " tracks, " << total.segments
            << " segments into " << o.out_path;
    if (failed) ctx.out << "; " << failed << " shard" << (failed > 1 ? "s" : "") << " refused";
    ctx.out << "\n";
    if (interrupted) ctx.out << "The shard in progress was not merged; run the same command again to finish.\n";
  }
  if (interrupted) return kExitInterrupted;
  return failed ? kExitFailure : kExitOk;
}

}  // namespace

CommandFn RegisterMergeCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<MergeCommandOptions>();
  CLI::App* sub = app.add_subcommand("merge", "Fold shard indexes (vidx index --shard K/N) into one index");
  sub->footer(
      "Each shard is merged in one transaction: an interrupted merge leaves OUT as it was before that shard,\n"
      "and merging a shard again changes nothing. A video in two indexes keeps the newer run (and says so);\n"
      "if the two were recognised with different models the shard is refused unless --replace.\n"
      "Example:\n  vidx merge archive.db shard-*.db\n  vidx videos --db archive.db --json   # each video's shard and "
      "run");
  sub->add_option("out", o->out_path, "the merged index (created if missing)")->required();
  sub->add_option("shards", o->shards, "shard indexes to fold in, in order")->required()->check(ReadableFile());
  sub->add_flag("--replace", o->merge.replace,
                "accept a video recognised with another model than the output's copy (the newer run is kept)");
  sub->add_flag("--json", o->json, "print the report as JSON");
  sub->add_flag("-q,--quiet", o->quiet, "no line per shard, only the summary");
  return [o, &ctx]() { return RunMergeCommand(*o, ctx); };
}

}  // namespace vidx
