// vidx_render_dev: renders motion capture as grayscale video of a solid figure
// so that a person can look at it.
//   One take:  vidx_render_dev --bvh take.bvh --out /tmp/vidx_render/walk [--seed 3] [--plate vtest.avi]
//              writes <out>.avi and <out>.png (a contact sheet of evenly spaced frames, boxes drawn).
//   Data set:  vidx_render_dev --dataset ../shared/data/mocap-bandai --out /tmp/vidx_render/set
//              renders every selected take like the recognizer's training data, prints per-label
//              counts, frames, box heights and time, and writes <out>_<label>.png for each label's first clip.
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/options.h"
#include "synth/bvh.h"
#include "synth/figure_renderer.h"
#include "synth/mocap_dataset.h"
#include "synth/procedural_motion.h"

namespace {

void WriteSheet(const std::vector<cv::Mat>& frames, const std::vector<vidx::BoxPx>& boxes, int count, int columns,
                const std::string& path) {
  const int n = static_cast<int>(frames.size());
  count = std::min(count, n);
  // Wide frames (a fixed camera over a long path) are cut to a square around the person.
  const int rows_px = frames[0].rows;
  const int tile_w = frames[0].cols > 3 * rows_px / 2 ? rows_px : frames[0].cols;
  const cv::Size size(tile_w, rows_px);
  const int rows = (count + columns - 1) / columns;
  cv::Mat sheet(rows * size.height, std::min(count, columns) * size.width, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < count; ++i) {
    const int f = count > 1 ? i * (n - 1) / (count - 1) : 0;
    const vidx::BoxPx& b = boxes[f];
    const int x0 = std::max(0, std::min(frames[f].cols - tile_w, static_cast<int>(b.CenterX()) - tile_w / 2));
    cv::Mat tile = frames[f](cv::Rect(x0, 0, tile_w, rows_px)).clone();
    cv::rectangle(
        tile, cv::Rect(static_cast<int>(b.x) - x0, static_cast<int>(b.y), static_cast<int>(b.w), static_cast<int>(b.h)),
        cv::Scalar(255), 1);
    cv::putText(tile, std::to_string(f), cv::Point(3, 12), cv::FONT_HERSHEY_PLAIN, 0.8, cv::Scalar(255), 1);
    tile.copyTo(sheet(cv::Rect((i % columns) * size.width, (i / columns) * size.height, size.width, size.height)));
  }
  cv::imwrite(path, sheet);
}

// Renders every selected take of the data set and prints per-label figures.
int RenderDataSet(const std::string& dataset_dir, const vidx::MocapDatasetOptions& dataset_options,
                  const cv::Mat& plate, const std::string& out_prefix, int sheet_frames, int sheet_columns) {
  if (vidx::Status s = dataset_options.Validate(); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.ToString().c_str());
    return 2;
  }
  std::vector<cv::Mat> plates;
  if (!plate.empty()) plates.push_back(plate);
  struct Stats {
    int clips = 0;
    double frames = 0, box_h = 0, box_n = 0, width = 0;
    std::map<std::string, int> views;
  };
  std::map<std::string, Stats> stats;
  const auto start = std::chrono::steady_clock::now();
  double bytes = 0;
  const vidx::Status status = vidx::ForEachMocapClip(dataset_dir, dataset_options, plates, [&](vidx::MocapClip&& clip) {
    Stats& s = stats[clip.label];
    if (s.clips == 0)
      WriteSheet(clip.frames, clip.boxes, sheet_frames, sheet_columns, out_prefix + "_" + clip.label + ".png");
    ++s.clips;
    s.frames += clip.frames.size();
    s.width += clip.frames[0].cols;
    ++s.views[clip.view];
    for (const vidx::BoxPx& b : clip.boxes) {
      s.box_h += b.h;
      ++s.box_n;
    }
    bytes += static_cast<double>(clip.frames.size()) * clip.frames[0].total();
    return true;
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!status.ok()) {
    std::fprintf(stderr, "%s\n", status.ToString().c_str());
    return 1;
  }
  int clips = 0;
  for (const auto& [label, s] : stats) {
    std::string views;
    for (const auto& [v, c] : s.views) views += v + ":" + std::to_string(c) + " ";
    std::printf("%-20s clips %3d  frames/clip %5.1f  width %5.0f px  mean box h %5.1f px  views %s\n", label.c_str(),
                s.clips, s.frames / s.clips, s.width / s.clips, s.box_h / std::max(1.0, s.box_n), views.c_str());
    clips += s.clips;
  }
  std::printf("%d clips, %.0f MB of frames, %.1f s (%.1f clips/s)\n", clips, bytes / 1e6, seconds, clips / seconds);
  return 0;
}

// Renders one take (a BVH file, or a procedural gait when `gait` is given).
int RenderOneTake(std::string bvh_path, const std::string& gait, int performer, uint64_t seed,
                  const vidx::FigureRendererOptions& options, const std::string& background, const cv::Mat& plate,
                  const std::string& out_prefix, int sheet_frames, int sheet_columns) {
  if (vidx::Status s = options.Validate(); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.ToString().c_str());
    return 2;
  }
  vidx::StatusOr<vidx::BvhMotion> motion = vidx::Status::NotFound("no motion");
  if (!gait.empty()) {
    vidx::GaitKind kind;
    if (!vidx::ParseGaitKind(gait, &kind)) {
      std::fprintf(stderr, "unknown gait '%s'\n", gait.c_str());
      return 2;
    }
    motion = vidx::MakeGaitMotion(kind, vidx::SampleGaitParameters(kind, seed, performer),
                                  options.start_s + options.duration_s + 1);
    bvh_path = "gait:" + gait;
    std::string text = vidx::WriteBvh(*motion);
    FILE* out = std::fopen((out_prefix + ".bvh").c_str(), "w");
    if (out) {
      std::fwrite(text.data(), 1, text.size(), out);
      std::fclose(out);
    }
  } else {
    motion = vidx::ReadBvhFile(bvh_path);
  }
  if (!motion.ok()) {
    std::fprintf(stderr, "%s\n", motion.status().ToString().c_str());
    return 1;
  }
  vidx::FigureAppearance appearance = vidx::SampleAppearance(seed, vidx::AppearanceRanges(), !plate.empty());
  if (background == "plain") appearance.background = vidx::BackgroundKind::kPlain;
  if (background == "noise") appearance.background = vidx::BackgroundKind::kNoise;
  if (background == "plate") appearance.background = vidx::BackgroundKind::kPlate;
  if (appearance.background == vidx::BackgroundKind::kNoise && appearance.texture_contrast_gray <= 0) {
    appearance.texture_contrast_gray = 20;
  }
  const vidx::FigureRenderer renderer(options);
  vidx::StatusOr<vidx::RenderedFigureClip> clip = renderer.Render(*motion, appearance, plate);
  if (!clip.ok()) {
    std::fprintf(stderr, "%s\n", clip.status().ToString().c_str());
    return 1;
  }
  const cv::Size size = clip->frames[0].size();
  cv::VideoWriter writer(out_prefix + ".avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), clip->fps, size, false);
  for (const cv::Mat& f : clip->frames) writer.write(f);
  WriteSheet(clip->frames, clip->boxes, sheet_frames, sheet_columns, out_prefix + ".png");
  std::printf(
      "%s: %zu frames %dx%d at %.1f fps, view %s, travel %.0f cm, %.3f px/cm, background %s -> %s.avi, %s.png\n",
      bvh_path.c_str(), clip->frames.size(), size.width, size.height, clip->fps, clip->view.kind.c_str(),
      clip->view.travel_cm, clip->view.pixels_per_cm, vidx::BackgroundKindName(appearance.background),
      out_prefix.c_str(), out_prefix.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Render motion capture as grayscale video of a solid figure (dev tool)"};
  std::string bvh_path, dataset_dir, out_prefix = "/tmp/vidx_render/take", plate_video, background = "sample";
  uint64_t seed = 1;
  int sheet_columns = 8, sheet_frames = 24;
  vidx::MocapDatasetOptions dataset_options;
  vidx::FigureRendererOptions options = vidx::MocapDatasetOptions::DefaultRenderOptions();
  options.fps = 25;
  options.duration_s = 3;
  std::string gait;
  int performer = 0;
  app.add_option("--bvh", bvh_path, "one BVH file to render");
  app.add_option("--gait", gait,
                 "render a procedural action instead: walk|run|march|line-walk|hop|skip|side-walk|side-skip");
  app.add_option("--performer", performer, "procedural performer (pace, arm use)");
  app.add_option("--dataset", dataset_dir, "mocap-bandai folder: render the data set (--set.* options)");
  app.add_option("--out", out_prefix, "output prefix");
  app.add_option("--seed", seed, "appearance seed (one take)");
  app.add_option("--plate", plate_video, "static-camera video whose median frame is the background plate");
  app.add_option("--background", background, "one take: sample|plain|noise|plate");
  app.add_option("--sheet-frames", sheet_frames, "frames on a contact sheet");
  app.add_option("--sheet-columns", sheet_columns, "contact sheet columns");
  vidx::ForEachOption(
      options, [&](const std::string& name, auto& field, const char* doc) { app.add_option("--" + name, field, doc); });
  vidx::ForEachOption(
      dataset_options,
      [&](const std::string& name, auto& field, const char* doc) { app.add_option("--" + name, field, doc); }, "set.");
  CLI11_PARSE(app, argc, argv);
  if ((bvh_path.empty() ? 0 : 1) + (dataset_dir.empty() ? 0 : 1) + (gait.empty() ? 0 : 1) != 1) {
    std::fprintf(stderr, "give exactly one of --bvh, --gait or --dataset\n");
    return 2;
  }
  cv::Mat plate;
  if (!plate_video.empty()) {
    vidx::StatusOr<cv::Mat> p = vidx::MedianBackgroundPlate(plate_video);
    if (!p.ok()) {
      std::fprintf(stderr, "%s\n", p.status().ToString().c_str());
      return 1;
    }
    plate = *p;
  }

  if (!dataset_dir.empty()) {
    return RenderDataSet(dataset_dir, dataset_options, plate, out_prefix, sheet_frames, sheet_columns);
  }
  return RenderOneTake(bvh_path, gait, performer, seed, options, background, plate, out_prefix, sheet_frames,
                       sheet_columns);
}
