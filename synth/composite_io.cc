#include "synth/composite_scene.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/options_json.h"
#include "synth/composite_internal.h"
#include "synth/mocap_dataset.h"

namespace vidx {
namespace {

StatusOr<std::unique_ptr<cv::VideoWriter>> OpenVideo(const std::string& folder, double fps, cv::Size size) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Status::IoError("cannot create folder " + folder + ": " + ec.message());
  const std::string video = (std::filesystem::path(folder) / "video.avi").string();
  auto writer = std::make_unique<cv::VideoWriter>();
  const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  if (!writer->open(video, cv::CAP_FFMPEG, fourcc, fps, size, true) &&
      !writer->open(video, cv::CAP_ANY, fourcc, fps, size, true)) {
    return Status::IoError("cannot open an MJPG video writer for " + video);
  }
  return writer;
}

}  // namespace

StatusOr<CompositeScene> RenderCompositeSceneToFolder(const CompositeSceneOptions& options, const cv::Mat& plate,
                                                      const std::string& mocap_root, const std::string& folder) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<cv::VideoWriter> writer,
                        OpenVideo(folder, options.fps, cv::Size(options.image_width_px, options.image_height_px)));
  const std::function<Status(const cv::Mat&)> sink = [&](const cv::Mat& frame) {
    writer->write(frame);
    return Status::Ok();
  };
  VIDX_ASSIGN_OR_RETURN(CompositeScene scene, composite::RenderScene(options, plate, mocap_root, &sink));
  writer->release();
  VIDX_RETURN_IF_ERROR(WriteCompositeGroundTruth(scene, folder));
  return scene;
}

Status WriteCompositeScene(const CompositeScene& scene, const std::string& folder) {
  if (scene.frames.empty()) return Status::InvalidArgument("the scene holds no frames (rendered to a folder?)");
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<cv::VideoWriter> writer, OpenVideo(folder, scene.fps, scene.frames[0].size()));
  for (const cv::Mat& f : scene.frames) writer->write(f);
  writer->release();
  return WriteCompositeGroundTruth(scene, folder);
}

Status WriteCompositeGroundTruth(const CompositeScene& scene, const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Status::IoError("cannot create folder " + folder + ": " + ec.message());
  const std::filesystem::path dir(folder);
  auto write_text = [&](const std::string& name, const std::string& text) -> Status {
    const std::string path = (dir / name).string();
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) return Status::IoError("cannot write " + path);
    return Status::Ok();
  };
  std::ostringstream tracks;
  tracks.precision(10);
  for (const CompositeGtBox& b : scene.boxes) {
    tracks << b.frame_index + 1 << ',' << b.id << ',' << b.box.x << ',' << b.box.y << ',' << b.box.w << ',' << b.box.h
           << ",1,-1,-1,-1\n";
  }
  VIDX_RETURN_IF_ERROR(write_text("gt_tracks.txt", tracks.str()));
  std::ostringstream segments;
  segments.precision(10);
  segments << "track,label,start_frame,end_frame,start_ms,end_ms\n";
  for (const ActionSegment& s : scene.segments) {
    segments << s.track_local_id << ',' << s.label << ',' << s.start_frame << ',' << s.end_frame << ',' << s.start_ms
             << ',' << s.end_ms << '\n';
  }
  VIDX_RETURN_IF_ERROR(write_text("gt_segments.csv", segments.str()));

  nlohmann::json j;
  j["options"] = OptionsToJson(scene.options);
  j["seed"] = scene.options.seed;
  j["fps"] = scene.fps;
  j["frames"] = scene.frame_count;
  j["width"] = scene.options.image_width_px;
  j["height"] = scene.options.image_height_px;
  j["frames_in_gt_tracks"] = "MOTChallenge, 1-based (decoded frame index + 1)";
  j["frames_in_gt_segments"] = "0-based decoded frame index, inclusive, as vidx export segments";
  j["suggested_camera"] = "../shared/data/pets09-s2l1/calibration/View_001.xml (the size model is fitted to it)";
  j["provenance"] = scene.provenance;
  j["rendering"] = true;
  nlohmann::json people = nlohmann::json::array();
  for (size_t i = 0; i < scene.appearances.size(); ++i) {
    nlohmann::json p;
    const int id = static_cast<int>(i) + 1;
    p["id"] = id;
    const FigureAppearance& a = scene.appearances[i];
    p["width_scale"] = a.width_scale;
    p["torso_width_scale"] = a.torso_width_scale;
    p["height_scale"] = a.height_scale;
    const cv::Scalar& s = scene.shirt_bgr[i];
    const cv::Scalar& t = scene.trousers_bgr[i];
    p["shirt_bgr"] = {s[0], s[1], s[2]};
    p["trousers_bgr"] = {t[0], t[1], t[2]};
    nlohmann::json takes = nlohmann::json::array();
    for (const CompositePiece& piece : scene.pieces) {
      if (piece.id != id) continue;
      takes.push_back({{"label", piece.label},
                       {"bvh", piece.file},
                       {"take_start_s", piece.take_start_s},
                       {"take_duration_s", piece.take_duration_s},
                       {"first_frame", piece.first_frame + 1},
                       {"last_frame", piece.last_frame + 1}});
    }
    p["takes"] = takes;
    people.push_back(p);
  }
  j["people"] = people;
  return write_text("scene.json", j.dump(2) + "\n");
}

