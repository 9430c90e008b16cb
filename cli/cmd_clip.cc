// vidx clip SEGMENT_ID -o OUT.mp4 [--crop] : the footage of a found segment,
// for a person to review (optionally cropped to the person, with a margin).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include <opencv2/videoio.hpp>

#include "analytics/render.h"
#include "cli/cli.h"
#include "cli/output.h"
#include "db/index_db.h"
#include "indexer/video_source.h"

namespace vidx {
namespace {

struct ClipOptions {
  std::string db_path = "vidx.db";
  int64_t segment_id = 0;
  std::string output;
  bool crop = false;
  double margin = 0.25;  // Crop margin, share of the person's box size on each side.
  bool force = false;    // Replace an existing file.
};

// Encodes `frames` [start_frame, end_frame] of `source`, cropped, to `target`
// through a temporary file; returns the frames written.
StatusOr<int64_t> WriteClip(VideoSource* source, const SegmentRecord& s, const cv::Rect& crop, double fps,
                            const std::string& target) {
  VIDX_ASSIGN_OR_RETURN(const std::string tmp, CreateTempBeside(target, ".partial.mp4"));
  cv::VideoWriter writer(tmp, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, crop.size());
  if (!writer.isOpened()) {
    std::remove(tmp.c_str());
    return Status::IoError("cannot write " + target);
  }
  DecodedFrame frame;
  cv::Mat cropped;  // Continuous: OpenCV's FFmpeg writer reads a frame as one block.
  int64_t written = 0;
  while (source->Read(&frame) && frame.index <= s.end_frame) {
    if (frame.index < s.start_frame) continue;
    frame.bgr(crop).copyTo(cropped);
    writer.write(cropped);
    ++written;
  }
  writer.release();
  if (written == 0) {
    std::remove(tmp.c_str());
    return Status::IoError("no frames of the segment could be decoded from " + s.video_path);
  }
  const int64_t readable = DecodableFrames(tmp);
  if (readable != written) {
    std::remove(tmp.c_str());
    return Status::IoError("writing " + target + " failed (disk full?): " + std::to_string(readable) + " of " +
                           std::to_string(written) + " frames read back");
  }
  VIDX_RETURN_IF_ERROR(ReplaceWithTemp(tmp, target));
  return written;
}

int RunClip(const ClipOptions& o, CliContext& ctx) {
  if (o.margin < 0 || o.margin > 5) return ReportError(ctx, Status::InvalidArgument("--margin must be in [0, 5]"));
  auto target = CheckOutputForIndex(o.output, o.db_path, o.force);
  if (!target.ok()) return ReportError(ctx, target.status());
  if (target->in_place) {
    return ReportError(ctx,
                       Status::InvalidArgument("will not write " + o.output + ": a clip is written to a regular file"));
  }
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto segment = (*db)->GetSegment(o.segment_id);
  if (!segment.ok()) return ReportError(ctx, segment.status());
  if (!*segment)
    return ReportError(ctx, Status::NotFound("no segment " + std::to_string(o.segment_id) + " (see `vidx search`)"));
  const SegmentRecord& s = **segment;

  // The crop: the union of the person's boxes over the segment, widened by
  // the margin, clipped to the frame, rounded to even sizes for the encoder.
  cv::Rect crop;
  if (o.crop) {
    auto points = (*db)->LoadTrackPoints(s.track_id);
    if (!points.ok()) return ReportError(ctx, points.status());
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18, h = 0;
    for (const TrackPoint& p : *points) {
      if (p.frame_index < s.start_frame || p.frame_index > s.end_frame) continue;
      x0 = std::min(x0, p.box.x);
      y0 = std::min(y0, p.box.y);
      x1 = std::max(x1, p.box.Right());
      y1 = std::max(y1, p.box.Bottom());
      h = std::max(h, p.box.h);
    }
    if (h <= 0)
      return ReportError(ctx, Status::NotFound("segment " + std::to_string(s.id) + " has no boxes to crop to"));
    const double m = o.margin * h;
    crop = cv::Rect(cv::Point(static_cast<int>(std::floor(x0 - m)), static_cast<int>(std::floor(y0 - m))),
                    cv::Point(static_cast<int>(std::ceil(x1 + m)), static_cast<int>(std::ceil(y1 + m))));
  }

  auto source = VideoSource::Open(s.video_path);
  if (!source.ok()) return ReportError(ctx, source.status().WithContext(s.video_path));
  const VideoInfo info = (*source)->info();
  if (o.crop) {
    crop &= cv::Rect(0, 0, info.width, info.height);
    crop.width -= crop.width % 2;
    crop.height -= crop.height % 2;
  } else {
    crop = cv::Rect(0, 0, info.width - info.width % 2, info.height - info.height % 2);
  }
  if (crop.width < 2 || crop.height < 2) return ReportError(ctx, Status::InvalidArgument("the crop is empty"));

  auto written = WriteClip(source->get(), s, crop, info.fps, target->path);
  if (!written.ok()) return ReportError(ctx, written.status());
  ctx.out << "Wrote " << o.output << ": segment " << s.id << " (" << s.label << ", person " << s.track_local_id << ", "
          << FormatHms(s.start_ms) << "-" << FormatHms(s.end_ms) << "), " << *written << " frames, " << crop.width
          << "x" << crop.height << "\n";
  return kExitOk;
}

}  // namespace

CommandFn RegisterClipCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<ClipOptions>();
  CLI::App* sub = app.add_subcommand("clip", "Write the footage of a found segment to a video file, for review");
  sub->footer("Example:\n  vidx clip 42 -o run-42.mp4 --crop");
  sub->add_option("segment", o->segment_id, "segment id (from `vidx search`)")->required();
  sub->add_option("-o,--output", o->output, "video file to write (.mp4)")->required();
  AddForceFlag(sub, &o->force);
  sub->add_flag("--crop", o->crop, "crop to the person, with a margin");
  sub->add_option("--margin", o->margin, "crop margin, as a share of the person's height")
      ->capture_default_str()
      ->check(FiniteNumber());
  AddDbOption(sub, &o->db_path);
  return [o, &ctx]() { return RunClip(*o, ctx); };
}

}  // namespace vidx
