#include "tests/support/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/check.h"

namespace vidx {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Camera axes in world coordinates: right r = (1, 0, 0), forward
// f = (0, cos t, -sin t), down d = (0, -sin t, -cos t) (so r x d = f).
struct Axes {
  double fy, fz, dy, dz;
};
Axes CameraAxes(const SyntheticCamera& c) {
  const double t = c.tilt_deg * kPi / 180.0;
  return {std::cos(t), -std::sin(t), -std::sin(t), -std::cos(t)};
}

// Position of a figure's path at `frame`, or false if absent.
bool PathAt(const std::vector<PathPoint>& path, int64_t frame, double* x, double* y) {
  if (frame < path.front().frame_index || frame > path.back().frame_index) return false;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const PathPoint& a = path[i];
    const PathPoint& b = path[i + 1];
    if (frame >= a.frame_index && frame <= b.frame_index) {
      const double span = static_cast<double>(b.frame_index - a.frame_index);
      const double s = span > 0 ? static_cast<double>(frame - a.frame_index) / span : 0.0;
      *x = a.x + s * (b.x - a.x);
      *y = a.y + s * (b.y - a.y);
      return true;
    }
  }
  *x = path.back().x;
  *y = path.back().y;
  return true;
}

BoxPx ClipBox(const BoxPx& b, int width, int height) {
  const double x0 = std::clamp(b.x, 0.0, static_cast<double>(width));
  const double y0 = std::clamp(b.y, 0.0, static_cast<double>(height));
  const double x1 = std::clamp(b.Right(), 0.0, static_cast<double>(width));
  const double y1 = std::clamp(b.Bottom(), 0.0, static_cast<double>(height));
  return {x0, y0, x1 - x0, y1 - y0};
}

// Draws the figure's shape into a CV_8UC1 mask (255 inside).
void DrawFigureMask(const SyntheticFigure& figure, const BoxPx& box, cv::Mat& mask) {
  mask.setTo(0);
  const cv::Point2d centre(box.CenterX(), box.CenterY());
  if (figure.shape == FigureShape::kRectangle) {
    cv::rectangle(
        mask, cv::Point(static_cast<int>(std::lround(box.x)), static_cast<int>(std::lround(box.y))),
        cv::Point(static_cast<int>(std::lround(box.Right())) - 1, static_cast<int>(std::lround(box.Bottom())) - 1),
        cv::Scalar(255), cv::FILLED);
  } else {
    cv::ellipse(mask, cv::Point(static_cast<int>(std::lround(centre.x)), static_cast<int>(std::lround(centre.y))),
                cv::Size(static_cast<int>(std::lround(box.w / 2)), static_cast<int>(std::lround(box.h / 2))), 0, 0, 360,
                cv::Scalar(255), cv::FILLED);
  }
  if (figure.gap_fraction > 0) {
    const double half = 0.5 * figure.gap_fraction * box.h;
    cv::rectangle(mask, cv::Point(0, static_cast<int>(std::lround(centre.y - half))),
                  cv::Point(mask.cols - 1, static_cast<int>(std::lround(centre.y + half))), cv::Scalar(0), cv::FILLED);
  }
}

// Static background, CV_32FC3: a smooth texture (coarse uniform noise from
// `rng`, upsampled bicubically) around the mean grey level.
cv::Mat TexturedBackground(const SyntheticScene& scene, cv::RNG& rng) {
  cv::Mat coarse(std::max(2, scene.height_px / 12), std::max(2, scene.width_px / 12), CV_32FC3);
  rng.fill(coarse, cv::RNG::UNIFORM, cv::Scalar::all(-1), cv::Scalar::all(1));
  cv::Mat texture;
  cv::resize(coarse, texture, cv::Size(scene.width_px, scene.height_px), 0, 0, cv::INTER_CUBIC);
  return texture * scene.background_texture_gray + scene.background_gray;
}

