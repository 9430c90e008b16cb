// vidx_track_dev: development tool for the tracker. Decodes a video, runs the
// Tracker with options given as name=value, writes the tracks as MOTChallenge
// text and prints timing (tracker time per frame, decoding excluded) and, when
// built with eval/, CLEAR-MOT / identity / HOTA metrics against a GT file.
//
//   vidx_track_dev VIDEO [--gt GT.txt] [--out HYP.txt] [--set name=value ...]
//                  [--frames N] [--list]
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <type_traits>

#include <opencv2/videoio.hpp>

#include "core/options.h"
#include "tracker/tracker.h"

#ifdef VIDX_TRACK_DEV_HAS_EVAL
#include "eval/mot_metrics.h"
#endif

namespace {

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

[[maybe_unused]] std::string ReadFile(const std::string& path) {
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
  std::string video = argv[1], gt_path, out_path;
  int64_t max_frames = -1;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--gt" && i + 1 < argc) {
      gt_path = argv[++i];
    } else if (arg == "--out" && i + 1 < argc) {
      out_path = argv[++i];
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
  cv::VideoCapture capture(video);
  if (!capture.isOpened()) {
    std::cerr << "cannot open video " << video << "\n";
    return 1;
  }
  const double fps = capture.get(cv::CAP_PROP_FPS);
  vidx::Tracker tracker(options);
  cv::Mat frame;
  int64_t index = 0;
  double tracker_s = 0;
  while ((max_frames < 0 || index < max_frames) && capture.read(frame)) {
    const double timestamp_ms = fps > 0 ? 1000.0 * static_cast<double>(index) / fps
                                        : capture.get(cv::CAP_PROP_POS_MSEC);
    const auto start = std::chrono::steady_clock::now();
    tracker.ProcessFrame(frame, index, timestamp_ms);
    tracker_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++index;
  }
  const auto start = std::chrono::steady_clock::now();
  vidx::TrackingResult result = tracker.Finish();
  tracker_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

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
  std::cout << "tracker_ms_per_frame " << (index > 0 ? 1000.0 * tracker_s / index : 0) << "\n";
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
