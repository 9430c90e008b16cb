// Development tool: prints every sliding window of every stored pedestrian
// track of an indexed video (nearest label, distance, margin, energy, speed)
// for tuning the segmenter options. Not installed.
//   vidx_segment_dev INDEX.db VIDEO_ID MODEL.vidxmodel [--actions.* ...] [--csv]
#include <iostream>

#include <CLI/CLI.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include "core/options.h"
#include "db/index_db.h"
#include "indexer/video_source.h"
#include "recognizer/action_model.h"
#include "recognizer/feature_image.h"
#include "recognizer/track_segmenter.h"

namespace {

using namespace vidx;

// The frame's crop and feature image of `track` at `frame`, one above the other.
void AddTiles(const Track& track, const DecodedFrame& frame, FeatureImageExtractor& extractor,
              const FeatureImageOptions& feature, std::vector<cv::Mat>* tiles) {
  for (const TrackPoint& p : track.points) {
    if (p.frame_index != frame.index) continue;
    cv::Mat f = extractor.Extract(p.box, p.box.h);
    if (f.empty()) break;
    cv::Mat g, crop;
    cv::resize(f, g, cv::Size(50, 62), 0, 0, cv::INTER_AREA);
    g.convertTo(g, CV_8U, 255);
    const BoxPx fb = FeatureBox(p.box, feature, p.box.h);
    cv::Rect r(cv::Point(std::max(0, (int)fb.x), std::max(0, (int)fb.y)),
               cv::Point(std::min(frame.bgr.cols, (int)(fb.x + fb.w)), std::min(frame.bgr.rows, (int)(fb.y + fb.h))));
    cv::cvtColor(frame.bgr(r), crop, cv::COLOR_BGR2GRAY);
    cv::resize(crop, crop, cv::Size(50, 62));
    cv::Mat pair;
    cv::vconcat(crop, g, pair);
    tiles->push_back(pair);
  }
}

// Up to 6 rows of 20 tiles as one PNG.
void WriteMosaic(const std::vector<cv::Mat>& tiles, const std::string& path) {
  const int cols = 20;
  std::vector<cv::Mat> rows;
  for (size_t i = 0; i < tiles.size(); i += cols) {
    std::vector<cv::Mat> row(tiles.begin() + i, tiles.begin() + std::min(tiles.size(), i + cols));
    while (row.size() < static_cast<size_t>(cols)) row.push_back(cv::Mat::zeros(tiles[0].size(), CV_8U));
    cv::Mat r;
    cv::hconcat(row, r);
    rows.push_back(r);
    if (rows.size() >= 6) break;
  }
  cv::Mat mosaic;
  cv::vconcat(rows, mosaic);
  cv::imwrite(path, mosaic);
}

void PrintWindows(const TrackSegmenter& segmenter, bool csv) {
  std::cout << (csv ? "track,first_frame,last_frame,label,nearest,distance,margin,score,energy,speed_h_s,peak_energy,"
                      "travel_h,mirrored,candidates\n"
                    : "");
  for (const auto& [track, windows] : segmenter.windows()) {
    for (const WindowResult& w : windows) {
      std::cout << track << (csv ? "," : " ") << w.first_frame << (csv ? "," : "-") << w.last_frame << (csv ? "," : " ")
                << w.label << (csv ? "," : " ") << w.nearest << (csv ? "," : " d=") << w.distance << (csv ? "," : " m=")
                << w.margin << (csv ? "," : " s=") << w.score << (csv ? "," : " e=") << w.energy << (csv ? "," : " v=")
                << w.speed_h_s << (csv ? "," : " p=") << w.peak_energy;
      if (csv) {
        std::cout << "," << w.travel_h << "," << w.mirrored << ",";
        for (const RankedLabel& r : w.candidates) std::cout << r.label << ":" << r.distance << ";";
      }
      std::cout << "\n";
    }
  }
}

// One indexed video: its path, frame rate and pedestrian tracks.
struct VideoTracks {
  std::string path;
  double fps = 25;
  std::vector<Track> tracks;
};

StatusOr<VideoTracks> ReadVideoTracks(const std::string& db_path, int64_t video_id) {
  VIDX_ASSIGN_OR_RETURN(auto db, IndexDb::Open(db_path, IndexDb::Mode::kReadOnly));
  VIDX_ASSIGN_OR_RETURN(const auto videos, db->ListVideos());
  VideoTracks out;
  for (const auto& v : videos) {
    if (v.id != video_id) continue;
    out.path = v.info.path;
    out.fps = v.info.fps;
  }
  TrackFilter filter;
  filter.video_ids = {video_id};
  filter.kind = kTrackKindPedestrian;
  VIDX_ASSIGN_OR_RETURN(out.tracks, db->LoadTracks(filter));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vidx;
  std::string db_path, model_path;
  int64_t video_id = 0;
  SegmenterOptions options;
  bool csv = false;
  std::string dump;
  int64_t dump_track = 1;
  CLI::App app{"print the sliding windows of every track"};
  app.add_option("db", db_path)->required();
  app.add_option("video_id", video_id)->required();
  app.add_option("model", model_path)->required();
  app.add_flag("--csv", csv);
  bool change_points = false;
  app.add_flag("--change-points", change_points, "print each track's kinematic change points (track,frame) and stop");
  app.add_option("--dump", dump, "write a PNG mosaic of the feature images of --track to this file");
  app.add_option("--track", dump_track);
  ForEachOption(
      options,
      [&](const std::string& name, auto& value, const char* doc) {
        app.add_option("--" + name, value, doc)->capture_default_str();
      },
      "actions.");
  CLI11_PARSE(app, argc, argv);
  auto model = ReadActionModelFile(model_path);
  if (!model.ok()) {
    std::cerr << model.status().ToString() << "\n";
    return 1;
  }
  WindowClassifier classifier(*model);
  for (const std::string& label : model->labels) {
    std::cerr << "label " << label << " training speed p10 " << classifier.SlowSpeed(label) << " p90 "
              << classifier.FastSpeed(label) << " h/s\n";
  }
  auto input = ReadVideoTracks(db_path, video_id);
  if (!input.ok()) {
    std::cerr << input.status().ToString() << "\n";
    return 1;
  }
  std::vector<Track>& tracks = input->tracks;
  const double fps = input->fps;
  auto source = VideoSource::Open(input->path);
  if (!source.ok()) {
    std::cerr << source.status().ToString() << "\n";
    return 1;
  }
  TrackSegmenter segmenter(classifier, options, tracks, fps);
  if (change_points) {  // Known from the tracks alone: no decoding.
    std::cout << "track,frame\n";
    for (const auto& [track, frames] : segmenter.change_frames()) {
      for (int64_t f : frames) std::cout << track << "," << f << "\n";
    }
    return 0;
  }
  DecodedFrame frame;
  FeatureImageExtractor extractor(model->options.feature);
  const Track* dumped = nullptr;
  for (const Track& t : tracks)
    if (t.local_id == dump_track) dumped = &t;
  std::vector<cv::Mat> tiles;
  while ((*source)->Read(&frame) && frame.index <= segmenter.last_needed_frame()) {
    segmenter.AddFrame(frame.bgr, frame.index);
    if (dump.empty() || dumped == nullptr) continue;
    extractor.Update(frame.bgr);
    AddTiles(*dumped, frame, extractor, model->options.feature, &tiles);
  }
  if (!tiles.empty()) WriteMosaic(tiles, dump);
  const auto segments = segmenter.Finish();
  PrintWindows(segmenter, csv);
  std::cerr << segments.size() << " segments\n";
  return 0;
}