cv::Rect OccluderRect(const SyntheticOccluder& o) {
  return cv::Rect(static_cast<int>(o.box.x), static_cast<int>(o.box.y), static_cast<int>(o.box.w),
                  static_cast<int>(o.box.h));
}

void DrawDistractor(const SyntheticDistractor& d, int64_t frame, cv::Mat& image) {
  const double cx = d.center_x_px + d.amplitude_px * std::sin(2 * kPi * static_cast<double>(frame) / d.period_frames);
  cv::ellipse(image, cv::Point(static_cast<int>(std::lround(cx)), static_cast<int>(std::lround(d.center_y_px))),
              cv::Size(static_cast<int>(d.radius_x_px), static_cast<int>(d.radius_y_px)), 0, 0, 360, d.color_bgr,
              cv::FILLED);
}

// The ground truth of figure `f` at `frame` (visible_fraction not yet set) and
// its unclipped box in *box; nullopt when it is absent, behind the camera or
// wholly out of the image.
std::optional<SyntheticTruth> FigureAt(const SyntheticScene& scene, const SyntheticFigure& f, int64_t frame,
                                       BoxPx* box) {
  double px = 0, py = 0;
  if (!PathAt(f.path, frame, &px, &py)) return std::nullopt;
  SyntheticTruth truth;
  truth.frame_index = frame;
  truth.id = f.id;
  if (scene.camera) {
    double u_foot, v_foot, u_head, v_head, u_left, v_left, u_right, v_right;
    const SyntheticCamera& c = *scene.camera;
    if (!c.Project(px, py, 0, &u_foot, &v_foot) || !c.Project(px, py, f.height_m, &u_head, &v_head) ||
        !c.Project(px - 0.5 * f.width_m, py, 0, &u_left, &v_left) ||
        !c.Project(px + 0.5 * f.width_m, py, 0, &u_right, &v_right)) {
      return std::nullopt;
    }
    const double w = u_right - u_left;
    *box = {u_foot - 0.5 * w, v_head, w, v_foot - v_head};
    truth.world_x_m = px;
    truth.world_y_m = py;
  } else {
    *box = {px - 0.5 * f.width_px, py - 0.5 * f.height_px, f.width_px, f.height_px};
  }
  truth.box = ClipBox(*box, scene.width_px, scene.height_px);
  if (truth.box.Area() <= 0) return std::nullopt;
  return truth;
}

// Paints the figure's colour, with its stripes, where `mask` is set.
void PaintFigure(const SyntheticFigure& f, const BoxPx& box, const cv::Mat& mask, cv::Mat& image) {
  for (int r = 0; r < image.rows; ++r) {
    const uchar* m = mask.ptr<uchar>(r);
    cv::Vec3f* out = image.ptr<cv::Vec3f>(r);
    const double stripe = f.texture_amplitude_gray * std::sin(2 * kPi * (r - box.y) / 6.0);
    for (int c = 0; c < image.cols; ++c) {
      if (m[c] == 0) continue;
      for (int k = 0; k < 3; ++k) out[c][k] = static_cast<float>(f.color_bgr[k] + stripe);
    }
  }
}

}  // namespace

bool SyntheticCamera::Project(double x_m, double y_m, double z_m, double* u_px, double* v_px) const {
  const Axes a = CameraAxes(*this);
  const double dx = x_m, dy = y_m, dz = z_m - height_m;
  const double depth = dy * a.fy + dz * a.fz;
  if (depth <= 1e-9) return false;
  *u_px = 0.5 * width_px + focal_px * dx / depth;
  *v_px = 0.5 * height_px + focal_px * (dy * a.dy + dz * a.dz) / depth;
  return true;
}

bool SyntheticCamera::ImageToGround(double u_px, double v_px, double* x_m, double* y_m) const {
  const Axes a = CameraAxes(*this);
  // Ray direction = f + ((u - cx) / focal) r + ((v - cy) / focal) d.
  const double ku = (u_px - 0.5 * width_px) / focal_px;
  const double kv = (v_px - 0.5 * height_px) / focal_px;
  const double rx = ku, ry = a.fy + kv * a.dy, rz = a.fz + kv * a.dz;
  if (rz >= -1e-12) return false;   // Parallel to or away from the ground.
  const double s = -height_m / rz;  // height + s rz = 0.
  *x_m = s * rx;
  *y_m = s * ry;
  return true;
}

