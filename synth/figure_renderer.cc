#include "synth/figure_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "core/enum_names.h"
#include "synth/figure_body.h"
#include "synth/figure_geometry.h"

namespace vidx {
namespace {

using namespace figure_geometry;  // The body both renderers draw (synth/figure_geometry.h).
using namespace figure_body;
constexpr int kCirclePoints = 24;   // Polygon vertices per projected sphere.
constexpr int kEllipsePoints = 32;  // Polygon vertices of the head.

// Orthographic or pinhole projection from world cm to image px (corner convention).
struct Projector {
  Eigen::Vector3d x_axis, down_axis, z_axis;  // Camera axes in world coordinates.
  Eigen::Vector3d look_at;                    // World point imaged at (u0, v0).
  Eigen::Vector3d center;                     // Camera centre (perspective).
  double pixels_per_cm = 1;
  double focal_px = 1;
  double u0 = 0, v0 = 0;
  bool perspective = false;

  // Returns false when the point is behind the camera.
  bool Project(const Eigen::Vector3d& p, double radius_cm, cv::Point2d* uv, double* radius_px, double* depth) const {
    if (!perspective) {
      const Eigen::Vector3d q = p - look_at;
      *uv = cv::Point2d(u0 + pixels_per_cm * q.dot(x_axis), v0 + pixels_per_cm * q.dot(down_axis));
      *radius_px = pixels_per_cm * radius_cm;
      *depth = q.dot(z_axis);
      return true;
    }
    // u = u0 + f X / Z, v = v0 + f Y / Z, with (X, Y, Z) the point in camera axes.
    const Eigen::Vector3d q = p - center;
    const double z = q.dot(z_axis);
    if (z <= radius_cm) return false;
    *uv = cv::Point2d(u0 + focal_px * q.dot(x_axis) / z, v0 + focal_px * q.dot(down_axis) / z);
    *radius_px = focal_px * radius_cm / z;
    *depth = z;
    return true;
  }
};

// Backdrop of the scene, wide enough for the camera pan.
StatusOr<cv::Mat> MakeBackdrop(const FigureAppearance& a, const cv::Mat& plate, int width, int height) {
  cv::Mat backdrop;
  switch (a.background) {
    case BackgroundKind::kPlain:
      backdrop = cv::Mat(height, width, CV_8UC1, cv::Scalar(std::clamp(a.background_gray, 0.0, 255.0)));
      break;
    case BackgroundKind::kNoise: {
      // Two octaves of smoothed Gaussian noise: blobs of texture_scale_px and half that.
      cv::RNG rng(a.noise_seed * 2654435761ULL + 17);
      cv::Mat sum(height, width, CV_32F, cv::Scalar(0));
      double weight = 1.0;
      for (int octave = 0; octave < 2; ++octave) {
        const double scale = std::max(1.0, a.texture_scale_px / (1 << octave));
        const int w = std::max(2, static_cast<int>(std::ceil(width / scale)) + 1);
        const int h = std::max(2, static_cast<int>(std::ceil(height / scale)) + 1);
        cv::Mat coarse(h, w, CV_32F);
        rng.fill(coarse, cv::RNG::NORMAL, 0, 1);
        cv::Mat fine;
        cv::resize(coarse, fine, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
        sum += weight * fine;
        weight *= 0.5;
      }
      cv::Scalar mean, stddev;
      cv::meanStdDev(sum, mean, stddev);
      const double gain = stddev[0] > 0 ? a.texture_contrast_gray / stddev[0] : 0;
      sum.convertTo(backdrop, CV_8UC1, gain, a.background_gray - gain * mean[0]);
      break;
    }
    case BackgroundKind::kPlate: {
      if (plate.empty())
        return Status::InvalidArgument("the appearance asks for a background plate but none was given");
      if (plate.depth() != CV_8U || (plate.channels() != 1 && plate.channels() != 3 && plate.channels() != 4)) {
        return Status::InvalidArgument("background plate must be 8-bit gray, BGR or BGRA");
      }
      cv::Mat gray;
      if (plate.channels() == 3) {
        cv::cvtColor(plate, gray, cv::COLOR_BGR2GRAY);
      } else if (plate.channels() == 4) {
        cv::cvtColor(plate, gray, cv::COLOR_BGRA2GRAY);
      } else {
        gray = plate;
      }
      // A crop of the backdrop's aspect ratio: plate_h of the plate's height
      // (less if the plate is too narrow), placed by plate_x / plate_y in the
      // room left over, then scaled to the backdrop (no reflection seams).
      const double aspect = static_cast<double>(width) / height;
      double crop_h = std::max(1.0, std::clamp(a.plate_h, 0.0, 1.0) * gray.rows);
      double crop_w = aspect * crop_h;
      if (crop_w > gray.cols) {
        crop_w = gray.cols;
        crop_h = crop_w / aspect;
      }
      const int cw = std::max(1, static_cast<int>(crop_w)), ch = std::max(1, static_cast<int>(crop_h));
      const int cx = static_cast<int>(std::clamp(a.plate_x, 0.0, 1.0) * (gray.cols - cw));
      const int cy = static_cast<int>(std::clamp(a.plate_y, 0.0, 1.0) * (gray.rows - ch));
      cv::resize(gray(cv::Rect(cx, cy, cw, ch)), backdrop, cv::Size(width, height), 0, 0, cv::INTER_AREA);
      break;
    }
  }
  return backdrop;
}

// Trailing/centred moving average of a sequence of points over `half` samples each side.
std::vector<Eigen::Vector3d> Smooth(const std::vector<Eigen::Vector3d>& points, int half) {
  std::vector<Eigen::Vector3d> out(points.size());
  const int n = static_cast<int>(points.size());
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (int j = std::max(0, i - half); j <= std::min(n - 1, i + half); ++j) {
      sum += points[j];
      ++count;
    }
    out[i] = sum / count;
  }
  return out;
}

}  // namespace

Status FigureRendererOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, ""));
  if (!(figure_height_px >= 8 && figure_height_px <= image_height_px * 4.0)) {
    return Status::InvalidArgument("figure_height_px must be in [8, 4 * image_height_px]");
  }
  if (!(ground_margin_px >= 0 && ground_margin_px < image_height_px)) {
    return Status::InvalidArgument("ground_margin_px must be in [0, image_height_px)");
  }
  if (!(in_place_max_displacement_cm >= 0)) return Status::InvalidArgument("in_place_max_displacement_cm must be >= 0");
  if (!(start_s >= 0)) return Status::InvalidArgument("start_s must be >= 0");
  if (!(duration_s >= 0)) return Status::InvalidArgument("duration_s must be >= 0 (0 = to the end)");
  return Status::Ok();
}

