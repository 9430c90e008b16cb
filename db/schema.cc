#include "db/schema.h"

namespace vidx {
namespace {

// Version 1: the whole product's tables. Times are ms from the start of the
// video; wall-clock times are ISO 8601 UTC text. Rows that belong to a video
// cascade from it, so re-indexing deletes and re-inserts them in one
// transaction.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE runs (
  id               INTEGER PRIMARY KEY,
  command          TEXT NOT NULL,                 -- index | rescore | train
  software_version TEXT NOT NULL,
  options_json     TEXT NOT NULL,                 -- every option in force, as JSON
  model_id         INTEGER REFERENCES models(id) ON DELETE SET NULL,
  started_at       TEXT NOT NULL,
  finished_at      TEXT,
  status           TEXT NOT NULL CHECK (status IN ('running', 'finished', 'interrupted', 'failed')),
  pid              INTEGER,
  host             TEXT,
  summary_json     TEXT
);

CREATE TABLE cameras (
  id               INTEGER PRIMARY KEY,
  name             TEXT NOT NULL,
  source_path      TEXT,
  width            INTEGER,
  height           INTEGER,
  calibration_json TEXT NOT NULL,
  fingerprint      TEXT NOT NULL UNIQUE,
  created_at       TEXT NOT NULL
);

CREATE TABLE videos (
  id           INTEGER PRIMARY KEY,
  path         TEXT NOT NULL UNIQUE,
  size_bytes   INTEGER NOT NULL,
  mtime_ns     INTEGER NOT NULL,
  fingerprint  TEXT NOT NULL,
  fps          REAL,
  frame_count  INTEGER,
  width        INTEGER,
  height       INTEGER,
  duration_ms  REAL,
  status       TEXT NOT NULL CHECK (status IN ('indexed', 'partial', 'failed')),
  error        TEXT,
  indexed_at   TEXT NOT NULL,
  run_id       INTEGER REFERENCES runs(id) ON DELETE SET NULL,
  camera_id    INTEGER REFERENCES cameras(id) ON DELETE SET NULL
);

CREATE TABLE tracks (
  id              INTEGER PRIMARY KEY,
  video_id        INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
  local_id        INTEGER NOT NULL,
  kind            TEXT NOT NULL,
  first_frame     INTEGER NOT NULL,
  last_frame      INTEGER NOT NULL,
  start_ms        REAL NOT NULL,
  end_ms          REAL NOT NULL,
  num_points      INTEGER NOT NULL,
  path_length_px  REAL NOT NULL,
  path_length_m   REAL,
  mean_speed_mps  REAL,
  mean_width_px   REAL NOT NULL,
  mean_height_px  REAL NOT NULL,
  run_id          INTEGER REFERENCES runs(id) ON DELETE SET NULL,
  UNIQUE (video_id, local_id)
);
CREATE INDEX tracks_by_time ON tracks(video_id, start_ms);

CREATE TABLE track_points (
  track_id     INTEGER NOT NULL REFERENCES tracks(id) ON DELETE CASCADE,
  frame_index  INTEGER NOT NULL,
  time_ms      REAL NOT NULL,
  x_px         REAL NOT NULL,
  y_px         REAL NOT NULL,
  w_px         REAL NOT NULL,
  h_px         REAL NOT NULL,
  world_x_m    REAL,
  world_y_m    REAL,
  vx           REAL NOT NULL,  -- m/s when world_* is set, else px/s
  vy           REAL NOT NULL,
  covered      REAL NOT NULL,
  PRIMARY KEY (track_id, frame_index)
) WITHOUT ROWID;

CREATE TABLE blob_events (
  id           INTEGER PRIMARY KEY,
  video_id     INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
  frame_index  INTEGER NOT NULL,
  time_ms      REAL NOT NULL,
  kind         TEXT NOT NULL CHECK (kind IN ('appear', 'vanish', 'split', 'merge')),
  x_px REAL NOT NULL, y_px REAL NOT NULL, w_px REAL NOT NULL, h_px REAL NOT NULL,
  parts        INTEGER NOT NULL,
  track_id     INTEGER REFERENCES tracks(id) ON DELETE SET NULL
);
CREATE INDEX blob_events_by_video ON blob_events(video_id, frame_index);
CREATE INDEX blob_events_by_track ON blob_events(track_id);

CREATE TABLE models (
  id              INTEGER PRIMARY KEY,
  name            TEXT NOT NULL,
  version         INTEGER NOT NULL,
  labels_json     TEXT NOT NULL,
  options_json    TEXT NOT NULL,
  provenance_json TEXT NOT NULL,   -- how it was made: data, sample ids, software version
  data            BLOB NOT NULL,   -- the serialised model (recognizer/action_model.h)
  created_at      TEXT NOT NULL,
  UNIQUE (name, version)
);

CREATE TABLE segments (
  id           INTEGER PRIMARY KEY,
  video_id     INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
  track_id     INTEGER NOT NULL REFERENCES tracks(id) ON DELETE CASCADE,
  label        TEXT NOT NULL,
  start_frame  INTEGER NOT NULL,
  end_frame    INTEGER NOT NULL,
  start_ms     REAL NOT NULL,
  end_ms       REAL NOT NULL,
  score        REAL NOT NULL,
  margin       REAL NOT NULL,
  model_id     INTEGER REFERENCES models(id) ON DELETE SET NULL,
  run_id       INTEGER REFERENCES runs(id) ON DELETE SET NULL
);
-- Covering for `vidx search LABEL` (best first, with duration/time/video
-- filters) and for the per-label totals of `vidx labels`.
CREATE INDEX segments_by_label ON segments(label, score DESC, start_ms, end_ms, video_id);
CREATE INDEX segments_by_track ON segments(track_id);
CREATE INDEX segments_by_video ON segments(video_id, start_ms);

CREATE TABLE samples (
  id           INTEGER PRIMARY KEY,
  label        TEXT NOT NULL,
  performer    TEXT,
  source_kind  TEXT NOT NULL CHECK (source_kind IN ('segment', 'clip', 'dataset')),
  source_path  TEXT NOT NULL,      -- the video or clip file the frames come from
  video_id     INTEGER REFERENCES videos(id) ON DELETE SET NULL,
  segment_id   INTEGER REFERENCES segments(id) ON DELETE SET NULL,
  track_local_id INTEGER,
  start_ms     REAL,
  end_ms       REAL,
  boxes_json   TEXT,               -- the person's box per frame, when known
  original_label TEXT,             -- the label the model gave, when relabelled
  created_at   TEXT NOT NULL
);
CREATE INDEX samples_by_label ON samples(label);
CREATE INDEX samples_by_segment ON samples(segment_id);
CREATE INDEX samples_by_video ON samples(video_id);
)sql";

