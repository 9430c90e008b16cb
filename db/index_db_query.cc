// Reading the index: videos, tracks and their points, action segments and
// the label summary.
#include "db/index_db.h"

#include "db/track_paths.h"

namespace vidx {
namespace {

VideoRecord ReadVideoRow(const Statement& s) {
  VideoRecord v;
  v.id = s.ColumnInt(0);
  v.info.path = s.ColumnText(1);
  v.info.size_bytes = s.ColumnInt(2);
  v.info.mtime_ns = s.ColumnInt(3);
  v.info.fingerprint = s.ColumnText(4);
  v.info.fps = s.ColumnDouble(5);
  v.info.frame_count = s.ColumnInt(6);
  v.info.width = static_cast<int>(s.ColumnInt(7));
  v.info.height = static_cast<int>(s.ColumnInt(8));
  v.info.duration_ms = s.ColumnDouble(9);
  v.status = s.ColumnText(10);
  v.error = s.ColumnText(11);
  v.indexed_at = s.ColumnText(12);
  v.run_id = s.ColumnInt(13);
  if (!s.ColumnIsNull(14)) v.camera_id = s.ColumnInt(14);
  return v;
}

constexpr const char* kVideoColumns =
    "v.id, v.path, v.size_bytes, v.mtime_ns, v.fingerprint, v.fps, v.frame_count, v.width, v.height, "
    "v.duration_ms, v.status, v.error, v.indexed_at, v.run_id, v.camera_id";

}  // namespace

StatusOr<std::optional<VideoRecord>> IndexDb::FindVideo(const std::string& path) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached(std::string("SELECT ") + kVideoColumns + " FROM videos v WHERE v.path = ?1"));
  s->Bind(1, path);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<VideoRecord> result;
  if (row) result = ReadVideoRow(*s);
  s->Reset();
  return result;
}

StatusOr<std::set<int64_t>> IndexDb::VideosWithEstimatedCamera() {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT v.id FROM videos v JOIN cameras c ON c.id = v.camera_id "
                                    "WHERE json_valid(c.calibration_json) AND "
                                    "json_extract(c.calibration_json, '$.provenance.kind') = 'estimated'"));
  std::set<int64_t> ids;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    ids.insert(s->ColumnInt(0));
  }
  s->Reset();
  return ids;
}

StatusOr<std::vector<VideoRecord>> IndexDb::ListVideos() {
  VIDX_ASSIGN_OR_RETURN(
      Statement * s,
      db_->Cached(std::string("SELECT ") + kVideoColumns +
                  ", (SELECT count(*) FROM tracks t WHERE t.video_id = v.id), "
                  "CASE WHEN json_valid(r.options_json) AND json_extract(r.options_json, '$.shard.count') > 1 "
                  "THEN json_extract(r.options_json, '$.shard.index') || '/' || "
                  "json_extract(r.options_json, '$.shard.count') ELSE '' END, "
                  "coalesce(r.source_db, ''), coalesce(r.source_run_id, 0) "
                  "FROM videos v LEFT JOIN runs r ON r.id = v.run_id ORDER BY v.path"));
  std::vector<VideoRecord> videos;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    VideoRecord v = ReadVideoRow(*s);
    v.num_tracks = s->ColumnInt(15);
    v.shard = s->ColumnText(16);
    v.source_db = s->ColumnText(17);
    v.source_run_id = s->ColumnInt(18);
    videos.push_back(std::move(v));
  }
  s->Reset();
  return videos;
}

StatusOr<std::vector<int64_t>> IndexDb::ResolveVideos(const std::string& query) {
  // Suffix matching is done here rather than with LIKE so that '%' and '_'
  // in a user's file name are plain characters.
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached("SELECT id, path FROM videos ORDER BY path"));
  std::vector<int64_t> ids;
  const std::string suffix = "/" + query;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    const int64_t id = s->ColumnInt(0);
    const std::string path = s->ColumnText(1);
    const bool id_match = std::to_string(id) == query;
    const bool suffix_match =
        path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
    if (id_match || path == query || suffix_match) ids.push_back(id);
  }
  s->Reset();
  return ids;
}

