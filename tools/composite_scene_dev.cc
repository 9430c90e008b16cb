// vidx_composite_dev: renders composite evaluation scenes (synth/composite_scene.h)
// so that a person can look at them and the benchmark can use them.
//   One scene:   vidx_composite_dev --out /tmp/vidx_composite/one [--scene.people "left 1 470: walk 4, bow 3"]
//   Default set: vidx_composite_dev --set --out /tmp/vidx_composite/set   (composite-1 ... composite-4)
// Each scene folder gets video.avi, gt_tracks.txt, gt_segments.csv, scene.json and sheet.png
// (a contact sheet with the ground-truth boxes and labels). Every scene is a rendering.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/options.h"
#include "synth/composite_scene.h"

int main(int argc, char** argv) {
  CLI::App app{"Render composite evaluation scenes from the mocap over a background plate (dev tool)"};
  std::string mocap_root = VIDX_DEFAULT_MOCAP_DIR;
  std::string plate_video = VIDX_DEFAULT_PLATE_VIDEO;
  std::string out = "/tmp/vidx_composite/scene";
  bool set = false;
  uint64_t set_seed = 1;
  int sheet_frames = 12;
  vidx::CompositeSceneOptions options;
  app.add_option("--mocap", mocap_root, "mocap-bandai folder");
  app.add_option("--plate", plate_video, "static-camera video whose per-pixel median is the background plate");
  app.add_option("--out", out, "output folder (with --set: parent of composite-1 ...)");
  app.add_flag("--set", set, "render the default composite set (MakeDefaultCompositeSet)");
  app.add_option("--set-seed", set_seed, "seed of the default set");
  app.add_option("--sheet-frames", sheet_frames, "frames on the contact sheet");
  vidx::ForEachOption(options, [&](const std::string& name, auto& field, const char* doc) {
    app.add_option("--scene." + name, field, doc);
  });
  CLI11_PARSE(app, argc, argv);

  const auto t0 = std::chrono::steady_clock::now();
  auto plate = vidx::MedianBackgroundPlateBgr(plate_video);
  if (!plate.ok()) {
    std::fprintf(stderr, "%s\n", plate.status().ToString().c_str());
    return 1;
  }
  std::printf("plate %dx%d from %s in %.2f s\n", plate->cols, plate->rows, plate_video.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::vector<vidx::CompositeSceneOptions> scenes = {options};
  std::vector<std::string> names = {""};
  if (set) {
    scenes = vidx::MakeDefaultCompositeSet(set_seed, &names);
    for (vidx::CompositeSceneOptions& s : scenes) s.exclude_files = options.exclude_files;  // --scene.exclude_files
  }
  int failures = 0;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const std::string folder = names[i].empty() ? out : (std::filesystem::path(out) / names[i]).string();
    const auto start = std::chrono::steady_clock::now();
    auto scene = vidx::RenderCompositeSceneToFolder(scenes[i], *plate, mocap_root, folder);
    // A set's scene whose randomly chosen takes do not fit the plan (a fast
    // run takes a person out of view and back) is drawn again with another
    // scene seed, at most kRedraws times, so that every set seed gives a set.
    constexpr int kRedraws = 5;
    for (int redraw = 1;
         set && redraw <= kRedraws && !scene.ok() && scene.status().code() == vidx::Status::Code::kInvalidArgument;
         ++redraw) {
      std::printf("%s: %s; drawing the takes again (scene seed %llu)\n", folder.c_str(),
                  scene.status().message().c_str(), static_cast<unsigned long long>(scenes[i].seed + 100000));
      scenes[i].seed += 100000;
      scene = vidx::RenderCompositeSceneToFolder(scenes[i], *plate, mocap_root, folder);
    }
    if (!scene.ok()) {
      std::fprintf(stderr, "%s: %s\n", folder.c_str(), scene.status().ToString().c_str());
      failures++;
      continue;
    }
    const double render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    auto sheet = vidx::CompositeContactSheetFromVideo(*scene, (std::filesystem::path(folder) / "video.avi").string(),
                                                      sheet_frames, 4, 0.4);
    if (!sheet.ok()) {
      std::fprintf(stderr, "%s\n", sheet.status().ToString().c_str());
      return 1;
    }
    cv::imwrite((std::filesystem::path(folder) / "sheet.png").string(), *sheet);
    std::printf("%s: %lld frames (%.1f s of video), %zu boxes, %zu segments; render + write %.2f s\n", folder.c_str(),
                static_cast<long long>(scene->frame_count), scene->frame_count / scene->fps, scene->boxes.size(),
                scene->segments.size(), render_s);
    for (const vidx::ActionSegment& s : scene->segments) {
      std::printf("  track %lld %-20s frames %5lld-%5lld  %7.0f-%7.0f ms\n", static_cast<long long>(s.track_local_id),
                  s.label.c_str(), static_cast<long long>(s.start_frame), static_cast<long long>(s.end_frame),
                  s.start_ms, s.end_ms);
    }
  }
  return failures == 0 ? 0 : 1;
}
