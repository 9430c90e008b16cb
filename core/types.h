// Value types that cross folders: boxes, track points, tracks, blob events,
// action segments and video facts. Plain aggregates, no behaviour beyond
// small geometric helpers.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vidx {

// Axis-aligned box in image pixels; origin at the top-left image corner,
// x to the right, y down. Width and height are >= 0.
struct BoxPx {
  double x = 0;
  double y = 0;
  double w = 0;
  double h = 0;

  double Area() const { return w * h; }
  double Right() const { return x + w; }
  double Bottom() const { return y + h; }
  double CenterX() const { return x + 0.5 * w; }
  double CenterY() const { return y + 0.5 * h; }
};

// Area of the intersection of two boxes (0 if disjoint).
double IntersectionArea(const BoxPx& a, const BoxPx& b);
// Intersection over union, in [0, 1]; 0 when both boxes are empty.
double IoU(const BoxPx& a, const BoxPx& b);

// One observation of a tracked object in one frame.
struct TrackPoint {
  int64_t frame_index = 0;          // 0-based index of the decoded frame.
  double timestamp_ms = 0;          // Presentation time of the frame from the stream.
  BoxPx box;                        // Image box of the whole object.
  std::optional<double> world_x_m;  // Ground position (calibrated camera only).
  std::optional<double> world_y_m;
  double velocity_x = 0;  // Image px/s, or m/s on the ground when world_* is set.
  double velocity_y = 0;
  double covered_fraction = 1;  // Share of the object's box covered by its blobs, [0, 1].
};

// Kinds of tracked objects.
inline constexpr const char* kTrackKindBlob = "blob";
inline constexpr const char* kTrackKindPedestrian = "pedestrian";
inline constexpr const char* kTrackKindVehicle = "vehicle";

// A trajectory of one object within one video. Points are ordered by frame,
// at most one per frame.
struct Track {
  int64_t local_id = 0;  // 1-based id, unique within the video.
  std::string kind = kTrackKindBlob;
  std::vector<TrackPoint> points;

  int64_t FirstFrame() const { return points.empty() ? -1 : points.front().frame_index; }
  int64_t LastFrame() const { return points.empty() ? -1 : points.back().frame_index; }
  double DurationMs() const { return points.empty() ? 0 : points.back().timestamp_ms - points.front().timestamp_ms; }
};

// A change in the blob graph between two frames (thesis §3.2.2).
enum class BlobEventKind { kAppear, kVanish, kSplit, kMerge };
const char* BlobEventKindName(BlobEventKind kind);

struct BlobEvent {
  int64_t frame_index = 0;  // The frame in which the new blob set is seen.
  double timestamp_ms = 0;
  BlobEventKind kind = BlobEventKind::kAppear;
  BoxPx box;                   // Box of the blob that appeared/vanished/split/was formed by the merge.
  int parts = 1;               // Number of blobs on the other side (children of a split, parents of a merge).
  int64_t track_local_id = 0;  // Track the blob belongs to, 0 if none.
};

// A labelled interval along one track (recognizer output, chapter 4).
struct ActionSegment {
  int64_t track_local_id = 0;
  std::string label;
  int64_t start_frame = 0;  // Inclusive.
  int64_t end_frame = 0;    // Inclusive.
  double start_ms = 0;
  double end_ms = 0;
  double score = 0;   // Higher is better, [0, 1].
  double margin = 0;  // Distance margin over the runner-up class.
};

// Facts about a video file and its stream.
struct VideoInfo {
  std::string path;  // Absolute, normalised path.
  int64_t size_bytes = 0;
  int64_t mtime_ns = 0;     // Modification time, ns since the Unix epoch.
  std::string fingerprint;  // Content fingerprint (hex), see indexer/fingerprint.h.
  double fps = 0;           // As the container announces it.
  int64_t frame_count = 0;  // Frames decoded (or announced, before decoding).
  int width = 0;
  int height = 0;
  double pixel_aspect = 1.0;  // Sample aspect ratio: a pixel's width / its height.
  double duration_ms = 0;
};

// Counters a component reports about one video (e.g. "frames", "blobs",
// "graph_bound_hits"), stored as the run's summary.
using Summary = std::map<std::string, double>;

}  // namespace vidx
