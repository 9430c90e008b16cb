#include "cli/model_spec.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/files.h"
#include "core/json.h"
#include "core/limits.h"
#include "core/version.h"
#include "indexer/options_json.h"
#include "recognizer/action_model.h"

namespace vidx {
namespace fs = std::filesystem;

namespace {

std::string SelfDirectory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

StatusOr<std::string> ReadModelFile(const std::string& path) {
  return ReadTextFile(path, "model file", kMaxModelFileBytes);
}

bool AllDigits(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

StatusOr<ActionModelSetup> SetupFromBytes(const std::string& bytes, int64_t id, const std::string& description) {
  auto model = ParseActionModel(bytes);
  if (!model.ok()) return model.status().WithContext(description);
  ActionModelSetup setup;
  setup.classifier = std::make_shared<WindowClassifier>(*model);
  setup.model_id = id;
  setup.description = description;
  return setup;
}

// Stores a model file under `name` (no new version if the same bytes are there).
StatusOr<ActionModelSetup> SetupFromFile(IndexDb* db, const std::string& path, const std::string& name,
                                         const std::string& kind) {
  VIDX_ASSIGN_OR_RETURN(std::string bytes, ReadModelFile(path));
  auto model = ParseActionModel(bytes);
  if (!model.ok()) return model.status().WithContext(path);
  ModelRecord record;
  record.name = name;
  record.labels = model->labels;
  record.options_json = OptionsToJson(model->options).dump();
  nlohmann::json provenance = {{"file", fs::absolute(path).string()}, {"kind", kind}};
  // A provenance file beside the model (models/README.md) says how it was made.
  fs::path sidecar = fs::path(path);
  sidecar.replace_extension(".provenance.json");
  if (fs::exists(sidecar)) {
    auto text = ReadTextFile(sidecar.string(), "provenance file");
    auto made = text.ok() ? ParseJsonText(*text, sidecar.string()) : StatusOr<nlohmann::json>(text.status());
    if (made.ok()) provenance["made"] = *made;
  }
  record.provenance_json = provenance.dump();
  record.data = bytes;
  VIDX_ASSIGN_OR_RETURN(int64_t id, db->FindOrAddModel(&record));
  ActionModelSetup setup;
  setup.classifier = std::make_shared<WindowClassifier>(*model);
  setup.model_id = id;
  setup.description = record.name + " v" + std::to_string(record.version) + " (model " + std::to_string(id) + ")";
  return setup;
}

}  // namespace

std::string FindDefaultModelFile() {
  if (const char* env = std::getenv("VIDX_DEFAULT_MODEL"); env != nullptr && *env != '\0') return env;
  const std::string self = SelfDirectory();
  if (self.empty()) return "";
  for (const char* relative : {"../models/default.vidxmodel", "../share/vidx/default.vidxmodel"}) {
    const fs::path candidate = fs::path(self) / relative;
    std::error_code ec;
    if (fs::exists(candidate, ec)) return fs::weakly_canonical(candidate, ec).string();
  }
  return "";
}

StatusOr<ActionModelSetup> ResolveActionModel(IndexDb* db, const std::string& spec) {
  if (spec == "none") return ActionModelSetup{};
  if (spec.empty()) {
    const std::string path = FindDefaultModelFile();
    if (path.empty()) {
      return Status::NotFound(
          "the default action model was not found (looked in $VIDX_DEFAULT_MODEL and next to the vidx binary: "
          "../models/default.vidxmodel); build it with `make` or give --model FILE, or --model none to index "
          "without action recognition");
    }
    return SetupFromFile(db, path, "default", "default model shipped with vidx");
  }
  if (AllDigits(spec)) {
    const int64_t id = std::stoll(spec);
    VIDX_ASSIGN_OR_RETURN(auto record, db->GetModel(id));
    if (!record) return Status::NotFound("no model with id " + spec + " in " + db->path() + " (see `vidx models`)");
    return SetupFromBytes(record->data, id,
                          record->name + " v" + std::to_string(record->version) + " (model " + spec + ")");
  }
  std::error_code ec;
  if (fs::is_regular_file(spec, ec)) {
    return SetupFromFile(db, spec, fs::path(spec).stem().string(), "model file");
  }
  VIDX_ASSIGN_OR_RETURN(auto latest, db->LatestModel(spec));
  if (latest) {
    VIDX_ASSIGN_OR_RETURN(auto record, db->GetModel(*latest));
    return SetupFromBytes(
        record->data, *latest,
        record->name + " v" + std::to_string(record->version) + " (model " + std::to_string(*latest) + ")");
  }
  return Status::NotFound("'" + spec + "' is neither a model file, nor a model id or name in " + db->path() +
                          " (see `vidx models`)");
}

}  // namespace vidx
