// vidx_track_dev: development tool for the tracker. Decodes a video, runs the
// Tracker with options given as name=value, writes the tracks as MOTChallenge
// text and prints timing (tracker CPU time per frame, single-threaded, decoding
// excluded) and, when
// built with eval/, CLEAR-MOT / identity / HOTA metrics against a GT file.
//
//   vidx_track_dev VIDEO [--gt GT.txt] [--out HYP.txt] [--set name=value ...]
//                  [--camera TSAI.xml] [--scene SCENE.json] [--frames N] [--list]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <type_traits>

#include <opencv2/core/utility.hpp>
#include <opencv2/videoio.hpp>

#include "core/options.h"
#include "tracker/tracker.h"

#ifdef VIDX_TRACK_DEV_HAS_EVAL
#include "eval/mot_metrics.h"
#endif

namespace {

// CPU time of this thread, s: the tracker's cost without the machine's load.
// OpenCV runs single-threaded here (cv::setNumThreads(1)) so that it is all of it.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

bool SetOption(vidx::TrackerOptions& options, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) return false;
  const std::string name = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  bool found = false;
  vidx::ForEachOption(options, [&](const std::string& dotted, auto& field, const char*) {
    if (dotted != name) return;
    found = true;
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, bool>) {
      field = value == "1" || value == "true";
    } else if constexpr (std::is_same_v<T, std::string>) {
      field = value;
    } else {
      std::istringstream in(value);
      in >> field;
    }
  });
  return found;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: vidx_track_dev VIDEO [--gt GT] [--out HYP] [--set name=value] [--list]\n";
    return 2;
  }
  vidx::TrackerOptions options;
  std::string video = argv[1], gt_path, out_path, camera_path, scene_path;
  int64_t max_frames = -1;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--gt" && i + 1 < argc) {
      gt_path = argv[++i];
    } else if (arg == "--out" && i + 1 < argc) {
      out_path = argv[++i];
    } else if (arg == "--camera" && i + 1 < argc) {
      camera_path = argv[++i];
    } else if (arg == "--scene" && i + 1 < argc) {
      scene_path = argv[++i];
    } else if (arg == "--frames" && i + 1 < argc) {
      max_frames = std::atoll(argv[++i]);
    } else if (arg == "--set" && i + 1 < argc) {
      if (!SetOption(options, argv[++i])) {
        std::cerr << "unknown option in --set " << argv[i] << "\n";
        return 2;
      }
    } else if (arg == "--list") {
      vidx::ForEachOption(options, [](const std::string& name, auto& field, const char* doc) {
        std::cout << name << " = " << field << "  # " << doc << "\n";
      });
      return 0;
    } else {
      std::cerr << "unknown argument " << arg << "\n";
      return 2;
    }
  }
  const vidx::Status valid = options.Validate();
  if (!valid.ok()) {
    std::cerr << valid.ToString() << "\n";
    return 2;
  }
  cv::setNumThreads(1);
  cv::VideoCapture capture(video);
  if (!capture.isOpened()) {
    std::cerr << "cannot open video " << video << "\n";
    return 1;
  }
  const double fps = capture.get(cv::CAP_PROP_FPS);
  vidx::TrackerSetup setup;
  if (!camera_path.empty()) {
    auto camera = vidx::Camera::FromTsaiXml(ReadFile(camera_path), camera_path);
    if (!camera.ok()) {
      std::cerr << camera.status().ToString() << "\n";
      return 1;
    }
    setup.camera = *camera;
  }
  if (!scene_path.empty()) {
    auto scene = vidx::ParseSceneJson(ReadFile(scene_path), scene_path);
    if (!scene.ok()) {
      std::cerr << scene.status().ToString() << "\n";
      return 1;
    }
    setup.scene = *scene;
  }
  const vidx::Status setup_status =
      vidx::ValidateTrackerSetup(options, setup, static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH)),
                                 static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT)));
  if (!setup_status.ok()) {
    std::cerr << setup_status.ToString() << "\n";
    return 1;
  }
  vidx::Tracker tracker(options, setup);
  cv::Mat frame;
  int64_t index = 0;
  double tracker_s = 0;
  std::vector<double> steady_ms;  // Per-frame time after the training period.
  double decode_s = 0;
  while (max_frames < 0 || index < max_frames) {
    const double decode_start = ThreadCpuSeconds();
    const bool decoded = capture.read(frame);
    decode_s += ThreadCpuSeconds() - decode_start;
    if (!decoded) break;
    const double timestamp_ms = fps > 0 ? 1000.0 * static_cast<double>(index) / fps
                                        : capture.get(cv::CAP_PROP_POS_MSEC);
    const double start = ThreadCpuSeconds();
    tracker.ProcessFrame(frame, index, timestamp_ms);
    const double s = ThreadCpuSeconds() - start;
    tracker_s += s;
    if (timestamp_ms > 1000.0 * options.background.training_period_s) steady_ms.push_back(1000.0 * s);
    ++index;
  }
  const double finish_start = ThreadCpuSeconds();
  vidx::TrackingResult result = tracker.Finish();
  tracker_s += ThreadCpuSeconds() - finish_start;

  std::ostringstream mot;
  for (const vidx::Track& track : result.tracks) {
    for (const vidx::TrackPoint& p : track.points) {
      mot << p.frame_index + 1 << "," << track.local_id << "," << p.box.x << "," << p.box.y << ","
          << p.box.w << "," << p.box.h << ",1,-1,-1,-1\n";
    }
  }
  if (!out_path.empty()) std::ofstream(out_path) << mot.str();
  std::cout << "frames " << index << "  tracks " << result.tracks.size() << "  events "
            << result.events.size() << "\n";
  std::cout << "tracker_ms_per_frame " << (index > 0 ? 1000.0 * tracker_s / index : 0)
            << " (all frames, incl. training and learning)\n";
  std::cout << "decode_ms_per_frame " << (index > 0 ? 1000.0 * decode_s / index : 0) << "\n";
  if (!steady_ms.empty()) {
    std::sort(steady_ms.begin(), steady_ms.end());
    double sum = 0;
    for (double v : steady_ms) sum += v;
    std::cout << "steady_ms_per_frame median " << steady_ms[steady_ms.size() / 2] << " mean "
              << sum / static_cast<double>(steady_ms.size()) << "\n";
  }
  for (const auto& [key, value] : result.summary) std::cout << "summary." << key << " " << value << "\n";
#ifdef VIDX_TRACK_DEV_HAS_EVAL
  if (!gt_path.empty()) {
    auto gt = vidx::ParseMotText(ReadFile(gt_path), gt_path);
    auto hyp = vidx::ParseMotText(mot.str(), "hypothesis");
    if (!gt.ok() || !hyp.ok()) {
      std::cerr << (gt.ok() ? hyp.status() : gt.status()).ToString() << "\n";
      return 1;
    }
    const vidx::MotMetrics m = vidx::EvaluateMot(*gt, *hyp);
    std::cout << "MOTA " << 100 * m.mota << "  IDF1 " << 100 * m.idf1 << "  HOTA " << 100 * m.hota
              << "  MOTP " << 100 * m.motp << "  IDsw " << m.id_switches << "  FP " << m.fp
              << "  FN " << m.fn << "  MT " << m.mostly_tracked << "  ML " << m.mostly_lost << "\n";
  }
#else
  if (!gt_path.empty()) std::cout << "(built without eval/: no metrics)\n";
#endif
  return 0;
}
