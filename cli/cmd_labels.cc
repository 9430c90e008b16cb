// vidx labels : the action labels in the index with counts and total time.
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "db/index_db.h"

namespace vidx {
namespace {

struct LabelsOptions {
  std::string db_path = "vidx.db";
  bool json = false;
};

int RunLabels(const LabelsOptions& o, CliContext& ctx) {
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto labels = (*db)->ListLabels();
  if (!labels.ok()) return ReportError(ctx, labels.status());
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const LabelSummary& l : *labels) {
      j.push_back({{"label", l.label}, {"segments", l.segments}, {"total_ms", l.total_ms}, {"videos", l.videos}});
    }
    ctx.out << j.dump(2) << std::endl;
    return kExitOk;
  }
  if (labels->empty()) {
    ctx.out << "No action segments in " << o.db_path << ".\n";
    return kExitOk;
  }
  Table t({"LABEL", "SEGMENTS", "TOTAL TIME", "VIDEOS"});
  for (size_t c : {1, 2, 3}) t.RightAlign(c);
  for (const LabelSummary& l : *labels) {
    t.AddRow({l.label, std::to_string(l.segments), FormatDuration(l.total_ms), std::to_string(l.videos)});
  }
  t.Print(ctx.out);
  return kExitOk;
}

}  // namespace

CommandFn RegisterLabelsCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<LabelsOptions>();
  CLI::App* sub = app.add_subcommand("labels", "List the action labels in the index with counts and total time");
  AddDbOption(sub, &o->db_path);
  sub->add_flag("--json", o->json, "print JSON");
  return [o, &ctx]() { return RunLabels(*o, ctx); };
}

}  // namespace vidx