// Version 2: per-label, per-video segment totals kept by triggers, so that
// `vidx labels` reads a few rows per label instead of scanning every segment
// (455 ms on an index of one million segments with version 1).
constexpr const char* kSchemaV2 = R"sql(
CREATE TABLE label_stats (
  label     TEXT NOT NULL,
  video_id  INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
  segments  INTEGER NOT NULL,
  total_ms  REAL NOT NULL,
  PRIMARY KEY (label, video_id)
) WITHOUT ROWID;
CREATE INDEX label_stats_by_video ON label_stats(video_id);

INSERT INTO label_stats (label, video_id, segments, total_ms)
  SELECT label, video_id, count(*), sum(end_ms - start_ms) FROM segments GROUP BY label, video_id;

CREATE TRIGGER segments_stats_insert AFTER INSERT ON segments BEGIN
  INSERT INTO label_stats (label, video_id, segments, total_ms)
    VALUES (new.label, new.video_id, 1, new.end_ms - new.start_ms)
    ON CONFLICT (label, video_id) DO UPDATE SET segments = segments + 1, total_ms = total_ms + excluded.total_ms;
END;

CREATE TRIGGER segments_stats_delete AFTER DELETE ON segments BEGIN
  UPDATE label_stats SET segments = segments - 1, total_ms = total_ms - (old.end_ms - old.start_ms)
    WHERE label = old.label AND video_id = old.video_id;
  DELETE FROM label_stats WHERE label = old.label AND video_id = old.video_id AND segments <= 0;
END;

CREATE TRIGGER segments_stats_update AFTER UPDATE OF label, video_id, start_ms, end_ms ON segments BEGIN
  UPDATE label_stats SET segments = segments - 1, total_ms = total_ms - (old.end_ms - old.start_ms)
    WHERE label = old.label AND video_id = old.video_id;
  DELETE FROM label_stats WHERE label = old.label AND video_id = old.video_id AND segments <= 0;
  INSERT INTO label_stats (label, video_id, segments, total_ms)
    VALUES (new.label, new.video_id, 1, new.end_ms - new.start_ms)
    ON CONFLICT (label, video_id) DO UPDATE SET segments = segments + 1, total_ms = total_ms + excluded.total_ms;
END;
)sql";

// Version 3: each track's path simplified for questions asked in places
// (core/track_path.h), so that zones and lines over 1,000 hours read a few
// points per track instead of every frame's. Tracks stored before this
// version have no row; readers simplify their points when asked.
constexpr const char* kSchemaV3 = R"sql(
CREATE TABLE track_paths (
  track_id  INTEGER PRIMARY KEY REFERENCES tracks(id) ON DELETE CASCADE,
  points    BLOB NOT NULL   -- EncodeTrackPath (core/track_path.h)
);
)sql";

// Version 4: provenance of runs folded in from other indexes by `vidx merge`
// (db/merge.h). A merged run keeps a key that names it in every index it
// reaches (the host, process, start time and id where it ran), the file it
// was merged from and its id there; the videos, tracks and segments it made
// point to it as before. Local runs leave these NULL.
constexpr const char* kSchemaV4 = R"sql(
ALTER TABLE runs ADD COLUMN origin TEXT;
ALTER TABLE runs ADD COLUMN source_db TEXT;
ALTER TABLE runs ADD COLUMN source_run_id INTEGER;
ALTER TABLE runs ADD COLUMN merged_at TEXT;
CREATE UNIQUE INDEX runs_by_origin ON runs(origin);
)sql";

}  // namespace

const std::vector<Migration>& IndexMigrations() {
  static const std::vector<Migration> migrations = {
      {1, kSchemaV1},
      {2, kSchemaV2},
      {3, kSchemaV3},
      {4, kSchemaV4},
  };
  return migrations;
}

int LatestSchemaVersion() { return IndexMigrations().back().version; }

}  // namespace vidx
