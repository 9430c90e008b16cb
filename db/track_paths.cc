// Track paths (schema version 3) and the camera stored for a video.
#include "db/track_paths.h"

#include "core/track_path.h"
#include "db/index_db.h"

namespace vidx {

void AppendTrackFilterSql(const TrackFilter& filter, std::string* sql) {
  if (!filter.video_ids.empty()) *sql += " AND t.video_id IN (SELECT value FROM json_each(?1))";
  if (filter.min_duration_ms > 0) *sql += " AND (t.end_ms - t.start_ms) >= ?2";
  if (filter.from_ms) *sql += " AND t.end_ms >= ?3";
  if (filter.to_ms) *sql += " AND t.start_ms <= ?4";
  if (!filter.kind.empty()) *sql += " AND t.kind = ?5";
}

void BindTrackFilter(const TrackFilter& filter, Statement* s) {
  if (!filter.video_ids.empty()) s->Bind(1, IdsJson(filter.video_ids));
  if (filter.min_duration_ms > 0) s->Bind(2, filter.min_duration_ms);
  if (filter.from_ms) s->Bind(3, *filter.from_ms);
  if (filter.to_ms) s->Bind(4, *filter.to_ms);
  if (!filter.kind.empty()) s->Bind(5, filter.kind);
}

Status StoreTrackPath(Database* db, int64_t track_id, const Track& track) {
  VIDX_ASSIGN_OR_RETURN(Statement * s, db->Cached("INSERT INTO track_paths (track_id, points) VALUES (?1, ?2)"));
  s->Bind(1, track_id).BindBlob(2, EncodeTrackPath(SimplifyTrackPath(track)));
  return s->Run().WithContext("storing the path of track " + std::to_string(track.local_id));
}

StatusOr<std::vector<TrackPathRecord>> IndexDb::LoadTrackPaths(const TrackFilter& filter) {
  // An index older than version 3 (opened read-only) has no track_paths table.
  const bool stored = schema_version_ >= 3;
  std::string sql = "SELECT t.id, t.video_id, t.local_id, t.start_ms, t.end_ms, ";
  sql += stored ? "p.points FROM tracks t LEFT JOIN track_paths p ON p.track_id = t.id WHERE 1"
                : "NULL FROM tracks t WHERE 1";
  AppendTrackFilterSql(filter, &sql);
  sql += " ORDER BY t.video_id, t.start_ms, t.local_id";
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(sql));
  BindTrackFilter(filter, s);
  std::vector<TrackPathRecord> out;
  std::vector<size_t> missing;  // Tracks stored without a path.
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    TrackPathRecord r;
    r.track_id = s->ColumnInt(0);
    r.video_id = s->ColumnInt(1);
    r.local_id = s->ColumnInt(2);
    r.start_ms = s->ColumnDouble(3);
    r.end_ms = s->ColumnDouble(4);
    if (s->ColumnIsNull(5)) {
      missing.push_back(out.size());
    } else {
      auto points = DecodeTrackPath(s->ColumnBlob(5));
      if (!points.ok()) {
        s->Reset();
        return points.status().WithContext("track " + std::to_string(r.track_id));
      }
      r.points = std::move(*points);
    }
    out.push_back(std::move(r));
  }
  s->Reset();
  for (size_t i : missing) {
    Track track;
    VIDX_ASSIGN_OR_RETURN(track.points, LoadTrackPoints(out[i].track_id));
    out[i].points = SimplifyTrackPath(track);
  }
  std::vector<TrackPathRecord> kept;
  kept.reserve(out.size());
  for (TrackPathRecord& r : out) {
    if (!r.points.empty()) kept.push_back(std::move(r));
  }
  return kept;
}

StatusOr<std::optional<std::string>> IndexDb::CameraCalibrationJson(int64_t video_id) {
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached("SELECT c.calibration_json FROM videos v JOIN cameras c "
                                                   "ON c.id = v.camera_id WHERE v.id = ?1"));
  s->Bind(1, video_id);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<std::string> json;
  if (row) json = s->ColumnText(0);
  s->Reset();
  return json;
}

}  // namespace vidx