Status AppearanceRanges::Validate() const {
  if (!(width_scale_min > 0 && width_scale_min <= width_scale_max && width_scale_max <= 3)) {
    return Status::InvalidArgument("width_scale_min/max must satisfy 0 < min <= max <= 3");
  }
  if (!(torso_scale_min > 0 && torso_scale_min <= torso_scale_max && torso_scale_max <= 3)) {
    return Status::InvalidArgument("torso_scale_min/max must satisfy 0 < min <= max <= 3");
  }
  if (!(height_scale_min > 0 && height_scale_min <= height_scale_max && height_scale_max <= 3)) {
    return Status::InvalidArgument("height_scale_min/max must satisfy 0 < min <= max <= 3");
  }
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, ""));
  if (!(plain_probability >= 0 && noise_probability >= 0 && plain_probability + noise_probability <= 1)) {
    return Status::InvalidArgument("plain_probability and noise_probability must be >= 0 and sum to <= 1");
  }
  if (!(noise_sigma_min_gray >= 0 && noise_sigma_min_gray <= noise_sigma_max_gray && noise_sigma_max_gray <= 50)) {
    return Status::InvalidArgument("noise_sigma_min_gray/max must satisfy 0 <= min <= max <= 50");
  }
  return Status::Ok();
}

const char* BackgroundKindName(BackgroundKind kind) {
  static constexpr EnumName<BackgroundKind> kNames[] = {
      {BackgroundKind::kPlain, "plain"}, {BackgroundKind::kNoise, "noise"}, {BackgroundKind::kPlate, "plate"}};
  return NameIn(kNames, kind, "unknown");
}