StatusOr<std::vector<TrackRecord>> IndexDb::ListTracks(const TrackFilter& filter) {
  // Fixed fragments per filter that is set (see SearchSegments); all values bound.
  std::string sql =
      "SELECT t.id, t.video_id, v.path, t.local_id, t.kind, t.first_frame, t.last_frame, t.start_ms, "
      "t.end_ms, t.num_points, t.path_length_px, t.path_length_m, t.mean_speed_mps, t.mean_width_px, "
      "t.mean_height_px FROM tracks t JOIN videos v ON v.id = t.video_id WHERE 1";
  AppendTrackFilterSql(filter, &sql);
  sql += " ORDER BY v.path, t.start_ms, t.local_id LIMIT ?6";
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(sql));
  BindTrackFilter(filter, s);
  s->Bind(6, filter.limit);
  std::vector<TrackRecord> tracks;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    TrackRecord t;
    t.id = s->ColumnInt(0);
    t.video_id = s->ColumnInt(1);
    t.video_path = s->ColumnText(2);
    t.local_id = s->ColumnInt(3);
    t.kind = s->ColumnText(4);
    t.first_frame = s->ColumnInt(5);
    t.last_frame = s->ColumnInt(6);
    t.start_ms = s->ColumnDouble(7);
    t.end_ms = s->ColumnDouble(8);
    t.num_points = s->ColumnInt(9);
    t.path_length_px = s->ColumnDouble(10);
    t.path_length_m = s->ColumnOptionalDouble(11);
    t.mean_speed_mps = s->ColumnOptionalDouble(12);
    t.mean_width_px = s->ColumnDouble(13);
    t.mean_height_px = s->ColumnDouble(14);
    tracks.push_back(std::move(t));
  }
  s->Reset();
  return tracks;
}

StatusOr<std::vector<TrackPoint>> IndexDb::LoadTrackPoints(int64_t track_id) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT frame_index, time_ms, x_px, y_px, w_px, h_px, world_x_m, world_y_m, "
                                    "vx, vy, covered FROM track_points WHERE track_id = ?1 ORDER BY frame_index"));
  s->Bind(1, track_id);
  std::vector<TrackPoint> points;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    TrackPoint p;
    p.frame_index = s->ColumnInt(0);
    p.timestamp_ms = s->ColumnDouble(1);
    p.box = BoxPx{s->ColumnDouble(2), s->ColumnDouble(3), s->ColumnDouble(4), s->ColumnDouble(5)};
    p.world_x_m = s->ColumnOptionalDouble(6);
    p.world_y_m = s->ColumnOptionalDouble(7);
    p.velocity_x = s->ColumnDouble(8);
    p.velocity_y = s->ColumnDouble(9);
    p.covered_fraction = s->ColumnDouble(10);
    points.push_back(p);
  }
  s->Reset();
  return points;
}

namespace {

constexpr const char* kSegmentColumns =
    "s.id, s.video_id, v.path, s.track_id, t.local_id, s.label, s.start_frame, s.end_frame, s.start_ms, "
    "s.end_ms, s.score, s.margin, s.model_id FROM segments s JOIN videos v ON v.id = s.video_id "
    "JOIN tracks t ON t.id = s.track_id";

SegmentRecord ReadSegmentRow(const Statement& s) {
  SegmentRecord r;
  r.id = s.ColumnInt(0);
  r.video_id = s.ColumnInt(1);
  r.video_path = s.ColumnText(2);
  r.track_id = s.ColumnInt(3);
  r.track_local_id = s.ColumnInt(4);
  r.label = s.ColumnText(5);
  r.start_frame = s.ColumnInt(6);
  r.end_frame = s.ColumnInt(7);
  r.start_ms = s.ColumnDouble(8);
  r.end_ms = s.ColumnDouble(9);
  r.score = s.ColumnDouble(10);
  r.margin = s.ColumnDouble(11);
  if (!s.ColumnIsNull(12)) r.model_id = s.ColumnInt(12);
  return r;
}

}  // namespace

namespace {

// Every row of a statement selecting kSegmentColumns; resets it.
StatusOr<std::vector<SegmentRecord>> CollectSegments(Statement* s) {
  std::vector<SegmentRecord> out;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    out.push_back(ReadSegmentRow(*s));
  }
  s->Reset();
  return out;
}

}  // namespace

