#include "testing/index_content.h"

#include <algorithm>
#include <memory>

#include "db/index_db.h"

namespace vidx::testing {
namespace {

// The rows of `sql` as text, one line per row (columns as SQLite's quote()).
std::string Rows(Database* db, const std::string& sql, std::map<std::string, std::string>* by_first = nullptr) {
  auto s = db->Prepare(sql);
  if (!s.ok()) return "error: " + s.status().message();
  std::string out;
  const int columns = (*s)->ColumnCount();
  while (true) {
    auto row = (*s)->Step();
    if (!row.ok()) return out + "error: " + row.status().message();
    if (!*row) break;
    std::string line;
    for (int c = by_first ? 1 : 0; c < columns; ++c) line += (*s)->ColumnText(c) + "|";
    if (by_first) {
      (*by_first)[(*s)->ColumnText(0)] += line + "\n";
    } else {
      out += line + "\n";
    }
  }
  return out;
}

}  // namespace

std::map<std::string, std::string> VideoContent(const std::string& db_path) {
  std::map<std::string, std::string> content;
  auto db = IndexDb::Open(db_path, IndexDb::Mode::kReadOnly);
  if (!db.ok()) return content;
  Database* d = (*db)->database();
  Rows(d, "SELECT path, 'V', status, frame_count, fps, width, height FROM videos ORDER BY path", &content);
  Rows(d,
       "SELECT v.path, 'T', t.local_id, t.kind, t.first_frame, t.last_frame, t.num_points, "
       "printf('%.6g', t.path_length_px) FROM tracks t JOIN videos v ON v.id = t.video_id "
       "ORDER BY v.path, t.local_id",
       &content);
  Rows(d,
       "SELECT v.path, 'P', t.local_id, p.frame_index, printf('%.6g %.6g %.6g %.6g', p.x_px, p.y_px, p.w_px, "
       "p.h_px) FROM track_points p JOIN tracks t ON t.id = p.track_id JOIN videos v ON v.id = t.video_id "
       "ORDER BY v.path, t.local_id, p.frame_index",
       &content);
  Rows(d,
       "SELECT v.path, 'S', t.local_id, s.label, s.start_frame, s.end_frame, printf('%.6g %.6g', s.score, "
       "s.margin) FROM segments s JOIN tracks t ON t.id = s.track_id JOIN videos v ON v.id = s.video_id "
       "ORDER BY v.path, t.local_id, s.start_frame, s.label",
       &content);
  return content;
}

Status WriteSyntheticShard(const std::string& path, const std::string& shard, int first_video, int videos,
                           int segments_per_video, int points_per_track) {
  static const char* kLabels[] = {"walk", "run", "unknown", "wave", "bend", "jack", "standing", "skip"};
  VIDX_ASSIGN_OR_RETURN(auto db, IndexDb::Open(path));
  ModelRecord model;
  model.name = "default";
  model.labels = {"walk", "run", "wave", "bend", "jack", "skip"};
  model.data = "synthetic model bytes";
  VIDX_ASSIGN_OR_RETURN(const int64_t model_id, db->FindOrAddModel(&model));
  const size_t slash = shard.find('/');
  const std::string options =
      "{\"shard\": {\"index\": " + shard.substr(0, slash) + ", \"count\": " + shard.substr(slash + 1) + "}}";
  VIDX_ASSIGN_OR_RETURN(const int64_t run, db->BeginRun("index", options, model_id));
  for (int i = 0; i < videos; ++i) {
    const int v = first_video + i;
    VideoIndexData d;
    d.info.path = "/archive/cam" + std::to_string(v % 8) + "/video" + std::to_string(v) + ".mp4";
    d.info.fingerprint = "synthetic-" + std::to_string(v);
    d.info.size_bytes = 1000000 + v;
    d.info.fps = 25;
    d.info.frame_count = 90000;
    d.info.width = 768;
    d.info.height = 576;
    d.run_id = run;
    d.model_id = model_id;
    const int tracks = std::max(1, segments_per_video / 10);
    for (int t = 1; t <= tracks; ++t) {
      Track track;
      track.local_id = t;
      track.kind = kTrackKindPedestrian;
      for (int p = 0; p < std::max(1, points_per_track); ++p) {
        TrackPoint point;
        point.frame_index = t * 20 + p;
        point.timestamp_ms = point.frame_index * 40.0;
        point.box = BoxPx{10.0 + (v * 7 + t * 3 + p) % 700, 100.0 + t % 300, 30, 80};
        track.points.push_back(point);
      }
      d.tracks.push_back(std::move(track));
    }
    for (int s = 0; s < segments_per_video; ++s) {
      const int h = (v * 7919 + s * 104729) % 100000;
      ActionSegment seg;
      seg.track_local_id = 1 + s % tracks;
      seg.label = kLabels[(h / 7) % 8];
      seg.start_ms = (h % 36000) * 100.0;
      seg.end_ms = seg.start_ms + 500 + h % 8000;
      seg.start_frame = static_cast<int64_t>(seg.start_ms / 40);
      seg.end_frame = static_cast<int64_t>(seg.end_ms / 40);
      seg.score = (h % 1000) / 1000.0;
      seg.margin = (h % 300) / 1000.0;
      d.segments.push_back(seg);
    }
    VIDX_RETURN_IF_ERROR(db->StoreVideo(d).status());
  }
  return db->FinishRun(run, "finished", "{}");
}

std::string DumpIndex(const std::string& db_path) {
  auto db = IndexDb::Open(db_path, IndexDb::Mode::kReadOnly);
  if (!db.ok()) return "error: " + db.status().message();
  Database* d = (*db)->database();
  std::string out;
  for (const char* table : {"runs", "cameras", "videos", "tracks", "track_points", "blob_events", "models", "segments",
                            "samples", "label_stats"}) {
    out += std::string("== ") + table + "\n" + Rows(d, std::string("SELECT * FROM ") + table + " ORDER BY 1, 2");
  }
  return out;
}

}  // namespace vidx::testing