SyntheticVideo RenderSyntheticScene(const SyntheticScene& scene) {
  VIDX_CHECK(scene.width_px > 0 && scene.height_px > 0 && scene.frame_count >= 0 && scene.fps > 0);
  if (scene.camera) {
    VIDX_CHECK(scene.camera->width_px == scene.width_px && scene.camera->height_px == scene.height_px)
        << "camera size must match the scene size";
  }
  for (const SyntheticFigure& f : scene.figures) VIDX_CHECK(!f.path.empty()) << "figure without a path";

  SyntheticVideo video;
  video.fps = scene.fps;
  cv::RNG rng(scene.seed);
  const cv::Mat background = TexturedBackground(scene, rng);
  cv::Mat occluder_mask(scene.height_px, scene.width_px, CV_8UC1, cv::Scalar(0));
  for (const SyntheticOccluder& o : scene.occluders) {
    cv::rectangle(occluder_mask, OccluderRect(o), cv::Scalar(255), cv::FILLED);
  }
  cv::Mat figure_mask(scene.height_px, scene.width_px, CV_8UC1);
  cv::Mat noise(scene.height_px, scene.width_px, CV_32FC3);

  for (int64_t frame = 0; frame < scene.frame_count; ++frame) {
    cv::Mat image = background.clone();
    for (const SyntheticDistractor& d : scene.distractors) DrawDistractor(d, frame, image);
    for (const SyntheticFigure& f : scene.figures) {
      BoxPx box;
      std::optional<SyntheticTruth> truth = FigureAt(scene, f, frame, &box);
      if (!truth) continue;
      DrawFigureMask(f, box, figure_mask);
      const double drawn = cv::countNonZero(figure_mask);
      cv::Mat hidden;
      cv::bitwise_and(figure_mask, occluder_mask, hidden);
      truth->visible_fraction = drawn > 0 ? 1.0 - cv::countNonZero(hidden) / drawn : 0.0;
      PaintFigure(f, box, figure_mask, image);
      video.truth.push_back(*truth);
    }
    for (const SyntheticOccluder& o : scene.occluders) cv::rectangle(image, OccluderRect(o), o.color_bgr, cv::FILLED);
    if (scene.noise_sigma_gray > 0) {
      rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(scene.noise_sigma_gray));
      image += noise;
    }
    cv::Mat bgr;
    image.convertTo(bgr, CV_8UC3);
    video.frames.push_back(bgr);
  }
  return video;
}

Status WriteSyntheticAvi(const SyntheticVideo& video, const std::string& path) {
  if (video.frames.empty()) return Status::InvalidArgument("no frames to write to " + path);
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), video.fps, video.frames.front().size(),
                         true);
  if (!writer.isOpened()) {
    return Status::IoError("cannot open " + path + " for writing (MJPG .avi)");
  }
  for (const cv::Mat& frame : video.frames) writer.write(frame);
  writer.release();
  return Status::Ok();
}

std::string SyntheticTruthToMot(const std::vector<SyntheticTruth>& truth) {
  std::ostringstream out;
  for (const SyntheticTruth& t : truth) {
    out << t.frame_index + 1 << "," << t.id << "," << t.box.x << "," << t.box.y << "," << t.box.w << "," << t.box.h
        << ",1,-1,-1,-1\n";
  }
  return out.str();
}

SyntheticScene OneWalkerScene(int frame_count, const PathPoint& from, const PathPoint& to) {
  SyntheticScene scene;
  scene.frame_count = frame_count;
  SyntheticFigure f;
  f.width_px = 20;
  f.height_px = 50;
  f.path = {from, to};
  scene.figures = {f};
  return scene;
}

}  // namespace vidx
