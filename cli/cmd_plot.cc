// vidx plot tracks : a picture of where people walked — every track's foot
// path drawn over the video's empty background (median of sampled frames).
#include <algorithm>
#include <filesystem>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "analytics/render.h"
#include "cli/cli.h"
#include "cli/output.h"
#include "cli/track_query.h"
#include "indexer/video_source.h"
#include "synth/mocap_dataset.h"

namespace vidx {
namespace {

struct PlotOptions {
  std::string db_path = "vidx.db";
  TrackQueryOptions query;
  std::string output = "tracks.png";
  bool force = false;          // Replace an existing picture.
  int background_frames = 25;  // Frames sampled for the median background.
};

}  // namespace

// The per-pixel median of frames sampled evenly over the video: the scene
// without the people passing through it.
StatusOr<cv::Mat> MedianBackground(const std::string& path, int samples) {
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) return Status::NotFound("cannot open " + path + " for the background picture");
  const int64_t frames = static_cast<int64_t>(capture.get(cv::CAP_PROP_FRAME_COUNT));
  std::vector<cv::Mat> picked;
  cv::Mat frame;
  // Seek to each sample rather than decoding the whole video; a stream that
  // cannot seek falls back to reading on from where it is.
  const int64_t step = std::max<int64_t>(1, frames / std::max(1, samples));
  for (int64_t i = 0; static_cast<int>(picked.size()) < samples && (frames <= 0 || i < frames); i += step) {
    if (i > 0) capture.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(i));
    if (!capture.read(frame)) break;
    picked.push_back(frame.clone());
  }
  if (picked.empty()) return Status::Corrupt("no decodable frame in " + path);
  return PerPixelMedian(picked);
}

Status CheckPictureName(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension != ".png" && extension != ".jpg" && extension != ".jpeg") {
    return Status::InvalidArgument("cannot write " + path + ": use a .png or .jpg name");
  }
  return Status::Ok();
}

Status WritePicture(const OutputTarget& target, const std::string& path, const cv::Mat& picture) {
  std::vector<uchar> encoded;
  const std::string extension = std::filesystem::path(path).extension().string();
  if (!cv::imencode(extension, picture, encoded)) return Status::Internal("cannot encode the picture");
  return WriteFileAtomically(target, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

namespace {

int RunPlot(const PlotOptions& o, CliContext& ctx) {
  Status valid = ValidateTrackQuery(o.query);
  if (!valid.ok()) return ReportError(ctx, valid);
  const Status name = CheckPictureName(o.output);
  if (!name.ok()) return ReportError(ctx, name);
  auto target = CheckOutputForIndex(o.output, o.db_path, o.force);
  if (!target.ok()) return ReportError(ctx, target.status());
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto filter = BuildTrackFilter(db->get(), o.query);
  if (!filter.ok()) return ReportError(ctx, filter.status());
  auto videos = (*db)->ListVideos();
  if (!videos.ok()) return ReportError(ctx, videos.status());
  if (filter->video_ids.size() != 1) {
    if (filter->video_ids.empty() && videos->size() == 1) {
      filter->video_ids = {(*videos)[0].id};
    } else {
      return ReportError(ctx, Status::InvalidArgument("a picture shows one video; choose it with --video"));
    }
  }
  auto tracks = (*db)->ListTracks(*filter);
  if (!tracks.ok()) return ReportError(ctx, tracks.status());
  std::string video_path;
  for (const VideoRecord& v : *videos) {
    if (v.id == filter->video_ids[0]) video_path = v.info.path;
  }
  auto background = MedianBackground(video_path, o.background_frames);
  if (!background.ok()) return ReportError(ctx, background.status());
  cv::Mat canvas;
  cv::addWeighted(*background, 0.75, cv::Mat(background->size(), CV_8UC3, cv::Scalar(255, 255, 255)), 0.25, 0, canvas);

  for (const TrackRecord& t : *tracks) {
    auto points = (*db)->LoadTrackPoints(t.id);
    if (!points.ok()) return ReportError(ctx, points.status());
    if (points->empty()) continue;
    std::vector<cv::Point> path;
    for (const TrackPoint& p : *points) path.emplace_back(cvRound(p.box.CenterX()), cvRound(p.box.Bottom()));
    const cv::Scalar color = IdentityColor(t.local_id);
    cv::polylines(canvas, path, false, color, 2, cv::LINE_AA);
    cv::circle(canvas, path.front(), 4, color, cv::FILLED, cv::LINE_AA);
    const TrackPoint& last = points->back();
    cv::rectangle(canvas, cv::Rect(cvRound(last.box.x), cvRound(last.box.y), cvRound(last.box.w), cvRound(last.box.h)),
                  color, 1, cv::LINE_AA);
    cv::putText(canvas, std::to_string(t.local_id), path.back() + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(canvas, std::to_string(t.local_id), path.back() + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                color, 1, cv::LINE_AA);
  }
  const std::string caption =
      BaseName(video_path) + ": " + std::to_string(tracks->size()) + " tracks (dot = first position, box = last)";
  cv::putText(canvas, caption, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(canvas, caption, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  const Status written = WritePicture(*target, o.output, canvas);
  if (!written.ok()) return ReportError(ctx, written);
  ctx.err << "wrote " << o.output << " (" << tracks->size() << " tracks)\n";
  return kExitOk;
}

}  // namespace

CommandFn RegisterPlotCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* sub = app.add_subcommand("plot", "Draw where people walked over the video's background (PNG)");
  sub->footer("Example:\n  vidx plot --video vtest.avi --min-duration 3 -o vtest-tracks.png");
  AddDbOption(sub, &o->db_path);
  AddTrackQueryOptions(sub, &o->query);
  sub->add_option("-o,--output", o->output, "picture to write (.png or .jpg)")->capture_default_str();
  AddForceFlag(sub, &o->force);
  return [o, &ctx]() { return RunPlot(*o, ctx); };
}

}  // namespace vidx