StatusOr<std::vector<SegmentRecord>> IndexDb::SearchSegments(const SegmentFilter& filter) {
  // The statement is assembled from fixed fragments, one per filter that is
  // set, so that SQLite can use the (label, score DESC, ...) index (a
  // condition like "?1 = '' OR label = ?1" would defeat it). Every value is
  // bound; no user text reaches the SQL. Each combination is prepared once.
  std::string sql = std::string("SELECT ") + kSegmentColumns + " WHERE 1";
  if (!filter.label.empty()) sql += " AND s.label = ?1";
  if (!filter.video_ids.empty()) sql += " AND s.video_id IN (SELECT value FROM json_each(?2))";
  if (filter.min_score > 0) sql += " AND s.score >= ?3";
  if (filter.min_duration_ms > 0) sql += " AND (s.end_ms - s.start_ms) >= ?4";
  if (filter.from_ms) sql += " AND s.end_ms >= ?5";
  if (filter.to_ms) sql += " AND s.start_ms <= ?6";
  sql += filter.best_first ? " ORDER BY s.score DESC, s.id" : " ORDER BY v.path, s.start_ms, s.id";
  sql += " LIMIT ?7";
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(sql));
  if (!filter.label.empty()) s->Bind(1, filter.label);
  if (!filter.video_ids.empty()) s->Bind(2, IdsJson(filter.video_ids));
  if (filter.min_score > 0) s->Bind(3, filter.min_score);
  if (filter.min_duration_ms > 0) s->Bind(4, filter.min_duration_ms);
  if (filter.from_ms) s->Bind(5, *filter.from_ms);
  if (filter.to_ms) s->Bind(6, *filter.to_ms);
  s->Bind(7, filter.limit);
  return CollectSegments(s);
}

StatusOr<std::vector<Track>> IndexDb::LoadTracks(const TrackFilter& filter) {
  VIDX_ASSIGN_OR_RETURN(const std::vector<TrackRecord> records, ListTracks(filter));
  std::vector<Track> tracks;
  tracks.reserve(records.size());
  for (const TrackRecord& r : records) {
    Track t;
    t.local_id = r.local_id;
    t.kind = r.kind;
    VIDX_ASSIGN_OR_RETURN(t.points, LoadTrackPoints(r.id));
    tracks.push_back(std::move(t));
  }
  return tracks;
}

StatusOr<std::vector<SegmentRecord>> IndexDb::ReviewQueue(const std::string& unknown_label,
                                                          const std::string& skip_label, double max_score,
                                                          const std::vector<int64_t>& video_ids, int64_t limit) {
  std::string sql =
      std::string("SELECT ") + kSegmentColumns + " WHERE (s.label = ?1 OR (s.label <> ?2 AND s.score < ?3))";
  if (!video_ids.empty()) sql += " AND s.video_id IN (SELECT value FROM json_each(?4))";
  sql +=
      " ORDER BY CASE WHEN s.label = ?1 THEN 0 ELSE 1 END, "
      "CASE WHEN s.label = ?1 THEN s.start_ms - s.end_ms ELSE s.score END, s.id LIMIT ?5";
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(sql));
  s->Bind(1, unknown_label).Bind(2, skip_label).Bind(3, max_score);
  if (!video_ids.empty()) s->Bind(4, IdsJson(video_ids));
  s->Bind(5, limit);
  return CollectSegments(s);
}

StatusOr<std::optional<SegmentRecord>> IndexDb::GetSegment(int64_t segment_id) {
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(std::string("SELECT ") + kSegmentColumns + " WHERE s.id = ?1"));
  s->Bind(1, segment_id);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<SegmentRecord> r;
  if (row) r = ReadSegmentRow(*s);
  s->Reset();
  return r;
}

StatusOr<std::vector<LabelSummary>> IndexDb::ListLabels() {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT label, sum(segments), sum(total_ms), count(*) FROM label_stats "
                                    "GROUP BY label ORDER BY sum(total_ms) DESC, label"));
  std::vector<LabelSummary> out;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    out.push_back({s->ColumnText(0), s->ColumnInt(1), s->ColumnDouble(2), s->ColumnInt(3)});
  }
  s->Reset();
  return out;
}

}  // namespace vidx