namespace {

// Frame numbers (0-based) of a contact sheet of `count` evenly spaced frames out of `n`.
std::vector<int64_t> SheetFrames(int64_t n, int count) {
  std::vector<int64_t> out;
  count = static_cast<int>(std::min<int64_t>(count, n));
  for (int i = 0; i < count; ++i) out.push_back(count > 1 ? static_cast<int64_t>(i) * (n - 1) / (count - 1) : 0);
  return out;
}

cv::Mat Sheet(const CompositeScene& scene, const std::vector<int64_t>& picks, const std::vector<cv::Mat>& frames,
              int columns, double scale) {
  if (frames.empty()) return cv::Mat();
  const cv::Size tile(static_cast<int>(frames[0].cols * scale), static_cast<int>(frames[0].rows * scale));
  const int count = static_cast<int>(frames.size());
  const int rows = (count + columns - 1) / columns;
  cv::Mat sheet(rows * tile.height, std::min(count, columns) * tile.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < count; ++i) {
    const int64_t f = picks[i];
    cv::Mat big = frames[i].clone();
    for (const CompositeGtBox& b : scene.boxes) {
      if (b.frame_index != f) continue;
      std::string label;
      for (const ActionSegment& s : scene.segments) {
        if (s.track_local_id == b.id && s.start_frame <= f && f <= s.end_frame) label = s.label;
      }
      cv::rectangle(big, cv::Rect(cvRound(b.box.x), cvRound(b.box.y), cvRound(b.box.w), cvRound(b.box.h)),
                    cv::Scalar(0, 255, 255), 2);
      cv::putText(big, std::to_string(b.id) + " " + label,
                  cv::Point(cvRound(b.box.x), std::max(12, cvRound(b.box.y) - 4)), cv::FONT_HERSHEY_SIMPLEX, 0.7,
                  cv::Scalar(0, 255, 255), 2);
    }
    cv::putText(big, "frame " + std::to_string(f), cv::Point(8, 28), cv::FONT_HERSHEY_SIMPLEX, 0.9,
                cv::Scalar(255, 255, 255), 2);
    cv::Mat small;
    cv::resize(big, small, tile, 0, 0, cv::INTER_AREA);
    small.copyTo(sheet(cv::Rect((i % columns) * tile.width, (i / columns) * tile.height, tile.width, tile.height)));
  }
  return sheet;
}

}  // namespace

cv::Mat CompositeContactSheet(const CompositeScene& scene, int count, int columns, double scale) {
  VIDX_CHECK(count >= 1 && columns >= 1 && scale > 0);
  const std::vector<int64_t> picks = SheetFrames(static_cast<int64_t>(scene.frames.size()), count);
  std::vector<cv::Mat> frames;
  for (int64_t f : picks) frames.push_back(scene.frames[f]);
  return Sheet(scene, picks, frames, columns, scale);
}

StatusOr<cv::Mat> CompositeContactSheetFromVideo(const CompositeScene& scene, const std::string& video_path, int count,
                                                 int columns, double scale) {
  VIDX_CHECK(count >= 1 && columns >= 1 && scale > 0);
  cv::VideoCapture capture(video_path);
  if (!capture.isOpened()) return Status::IoError("cannot open video " + video_path);
  const std::vector<int64_t> picks = SheetFrames(scene.frame_count, count);
  std::vector<cv::Mat> frames;
  cv::Mat frame;
  for (int64_t f = 0; frames.size() < picks.size() && capture.read(frame); ++f) {
    if (f == picks[frames.size()]) frames.push_back(frame.clone());
  }
  if (frames.size() != picks.size()) return Status::Corrupt(video_path + ": fewer frames than the scene has");
  return Sheet(scene, picks, frames, columns, scale);
}

StatusOr<cv::Mat> MedianBackgroundPlateBgr(const std::string& video_path, int frame_count) {
  VIDX_ASSIGN_OR_RETURN(std::vector<cv::Mat> frames, SampleVideoFrames(video_path, frame_count, /*gray=*/false));
  return PerPixelMedian(frames);
}

}  // namespace vidx
