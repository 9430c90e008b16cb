// Writing a video's rows: StoreVideo replaces everything stored for one video
// in one transaction; ReplaceSegments replaces only its action segments.
#include "db/index_db.h"

#include <cmath>
#include <map>

#include "db/track_paths.h"

namespace vidx {
namespace {

// Summary figures of a track, stored with it so that listing and filtering
// never has to read the points.
struct TrackFigures {
  double path_length_px = 0;
  std::optional<double> path_length_m;
  std::optional<double> mean_speed_mps;
  double mean_width_px = 0;
  double mean_height_px = 0;
};

TrackFigures ComputeFigures(const Track& track) {
  TrackFigures f;
  double world_length = 0;
  bool all_world = !track.points.empty();
  for (size_t i = 0; i < track.points.size(); ++i) {
    const TrackPoint& p = track.points[i];
    f.mean_width_px += p.box.w;
    f.mean_height_px += p.box.h;
    if (!p.world_x_m || !p.world_y_m) all_world = false;
    if (i == 0) continue;
    const TrackPoint& q = track.points[i - 1];
    // The foot point (bottom centre) is where the object touches the ground.
    f.path_length_px += std::hypot(p.box.CenterX() - q.box.CenterX(), p.box.Bottom() - q.box.Bottom());
    if (all_world) world_length += std::hypot(*p.world_x_m - *q.world_x_m, *p.world_y_m - *q.world_y_m);
  }
  if (!track.points.empty()) {
    f.mean_width_px /= track.points.size();
    f.mean_height_px /= track.points.size();
  }
  if (all_world) {
    f.path_length_m = world_length;
    const double seconds = track.DurationMs() / 1000.0;
    if (seconds > 0) f.mean_speed_mps = world_length / seconds;
  }
  return f;
}

// Upserts the video's row (keyed on its path) and returns its id.
StatusOr<int64_t> UpsertVideoRow(Database* db, const VideoIndexData& data) {
  const VideoInfo& info = data.info;
  VIDX_ASSIGN_OR_RETURN(
      Statement * upsert,
      db->Cached("INSERT INTO videos (path, size_bytes, mtime_ns, fingerprint, fps, frame_count, width, height, "
                 "duration_ms, status, error, indexed_at, run_id, camera_id) "
                 "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14) "
                 "ON CONFLICT (path) DO UPDATE SET size_bytes = excluded.size_bytes, mtime_ns = excluded.mtime_ns, "
                 "fingerprint = excluded.fingerprint, fps = excluded.fps, frame_count = excluded.frame_count, "
                 "width = excluded.width, height = excluded.height, duration_ms = excluded.duration_ms, "
                 "status = excluded.status, error = excluded.error, indexed_at = excluded.indexed_at, "
                 "run_id = excluded.run_id, camera_id = excluded.camera_id RETURNING id"));
  upsert->Bind(1, info.path).Bind(2, info.size_bytes).Bind(3, info.mtime_ns).Bind(4, info.fingerprint);
  upsert->Bind(5, info.fps).Bind(6, info.frame_count).Bind(7, info.width).Bind(8, info.height);
  upsert->Bind(9, info.duration_ms).Bind(10, data.status);
  if (data.error.empty())
    upsert->BindNull(11);
  else
    upsert->Bind(11, data.error);
  upsert->Bind(12, UtcNowIso8601());
  if (data.run_id > 0)
    upsert->Bind(13, data.run_id);
  else
    upsert->BindNull(13);
  if (data.camera_id)
    upsert->Bind(14, *data.camera_id);
  else
    upsert->BindNull(14);
  VIDX_ASSIGN_OR_RETURN(bool row, upsert->Step());
  if (!row) return Status::Internal("upsert of video returned no id");
  const int64_t video_id = upsert->ColumnInt(0);
  upsert->Reset();
  return video_id;
}

// Deletes the rows derived from a video (points cascade from tracks).
Status DeleteDerivedRows(Database* db, int64_t video_id) {
  for (const char* table : {"segments", "blob_events", "tracks"}) {
    VIDX_ASSIGN_OR_RETURN(Statement * del, db->Cached(std::string("DELETE FROM ") + table + " WHERE video_id = ?1"));
    del->Bind(1, video_id);
    VIDX_RETURN_IF_ERROR(del->Run());
  }
  return Status::Ok();
}

// Inserts the tracks with their figures, paths and points; returns the row id
// of each local track id.
StatusOr<std::map<int64_t, int64_t>> InsertTracks(Database* db, int64_t video_id, const VideoIndexData& data) {
  VIDX_ASSIGN_OR_RETURN(
      Statement * ins_track,
      db->Cached("INSERT INTO tracks (video_id, local_id, kind, first_frame, last_frame, start_ms, end_ms, "
                 "num_points, path_length_px, path_length_m, mean_speed_mps, mean_width_px, mean_height_px, run_id) "
                 "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)"));
  VIDX_ASSIGN_OR_RETURN(
      Statement * ins_point,
      db->Cached("INSERT INTO track_points (track_id, frame_index, time_ms, x_px, y_px, w_px, h_px, world_x_m, "
                 "world_y_m, vx, vy, covered) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)"));
  std::map<int64_t, int64_t> track_ids;  // local id -> row id
  for (const Track& track : data.tracks) {
    if (track.points.empty())
      return Status::InvalidArgument("track " + std::to_string(track.local_id) + " has no points");
    const TrackFigures f = ComputeFigures(track);
    ins_track->Bind(1, video_id).Bind(2, track.local_id).Bind(3, track.kind);
    ins_track->Bind(4, track.FirstFrame()).Bind(5, track.LastFrame());
    ins_track->Bind(6, track.points.front().timestamp_ms).Bind(7, track.points.back().timestamp_ms);
    ins_track->Bind(8, static_cast<int64_t>(track.points.size())).Bind(9, f.path_length_px);
    ins_track->Bind(10, f.path_length_m).Bind(11, f.mean_speed_mps);
    ins_track->Bind(12, f.mean_width_px).Bind(13, f.mean_height_px);
    if (data.run_id > 0)
      ins_track->Bind(14, data.run_id);
    else
      ins_track->BindNull(14);
    VIDX_RETURN_IF_ERROR(ins_track->Run().WithContext("storing track " + std::to_string(track.local_id)));
    const int64_t track_id = db->LastInsertRowId();
    track_ids[track.local_id] = track_id;
    VIDX_RETURN_IF_ERROR(StoreTrackPath(db, track_id, track));
    for (const TrackPoint& p : track.points) {
      ins_point->Bind(1, track_id).Bind(2, p.frame_index).Bind(3, p.timestamp_ms);
      ins_point->Bind(4, p.box.x).Bind(5, p.box.y).Bind(6, p.box.w).Bind(7, p.box.h);
      ins_point->Bind(8, p.world_x_m).Bind(9, p.world_y_m);
      ins_point->Bind(10, p.velocity_x).Bind(11, p.velocity_y).Bind(12, p.covered_fraction);
      VIDX_RETURN_IF_ERROR(ins_point->Run().WithContext("storing a point of track " + std::to_string(track.local_id)));
    }
  }
  return track_ids;
}

// Inserts the blob events, linked to their track's row where it has one.
Status InsertBlobEvents(Database* db, int64_t video_id, const std::vector<BlobEvent>& events,
                        const std::map<int64_t, int64_t>& track_ids) {
  VIDX_ASSIGN_OR_RETURN(
      Statement * ins_event,
      db->Cached("INSERT INTO blob_events (video_id, frame_index, time_ms, kind, x_px, y_px, w_px, h_px, parts, "
                 "track_id) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)"));
  for (const BlobEvent& e : events) {
    ins_event->Bind(1, video_id).Bind(2, e.frame_index).Bind(3, e.timestamp_ms);
    ins_event->Bind(4, std::string(BlobEventKindName(e.kind)));
    ins_event->Bind(5, e.box.x).Bind(6, e.box.y).Bind(7, e.box.w).Bind(8, e.box.h).Bind(9, e.parts);
    auto it = track_ids.find(e.track_local_id);
    if (it != track_ids.end())
      ins_event->Bind(10, it->second);
    else
      ins_event->BindNull(10);
    VIDX_RETURN_IF_ERROR(ins_event->Run());
  }
  return Status::Ok();
}

// Inserts action segments of one video; each must name one of its tracks
// (track_ids: local id -> row id). `video_name` says which video in the error.
Status InsertSegments(Database* db, int64_t video_id, const std::vector<ActionSegment>& segments,
                      const std::map<int64_t, int64_t>& track_ids, std::optional<int64_t> model_id, int64_t run_id,
                      const std::string& video_name) {
  VIDX_ASSIGN_OR_RETURN(
      Statement * ins,
      db->Cached("INSERT INTO segments (video_id, track_id, label, start_frame, end_frame, start_ms, end_ms, "
                 "score, margin, model_id, run_id) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)"));
  for (const ActionSegment& seg : segments) {
    auto it = track_ids.find(seg.track_local_id);
    if (it == track_ids.end()) {
      return Status::InvalidArgument("segment '" + seg.label + "' refers to track " +
                                     std::to_string(seg.track_local_id) + ", which is not in " + video_name);
    }
    ins->Bind(1, video_id).Bind(2, it->second).Bind(3, seg.label);
    ins->Bind(4, seg.start_frame).Bind(5, seg.end_frame).Bind(6, seg.start_ms).Bind(7, seg.end_ms);
    ins->Bind(8, seg.score).Bind(9, seg.margin);
    if (model_id)
      ins->Bind(10, *model_id);
    else
      ins->BindNull(10);
    if (run_id > 0)
      ins->Bind(11, run_id);
    else
      ins->BindNull(11);
    VIDX_RETURN_IF_ERROR(ins->Run());
  }
  return Status::Ok();
}

}  // namespace

StatusOr<int64_t> IndexDb::StoreVideo(const VideoIndexData& data) {
  VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::Begin(db_.get()));
  VIDX_ASSIGN_OR_RETURN(const int64_t video_id, UpsertVideoRow(db_.get(), data));
  // Derived rows are replaced whole.
  VIDX_RETURN_IF_ERROR(DeleteDerivedRows(db_.get(), video_id));
  VIDX_ASSIGN_OR_RETURN(const auto track_ids, InsertTracks(db_.get(), video_id, data));
  VIDX_RETURN_IF_ERROR(InsertBlobEvents(db_.get(), video_id, data.events, track_ids));
  VIDX_RETURN_IF_ERROR(
      InsertSegments(db_.get(), video_id, data.segments, track_ids, data.model_id, data.run_id, "this video"));
  VIDX_RETURN_IF_ERROR(txn->Commit());
  return video_id;
}

