// Labelled training/evaluation clips rendered from the mocap-bandai motion
// capture (../shared/data/mocap-bandai): reads its index.csv, parses the BVH
// takes and renders each through FigureRenderer with a per-sample appearance.
// Any video made this way is a rendering of real motion, not real video.
//
// Seeds: the appearance of (take, variant) depends only on options.seed, the
// take's file name and the variant number, so a clip looks the same whichever
// other labels are selected.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "core/options.h"
#include "core/status.h"
#include "core/types.h"
#include "recognizer/labelled_clip.h"
#include "synth/figure_renderer.h"
#include "synth/procedural_motion.h"

namespace vidx {

// One row of mocap-bandai/index.csv.
struct MocapTake {
  std::string file;             // Relative to the data set folder, e.g. "bvh/dataset-1_walk_normal_001.bvh".
  std::string path;             // Absolute path of the BVH file.
  int dataset = 0;              // 1 or 2 (Bandai-Namco dataset number).
  std::string content;          // The action label: walk, run, dash, walk-left, ...
  std::string style;            // normal, active, elderly, ...
  std::string take;             // "001", ...
  std::string recording_group;  // Leave-one-group-out unit (G1A, G1B, G2A, ...).
  int frames = 0;
  double fps = 0;
  double seconds = 0;
  double root_dx_cm = 0, root_dy_cm = 0, root_dz_cm = 0;  // Hips displacement, first to last frame.
};

// Reads `<root_dir>/index.csv` (columns are found by name). kNotFound if it is
// missing, kCorrupt (naming file and line) if a row does not parse.
StatusOr<std::vector<MocapTake>> ReadMocapIndex(const std::string& root_dir);

// Removes from `takes` (as read from `root_dir`/index.csv) the comma-separated
// index.csv `file` names of `exclude_files`; kNotFound naming a name that is
// not one of `takes`.
Status RemoveExcludedTakes(const std::string& exclude_files, const std::string& root_dir,
                           std::vector<MocapTake>* takes);

struct MocapDatasetOptions {
  std::string labels;  // Comma-separated `content` values to render; empty = all.
  // Comma-separated BVH files (index.csv `file`, relative to the data set
  // folder, e.g. "bvh/dataset-1_walk_normal_001.bvh") left out, e.g. the takes
  // an evaluation scene plays (its scene.json), so that a model is not trained
  // on the motion it is evaluated on. A name not in index.csv is kNotFound.
  std::string exclude_files;
  double fps = 25;            // Output frame rate (the mocap is 30 fps), Hz.
  double max_seconds = 3;     // Longest clip, s; 0 = the whole take.
  bool centre_window = true;  // A shorter window is taken from the middle of the take (false: the start).
  // Comma-separated labels whose shorter window is always the take's start:
  // actions that begin from a neutral pose, whose opening (raising both arms
  // to wave) the middle of a long take leaves out.
  std::string start_window_labels;
  int variants_per_take = 1;  // Renderings of each take with different appearances.
  // Cameras (thesis §5.3.3: actions "at different viewing angles"), folded
  // into each label: every (azimuth, elevation) pair of these comma-separated
  // lists is one camera; azimuth rotates about the vertical from the
  // automatic view (render.view_azimuth_offset_deg), elevation looks down
  // from above the horizontal (render.view_elevation_deg), degrees. Rendering
  // v of a take uses camera (h + v) mod V, h a hash of the take's file name,
  // so that with fewer renderings than cameras every camera is still used
  // about equally over the takes. Empty = the render options' single camera
  // (an empty list of the pair takes the render option's value). Elevated
  // cameras want render.fit_height_to_path.
  std::string view_azimuths_deg;
  std::string view_elevations_deg;
  // Comma-separated labels whose side views are taken from the person's left
  // (the others from the right). E.g. "walk-right": mocap-bandai's walk-left
  // and walk-right are forward walks along +X / -X with the body turned 10-45
  // degrees towards +Z; seen from the right both go left-to-right, with this
  // walk-right goes right-to-left and both are seen from the +Z side.
  std::string left_view_labels;
  // Comma-separated labels rendered by a world-fixed camera
  // (render.world_view, azimuth render.world_view_azimuth_deg) instead of the
  // automatic view; render.world_view = true puts every take there. From
  // azimuth 0 (+Z) mocap-bandai's walk-left (+X) crosses left-to-right and
  // walk-right right-to-left, both turned towards the camera; keep their travel
  // direction in the recognizer (direction.directional_labels, whose default
  // names the same two labels). Seen from the automatic view they look like
  // `walk`, hence the default.
  std::string world_view_labels = "walk-left,walk-right";
  // Comma-separated FROM=TO pairs: a rendered take whose content is FROM is
  // labelled TO (after the view rules above, which see FROM). Labels defined
  // by motion: "walk-left=walk,walk-right=walk,dash=run" (mocap-bandai's
  // walk-left/right are walks in other directions, dash is a run). Empty =
  // the takes' own labels.
  std::string label_map;
  // Labels that name a procedural action (skip, hop, march, line-walk,
  // side-walk, side-skip) and have no mocap take are rendered procedurally:
  // this many synthetic performers (groups "performer-<n>") x takes each.
  int procedural_performers = 8;
  int procedural_takes = 3;
  uint64_t seed = 1;  // Seeds every appearance.
  FigureRendererOptions render = DefaultRenderOptions();
  AppearanceRanges appearance;

