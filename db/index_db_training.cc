// What training reads and writes: the models and the labelled samples.
#include "db/index_db.h"

#include <nlohmann/json.hpp>

namespace vidx {
namespace {

ModelRecord ReadModelRow(const Statement& s, bool with_data) {
  ModelRecord m;
  m.id = s.ColumnInt(0);
  m.name = s.ColumnText(1);
  m.version = s.ColumnInt(2);
  const nlohmann::json labels = nlohmann::json::parse(s.ColumnText(3), nullptr, false);
  if (labels.is_array()) {
    for (const auto& l : labels) {
      if (l.is_string()) m.labels.push_back(l.get<std::string>());
    }
  }
  m.options_json = s.ColumnText(4);
  m.provenance_json = s.ColumnText(5);
  m.created_at = s.ColumnText(6);
  if (with_data) m.data = s.ColumnBlob(7);
  return m;
}

constexpr const char* kModelColumns = "id, name, version, labels_json, options_json, provenance_json, created_at";

}  // namespace

StatusOr<int64_t> IndexDb::AddModel(ModelRecord* model) {
  VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::Begin(db_.get()));
  VIDX_ASSIGN_OR_RETURN(Statement * max, db_->Cached("SELECT coalesce(max(version), 0) FROM models WHERE name = ?1"));
  max->Bind(1, model->name);
  VIDX_ASSIGN_OR_RETURN(bool row, max->Step());
  model->version = row ? max->ColumnInt(0) + 1 : 1;
  max->Reset();
  model->created_at = UtcNowIso8601();
  VIDX_ASSIGN_OR_RETURN(Statement * ins,
                        db_->Cached("INSERT INTO models (name, version, labels_json, options_json, provenance_json, "
                                    "data, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
  ins->Bind(1, model->name).Bind(2, model->version).Bind(3, nlohmann::json(model->labels).dump());
  ins->Bind(4, model->options_json.empty() ? std::string("{}") : model->options_json);
  ins->Bind(5, model->provenance_json.empty() ? std::string("{}") : model->provenance_json);
  ins->BindBlob(6, model->data).Bind(7, model->created_at);
  VIDX_RETURN_IF_ERROR(ins->Run());
  model->id = db_->LastInsertRowId();
  VIDX_RETURN_IF_ERROR(txn->Commit());
  return model->id;
}

StatusOr<int64_t> IndexDb::FindOrAddModel(ModelRecord* model) {
  VIDX_ASSIGN_OR_RETURN(
      Statement * s, db_->Cached("SELECT id, version FROM models WHERE name = ?1 AND length(data) = ?2 AND data = ?3 "
                                 "ORDER BY version DESC LIMIT 1"));
  s->Bind(1, model->name).Bind(2, static_cast<int64_t>(model->data.size())).BindBlob(3, model->data);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  if (row) {
    model->id = s->ColumnInt(0);
    model->version = s->ColumnInt(1);
    s->Reset();
    return model->id;
  }
  s->Reset();
  return AddModel(model);
}

StatusOr<std::optional<ModelRecord>> IndexDb::GetModel(int64_t model_id, bool with_data) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached(std::string("SELECT ") + kModelColumns + ", data FROM models WHERE id = ?1"));
  s->Bind(1, model_id);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<ModelRecord> m;
  if (row) m = ReadModelRow(*s, with_data);
  s->Reset();
  return m;
}

StatusOr<std::vector<ModelRecord>> IndexDb::ListModels() {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached(std::string("SELECT ") + kModelColumns + " FROM models ORDER BY id DESC"));
  std::vector<ModelRecord> out;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    out.push_back(ReadModelRow(*s, false));
  }
  s->Reset();
  return out;
}

StatusOr<std::optional<int64_t>> IndexDb::LatestModel(const std::string& name) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT id FROM models WHERE name = ?1 ORDER BY version DESC LIMIT 1"));
  s->Bind(1, name);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<int64_t> id;
  if (row) id = s->ColumnInt(0);
  s->Reset();
  return id;
}

StatusOr<int64_t> IndexDb::AddSample(const SampleRecord& r) {
  VIDX_ASSIGN_OR_RETURN(
      Statement * s,
      db_->Cached("INSERT INTO samples (label, performer, source_kind, source_path, video_id, segment_id, "
                  "track_local_id, start_ms, end_ms, boxes_json, original_label, created_at) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)"));
  s->Bind(1, r.label);
  if (r.performer.empty())
    s->BindNull(2);
  else
    s->Bind(2, r.performer);
  s->Bind(3, r.source_kind).Bind(4, r.source_path);
  if (r.video_id)
    s->Bind(5, *r.video_id);
  else
    s->BindNull(5);
  if (r.segment_id)
    s->Bind(6, *r.segment_id);
  else
    s->BindNull(6);
  if (r.track_local_id)
    s->Bind(7, *r.track_local_id);
  else
    s->BindNull(7);
  s->Bind(8, r.start_ms).Bind(9, r.end_ms);
  if (r.boxes_json.empty())
    s->BindNull(10);
  else
    s->Bind(10, r.boxes_json);
  if (r.original_label.empty())
    s->BindNull(11);
  else
    s->Bind(11, r.original_label);
  s->Bind(12, UtcNowIso8601());
  VIDX_RETURN_IF_ERROR(s->Run());
  return db_->LastInsertRowId();
}

StatusOr<std::vector<int64_t>> IndexDb::AddSamples(const std::vector<SampleRecord>& samples) {
  VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::Begin(db_.get()));
  std::vector<int64_t> ids;
  for (const SampleRecord& r : samples) {
    VIDX_ASSIGN_OR_RETURN(int64_t id, AddSample(r));
    ids.push_back(id);
  }
  VIDX_RETURN_IF_ERROR(txn->Commit());
  return ids;
}

StatusOr<std::vector<SampleRecord>> IndexDb::ListSamples(const std::string& label) {
  std::string sql =
      "SELECT id, label, coalesce(performer, ''), source_kind, source_path, video_id, segment_id, track_local_id, "
      "start_ms, end_ms, coalesce(boxes_json, ''), coalesce(original_label, ''), created_at FROM samples";
  if (!label.empty()) sql += " WHERE label = ?1";
  sql += " ORDER BY label, id";
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(sql));
  if (!label.empty()) s->Bind(1, label);
  std::vector<SampleRecord> out;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    SampleRecord r;
    r.id = s->ColumnInt(0);
    r.label = s->ColumnText(1);
    r.performer = s->ColumnText(2);
    r.source_kind = s->ColumnText(3);
    r.source_path = s->ColumnText(4);
    if (!s->ColumnIsNull(5)) r.video_id = s->ColumnInt(5);
    if (!s->ColumnIsNull(6)) r.segment_id = s->ColumnInt(6);
    if (!s->ColumnIsNull(7)) r.track_local_id = s->ColumnInt(7);
    r.start_ms = s->ColumnOptionalDouble(8);
    r.end_ms = s->ColumnOptionalDouble(9);
    r.boxes_json = s->ColumnText(10);
    r.original_label = s->ColumnText(11);
    r.created_at = s->ColumnText(12);
    out.push_back(std::move(r));
  }
  s->Reset();
  return out;
}

StatusOr<bool> IndexDb::RemoveSample(int64_t sample_id) {
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached("DELETE FROM samples WHERE id = ?1"));
  s->Bind(1, sample_id);
  VIDX_RETURN_IF_ERROR(s->Run());
  return sqlite3_changes(db_->handle()) > 0;
}

}  // namespace vidx
