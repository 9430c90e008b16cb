// Questions asked in places after indexing: entries, exits, people present
// and dwell time per zone, crossings per line and direction, per video and
// time bucket; answered from the stored track paths, without re-tracking.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analytics/place_events.h"
#include "analytics/zones_file.h"
#include "core/status.h"
#include "db/index_db.h"

namespace vidx {

struct PlaceQuery {
  TrackFilter filter;  // Which tracks (kind, videos, duration, time).
  PlaceEventOptions events;
  double bucket_s = 0;  // Bucket length, s; 0 = one bucket per video.
};

struct DwellStats {
  int64_t visits = 0;
  double mean_s = 0;
  double median_s = 0;
  double p90_s = 0;
};

struct ZoneBucketRow {
  int64_t video_id = 0;
  std::string video;
  std::string zone;
  double start_ms = 0;
  double end_ms = 0;
  int64_t entries = 0;     // Visits that began in the bucket.
  int64_t exits = 0;       // Visits that ended in the bucket.
  int64_t present = 0;     // People inside at some time in the bucket.
  double mean_inside = 0;  // People inside on average over the bucket.
  DwellStats dwell;        // Of the visits that began in the bucket.
};

struct LineBucketRow {
  int64_t video_id = 0;
  std::string video;
  std::string line;
  double start_ms = 0;
  double end_ms = 0;
  std::string forward_name;
  std::string backward_name;
  int64_t forward = 0;
  int64_t backward = 0;
};

struct PlaceReport {
  PlaceUnits units = PlaceUnits::kImagePx;
  std::vector<ZoneBucketRow> zones;  // By video, zone (file order), time.
  std::vector<LineBucketRow> lines;
  int64_t tracks = 0;       // Tracks read.
  int64_t path_points = 0;  // Their path points.
};

// Answers for every zone and line of `places`. Ground-metre places need every
// selected video to have a camera (given or estimated); InvalidArgument names
// the first that has none. Too many buckets (core/limits.h) is InvalidArgument.
StatusOr<PlaceReport> QueryPlaces(IndexDb* db, const PlaceSet& places, const PlaceQuery& query);

// The segments (of any track) that overlap a visit of zone `zone_name` by
// their track; order kept. NotFound when the file has no such zone.
StatusOr<std::vector<SegmentRecord>> SegmentsInZone(IndexDb* db, const PlaceSet& places, const std::string& zone_name,
                                                    const std::vector<SegmentRecord>& segments,
                                                    const PlaceEventOptions& options);

// Dwell statistics of durations in seconds (any order).
DwellStats ComputeDwell(std::vector<double> seconds);

// A bucket or duration the user typed: seconds ("90", "2.5"), or a number with
// a unit "s", "min" or "h" ("15min", "1h"). InvalidArgument otherwise.
StatusOr<double> ParseDurationSeconds(const std::string& text);

}  // namespace vidx
