// Synthetic video with exact ground truth, for tracker and integration tests.
//
// Figures (rectangles or ellipses of a colour, optionally striped, optionally
// with a transparent band across the middle so they fall apart into two blobs)
// move on piecewise-linear paths over a static, smoothly textured background
// with per-frame Gaussian noise. Static occluders are drawn over the figures;
// oscillating distractors ("a tree in the wind") are drawn under them.
//
// Without a camera, paths and sizes are in image pixels (path point = box
// centre). With a camera, paths are ground positions in metres (x lateral, y
// forward from the camera's foot point) and each figure is a person of
// width_m x height_m standing there; its box is the projection, and the ground
// truth carries the ground position.
//
// Rendering is deterministic from the seed. Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/status.h"
#include "core/types.h"

namespace vidx {

// A pinhole camera at height_m above a flat ground, looking along +y, pitched
// down by tilt_deg; principal point at the image centre, no distortion.
// World frame: x to the right, y forward (on the ground), z up, metres; the
// camera stands at (0, 0, height_m).
struct SyntheticCamera {
  double height_m = 6.0;
  double tilt_deg = 30.0;
  double focal_px = 300.0;
  int width_px = 320;
  int height_px = 240;

  // Projects a world point to image pixels; false if behind the camera.
  bool Project(double x_m, double y_m, double z_m, double* u_px, double* v_px) const;
  // Intersects the ray through pixel (u, v) with the ground z = 0; false if the
  // ray does not hit the ground in front of the camera.
  bool ImageToGround(double u_px, double v_px, double* x_m, double* y_m) const;
};

struct PathPoint {
  int64_t frame_index = 0;  // Frame at which the figure is at (x, y).
  double x = 0;             // Box centre, px; or ground x, m, with a camera.
  double y = 0;             // Box centre, px; or ground y, m, with a camera.
};

enum class FigureShape { kRectangle, kEllipse };

struct SyntheticFigure {
  int64_t id = 1;  // Ground-truth identity.
  FigureShape shape = FigureShape::kRectangle;
  cv::Scalar color_bgr{40, 40, 200};
  double width_px = 16;  // Size without a camera, px.
  double height_px = 40;
  double width_m = 0.6;  // Size with a camera, m.
  double height_m = 1.75;
  double texture_amplitude_gray = 0;  // Horizontal stripes of +- this many grey levels.
  double gap_fraction = 0;            // Undrawn band across the middle, share of the height.
  // Present from the first to the last point's frame; linear in between.
  std::vector<PathPoint> path;
};

struct SyntheticOccluder {
  BoxPx box;  // Image box, px; static, drawn over figures.
  cv::Scalar color_bgr{90, 140, 90};
};

// An ellipse swinging horizontally: centre_x + amplitude * sin(2 pi frame / period).
struct SyntheticDistractor {
  double center_x_px = 40;
  double center_y_px = 40;
  double radius_x_px = 10;
  double radius_y_px = 14;
  double amplitude_px = 6;
  double period_frames = 6;
  cv::Scalar color_bgr{30, 110, 30};
};

struct SyntheticScene {
  int width_px = 320;
  int height_px = 240;
  int frame_count = 60;
  double fps = 10;
  uint64_t seed = 1;
  double background_gray = 120;          // Mean background level.
  double background_texture_gray = 25;   // Amplitude of the smooth static texture.
  double noise_sigma_gray = 2;           // Per-frame, per-pixel Gaussian noise.
  std::vector<SyntheticFigure> figures;  // Drawn in this order (later ones in front).
  std::vector<SyntheticOccluder> occluders;
  std::vector<SyntheticDistractor> distractors;
  std::optional<SyntheticCamera> camera;  // Its width/height must match the scene's.
};

struct SyntheticTruth {
  int64_t frame_index = 0;
  int64_t id = 0;
  BoxPx box;                        // Full figure box, clipped to the image, px.
  double visible_fraction = 1;      // Share of the figure's pixels not hidden by occluders.
  std::optional<double> world_x_m;  // Ground position (camera scenes only).
  std::optional<double> world_y_m;
};

struct SyntheticVideo {
  double fps = 10;
  std::vector<cv::Mat> frames;        // CV_8UC3 BGR.
  std::vector<SyntheticTruth> truth;  // Ordered by frame, then figure order.

  double TimestampMs(int64_t frame_index) const { return 1000.0 * static_cast<double>(frame_index) / fps; }
};

// A scene of `frame_count` frames (the other fields their defaults) with one
// 20 x 50 px figure, id 1, walking straight from `from` to `to`.
SyntheticScene OneWalkerScene(int frame_count, const PathPoint& from, const PathPoint& to);

// Renders the scene. A violated precondition (camera size mismatch, empty
// path) throws vidx::CheckError.
SyntheticVideo RenderSyntheticScene(const SyntheticScene& scene);

// Writes the frames as an MJPG .avi; IoError if the writer cannot open `path`.
Status WriteSyntheticAvi(const SyntheticVideo& video, const std::string& path);

// Ground truth as MOTChallenge text: frame (1-based), id, left, top, w, h, 1, -1, -1, -1.
std::string SyntheticTruthToMot(const std::vector<SyntheticTruth>& truth);

}  // namespace vidx
