#include "analytics/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace vidx {
namespace {

struct Drawn {
  Track track;
  size_t next = 0;                      // First point not yet passed.
  std::vector<SegmentRecord> segments;  // By start time.
};

std::string LabelAt(const Drawn& d, int64_t frame) {
  for (const SegmentRecord& s : d.segments) {
    if (s.start_frame <= frame && frame <= s.end_frame) return s.label;
  }
  return "";
}

void DrawPerson(const Drawn& d, size_t i, int64_t frame, double trail_ms, cv::Mat* image) {
  const TrackPoint& p = d.track.points[i];
  const cv::Scalar color = IdentityColor(d.track.local_id);
  const int thick = std::max(1, image->cols / 500);
  std::vector<cv::Point> trail;
  for (size_t k = i + 1; k-- > 0;) {
    const TrackPoint& q = d.track.points[k];
    if (p.timestamp_ms - q.timestamp_ms > trail_ms) break;
    trail.emplace_back(cvRound(q.box.CenterX()), cvRound(q.box.Bottom()));
  }
  if (trail.size() > 1) cv::polylines(*image, trail, false, color, thick + 1, cv::LINE_AA);
  cv::rectangle(*image, cv::Rect(cvRound(p.box.x), cvRound(p.box.y), cvRound(p.box.w), cvRound(p.box.h)), color,
                thick + 1, cv::LINE_AA);
  std::string text = std::to_string(d.track.local_id);
  const std::string label = LabelAt(d, frame);
  if (!label.empty()) text += " " + label;
  const double scale = std::max(0.45, image->cols / 1600.0);
  const cv::Point at(cvRound(p.box.x), std::max(12, cvRound(p.box.y) - 4));
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

StatusOr<std::vector<Drawn>> LoadPeople(IndexDb* db, const VideoRecord& video, const RenderOptions& o) {
  TrackFilter filter;
  filter.video_ids = {video.id};
  filter.from_ms = o.from_ms;
  filter.to_ms = o.to_ms;
  VIDX_ASSIGN_OR_RETURN(std::vector<Track> tracks, db->LoadTracks(filter));
  SegmentFilter sf;
  sf.video_ids = {video.id};
  sf.from_ms = o.from_ms;
  sf.to_ms = o.to_ms;
  sf.best_first = false;
  VIDX_ASSIGN_OR_RETURN(const std::vector<SegmentRecord> segments, db->SearchSegments(sf));
  std::map<int64_t, std::vector<SegmentRecord>> by_track;
  for (const SegmentRecord& s : segments) by_track[s.track_local_id].push_back(s);
  std::vector<Drawn> people;
  for (Track& t : tracks) {
    if (o.track_local_id && t.local_id != *o.track_local_id) continue;
    Drawn d;
    d.segments = by_track[t.local_id];
    d.track = std::move(t);
    people.push_back(std::move(d));
  }
  if (o.track_local_id && people.empty()) {
    return Status::NotFound("no track " + std::to_string(*o.track_local_id) + " in " + video.info.path +
                            (o.from_ms || o.to_ms ? " in that time" : "") + " (see `vidx tracks`)");
  }
  return people;
}

}  // namespace

int64_t DecodableFrames(const std::string& path) {
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) return 0;
  int64_t n = 0;
  cv::Mat frame;
  while (capture.read(frame)) ++n;
  return n;
}

cv::Scalar IdentityColor(int64_t id) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<double>((id * 47) % 180), 230, 255));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

Status RenderOptions::Validate() const {
  if (from_ms && to_ms && *from_ms > *to_ms) return Status::InvalidArgument("--from is after --to");
  if (!(trail_s >= 0 && trail_s <= 600)) return Status::InvalidArgument("--trail must be in [0, 600] seconds");
  return Status::Ok();
}

StatusOr<int64_t> RenderTracksVideo(IndexDb* db, const VideoRecord& video, const RenderOptions& options,
                                    const std::string& output_path, const std::atomic<bool>* cancel) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::vector<Drawn> people, LoadPeople(db, video, options));
  cv::VideoCapture capture(video.info.path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) return Status::NotFound("cannot open " + video.info.path);
  double fps = capture.get(cv::CAP_PROP_FPS);
  if (!(fps > 0 && fps < 1000)) fps = video.info.fps > 0 ? video.info.fps : 25;
  cv::VideoWriter writer;
  cv::Mat frame;
  int64_t written = 0;
  for (int64_t index = 0; capture.read(frame); ++index) {
    if (cancel && cancel->load()) {
      writer.release();
      return Status::Aborted("interrupted");
    }
    const double t = capture.get(cv::CAP_PROP_POS_MSEC);
    if (options.from_ms && t < *options.from_ms) continue;
    if (options.to_ms && t > *options.to_ms) break;
    cv::Mat shown = frame(cv::Rect(0, 0, frame.cols - frame.cols % 2, frame.rows - frame.rows % 2)).clone();
    if (!writer.isOpened()) {
      writer.open(output_path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, shown.size());
      if (!writer.isOpened()) return Status::IoError("cannot write " + output_path);
    }
    for (Drawn& d : people) {
      const auto& pts = d.track.points;
      while (d.next < pts.size() && pts[d.next].frame_index < index) ++d.next;
      if (d.next < pts.size() && pts[d.next].frame_index == index) {
        DrawPerson(d, d.next, index, 1000 * options.trail_s, &shown);
      }
    }
    writer.write(shown);
    ++written;
  }
  writer.release();
  if (written == 0) return Status::NotFound("no frames of " + video.info.path + " in that time");
  const int64_t readable = DecodableFrames(output_path);
  if (readable != written) {
    return Status::IoError("writing " + output_path + " failed (disk full?): " + std::to_string(readable) + " of " +
                           std::to_string(written) + " frames read back");
  }
  return written;
}

}  // namespace vidx
