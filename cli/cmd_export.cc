// vidx export tracks   : trajectories as CSV, MOTChallenge text or JSON, or
//                        for other tools: CVAT for video XML (with the
//                        segments), KW18, GeoJSON (ground metres with a camera).
// vidx export segments : action segments as CSV, JSON, WebVTT/SRT subtitles
//                        a video player shows over the footage, or ELAN tiers.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "cli/annotation_io.h"
#include "cli/cli.h"
#include "cli/output.h"
#include "cli/track_query.h"

namespace vidx {
namespace {

struct ExportTracksOptions {
  std::string db_path = "vidx.db";
  TrackQueryOptions query;
  std::string format = "csv";
  std::string output;  // Empty or "-": standard output.
  bool force = false;  // Replace an existing output file.
};

std::string Num(double v, int decimals) { return FormatFixed(v, decimals); }
std::string OptNum(const std::optional<double>& v, int decimals) { return v ? FormatFixed(*v, decimals) : ""; }

AnnotationFormat AnnotationFormatByName(const std::string& name) {
  if (name == "cvat") return AnnotationFormat::kCvatXml;
  if (name == "kw18") return AnnotationFormat::kKw18;
  if (name == "geojson") return AnnotationFormat::kGeoJson;
  if (name == "eaf") return AnnotationFormat::kElan;
  return AnnotationFormat::kNone;
}

Status ExportTracks(IndexDb* db, const ExportTracksOptions& o, std::ostream& out) {
  VIDX_ASSIGN_OR_RETURN(TrackFilter filter, BuildTrackFilter(db, o.query));
  if (const AnnotationFormat format = AnnotationFormatByName(o.format); format != AnnotationFormat::kNone) {
    VIDX_ASSIGN_OR_RETURN(const VideoAnnotation annotation, AnnotationFromIndex(db, filter));
    VIDX_ASSIGN_OR_RETURN(const std::string text, FormatAnnotation(annotation, format));
    out << text;
    return Status::Ok();
  }
  VIDX_ASSIGN_OR_RETURN(std::vector<TrackRecord> tracks, db->ListTracks(filter));
  if (o.format == "mot") {
    std::set<int64_t> videos;
    for (const TrackRecord& t : tracks) videos.insert(t.video_id);
    if (videos.size() > 1) {
      return Status::InvalidArgument("the MOT format holds one video and " + std::to_string(videos.size()) +
                                     " match; choose one with --video");
    }
    // MOTChallenge: frame (1-based), id, left, top, width, height, conf, x, y, z.
    struct Row {
      int64_t frame, id;
      BoxPx box;
      double conf;
    };
    std::vector<Row> rows;
    for (const TrackRecord& t : tracks) {
      VIDX_ASSIGN_OR_RETURN(auto points, db->LoadTrackPoints(t.id));
      for (const TrackPoint& p : points) rows.push_back({p.frame_index + 1, t.local_id, p.box, p.covered_fraction});
    }
    std::sort(rows.begin(), rows.end(),
              [](const Row& a, const Row& b) { return a.frame != b.frame ? a.frame < b.frame : a.id < b.id; });
    for (const Row& r : rows) {
      out << r.frame << ',' << r.id << ',' << Num(r.box.x, 2) << ',' << Num(r.box.y, 2) << ',' << Num(r.box.w, 2) << ','
          << Num(r.box.h, 2) << ',' << Num(r.conf, 3) << ",-1,-1,-1\n";
    }
  } else if (o.format == "csv") {
    VIDX_ASSIGN_OR_RETURN(const std::set<int64_t> estimated, db->VideosWithEstimatedCamera());
    // metres_estimated: 1 where the camera was estimated from the footage (approximate metres).
    WriteCsvRow(out, {"video", "track", "kind", "frame", "time_ms", "x_px", "y_px", "w_px", "h_px", "world_x_m",
                      "world_y_m", "vx", "vy", "covered", "metres_estimated"});
    for (const TrackRecord& t : tracks) {
      VIDX_ASSIGN_OR_RETURN(auto points, db->LoadTrackPoints(t.id));
      const std::string approximate = estimated.count(t.video_id) > 0 ? "1" : "0";
      for (const TrackPoint& p : points) {
        WriteCsvRow(out, {t.video_path, std::to_string(t.local_id), t.kind, std::to_string(p.frame_index),
                          Num(p.timestamp_ms, 1), Num(p.box.x, 2), Num(p.box.y, 2), Num(p.box.w, 2), Num(p.box.h, 2),
                          OptNum(p.world_x_m, 3), OptNum(p.world_y_m, 3), Num(p.velocity_x, 3), Num(p.velocity_y, 3),
                          Num(p.covered_fraction, 3), approximate});
      }
    }
  } else {
    VIDX_ASSIGN_OR_RETURN(const std::set<int64_t> estimated, db->VideosWithEstimatedCamera());
    nlohmann::json j = nlohmann::json::array();
    for (const TrackRecord& t : tracks) {
      VIDX_ASSIGN_OR_RETURN(auto points, db->LoadTrackPoints(t.id));
      nlohmann::json jt = {{"video", t.video_path},
                           {"track", t.local_id},
                           {"kind", t.kind},
                           {"start_ms", t.start_ms},
                           {"end_ms", t.end_ms},
                           {"metres_estimated", estimated.count(t.video_id) > 0},
                           {"points", nlohmann::json::array()}};
      for (const TrackPoint& p : points) {
        nlohmann::json jp = {{"frame", p.frame_index},
                             {"time_ms", p.timestamp_ms},
                             {"box", {p.box.x, p.box.y, p.box.w, p.box.h}},
                             {"velocity", {p.velocity_x, p.velocity_y}},
                             {"covered", p.covered_fraction}};
        if (p.world_x_m && p.world_y_m) jp["world_m"] = {*p.world_x_m, *p.world_y_m};
        jt["points"].push_back(std::move(jp));
      }
      j.push_back(std::move(jt));
    }
    out << j.dump(1) << "\n";
  }
  return Status::Ok();
}

bool ToStdout(const std::string& path) { return path.empty() || path == "-"; }

// Writes to standard output for "" or "-", else to the checked file, atomically.
Status WriteOutput(const std::string& path, const OutputTarget& target, CliContext& ctx,
                   const std::function<Status(std::ostream&)>& write) {
  if (ToStdout(path)) return write(ctx.out);
  VIDX_RETURN_IF_ERROR(WriteFileAtomically(target, write));
  ctx.err << "wrote " << path << "\n";
  return Status::Ok();
}

struct ExportSegmentsOptions {
  std::string db_path = "vidx.db";
  std::string format = "csv";
  std::string video;
  std::string label;
  double min_score = 0;
  std::string output;  // File, or a folder for one subtitle file per video.
  bool force = false;  // Replace existing output files.
};

// "00:01:02.345" (WebVTT) or "00:01:02,345" (SRT).
std::string CueTime(double ms, bool srt) {
  std::string t = FormatHms(ms);
  if (srt) t[8] = ',';
  return t;
}

void WriteSubtitles(const std::vector<SegmentRecord>& segments, bool srt, std::ostream& out) {
  if (!srt) out << "WEBVTT\n\n";
  std::vector<SegmentRecord> sorted = segments;
  std::sort(sorted.begin(), sorted.end(), [](const SegmentRecord& a, const SegmentRecord& b) {
    return a.start_ms != b.start_ms ? a.start_ms < b.start_ms : a.track_local_id < b.track_local_id;
  });
  int cue = 1;
  for (const SegmentRecord& s : sorted) {
    out << cue++ << "\n"
        << CueTime(s.start_ms, srt) << " --> " << CueTime(std::max(s.end_ms, s.start_ms + 1), srt) << "\nperson "
        << s.track_local_id << ": " << s.label << " (" << FormatFixed(s.score, 2) << ")\n\n";
  }
}

// --format csv or json: one file (or standard output) for every segment.
Status WriteSegmentTable(const ExportSegmentsOptions& o, const std::vector<SegmentRecord>& found, CliContext& ctx) {
  OutputTarget target;
  if (!ToStdout(o.output)) {
    VIDX_ASSIGN_OR_RETURN(target, CheckOutputForIndex(o.output, o.db_path, o.force));
  }
  return WriteOutput(o.output, target, ctx, [&](std::ostream& out) {
    if (o.format == "csv") {
      WriteCsvRow(out, {"segment", "video", "track", "label", "start_frame", "end_frame", "start_ms", "end_ms", "score",
                        "margin", "model_id"});
      for (const SegmentRecord& r : found) {
        WriteCsvRow(out, {std::to_string(r.id), r.video_path, std::to_string(r.track_local_id), r.label,
                          std::to_string(r.start_frame), std::to_string(r.end_frame), FormatFixed(r.start_ms, 1),
                          FormatFixed(r.end_ms, 1), FormatFixed(r.score, 4), FormatFixed(r.margin, 4),
                          r.model_id ? std::to_string(*r.model_id) : ""});
      }
    } else {
      nlohmann::json j = nlohmann::json::array();
      for (const SegmentRecord& r : found) {
        j.push_back({{"segment", r.id},
                     {"video", r.video_path},
                     {"track", r.track_local_id},
                     {"label", r.label},
                     {"start_frame", r.start_frame},
                     {"end_frame", r.end_frame},
                     {"start_ms", r.start_ms},
                     {"end_ms", r.end_ms},
                     {"score", r.score},
                     {"margin", r.margin}});
      }
      out << j.dump(1) << "\n";
    }
    return Status::Ok();
  });
}

// --format vtt, srt or eaf: one file per video, into -o when it is an
// existing folder. Every file is checked before any is written.
Status WriteSubtitleFiles(const ExportSegmentsOptions& o, IndexDb* db, const std::vector<SegmentRecord>& found,
                          CliContext& ctx) {
  namespace fs = std::filesystem;
  const bool srt = o.format == "srt";
  const bool eaf = o.format == "eaf";
  std::map<std::string, double> fps_of;
  if (eaf) {
    VIDX_ASSIGN_OR_RETURN(const std::vector<VideoRecord> videos, db->ListVideos());
    for (const VideoRecord& v : videos) fps_of[v.info.path] = v.info.fps;
  }
  std::map<std::string, std::vector<SegmentRecord>> by_video;
  for (const SegmentRecord& r : found) by_video[r.video_path].push_back(r);
  std::error_code ec;
  const bool to_folder = !o.output.empty() && o.output != "-" && fs::is_directory(o.output, ec);
  if (!to_folder && by_video.size() > 1) {
    return Status::InvalidArgument(std::to_string(by_video.size()) +
                                   " videos have segments; a subtitle file holds one: choose one with --video, or "
                                   "give an existing folder as -o to get a file per video");
  }
  if (by_video.empty()) {
    ctx.err << "No segments match; writing an empty " << (eaf ? "ELAN" : "subtitle") << " file.\n";
    by_video[""];
  }
  const std::string extension = eaf ? ".eaf" : srt ? ".srt" : ".vtt";
  std::vector<std::pair<std::string, OutputTarget>> targets;
  for (const auto& entry : by_video) {
    const std::string path =
        to_folder ? (fs::path(o.output) / (fs::path(entry.first).stem().string() + extension)).string() : o.output;
    OutputTarget target;
    if (!ToStdout(path)) {
      VIDX_ASSIGN_OR_RETURN(target, CheckOutputForIndex(path, o.db_path, o.force));
    }
    targets.emplace_back(path, target);
  }
  size_t next = 0;
  for (const auto& [video, segments] : by_video) {
    const auto& [path, target] = targets[next++];
    VIDX_RETURN_IF_ERROR(WriteOutput(path, target, ctx, [&, &video = video, &segments = segments](std::ostream& out) {
      if (!eaf) {
        WriteSubtitles(segments, srt, out);
        return Status::Ok();
      }
      VideoAnnotation a;
      a.video = video;
      a.fps = video.empty() ? 1.0 : fps_of[video];  // No video: no segments, any rate will do.
      a.segments = ToActionSegments(segments);
      VIDX_ASSIGN_OR_RETURN(const std::string text, FormatAnnotation(a, AnnotationFormat::kElan));
      out << text;
      return Status::Ok();
    }));
  }
  return Status::Ok();
}

int RunExportSegments(const ExportSegmentsOptions& o, CliContext& ctx) {
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  SegmentFilter f;
  f.label = o.label;
  f.min_score = o.min_score;
  f.best_first = false;
  const Status videos = ResolveVideoQuery(db->get(), o.video, &f.video_ids);
  if (!videos.ok()) return ReportError(ctx, videos);
  auto found = (*db)->SearchSegments(f);
  if (!found.ok()) return ReportError(ctx, found.status());
  const Status written = o.format == "csv" || o.format == "json" ? WriteSegmentTable(o, *found, ctx)
                                                                 : WriteSubtitleFiles(o, db->get(), *found, ctx);
  return written.ok() ? kExitOk : ReportError(ctx, written);
}

int RunExportTracks(const ExportTracksOptions& o, CliContext& ctx) {
  Status valid = ValidateTrackQuery(o.query);
  if (!valid.ok()) return ReportError(ctx, valid);
  OutputTarget target;
  if (!ToStdout(o.output)) {
    auto checked = CheckOutputForIndex(o.output, o.db_path, o.force);
    if (!checked.ok()) return ReportError(ctx, checked.status());
    target = *checked;
  }
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  Status s = WriteOutput(o.output, target, ctx, [&](std::ostream& out) { return ExportTracks(db->get(), o, out); });
  return s.ok() ? kExitOk : ReportError(ctx, s);
}

}  // namespace

CommandFn RegisterExportCommand(CLI::App& app, CliContext& ctx) {
  CLI::App* sub = app.add_subcommand("export", "Export tracks or action segments for other tools");
  sub->require_subcommand(1);
  auto o = std::make_shared<ExportTracksOptions>();
  CLI::App* tracks = sub->add_subcommand(
      "tracks", "Export track points as CSV, MOTChallenge text, JSON, CVAT for video XML, KW18 or GeoJSON");
  tracks->footer(
      "MOT columns: frame (1-based), id, left, top, width, height, confidence (covered fraction), -1, -1, -1.\n"
      "cvat: CVAT for video 1.1 XML, the segments as the boxes' mutable attribute 'action' (correct them in CVAT,\n"
      "  then `vidx samples add --cvat` or `vidx eval tracks|segments --gt FILE.xml`). kw18: KWIVER/VIAME tracks.\n"
      "geojson: one LineString per track, in metres on the ground when the video has a camera (marked\n"
      "  \"estimated\" when vidx estimated it), else image pixels; boxes and segments in the properties.\n"
      "Examples:\n  vidx export tracks --video vtest.avi --format mot -o vtest.mot.txt\n"
      "  vidx export tracks --video vtest.avi --format cvat -o vtest.xml");
  AddDbOption(tracks, &o->db_path);
  AddTrackQueryOptions(tracks, &o->query);
  tracks->add_option("--format", o->format, "csv, mot, json, cvat, kw18 or geojson")
      ->check(CLI::IsMember({"csv", "mot", "json", "cvat", "kw18", "geojson"}))
      ->capture_default_str();
  tracks->add_option("-o,--output", o->output, "write to this file instead of standard output");
  AddForceFlag(tracks, &o->force);
  auto so = std::make_shared<ExportSegmentsOptions>();
  CLI::App* segments = sub->add_subcommand("segments", "Export action segments as CSV, JSON, WebVTT, SRT or ELAN");
  segments->footer(
      "WebVTT/SRT put the labels over the footage in a video player (one file per video).\n"
      "eaf: an ELAN document, one tier per person ('person N'), for behavioural annotation (one file per video).\n"
      "Examples:\n  vidx export segments --video vtest.avi --format vtt -o vtest.vtt\n"
      "  vidx export segments --format srt -o subtitles/      # a file per video into an existing folder");
  AddDbOption(segments, &so->db_path);
  segments->add_option("--format", so->format, "csv, json, vtt, srt or eaf")
      ->check(CLI::IsMember({"csv", "json", "vtt", "srt", "eaf"}))
      ->capture_default_str();
  AddVideoOption(segments, &so->video);
  segments->add_option("--label", so->label, "only this label");
  segments->add_option("--min-score", so->min_score, "only segments scoring at least this")
      ->check(FiniteNumber())
      ->check(CLI::Range(0.0, 1.0));
  segments->add_option("-o,--output", so->output, "file (or, for vtt/srt/eaf, an existing folder); default stdout");
  AddForceFlag(segments, &so->force);
  return [o, so, tracks, segments, &ctx]() {
    if (tracks->parsed()) return RunExportTracks(*o, ctx);
    if (segments->parsed()) return RunExportSegments(*so, ctx);
    return kExitUsage;
  };
}

}  // namespace vidx
