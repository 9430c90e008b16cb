#include "fuzz/targets.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "analytics/place_events.h"
#include "core/crc32.h"
#include "datasets/readers.h"
#include "eval/mot_metrics.h"
#include "eval/segment_csv.h"
#include "eval/segment_metrics.h"
#include "recognizer/action_model.h"
#include "synth/bvh.h"
#include "testing/temp_dir.h"
#include "tracker/camera.h"
#include "tracker/scene.h"

namespace vidx {
namespace fs = std::filesystem;
namespace {

std::string Text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

void PutLittleEndian(uint64_t value, int bytes, char* out) {
  for (int i = 0; i < bytes; ++i) out[i] = static_cast<char>((value >> (8 * i)) & 0xFF);
}

// A folder of annotated footage with one scene holding a tiny video, made
// once per process and removed at exit; the scene's text files are rewritten
// for every input.
struct TempScene {
  testing::TempDir root{"fuzz"};
  fs::path scene = fs::path(root.path()) / "scene";
  TempScene() {
    fs::create_directories(scene);
    const cv::Size size(32, 24);
    cv::VideoWriter writer((scene / "video.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, size);
    if (!writer.isOpened()) throw std::runtime_error("cannot write the fuzzer's tiny video");
    for (int i = 0; i < 20; ++i) {
      cv::Mat frame(size, CV_8UC3, cv::Scalar(40, 40, 40));
      frame(cv::Rect(i % 24, 4, 6, 16)).setTo(cv::Scalar(220, 220, 220));
      writer.write(frame);
    }
  }
};

const fs::path& AnnotatedScene() {
  static const TempScene temp;
  return temp.scene;
}

void WriteFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void ReadAnnotated(const std::string& tracks, const std::string& segments) {
  const fs::path& scene = AnnotatedScene();
  WriteFile(scene / "gt_tracks.txt", tracks);
  WriteFile(scene / "gt_segments.csv", segments);
  AnnotatedVideoOptions options;
  options.min_seconds = 0;  // Let short segments reach the cropping code.
  (void)ReadAnnotatedVideos(scene.parent_path().string(), options);
}

}  // namespace

void FuzzCameraXml(const uint8_t* data, size_t size) { (void)Camera::FromTsaiXml(Text(data, size), "fuzz.xml"); }

void FuzzCameraJson(const uint8_t* data, size_t size) { (void)Camera::FromJson(Text(data, size), "fuzz.json"); }

void FuzzSceneJson(const uint8_t* data, size_t size) {
  auto scene = ParseSceneJson(Text(data, size), "fuzz.json");
  if (!scene.ok()) return;
  (void)scene->IgnoreMask(cv::Size(64, 48));
  (void)scene->AllowsEntryAt(10, 10);
}

void FuzzZonesGeojson(const uint8_t* data, size_t size) {
  auto places = ParsePlacesGeoJson(Text(data, size), "fuzz.geojson");
  if (!places.ok()) return;
  std::vector<TrackPathPoint> path;
  for (int i = 0; i <= 20; ++i) {
    path.push_back({100.0 * i, 40.0 * i - 100, 20.0 * i, 50, 1, 0.5 * i - 2, 0.25 * i});
  }
  for (const Place& p : places->places) {
    const PlaceShape shape(p);
    if (p.is_line)
      (void)LineCrossings(shape, places->units, path, {});
    else
      (void)ZoneVisits(shape, places->units, path, {});
  }
}

void FuzzActionModel(const uint8_t* data, size_t size) {
  std::string bytes = Text(data, size);
  (void)ParseActionModel(bytes);
  // Header: 8-byte magic, u32 version, u64 payload size, u32 CRC-32.
  constexpr size_t kHeaderBytes = 24;
  if (bytes.size() < kHeaderBytes || bytes.compare(0, 8, "VIDXACTM") != 0) return;
  PutLittleEndian(bytes.size() - kHeaderBytes, 8, &bytes[12]);
  PutLittleEndian(Crc32(bytes.data() + kHeaderBytes, bytes.size() - kHeaderBytes), 4, &bytes[20]);
  (void)ParseActionModel(bytes);
}

void FuzzBvh(const uint8_t* data, size_t size) { (void)ParseBvh(Text(data, size), "fuzz.bvh"); }

void FuzzMotText(const uint8_t* data, size_t size) { (void)ParseMotText(Text(data, size), "fuzz.txt"); }

void FuzzEvalSegmentCsv(const uint8_t* data, size_t size) {
  auto segments = ParseSegmentCsv(Text(data, size), "fuzz.csv");
  if (!segments.ok()) return;
  // What parsed must be scorable: against itself and, across tracks, against nothing.
  (void)EvaluateSegments(*segments, *segments);
  SegmentEvalOptions any_track;
  any_track.match_track_ids = false;
  (void)EvaluateSegments(*segments, {}, any_track);
}

void FuzzSegmentCsv(const uint8_t* data, size_t size) {
  // Person 1 in every frame of the tiny video (MOT frames are 1-based).
  static const std::string tracks = [] {
    std::string t;
    for (int frame = 1; frame <= 20; ++frame) t += std::to_string(frame) + ",1,4,4,6,16,1,-1,-1,-1\n";
    return t;
  }();
  ReadAnnotated(tracks, Text(data, size));
}

void FuzzAnnotated(const uint8_t* data, size_t size) {
  const std::string text = Text(data, size);
  size_t split = text.find("\n---\n");
  if (split == std::string::npos) {
    ReadAnnotated(text, "track,label,start_frame,end_frame\n1,walk,0,9\n");
    return;
  }
  ReadAnnotated(text.substr(0, split + 1), text.substr(split + 5));
}

FuzzTarget FuzzTargetByName(const std::string& name) {
  static const std::map<std::string, FuzzTarget> kTargets = {
      {"camera_xml", FuzzCameraXml},
      {"camera_json", FuzzCameraJson},
      {"scene_json", FuzzSceneJson},
      {"action_model", FuzzActionModel},
      {"bvh", FuzzBvh},
      {"mot_text", FuzzMotText},
      {"segment_csv", FuzzSegmentCsv},
      {"annotated", FuzzAnnotated},
      {"zones_geojson", FuzzZonesGeojson},
      {"cvat_xml", FuzzCvatXml},
      {"kw18", FuzzKw18},
      {"geojson", FuzzGeoJson},
      {"elan", FuzzElan},
      {"config", FuzzConfig},
      {"eval_segment_csv", FuzzEvalSegmentCsv},
  };
  auto it = kTargets.find(name);
  return it == kTargets.end() ? nullptr : it->second;
}

}  // namespace vidx