FigureAppearance SampleAppearance(uint64_t seed, const AppearanceRanges& r, bool have_plates) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 1);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  FigureAppearance a;
  a.width_scale = uniform(r.width_scale_min, r.width_scale_max);
  a.torso_width_scale = uniform(r.torso_scale_min, r.torso_scale_max);
  a.height_scale = uniform(r.height_scale_min, r.height_scale_max);
  const double kind = uniform(0, 1);
  if (kind < r.plain_probability) {
    a.background = BackgroundKind::kPlain;
  } else if (kind < r.plain_probability + r.noise_probability || !have_plates) {
    a.background = BackgroundKind::kNoise;
  } else {
    a.background = BackgroundKind::kPlate;
  }
  a.background_gray = uniform(40, 215);
  a.texture_contrast_gray =
      a.background == BackgroundKind::kNoise ? uniform(5, std::max(5.0, r.texture_contrast_max_gray)) : 0;
  a.texture_scale_px = uniform(2, 12);
  // A gray level at least min_contrast away from the background (plates: from mid-gray-ish mean).
  auto contrasting = [&](double background) {
    for (int attempt = 0; attempt < 64; ++attempt) {
      const double g = uniform(10, 245);
      if (std::abs(g - background) >= r.min_contrast_gray) return g;
    }
    return background > 128 ? background - r.min_contrast_gray : background + r.min_contrast_gray;
  };
  a.upper_gray = contrasting(a.background_gray);
  a.lower_gray = contrasting(a.background_gray);
  a.skin_gray = contrasting(a.background_gray);
  a.shoe_gray = uniform(10, 80);
  a.plate_h = uniform(0.3, 0.7);
  a.plate_x = uniform(0, 1);
  a.plate_y = uniform(0.2, 1);
  a.noise_sigma_gray = uniform(r.noise_sigma_min_gray, r.noise_sigma_max_gray);
  a.noise_seed = rng();
  return a;
}

std::vector<std::vector<Eigen::Vector3d>> SampleJointPositions(const BvhMotion& motion, double fps, double start_s,
                                                               double duration_s) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  if (motion.frame_count() == 0 || !(fps > 0)) return out;
  const double last_t = (motion.frame_count() - 1) * motion.frame_time_s;
  const double end_t = duration_s > 0 ? std::min(last_t, start_s + duration_s) : last_t;
  std::vector<std::vector<Eigen::Vector3d>> cache(static_cast<size_t>(motion.frame_count()));
  auto positions = [&](int f) -> const std::vector<Eigen::Vector3d>& {
    if (cache[f].empty()) cache[f] = ForwardKinematics(motion, f).positions;
    return cache[f];
  };
  constexpr double kTimeEps = 1e-9;
  for (int k = 0;; ++k) {
    const double t = start_s + k / fps;
    if (t > end_t + kTimeEps) break;
    // Linear interpolation between frames i and i+1: p = (1 - a) p_i + a p_{i+1}.
    const double f = t / motion.frame_time_s;
    int i = static_cast<int>(std::floor(f + kTimeEps));
    i = std::min(i, motion.frame_count() - 1);
    const double a = std::clamp(f - i, 0.0, 1.0);
    const std::vector<Eigen::Vector3d>& p0 = positions(i);
    if (a < kTimeEps || i + 1 >= motion.frame_count()) {
      out.push_back(p0);
      continue;
    }
    const std::vector<Eigen::Vector3d>& p1 = positions(i + 1);
    std::vector<Eigen::Vector3d> p(p0.size());
    for (size_t j = 0; j < p0.size(); ++j) p[j] = (1 - a) * p0[j] + a * p1[j];
    out.push_back(std::move(p));
  }
  return out;
}