Status IndexDb::ReplaceSegments(int64_t video_id, const std::vector<ActionSegment>& segments,
                                std::optional<int64_t> model_id, int64_t run_id) {
  VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::Begin(db_.get()));
  VIDX_ASSIGN_OR_RETURN(Statement * tracks, db_->Cached("SELECT local_id, id FROM tracks WHERE video_id = ?1"));
  tracks->Bind(1, video_id);
  std::map<int64_t, int64_t> track_ids;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, tracks->Step());
    if (!row) break;
    track_ids[tracks->ColumnInt(0)] = tracks->ColumnInt(1);
  }
  tracks->Reset();
  VIDX_ASSIGN_OR_RETURN(Statement * exists, db_->Cached("SELECT 1 FROM videos WHERE id = ?1"));
  exists->Bind(1, video_id);
  VIDX_ASSIGN_OR_RETURN(bool found, exists->Step());
  exists->Reset();
  if (!found) return Status::NotFound("no video with id " + std::to_string(video_id) + " in the index");
  VIDX_ASSIGN_OR_RETURN(Statement * del, db_->Cached("DELETE FROM segments WHERE video_id = ?1"));
  del->Bind(1, video_id);
  VIDX_RETURN_IF_ERROR(del->Run());
  VIDX_RETURN_IF_ERROR(
      InsertSegments(db_.get(), video_id, segments, track_ids, model_id, run_id, "video " + std::to_string(video_id)));
  return txn->Commit();
}

}  // namespace vidx