  // Recommended camera for the recognizer: 80-px figure in 128-row frames,
  // fixed camera, frames widened so the person crosses the frame in view.
  static FigureRendererOptions DefaultRenderOptions() {
    FigureRendererOptions r;
    r.image_width_px = 160;
    r.image_height_px = 128;
    r.figure_height_px = 80;
    r.ground_margin_px = 12;
    r.fit_width_to_path = true;
    r.max_image_width_px = 1024;
    return r;
  }

  template <typename V>
  void VisitFields(V& v) {
    v.Field("labels", labels, "comma-separated action labels to render; empty = all");
    v.Field("exclude_files", exclude_files,
            "comma-separated BVH files (relative to the mocap folder, as in index.csv) to leave out");
    v.Field("fps", fps, "output frame rate, Hz (mocap is 30 fps)");
    v.Field("max_seconds", max_seconds, "longest clip, s; 0 = whole take");
    v.Field("centre_window", centre_window, "take a shorter window from the middle of the take");
    v.Field("start_window_labels", start_window_labels,
            "comma-separated labels whose shorter window is the take's start (actions that begin from a neutral pose)");
    v.Field("variants_per_take", variants_per_take, "renderings of each take with different appearances",
            Range(1, 1000));
    v.Field("view_azimuths_deg", view_azimuths_deg,
            "comma-separated camera azimuths from the automatic view, degrees; with view_elevations_deg, cameras "
            "cycled over each take's renderings (empty = render.view_azimuth_offset_deg)");
    v.Field("view_elevations_deg", view_elevations_deg,
            "comma-separated camera elevations, degrees (empty = render.view_elevation_deg)");
    v.Field("left_view_labels", left_view_labels, "comma-separated labels seen from the person's left side");
    v.Field("world_view_labels", world_view_labels,
            "comma-separated labels rendered by the world-fixed camera (render.world_view_azimuth_deg)");
    v.Field("label_map", label_map,
            "comma-separated FROM=TO pairs: takes of content FROM are labelled TO (e.g. walk-left=walk,dash=run); "
            "empty = the takes' labels");
    v.Field("procedural_performers", procedural_performers, "synthetic performers of each procedural action",
            Range(0, 1000));
    v.Field("procedural_takes", procedural_takes, "takes of each procedural action per performer", Range(0, 1000));
    v.Field("seed", seed, "seed of every appearance");
    v.Group("render", render);
    v.Group("appearance", appearance);
  }
  Status Validate() const;

  // The label a take of `content` gets under label_map (content itself when
  // unmapped). Precondition: Validate() is ok.
  std::string MappedLabel(const std::string& content) const;

