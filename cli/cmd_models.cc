// vidx models : the action models in the index, newest first, with provenance.
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "db/index_db.h"

namespace vidx {
namespace {

struct ModelsOptions {
  std::string db_path = "vidx.db";
  bool json = false;
};

int RunModels(const ModelsOptions& o, CliContext& ctx) {
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto models = (*db)->ListModels();
  if (!models.ok()) return ReportError(ctx, models.status());
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const ModelRecord& m : *models) {
      j.push_back({{"id", m.id},
                   {"name", m.name},
                   {"version", m.version},
                   {"labels", m.labels},
                   {"created_at", m.created_at},
                   {"provenance", nlohmann::json::parse(m.provenance_json, nullptr, false)}});
    }
    ctx.out << j.dump(2) << std::endl;
    return kExitOk;
  }
  if (models->empty()) {
    ctx.out << "No models in " << o.db_path << " yet (`vidx index` stores the default model on first use; "
            << "`vidx train` adds yours).\n";
    return kExitOk;
  }
  Table t({"ID", "NAME", "VERSION", "LABELS", "CREATED"});
  t.RightAlign(0);
  t.RightAlign(2);
  for (const ModelRecord& m : *models) {
    std::string labels;
    for (const std::string& l : m.labels) labels += (labels.empty() ? "" : ",") + l;
    t.AddRow({std::to_string(m.id), m.name, std::to_string(m.version), labels, m.created_at.substr(0, 19)});
  }
  t.Print(ctx.out);
  return kExitOk;
}

}  // namespace

CommandFn RegisterModelsCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<ModelsOptions>();
  CLI::App* sub = app.add_subcommand("models", "List the action models stored in the index, newest first");
  AddDbOption(sub, &o->db_path);
  sub->add_flag("--json", o->json, "JSON, with each model's provenance");
  return [o, &ctx]() { return RunModels(*o, ctx); };
}

}  // namespace vidx
