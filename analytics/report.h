// `vidx report`: one self-contained HTML page about an index or one video:
// the videos and their status, people over time as a chart, the heatmap, a
// timeline of action segments per track with a thumbnail of each person, the
// top search hits, and the command that reproduces each part. Pictures are
// embedded as data: URIs and the charts are inline SVG; no external asset,
// no network.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "analytics/pictures.h"
#include "analytics/zones_file.h"
#include "core/status.h"
#include "db/index_db.h"

namespace vidx {

struct ReportOptions {
  std::vector<int64_t> video_ids;   // Empty: every video of the index.
  std::string db_path = "vidx.db";  // As the user typed it, for the commands shown.
  std::string zones_file;           // Drawn on the heatmaps; empty = none.
  std::string track_kind = "pedestrian";
  double bucket_s = 0;                   // Chart bucket, s; 0 = about 40 buckets per video.
  int top_hits = 10;                     // Search hits listed.
  int max_timeline_tracks = 40;          // Longest tracks shown per video.
  int max_video_sections = 20;           // Videos with a section of their own (heatmap, timeline).
  std::vector<std::string> skip_labels;  // Labels left out of the top hits (e.g. standing).
  HeatmapOptions heatmap;
};

// Background picture of a video (the scene without people), or an error.
using BackgroundFn = std::function<StatusOr<cv::Mat>(const std::string& video_path)>;

// The page. A video whose footage cannot be read gets its section without
// pictures and a note saying why.
StatusOr<std::string> BuildHtmlReport(IndexDb* db, const ReportOptions& options, const BackgroundFn& background);

// Standard base64 (RFC 4648) of `bytes`, for data: URIs.
std::string Base64(const std::string& bytes);
// `text` with &, <, >, " and ' escaped for HTML.
std::string HtmlEscape(const std::string& text);

}  // namespace vidx