FigureRenderer::FigureRenderer(FigureRendererOptions options, FigureSkeleton skeleton)
    : options_(options), skeleton_(std::move(skeleton)) {
  const Status status = options_.Validate();
  VIDX_CHECK(status.ok()) << status.ToString();
}

namespace {

// The figure's scale: the ground (the lowest point of the feet over the
// window) and the stature (the kStaturePercentile of the head top above it:
// standing height, robust to bows and crouches).
struct FigureScale {
  double ground_y = 0;
  double stature_cm = 1;
};

FigureScale MeasureFigure(const std::vector<Pose>& poses, const FigureAppearance& a, double head_above_joint_cm,
                          double head_half_h) {
  const int n = static_cast<int>(poses.size());
  FigureScale scale;
  scale.ground_y = std::numeric_limits<double>::infinity();
  for (const Pose& p : poses) {
    for (const auto& sp : FootSpheres(p, kFootL, kToesL, a))
      scale.ground_y = std::min(scale.ground_y, sp.center.y() - sp.radius_cm);
    for (const auto& sp : FootSpheres(p, kFootR, kToesR, a))
      scale.ground_y = std::min(scale.ground_y, sp.center.y() - sp.radius_cm);
  }
  std::vector<double> heights(n);
  for (int t = 0; t < n; ++t) {
    heights[t] = HeadCentre(poses[t], head_above_joint_cm, nullptr).y() + head_half_h - scale.ground_y;
  }
  std::sort(heights.begin(), heights.end());
  scale.stature_cm = std::max(1.0, heights[static_cast<size_t>(std::floor(kStaturePercentile * (n - 1)))]);
  return scale;
}

// The automatic view (see the header): the unit horizontal direction from
// the person towards the camera, perpendicular to `travel` (the hips'
// displacement over the whole take), and the view's kind and travel.
Eigen::Vector3d DirectionToCamera(const FigureRendererOptions& o, const std::vector<Pose>& poses,
                                  const Eigen::Vector3d& travel, CameraView* view) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d left = Eigen::Vector3d::Zero();
  for (const Pose& p : poses) {
    left += Horizontal(p[kUpperLegL] - p[kUpperLegR]) + Horizontal(p[kUpperArmL] - p[kUpperArmR]);
  }
  left = left.norm() > 1e-9 ? Eigen::Vector3d(left.normalized()) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d facing = left.cross(up);  // forward = left x up (right-handed, Y up).
  const Eigen::Vector3d right = -left;
  view->travel_cm = travel.norm();
  Eigen::Vector3d to_camera;
  if (o.world_view) {
    // A static camera in the room: to_camera = (sin a, 0, cos a), a = world_view_azimuth_deg.
    const double a = o.world_view_azimuth_deg * kPi / 180.0;
    to_camera = Eigen::Vector3d(std::sin(a), 0.0, std::cos(a));
    view->kind = "world";
  } else if (view->travel_cm < o.in_place_max_displacement_cm) {
    view->kind = o.in_place_side_view ? "in-place-side" : "in-place-front";
    to_camera = o.in_place_side_view ? (o.side_view_from_right ? right : left) : facing;
  } else {
    const Eigen::Vector3d dir = travel.normalized();
    Eigen::Vector3d perp = up.cross(dir).normalized();
    const bool side_step = std::abs(dir.dot(facing)) < std::cos(o.side_step_angle_deg * kPi / 180.0);
    const Eigen::Vector3d wanted = side_step ? facing : (o.side_view_from_right ? right : left);
    if (perp.dot(wanted) < 0) perp = -perp;
    to_camera = perp;
    view->kind = side_step ? "front" : "side";
  }
  return Eigen::AngleAxisd(o.view_azimuth_offset_deg * kPi / 180.0, up) * to_camera;
}