  // The cameras as (azimuth, elevation) pairs, elevation-major; one pair
  // (the render options') when both lists are empty.
  StatusOr<std::vector<std::pair<double, double>>> Cameras() const;
};

// A rendered, labelled clip.
struct MocapClip {
  std::string label;  // The take's `content`.
  std::string group;  // The take's `recording_group`.
  std::string style;
  std::string source;  // "<file>#<variant>".
  double fps = 0;
  std::vector<cv::Mat> frames;  // CV_8UC1.
  std::vector<BoxPx> boxes;     // Full-body box per frame (includes raised arms).
  double figure_height_px = 0;  // Standing height of the figure, px (a stable h, thesis §4.3.2).
  double baseline_y_px = 0;     // Image row of the ground line.
  std::string view;             // CameraView::kind.
  FigureAppearance appearance;
};

// A rendered clip as the recognizer's input (label, group, source, fps; frames
// and boxes moved).
LabelledClip ToLabelledClip(MocapClip&& clip);

// Renders one take. `plates` may be empty (then no plate backgrounds); a
// plate is chosen per sample. Errors name the BVH file.
StatusOr<MocapClip> RenderMocapTake(const MocapTake& take, const MocapDatasetOptions& options, int variant,
                                    const std::vector<cv::Mat>& plates = {});

// Renders every selected take (all variants) in index order, then the
// selected procedural actions (see procedural_performers), and hands each
// clip to `sink`, so that callers need not hold them all. Stops at the first
// error and returns it; a `sink` returning false stops early with Ok.
Status ForEachMocapClip(const std::string& root_dir, const MocapDatasetOptions& options,
                        const std::vector<cv::Mat>& plates, const std::function<bool(MocapClip&&)>& sink);

// All selected clips in memory (about 3 MB each with the defaults).
StatusOr<std::vector<MocapClip>> LoadMocapClips(const std::string& root_dir, const MocapDatasetOptions& options,
                                                const std::vector<cv::Mat>& plates = {});

// A clip of a procedural action (synth/procedural_motion.h) by synthetic
// performer `performer` (group "performer-<n>", shared pace and arm use),
// take `take`, rendered like the mocap clips (options.labels is ignored; the
// label is GaitKindName(kind)). A procedural motion is 1 s longer than
// options.max_seconds (4 s if that is 0) and the first 0.5 s are skipped.
StatusOr<MocapClip> RenderProceduralClip(GaitKind kind, int performer, int take, const MocapDatasetOptions& options,
                                         const std::vector<cv::Mat>& plates = {});

// The stable seed of procedural take `name` ("label/performer-P/take-T")
// under options.seed (FNV-1a: the same on every platform).
uint64_t ProceduralTakeSeed(const std::string& name, const MocapDatasetOptions& options);

// One procedural `motion` rendered as a clip of `label` by `performer`, with
// `render` (fps and time span set): the camera picked by the hash of `name`
// among options.Cameras(), the appearance and plate drawn from `seed`. The
// common end of RenderProceduralClip and RenderGestureClip.
StatusOr<MocapClip> RenderProceduralMotion(const BvhMotion& motion, FigureRendererOptions render,
                                           const std::string& label, const std::string& name, uint64_t seed,
                                           int performer, const MocapDatasetOptions& options,
                                           const std::vector<cv::Mat>& plates);

// A clean background plate from a static-camera video with people in it: the
// per-pixel median of `frame_count` frames spread over the video (gray).
StatusOr<cv::Mat> MedianBackgroundPlate(const std::string& video_path, int frame_count = 25);

// `frame_count` frames spread evenly over a video (every stride-th decoded
// frame), as CV_8UC1 when `gray`, else CV_8UC3.
StatusOr<std::vector<cv::Mat>> SampleVideoFrames(const std::string& video_path, int frame_count, bool gray);

// The per-pixel, per-channel median of same-size CV_8U frames (a background
// without the people who pass through it). Precondition: frames not empty.
cv::Mat PerPixelMedian(const std::vector<cv::Mat>& frames);

}  // namespace vidx
