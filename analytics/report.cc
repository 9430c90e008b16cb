#include "analytics/report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "analytics/render.h"
#include "core/version.h"

namespace vidx {
namespace {

constexpr int kChartWidth = 720, kChartHeight = 180;

std::string Clock(double ms) {
  const int64_t s = static_cast<int64_t>(std::floor(std::max(0.0, ms) / 1000));
  char b[32];
  if (s >= 3600)
    std::snprintf(b, sizeof b, "%lld:%02lld:%02lld", static_cast<long long>(s / 3600),
                  static_cast<long long>(s / 60 % 60), static_cast<long long>(s % 60));
  else
    std::snprintf(b, sizeof b, "%lld:%02lld", static_cast<long long>(s / 60), static_cast<long long>(s % 60));
  return b;
}

std::string Fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string Hex(const cv::Scalar& bgr) {
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(bgr[2]), static_cast<int>(bgr[1]),
                static_cast<int>(bgr[0]));
  return b;
}

std::string DataUri(const cv::Mat& image, const std::string& ext) {
  std::vector<uchar> bytes;
  if (image.empty() || !cv::imencode(ext, image, bytes)) return "";
  return std::string("data:image/") + (ext == ".png" ? "png" : "jpeg") + ";base64," +
         Base64(std::string(bytes.begin(), bytes.end()));
}

std::string Command(const std::string& text) {
  return "<p class=\"cmd\">Reproduce: <code>" + HtmlEscape(text) + "</code></p>\n";
}

std::string Quote(const std::string& s) {
  if (s.find_first_of(" '\"$\\") == std::string::npos) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A colour per label, stable across the page.
std::string LabelColor(const std::string& label) {
  size_t h = std::hash<std::string>{}(label);
  return Hex(IdentityColor(static_cast<int64_t>(h % 997)));
}

std::string VideosTable(const std::vector<const VideoRecord*>& videos) {
  std::ostringstream o;
  o << "<table id=\"videos\"><tr><th>video</th><th>status</th><th>duration</th><th>frames</th><th>size</th>"
       "<th>tracks</th><th>indexed</th><th>note</th></tr>\n";
  for (const VideoRecord* v : videos) {
    o << "<tr><td>" << HtmlEscape(v->info.path) << "</td><td class=\"st-" << HtmlEscape(v->status) << "\">"
      << HtmlEscape(v->status) << "</td><td>" << Clock(v->info.duration_ms) << "</td><td>" << v->info.frame_count
      << "</td><td>" << v->info.width << "x" << v->info.height << "</td><td>" << v->num_tracks << "</td><td>"
      << HtmlEscape(v->indexed_at) << "</td><td>" << HtmlEscape(v->error) << "</td></tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

// People present per bucket as an SVG bar chart.
std::string CountsChart(const VideoRecord& v, const std::vector<TrackRecord>& tracks, double bucket_s) {
  const double duration = std::max(1.0, v.info.duration_ms);
  const double bucket_ms = bucket_s > 0 ? 1000 * bucket_s : std::max(1000.0, std::ceil(duration / 40000) * 1000);
  const int n = std::clamp(static_cast<int>(std::ceil(duration / bucket_ms)), 1, 2000);
  std::vector<int> present(n, 0);
  for (const TrackRecord& t : tracks) {
    const int a = std::clamp(static_cast<int>(t.start_ms / bucket_ms), 0, n - 1);
    const int b = std::clamp(static_cast<int>(t.end_ms / bucket_ms), 0, n - 1);
    for (int i = a; i <= b; ++i) ++present[i];
  }
  const int top = std::max(1, *std::max_element(present.begin(), present.end()));
  const double left = 40, bottom = kChartHeight - 24, plot_w = kChartWidth - left - 10, plot_h = bottom - 10;
  std::ostringstream o;
  o << "<svg class=\"chart counts\" width=\"" << kChartWidth << "\" height=\"" << kChartHeight << "\" viewBox=\"0 0 "
    << kChartWidth << " " << kChartHeight << "\" role=\"img\" aria-label=\"people over time\">\n";
  o << "<line x1=\"" << left << "\" y1=\"" << bottom << "\" x2=\"" << left + plot_w << "\" y2=\"" << bottom
    << "\" class=\"axis\"/><line x1=\"" << left << "\" y1=\"10\" x2=\"" << left << "\" y2=\"" << bottom
    << "\" class=\"axis\"/>\n";
  for (int i = 0; i < n; ++i) {
    const double w = plot_w / n, h = plot_h * present[i] / top;
    o << "<rect class=\"bar\" x=\"" << Fixed(left + i * w, 1) << "\" y=\"" << Fixed(bottom - h, 1) << "\" width=\""
      << Fixed(std::max(0.5, w - 1), 1) << "\" height=\"" << Fixed(h, 1) << "\"><title>" << Clock(i * bucket_ms) << "-"
      << Clock(std::min(duration, (i + 1) * bucket_ms)) << ": " << present[i] << " people</title></rect>\n";
  }
  o << "<text x=\"" << left - 6 << "\" y=\"16\" text-anchor=\"end\">" << top << "</text><text x=\"" << left - 6
    << "\" y=\"" << bottom << "\" text-anchor=\"end\">0</text>\n";
  o << "<text x=\"" << left << "\" y=\"" << kChartHeight - 6 << "\">0:00</text><text x=\"" << left + plot_w << "\" y=\""
    << kChartHeight - 6 << "\" text-anchor=\"end\">" << Clock(duration) << "</text>\n</svg>\n";
  o << "<p class=\"note\">People present per " << Fixed(bucket_ms / 1000, 0) << " s (tracks of the kind shown).</p>\n";
  return o.str();
}

// One frame at `frame_index` (seeking), or empty.
cv::Mat FrameAt(cv::VideoCapture* capture, int64_t frame_index) {
  cv::Mat frame;
  capture->set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(frame_index));
  capture->read(frame);
  return frame;
}

std::string Thumbnail(cv::VideoCapture* capture, IndexDb* db, const TrackRecord& t) {
  if (!capture || !capture->isOpened()) return "";
  auto points = db->LoadTrackPoints(t.id);
  if (!points.ok() || points->empty()) return "";
  const TrackPoint& p = (*points)[points->size() / 2];
  const cv::Mat frame = FrameAt(capture, p.frame_index);
  if (frame.empty()) return "";
  const double m = 0.15 * p.box.h;
  cv::Rect box(cvRound(p.box.x - m), cvRound(p.box.y - m), cvRound(p.box.w + 2 * m), cvRound(p.box.h + 2 * m));
  box &= cv::Rect(0, 0, frame.cols, frame.rows);
  if (box.width < 2 || box.height < 2) return "";
  cv::Mat crop;
  const double scale = 72.0 / box.height;
  cv::resize(frame(box), crop, {}, scale, scale, cv::INTER_AREA);
  return DataUri(crop, ".jpg");
}

std::string Timeline(IndexDb* db, const VideoRecord& v, std::vector<TrackRecord> tracks,
                     const std::vector<SegmentRecord>& segments, int max_tracks) {
  std::sort(tracks.begin(), tracks.end(), [](const TrackRecord& a, const TrackRecord& b) {
    return a.DurationMs() != b.DurationMs() ? a.DurationMs() > b.DurationMs() : a.local_id < b.local_id;
  });
  const size_t total = tracks.size();
  const size_t shown = std::min<size_t>(total, std::max(0, max_tracks));
  tracks.resize(shown);
  std::sort(tracks.begin(), tracks.end(),
            [](const TrackRecord& a, const TrackRecord& b) { return a.start_ms < b.start_ms; });
  std::map<int64_t, std::vector<const SegmentRecord*>> by_track;
  std::map<std::string, int> labels;
  for (const SegmentRecord& s : segments) by_track[s.track_id].push_back(&s);
  cv::VideoCapture capture(v.info.path, cv::CAP_FFMPEG);
  const double duration = std::max(1.0, v.info.duration_ms);
  const double w = 600;
  std::ostringstream o;
  o << "<table class=\"timeline\"><tr><th>person</th><th>track</th><th>actions over " << Clock(duration)
    << "</th></tr>\n";
  for (const TrackRecord& t : tracks) {
    const std::string thumb = Thumbnail(&capture, db, t);
    o << "<tr><td>"
      << (thumb.empty()
              ? ""
              : "<img class=\"thumb\" alt=\"track " + std::to_string(t.local_id) + "\" src=\"" + thumb + "\">")
      << "</td><td>" << t.local_id << "<br><small>" << Clock(t.start_ms) << "-" << Clock(t.end_ms)
      << "</small></td><td>"
      << "<svg class=\"chart track\" width=\"" << w << "\" height=\"22\" viewBox=\"0 0 " << w << " 22\">"
      << "<rect class=\"life\" x=\"" << Fixed(w * t.start_ms / duration, 1) << "\" y=\"9\" width=\""
      << Fixed(std::max(1.0, w * t.DurationMs() / duration), 1) << "\" height=\"4\"/>";
    for (const SegmentRecord* s : by_track[t.id]) {
      ++labels[s->label];
      o << "<rect class=\"seg\" fill=\"" << LabelColor(s->label) << "\" x=\"" << Fixed(w * s->start_ms / duration, 1)
        << "\" y=\"3\" width=\"" << Fixed(std::max(1.0, w * s->DurationMs() / duration), 1)
        << "\" height=\"16\"><title>" << HtmlEscape(s->label) << " " << Clock(s->start_ms) << "-" << Clock(s->end_ms)
        << " (score " << Fixed(s->score, 2) << ", segment " << s->id << ")</title></rect>";
    }
    o << "</svg></td></tr>\n";
  }
  o << "</table>\n<p class=\"legend\">";
  for (const auto& [label, n] : labels) {
    o << "<span><i style=\"background:" << LabelColor(label) << "\"></i>" << HtmlEscape(label) << " (" << n
      << ")</span> ";
  }
  o << "</p>\n";
  if (shown < total) o << "<p class=\"note\">The " << shown << " longest of " << total << " tracks.</p>\n";
  if (total == 0) o << "<p class=\"note\">No tracks.</p>\n";
  return o.str();
}

StatusOr<std::string> VideoSection(IndexDb* db, const VideoRecord& v, const ReportOptions& o,
                                   const std::optional<PlaceSet>& places, const BackgroundFn& background) {
  TrackFilter filter;
  filter.video_ids = {v.id};
  filter.kind = o.track_kind;
  VIDX_ASSIGN_OR_RETURN(const std::vector<TrackRecord> tracks, db->ListTracks(filter));
  SegmentFilter sf;
  sf.video_ids = {v.id};
  sf.best_first = false;
  VIDX_ASSIGN_OR_RETURN(const std::vector<SegmentRecord> segments, db->SearchSegments(sf));
  const std::string base = v.info.path.substr(v.info.path.find_last_of('/') + 1);
  const std::string db_arg = o.db_path == "vidx.db" ? "" : " --db " + Quote(o.db_path);
  std::ostringstream s;
  s << "<section class=\"video\"><h2>" << HtmlEscape(base) << "</h2>\n<h3>People over time</h3>\n"
    << CountsChart(v, tracks, o.bucket_s)
    << Command("vidx count" + db_arg + " --video " + Quote(base) + " --kind " + o.track_kind + " --bucket " +
               Fixed(o.bucket_s > 0 ? o.bucket_s : std::max(1.0, std::ceil(v.info.duration_ms / 40000)), 0));
  s << "<h3>Where people were</h3>\n";
  auto bg = background(v.info.path);
  if (!bg.ok()) {
    s << "<p class=\"note\">No heatmap: " << HtmlEscape(bg.status().message()) << "</p>\n";
  } else {
    VIDX_ASSIGN_OR_RETURN(const std::vector<TrackPathRecord> paths, db->LoadTrackPaths(filter));
    VIDX_ASSIGN_OR_RETURN(const std::optional<Camera> camera, LoadVideoCamera(db, v));
    auto draw_places = [&](cv::Mat* canvas) { DrawPlaces(*places, camera, canvas); };
    cv::Mat heat = RenderHeatmap(*bg, paths, o.heatmap, camera ? "m/s" : "px/s", base,
                                 places ? std::function<void(cv::Mat*)>(draw_places) : nullptr);
    if (heat.cols > 900) cv::resize(heat, heat, {}, 900.0 / heat.cols, 900.0 / heat.cols, cv::INTER_AREA);
    s << "<img class=\"heatmap\" alt=\"heatmap of " << HtmlEscape(base) << "\" src=\"" << DataUri(heat, ".png")
      << "\">\n"
      << Command("vidx heatmap" + db_arg + " --video " + Quote(base) +
                 (o.zones_file.empty() ? "" : " --zones " + Quote(o.zones_file)) + " -o heatmap.png");
  }
  s << "<h3>Actions per person</h3>\n"
    << Timeline(db, v, tracks, segments, o.max_timeline_tracks)
    << Command("vidx tracks" + db_arg + " --video " + Quote(base) + " && vidx render " + Quote(base) + db_arg + " -o " +
               Quote(base + ".tracks.mp4"));
  s << "</section>\n";
  return s.str();
}

std::string TopHits(IndexDb* db, const ReportOptions& o, const std::string& db_arg) {
  SegmentFilter f;
  f.video_ids = o.video_ids;
  f.best_first = true;
  f.limit = 50 * static_cast<int64_t>(std::max(1, o.top_hits));  // Room for the skipped labels.
  auto all = db->SearchSegments(f);
  std::ostringstream s;
  s << "<section><h2>Top search hits</h2>\n";
  if (!all.ok()) return s.str() + "<p class=\"note\">" + HtmlEscape(all.status().message()) + "</p></section>\n";
  s << "<table "
       "id=\"hits\"><tr><th>segment</th><th>label</th><th>video</th><th>person</th><th>time</th><th>score</th></tr>\n";
  int n = 0;
  std::string first_label;
  for (const SegmentRecord& r : *all) {
    if (n >= o.top_hits) break;
    if (std::find(o.skip_labels.begin(), o.skip_labels.end(), r.label) != o.skip_labels.end()) continue;
    if (first_label.empty()) first_label = r.label;
    ++n;
    s << "<tr><td>" << r.id << "</td><td><i style=\"background:" << LabelColor(r.label) << "\"></i>"
      << HtmlEscape(r.label) << "</td><td>" << HtmlEscape(r.video_path.substr(r.video_path.find_last_of('/') + 1))
      << "</td><td>" << r.track_local_id << "</td><td>" << Clock(r.start_ms) << "-" << Clock(r.end_ms) << "</td><td>"
      << Fixed(r.score, 2) << "</td></tr>\n";
  }
  s << "</table>\n";
  if (n == 0)
    s << "<p class=\"note\">No action segments.</p>\n";
  else
    s << Command("vidx search " + Quote(first_label) + db_arg + " --limit " + std::to_string(o.top_hits) +
                 " && vidx clip SEGMENT -o clip.mp4" + db_arg);
  return s.str() + "</section>\n";
}

constexpr const char* kStyle = R"css(
body{font:14px/1.4 system-ui,sans-serif;margin:24px;color:#222;background:#fafafa}
h1{font-size:22px}h2{font-size:18px;border-bottom:1px solid #ccc;padding-bottom:4px}h3{font-size:15px}
table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ddd;padding:3px 8px;text-align:left;vertical-align:middle}
th{background:#eee}.st-indexed{color:#060}.st-partial{color:#a60}.st-failed{color:#b00}
.cmd code{background:#eef;padding:2px 6px;border-radius:3px}.cmd{font-size:12px;color:#555}
.chart .bar{fill:#3b6fb6}.chart .bar:hover,.chart .hl{fill:#e07b00}.axis{stroke:#888}.chart text{font-size:11px;fill:#555}
.track .life{fill:#bbb}.thumb{height:72px;display:block}.heatmap{max-width:100%;border:1px solid #ccc}
.legend span{margin-right:12px}.legend i,#hits i{display:inline-block;width:10px;height:10px;margin-right:4px}
.note{color:#666;font-size:12px}
)css";

// Highlights the hovered chart element and marks the page as loaded (a check
// for tests: the script ran to its end).
constexpr const char* kScript = R"js(
(function () {
  var marks = document.querySelectorAll('svg.chart rect');
  for (var i = 0; i < marks.length; i++) {
    marks[i].addEventListener('mouseenter', function (e) { e.target.classList.add('hl'); });
    marks[i].addEventListener('mouseleave', function (e) { e.target.classList.remove('hl'); });
  }
  document.documentElement.setAttribute('data-charts', String(document.querySelectorAll('svg.chart').length));
  document.documentElement.setAttribute('data-ready', '1');
})();
)js";

}  // namespace

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t b0 = static_cast<unsigned char>(bytes[i]);
    const uint32_t b1 = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const uint32_t b2 = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

StatusOr<std::string> BuildHtmlReport(IndexDb* db, const ReportOptions& o, const BackgroundFn& background) {
  VIDX_RETURN_IF_ERROR(o.heatmap.Validate());
  std::optional<PlaceSet> places;
  if (!o.zones_file.empty()) {
    VIDX_ASSIGN_OR_RETURN(PlaceSet read, ReadPlacesFile(o.zones_file));
    places = std::move(read);
  }
  VIDX_ASSIGN_OR_RETURN(const std::vector<VideoRecord> all, db->ListVideos());
  std::vector<const VideoRecord*> videos;
  for (const VideoRecord& v : all) {
    if (o.video_ids.empty() || std::find(o.video_ids.begin(), o.video_ids.end(), v.id) != o.video_ids.end()) {
      videos.push_back(&v);
    }
  }
  const std::string db_arg = o.db_path == "vidx.db" ? "" : " --db " + Quote(o.db_path);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
       "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">"
    << "<title>vidx report: " << HtmlEscape(o.db_path) << "</title><style>" << kStyle << "</style></head><body>\n";
  h << "<h1>vidx report</h1>\n<p>Index <code>" << HtmlEscape(o.db_path) << "</code>, " << videos.size() << " video"
    << (videos.size() == 1 ? "" : "s") << "; made " << HtmlEscape(UtcNowIso8601()) << " by vidx " << kVersion
    << ".</p>\n";
  h << "<section><h2>Videos</h2>\n" << VideosTable(videos) << Command("vidx videos" + db_arg) << "</section>\n";
  int sections = 0;
  for (const VideoRecord* v : videos) {
    if (v->status == kVideoFailed) continue;
    if (sections++ >= o.max_video_sections) {
      h << "<p class=\"note\">Sections for the first " << o.max_video_sections
        << " videos only; choose others with --video.</p>\n";
      break;
    }
    VIDX_ASSIGN_OR_RETURN(std::string section, VideoSection(db, *v, o, places, background));
    h << section;
  }
  h << TopHits(db, o, db_arg);
  h << "<script>" << kScript << "</script>\n</body></html>\n";
  return h.str();
}

}  // namespace vidx