// The image size and the camera's principal point. A fixed camera may widen
// the image so that the whole path stays in view, and make it taller: the
// hips' offsets from the path's midpoint along image-down span [lo, hi] px;
// the frame grows by hi - lo rows and the farthest point of the path (offset
// lo) gets the ground row above, so the nearest one (offset hi) stays
// ground_margin_px above the bottom edge. Returns the rows the look-at
// point's ground moves down.
double FitImageToPath(const FigureRendererOptions& o, const std::vector<Pose>& poses, double s, double figure_px,
                      Projector* proj, cv::Size* size) {
  const int n = static_cast<int>(poses.size());
  const Eigen::Vector3d mid_hips = 0.5 * (poses[0][kHips] + poses[n - 1][kHips]);
  int width_px = o.image_width_px;
  if (o.fit_width_to_path && !o.follow) {
    double lo = 0, hi = 0;
    for (int t = 0; t < n; ++t) {
      const double x = (poses[t][kHips] - mid_hips).dot(proj->x_axis);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    const double needed = s * 2 * std::max(-lo, hi) + figure_px;
    width_px = std::max(width_px, static_cast<int>(std::ceil(needed / 4.0)) * 4);
    width_px = std::min(width_px, o.max_image_width_px);
  }
  proj->u0 = 0.5 * width_px;
  // The ground under the look-at point lands on row H - ground_margin (zero elevation).
  proj->v0 = o.image_height_px - o.ground_margin_px - s * o.camera_height_cm;
  int height_px = o.image_height_px;
  double ground_shift_px = 0;
  if (o.fit_height_to_path && !o.follow) {
    double lo = 0, hi = 0;
    for (int t = 0; t < n; ++t) {
      const double v = s * (poses[t][kHips] - mid_hips).dot(proj->down_axis);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    height_px = std::max(height_px, static_cast<int>(std::ceil((o.image_height_px + hi - lo) / 4.0)) * 4);
    height_px = std::min(height_px, o.max_image_height_px);
    ground_shift_px = -lo;
    proj->v0 += ground_shift_px;
  }
  *size = cv::Size(width_px, height_px);
  return ground_shift_px;
}

// The look-at point per frame (fixed at the path's midpoint, or following the
// hips) and the camera pan in px relative to frame 0, for the backdrop.
void LookAtAndPan(const FigureRendererOptions& o, const std::vector<Pose>& poses, double ground_y, double fps, double s,
                  const Eigen::Vector3d& x_axis, std::vector<Eigen::Vector3d>* look_at, std::vector<double>* pan) {
  const int n = static_cast<int>(poses.size());
  look_at->resize(n);
  const Eigen::Vector3d mid = 0.5 * (poses[0][kHips] + poses[n - 1][kHips]);
  for (int t = 0; t < n; ++t) {
    Eigen::Vector3d p = o.follow ? poses[t][kHips] : mid;
    p.y() = ground_y + o.camera_height_cm;
    (*look_at)[t] = p;
  }
  if (o.follow) *look_at = Smooth(*look_at, static_cast<int>(std::lround(0.5 * o.follow_smoothing_s * fps)));
  pan->resize(n);
  for (int t = 0; t < n; ++t) (*pan)[t] = s * ((*look_at)[t] - (*look_at)[0]).dot(x_axis);
}

// Draws the body of `pose` into `frame`, far to near (limbs behind the torso
// shaded), and returns where it lies in the image.
ImageBounds DrawBody(const Pose& pose, const FigureAppearance& a, const FigureRendererOptions& o, const Projector& proj,
                     double head_above_joint_cm, cv::Mat* frame) {
  std::vector<Part> parts = BuildParts(pose, a, head_above_joint_cm);
  // Painter's order by camera depth.
  double torso_depth = 0;
  {
    cv::Point2d uv;
    double r = 0;
    proj.Project(pose[kChest], 0, &uv, &r, &torso_depth);
  }
  for (Part& p : parts) {
    double sum = 0;
    for (const Sphere& sp : p.spheres) {
      cv::Point2d uv;
      double r = 0, d = 0;
      proj.Project(sp.center, 0, &uv, &r, &d);
      sum += d;
    }
    p.depth = sum / p.spheres.size();
  }
  // Pelvis and chest share the torso's depth so that the chest (listed
  // after the pelvis, stable sort) always covers the waist.
  parts[0].depth = parts[1].depth = torso_depth;
  std::stable_sort(parts.begin(), parts.end(), [](const Part& x, const Part& y) { return x.depth > y.depth; });

  auto project = [&](const Eigen::Vector3d& p, double radius_cm, cv::Point2d* uv, double* radius_px) {
    double d = 0;
    return proj.Project(p, radius_cm, uv, radius_px, &d);
  };
  ImageBounds bounds;
  std::vector<cv::Point2f> points, hull;
  std::vector<cv::Point> fixed;
  for (const Part& p : parts) {
    if (!PartOutline(p, project, kCirclePoints, kEllipsePoints, &points)) continue;
    FixedHull(points, &hull, &fixed, &bounds);
    double gray = p.paint == Paint::kUpper   ? a.upper_gray
                  : p.paint == Paint::kLower ? a.lower_gray
                  : p.paint == Paint::kSkin  ? a.skin_gray
                                             : a.shoe_gray;
    if (p.limb && o.far_limb_delta_gray > 0) {
      // Weight 0 at the torso's depth, 1 one hip radius behind it.
      const double w = std::clamp((p.depth - torso_depth) / std::max(1.0, a.hip_radius_cm), 0.0, 1.0);
      gray += (gray >= o.far_limb_delta_gray + 10 ? -1 : 1) * o.far_limb_delta_gray * w;
    }
    cv::fillConvexPoly(*frame, fixed, cv::Scalar(std::clamp(gray, 0.0, 255.0)), cv::LINE_AA, kDrawShift);
  }
  return bounds;
}

// The body's box clipped to the image (w = h = 0 if outside).
BoxPx ClippedBox(const ImageBounds& b, int width_px, int height_px) {
  BoxPx box;
  if (b.max_u > b.min_u && b.max_v > b.min_v) {
    const double x0 = std::clamp<double>(b.min_u, 0, width_px), x1 = std::clamp<double>(b.max_u, 0, width_px);
    const double y0 = std::clamp<double>(b.min_v, 0, height_px), y1 = std::clamp<double>(b.max_v, 0, height_px);
    if (x1 > x0 && y1 > y0) box = BoxPx{x0, y0, x1 - x0, y1 - y0};
  }
  return box;
}

// Optics and sensor: blur, then Gaussian camera noise.
void AddCameraEffects(const FigureRendererOptions& o, const FigureAppearance& a, cv::RNG* noise_rng, cv::Mat* frame) {
  if (o.blur_sigma_px > 0) cv::GaussianBlur(*frame, *frame, cv::Size(0, 0), o.blur_sigma_px);
  if (a.noise_sigma_gray > 0) {
    cv::Mat noise(frame->size(), CV_32F);
    noise_rng->fill(noise, cv::RNG::NORMAL, 0, a.noise_sigma_gray);
    cv::Mat f32;
    frame->convertTo(f32, CV_32F);
    f32 += noise;
    f32.convertTo(*frame, CV_8UC1);
  }
}

}  // namespace

StatusOr<RenderedFigureClip> FigureRenderer::Render(const BvhMotion& motion, const FigureAppearance& a,
                                                    const cv::Mat& plate) const {
  const FigureRendererOptions& o = options_;
  VIDX_ASSIGN_OR_RETURN(const std::vector<int> idx, JointIndices(motion, skeleton_, motion.source));
  const double fps = o.fps > 0 ? o.fps : motion.fps();
  const std::vector<std::vector<Eigen::Vector3d>> samples = SampleJointPositions(motion, fps, o.start_s, o.duration_s);
  if (samples.empty()) {
    return Status::InvalidArgument(motion.source + ": the window starting at " + std::to_string(o.start_s) +
                                   " s holds no frame of the motion");
  }
  const int n = static_cast<int>(samples.size());
  std::vector<Pose> poses(n, Pose(kJointCount));
  for (int t = 0; t < n; ++t) {
    for (int j = 0; j < kJointCount; ++j) poses[t][j] = samples[t][idx[j]];
  }
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  const double head_half_h = 0.5 * a.head_height_cm * a.width_scale;
  const double head_above_joint_cm = kHeadCentreAboveJoint * head_half_h;
  const FigureScale scale = MeasureFigure(poses, a, head_above_joint_cm, head_half_h);
  const double s = o.figure_height_px * a.height_scale / scale.stature_cm;

  // Travel is taken over the whole take (not just the window), so a short
  // window of a walk is still seen from the side.
  const Eigen::Vector3d travel = Horizontal(ForwardKinematics(motion, motion.frame_count() - 1).positions[idx[kHips]] -
                                            ForwardKinematics(motion, 0).positions[idx[kHips]]);
  CameraView view;
  const Eigen::Vector3d to_camera = DirectionToCamera(o, poses, travel, &view);
  const double elevation = o.view_elevation_deg * kPi / 180.0;
  const Eigen::Vector3d c_el = std::cos(elevation) * to_camera + std::sin(elevation) * up;

  Projector proj;
  proj.z_axis = -c_el;
  proj.x_axis = proj.z_axis.cross(up).normalized();  // image right = forward x up
  proj.down_axis = proj.z_axis.cross(proj.x_axis);   // image down = forward x right
  proj.pixels_per_cm = s;
  proj.perspective = o.perspective;
  const double distance_cm = o.camera_distance_m * 100.0;
  proj.focal_px = s * distance_cm;
  cv::Size size;
  const double ground_shift_px = FitImageToPath(o, poses, s, o.figure_height_px * a.height_scale, &proj, &size);
  view.look_direction = proj.z_axis;
  view.pixels_per_cm = s;

  std::vector<Eigen::Vector3d> look_at;
  std::vector<double> pan;
  LookAtAndPan(o, poses, scale.ground_y, fps, s, proj.x_axis, &look_at, &pan);
  const double pan_min = std::min(0.0, *std::min_element(pan.begin(), pan.end()));
  const double pan_max = std::max(0.0, *std::max_element(pan.begin(), pan.end()));
  const int backdrop_width = size.width + static_cast<int>(std::ceil(pan_max - pan_min)) + 2;
  VIDX_ASSIGN_OR_RETURN(cv::Mat backdrop, MakeBackdrop(a, plate, backdrop_width, size.height));

  RenderedFigureClip clip;
  clip.fps = fps;
  clip.view = view;
  clip.figure_height_px = o.figure_height_px * a.height_scale;
  clip.baseline_y_px = o.image_height_px - o.ground_margin_px + ground_shift_px;
  clip.frames.reserve(n);
  clip.boxes.reserve(n);
  cv::RNG noise_rng(a.noise_seed * 0x2545F4914F6CDD1DULL + 3);
  for (int t = 0; t < n; ++t) {
    proj.look_at = look_at[t];
    proj.center = look_at[t] + c_el * distance_cm;
    // Background, shifted by the pan (bilinear, sub-pixel).
    cv::Mat frame;
    const cv::Point2f centre(static_cast<float>(pan[t] - pan_min + 1 + 0.5 * size.width - 0.5),
                             static_cast<float>(0.5 * size.height - 0.5));
    cv::getRectSubPix(backdrop, size, centre, frame);
    BoxPx box = ClippedBox(DrawBody(poses[t], a, o, proj, head_above_joint_cm, &frame), size.width, size.height);
    AddCameraEffects(o, a, &noise_rng, &frame);
    if (o.mirror) {
      cv::flip(frame, frame, 1);
      if (box.w > 0) box.x = size.width - box.Right();
    }
    clip.frames.push_back(frame);
    clip.boxes.push_back(box);
  }
  return clip;
}

}  // namespace vidx
