#include "synth/figure_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "synth/figure_geometry.h"

namespace vidx {
namespace {

using namespace figure_geometry;  // The body both renderers draw (synth/figure_geometry.h).
constexpr int kCirclePoints = 24;   // Polygon vertices per projected sphere.
constexpr int kEllipsePoints = 32;  // Polygon vertices of the head.

double Clamp(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }

Eigen::Vector3d Horizontal(Eigen::Vector3d v) {
  v.y() = 0;
  return v;
}

// A sphere of the figure (part of a capsule or hull), world cm.
struct Sphere {
  Eigen::Vector3d center;
  double radius_cm;
};

// One body part: the convex hull of its spheres' projections, or the head ellipse.
struct Part {
  std::vector<Sphere> spheres;
  double gray = 0;
  bool limb = false;     // Gets the far-side shading.
  bool ellipse = false;  // Head: spheres[0] is the centre, up_axis the long axis.
  Eigen::Vector3d up_axis = Eigen::Vector3d::UnitY();
  double half_height_cm = 0, half_width_cm = 0;
  double depth = 0;      // Camera depth of the part, for painter's order.
};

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
  bool Project(const Eigen::Vector3d& p, double radius_cm, cv::Point2d* uv, double* radius_px,
               double* depth) const {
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
      backdrop = cv::Mat(height, width, CV_8UC1, cv::Scalar(Clamp(a.background_gray, 0, 255)));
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
      if (plate.empty()) return Status::InvalidArgument("the appearance asks for a background plate but none was given");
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
      double crop_h = std::max(1.0, Clamp(a.plate_h, 0, 1) * gray.rows);
      double crop_w = aspect * crop_h;
      if (crop_w > gray.cols) {
        crop_w = gray.cols;
        crop_h = crop_w / aspect;
      }
      const int cw = std::max(1, static_cast<int>(crop_w)), ch = std::max(1, static_cast<int>(crop_h));
      const int cx = static_cast<int>(Clamp(a.plate_x, 0, 1) * (gray.cols - cw));
      const int cy = static_cast<int>(Clamp(a.plate_y, 0, 1) * (gray.rows - ch));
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
  if (image_width_px < 16 || image_width_px > 8192) return Status::InvalidArgument("image_width_px must be in [16, 8192]");
  if (image_height_px < 16 || image_height_px > 8192) return Status::InvalidArgument("image_height_px must be in [16, 8192]");
  if (!(figure_height_px >= 8 && figure_height_px <= image_height_px * 4.0)) {
    return Status::InvalidArgument("figure_height_px must be in [8, 4 * image_height_px]");
  }
  if (!(ground_margin_px >= 0 && ground_margin_px < image_height_px)) {
    return Status::InvalidArgument("ground_margin_px must be in [0, image_height_px)");
  }
  if (!(camera_height_cm >= 0 && camera_height_cm <= 1000)) return Status::InvalidArgument("camera_height_cm must be in [0, 1000]");
  if (!(camera_distance_m >= 1 && camera_distance_m <= 1000)) return Status::InvalidArgument("camera_distance_m must be in [1, 1000]");
  if (!(follow_smoothing_s >= 0 && follow_smoothing_s <= 10)) return Status::InvalidArgument("follow_smoothing_s must be in [0, 10]");
  if (!(std::abs(view_azimuth_offset_deg) <= 360)) return Status::InvalidArgument("view_azimuth_offset_deg must be in [-360, 360]");
  if (!(std::abs(world_view_azimuth_deg) <= 360)) return Status::InvalidArgument("world_view_azimuth_deg must be in [-360, 360]");
  if (!(std::abs(view_elevation_deg) <= 80)) return Status::InvalidArgument("view_elevation_deg must be in [-80, 80]");
  if (!(in_place_max_displacement_cm >= 0)) return Status::InvalidArgument("in_place_max_displacement_cm must be >= 0");
  if (!(side_step_angle_deg >= 0 && side_step_angle_deg <= 90)) return Status::InvalidArgument("side_step_angle_deg must be in [0, 90]");
  if (!(fps >= 0 && fps <= 1000)) return Status::InvalidArgument("fps must be in [0, 1000] (0 = the motion's)");
  if (!(start_s >= 0)) return Status::InvalidArgument("start_s must be >= 0");
  if (!(duration_s >= 0)) return Status::InvalidArgument("duration_s must be >= 0 (0 = to the end)");
  if (!(far_limb_delta_gray >= 0 && far_limb_delta_gray <= 128)) return Status::InvalidArgument("far_limb_delta_gray must be in [0, 128]");
  if (max_image_width_px < image_width_px || max_image_width_px > 8192) {
    return Status::InvalidArgument("max_image_width_px must be in [image_width_px, 8192]");
  }
  if (max_image_height_px < image_height_px || max_image_height_px > 8192) {
    return Status::InvalidArgument("max_image_height_px must be in [image_height_px, 8192]");
  }
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 20)) return Status::InvalidArgument("blur_sigma_px must be in [0, 20]");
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
  if (!(min_contrast_gray >= 0 && min_contrast_gray <= 120)) return Status::InvalidArgument("min_contrast_gray must be in [0, 120]");
  if (!(plain_probability >= 0 && noise_probability >= 0 && plain_probability + noise_probability <= 1)) {
    return Status::InvalidArgument("plain_probability and noise_probability must be >= 0 and sum to <= 1");
  }
  if (!(texture_contrast_max_gray >= 0 && texture_contrast_max_gray <= 100)) {
    return Status::InvalidArgument("texture_contrast_max_gray must be in [0, 100]");
  }
  if (!(noise_sigma_min_gray >= 0 && noise_sigma_min_gray <= noise_sigma_max_gray && noise_sigma_max_gray <= 50)) {
    return Status::InvalidArgument("noise_sigma_min_gray/max must satisfy 0 <= min <= max <= 50");
  }
  return Status::Ok();
}

const char* BackgroundKindName(BackgroundKind kind) {
  switch (kind) {
    case BackgroundKind::kPlain: return "plain";
    case BackgroundKind::kNoise: return "noise";
    case BackgroundKind::kPlate: return "plate";
  }
  return "unknown";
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
  a.texture_contrast_gray = a.background == BackgroundKind::kNoise ? uniform(5, std::max(5.0, r.texture_contrast_max_gray)) : 0;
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
    const double a = Clamp(f - i, 0, 1);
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

StatusOr<RenderedFigureClip> FigureRenderer::Render(const BvhMotion& motion, const FigureAppearance& a,
                                                    const cv::Mat& plate) const {
  const FigureRendererOptions& o = options_;
  const FigureSkeleton& k = skeleton_;
  // Resolve the joints.
  const std::vector<const std::string*> names = {
      &k.hips, &k.spine, &k.chest, &k.neck, &k.head, &k.shoulder_l, &k.upper_arm_l, &k.lower_arm_l, &k.hand_l,
      &k.shoulder_r, &k.upper_arm_r, &k.lower_arm_r, &k.hand_r, &k.upper_leg_l, &k.lower_leg_l, &k.foot_l,
      &k.toes_l, &k.upper_leg_r, &k.lower_leg_r, &k.foot_r, &k.toes_r};
  std::vector<int> idx;
  for (const std::string* name : names) {
    const int j = motion.FindJoint(*name);
    if (j < 0) return Status::NotFound(motion.source + ": the figure needs joint '" + *name + "', which the motion lacks");
    idx.push_back(j);
  }
  enum {
    kHips, kSpine, kChest, kNeck, kHead, kShoulderL, kUpperArmL, kLowerArmL, kHandL, kShoulderR, kUpperArmR,
    kLowerArmR, kHandR, kUpperLegL, kLowerLegL, kFootL, kToesL, kUpperLegR, kLowerLegR, kFootR, kToesR
  };

  const double fps = o.fps > 0 ? o.fps : motion.fps();
  const std::vector<std::vector<Eigen::Vector3d>> samples = SampleJointPositions(motion, fps, o.start_s, o.duration_s);
  if (samples.empty()) {
    return Status::InvalidArgument(motion.source + ": the window starting at " + std::to_string(o.start_s) +
                                   " s holds no frame of the motion");
  }
  const int n = static_cast<int>(samples.size());
  auto J = [&](int t, int joint) -> const Eigen::Vector3d& { return samples[t][idx[joint]]; };
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();

  const double ws = a.width_scale, ts = a.torso_width_scale;
  const double toe_radius = a.foot_radius_cm * kToeRadiusScale * ws;
  const double head_half_h = 0.5 * a.head_height_cm * ws, head_half_w = 0.5 * a.head_width_cm * ws;
  // The head's centre sits above the Head joint (the skull base), along Neck -> Head.
  auto head_center = [&](int t, Eigen::Vector3d* axis) {
    Eigen::Vector3d u = J(t, kHead) - J(t, kNeck);
    u = u.norm() > 1e-9 ? Eigen::Vector3d(u.normalized()) : up;
    if (axis) *axis = u;
    return Eigen::Vector3d(J(t, kHead) + u * (kHeadCentreAboveJoint * head_half_h));
  };

  // Ground: the lowest point of the feet in the window. Stature: 95th percentile of
  // head top above ground (standing height, robust to bows and crouches).
  // Foot spheres: ankle, ball and a toe tip 6 cm beyond the ball.
  auto foot_spheres = [&](int t, int foot, int toes) {
    Eigen::Vector3d along = J(t, toes) - J(t, foot);
    along = along.norm() > 1e-9 ? Eigen::Vector3d(along.normalized()) : Eigen::Vector3d::UnitZ();
    return std::vector<Sphere>{{J(t, foot), a.foot_radius_cm * ws},
                               {J(t, toes), toe_radius},
                               {J(t, toes) + along * kToeTipLengthCm, a.foot_radius_cm * kToeTipScale * ws}};
  };
  double ground_y = std::numeric_limits<double>::infinity();
  for (int t = 0; t < n; ++t) {
    for (const auto& sp : foot_spheres(t, kFootL, kToesL)) ground_y = std::min(ground_y, sp.center.y() - sp.radius_cm);
    for (const auto& sp : foot_spheres(t, kFootR, kToesR)) ground_y = std::min(ground_y, sp.center.y() - sp.radius_cm);
  }
  std::vector<double> heights(n);
  for (int t = 0; t < n; ++t) heights[t] = head_center(t, nullptr).y() + head_half_h - ground_y;
  std::sort(heights.begin(), heights.end());
  const double stature_cm = std::max(1.0, heights[static_cast<size_t>(std::floor(kStaturePercentile * (n - 1)))]);
  const double s = o.figure_height_px * a.height_scale / stature_cm;

  // Automatic view (see the header): perpendicular to the hips' travel.
  // Travel is taken over the whole take (not just the window), so a short
  // window of a walk is still seen from the side.
  const Eigen::Vector3d travel =
      Horizontal(ForwardKinematics(motion, motion.frame_count() - 1).positions[idx[kHips]] -
                 ForwardKinematics(motion, 0).positions[idx[kHips]]);
  Eigen::Vector3d left = Eigen::Vector3d::Zero();
  for (int t = 0; t < n; ++t) {
    left += Horizontal(J(t, kUpperLegL) - J(t, kUpperLegR)) + Horizontal(J(t, kUpperArmL) - J(t, kUpperArmR));
  }
  left = left.norm() > 1e-9 ? Eigen::Vector3d(left.normalized()) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d facing = left.cross(up);  // forward = left x up (right-handed, Y up).
  const Eigen::Vector3d right = -left;
  CameraView view;
  view.travel_cm = travel.norm();
  Eigen::Vector3d to_camera;  // Unit, horizontal, from the person towards the camera.
  if (o.world_view) {
    // A static camera in the room: to_camera = (sin a, 0, cos a), a = world_view_azimuth_deg.
    const double a = o.world_view_azimuth_deg * kPi / 180.0;
    to_camera = Eigen::Vector3d(std::sin(a), 0.0, std::cos(a));
    view.kind = "world";
  } else if (view.travel_cm < o.in_place_max_displacement_cm) {
    view.kind = o.in_place_side_view ? "in-place-side" : "in-place-front";
    to_camera = o.in_place_side_view ? (o.side_view_from_right ? right : left) : facing;
  } else {
    const Eigen::Vector3d dir = travel.normalized();
    Eigen::Vector3d perp = up.cross(dir).normalized();
    const bool side_step = std::abs(dir.dot(facing)) < std::cos(o.side_step_angle_deg * kPi / 180.0);
    const Eigen::Vector3d wanted = side_step ? facing : (o.side_view_from_right ? right : left);
    if (perp.dot(wanted) < 0) perp = -perp;
    to_camera = perp;
    view.kind = side_step ? "front" : "side";
  }
  to_camera = Eigen::AngleAxisd(o.view_azimuth_offset_deg * kPi / 180.0, up) * to_camera;
  const double elevation = o.view_elevation_deg * kPi / 180.0;
  const Eigen::Vector3d c_el = std::cos(elevation) * to_camera + std::sin(elevation) * up;

  Projector proj;
  proj.z_axis = -c_el;
  proj.x_axis = proj.z_axis.cross(up).normalized();         // image right = forward x up
  proj.down_axis = proj.z_axis.cross(proj.x_axis);          // image down = forward x right
  proj.pixels_per_cm = s;
  proj.perspective = o.perspective;
  const double distance_cm = o.camera_distance_m * 100.0;
  proj.focal_px = s * distance_cm;
  // Fixed camera: the image may widen so that the whole path stays in view.
  int width_px = o.image_width_px;
  if (o.fit_width_to_path && !o.follow) {
    double lo = 0, hi = 0;
    const Eigen::Vector3d mid_hips = 0.5 * (J(0, kHips) + J(n - 1, kHips));
    for (int t = 0; t < n; ++t) {
      const double x = (J(t, kHips) - mid_hips).dot(proj.x_axis);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    const double needed = s * 2 * std::max(-lo, hi) + o.figure_height_px * a.height_scale;
    width_px = std::max(width_px, static_cast<int>(std::ceil(needed / 4.0)) * 4);
    width_px = std::min(width_px, o.max_image_width_px);
  }
  proj.u0 = 0.5 * width_px;
  // The ground under the look-at point lands on row H - ground_margin (zero elevation).
  proj.v0 = o.image_height_px - o.ground_margin_px - s * o.camera_height_cm;
  // Fixed camera, taller image: the hips' offsets from the path's midpoint
  // along image-down span [lo, hi] px; the frame grows by hi - lo rows and the
  // farthest point of the path (offset lo) gets the ground row above, so the
  // nearest one (offset hi) stays ground_margin_px above the bottom edge.
  int height_px = o.image_height_px;
  double ground_shift_px = 0;  // Rows the look-at point's ground moves down.
  if (o.fit_height_to_path && !o.follow) {
    double lo = 0, hi = 0;
    const Eigen::Vector3d mid_hips = 0.5 * (J(0, kHips) + J(n - 1, kHips));
    for (int t = 0; t < n; ++t) {
      const double v = s * (J(t, kHips) - mid_hips).dot(proj.down_axis);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    height_px = std::max(height_px, static_cast<int>(std::ceil((o.image_height_px + hi - lo) / 4.0)) * 4);
    height_px = std::min(height_px, o.max_image_height_px);
    ground_shift_px = -lo;
    proj.v0 += ground_shift_px;
  }
  view.look_direction = proj.z_axis;
  view.pixels_per_cm = s;

  // Look-at point per frame: fixed at the path's midpoint, or following the hips.
  std::vector<Eigen::Vector3d> look_at(n);
  const Eigen::Vector3d mid = 0.5 * (J(0, kHips) + J(n - 1, kHips));
  for (int t = 0; t < n; ++t) {
    Eigen::Vector3d p = o.follow ? J(t, kHips) : mid;
    p.y() = ground_y + o.camera_height_cm;
    look_at[t] = p;
  }
  if (o.follow) look_at = Smooth(look_at, static_cast<int>(std::lround(0.5 * o.follow_smoothing_s * fps)));
  // Camera pan in px relative to frame 0, for the backdrop.
  std::vector<double> pan(n);
  double pan_min = 0, pan_max = 0;
  for (int t = 0; t < n; ++t) {
    pan[t] = s * (look_at[t] - look_at[0]).dot(proj.x_axis);
    pan_min = std::min(pan_min, pan[t]);
    pan_max = std::max(pan_max, pan[t]);
  }
  const int backdrop_width = width_px + static_cast<int>(std::ceil(pan_max - pan_min)) + 2;
  VIDX_ASSIGN_OR_RETURN(cv::Mat backdrop, MakeBackdrop(a, plate, backdrop_width, height_px));

  RenderedFigureClip clip;
  clip.fps = fps;
  clip.view = view;
  clip.figure_height_px = o.figure_height_px * a.height_scale;
  clip.baseline_y_px = o.image_height_px - o.ground_margin_px + ground_shift_px;
  clip.frames.reserve(n);
  clip.boxes.reserve(n);
  cv::RNG noise_rng(a.noise_seed * 0x2545F4914F6CDD1DULL + 3);
  const cv::Size size(width_px, height_px);

  for (int t = 0; t < n; ++t) {
    proj.look_at = look_at[t];
    proj.center = look_at[t] + c_el * distance_cm;

    // Background, shifted by the pan (bilinear, sub-pixel).
    cv::Mat frame;
    const cv::Point2f centre(static_cast<float>(pan[t] - pan_min + 1 + 0.5 * width_px - 0.5),
                             static_cast<float>(0.5 * height_px - 0.5));
    cv::getRectSubPix(backdrop, size, centre, frame);

    // Body parts.
    auto capsule = [&](int j0, double r0, int j1, double r1, double gray, bool limb) {
      Part p;
      p.spheres = {{J(t, j0), r0}, {J(t, j1), r1}};
      p.gray = gray;
      p.limb = limb;
      return p;
    };
    std::vector<Part> parts;
    {
      Part pelvis;
      pelvis.spheres = {{J(t, kUpperLegL), a.hip_radius_cm * ts}, {J(t, kUpperLegR), a.hip_radius_cm * ts},
                        {J(t, kHips), a.waist_radius_cm * kPelvisCentreScale * ts}, {J(t, kSpine), a.waist_radius_cm * ts}};
      pelvis.gray = a.lower_gray;
      parts.push_back(pelvis);
      Part chest;
      chest.spheres = {{J(t, kSpine), a.waist_radius_cm * ts}, {J(t, kChest), a.chest_radius_cm * ts},
                       {J(t, kUpperArmL), a.shoulder_radius_cm * ts}, {J(t, kUpperArmR), a.shoulder_radius_cm * ts},
                       {J(t, kNeck), a.neck_radius_cm * kNeckBaseScale * ts}};
      chest.gray = a.upper_gray;
      parts.push_back(chest);
    }
    parts.push_back(capsule(kNeck, a.neck_radius_cm * ws, kHead, a.neck_radius_cm * ws, a.skin_gray, false));
    {
      Part head;
      head.ellipse = true;
      head.spheres = {{head_center(t, &head.up_axis), head_half_w}};
      head.half_height_cm = head_half_h;
      head.half_width_cm = head_half_w;
      head.gray = a.skin_gray;
      parts.push_back(head);
    }
    const int arms[2][3] = {{kUpperArmL, kLowerArmL, kHandL}, {kUpperArmR, kLowerArmR, kHandR}};
    for (const auto& arm : arms) {
      parts.push_back(capsule(arm[0], a.upper_arm_radius_cm * ws, arm[1], a.upper_arm_radius_cm * kUpperArmTaper * ws,
                              a.upper_gray, true));
      parts.push_back(capsule(arm[1], a.lower_arm_radius_cm * ws, arm[2], a.lower_arm_radius_cm * kForearmTaper * ws,
                              a.skin_gray, true));
      // The hand extends past the wrist along the forearm.
      Eigen::Vector3d forearm = J(t, arm[2]) - J(t, arm[1]);
      forearm = forearm.norm() > 1e-9 ? Eigen::Vector3d(forearm.normalized()) : -up;
      Part hand;
      hand.spheres = {{J(t, arm[2]), a.hand_radius_cm * kHandRootScale * ws},
                      {J(t, arm[2]) + forearm * kHandLengthCm, a.hand_radius_cm * kHandTipScale * ws}};
      hand.gray = a.skin_gray;
      hand.limb = true;
      parts.push_back(hand);
    }
    const int legs[2][4] = {{kUpperLegL, kLowerLegL, kFootL, kToesL}, {kUpperLegR, kLowerLegR, kFootR, kToesR}};
    for (const auto& leg : legs) {
      parts.push_back(capsule(leg[0], a.thigh_radius_cm * ws, leg[1], a.thigh_radius_cm * kThighTaper * ws, a.lower_gray, true));
      parts.push_back(capsule(leg[1], a.shin_radius_cm * ws, leg[2], a.shin_radius_cm * kShinTaper * ws, a.lower_gray, true));
      Part foot;
      foot.spheres = foot_spheres(t, leg[2], leg[3]);
      foot.gray = a.shoe_gray;
      foot.limb = true;
      parts.push_back(foot);
    }

    // Painter's order by camera depth; limbs behind the torso are shaded.
    double torso_depth = 0;
    {
      cv::Point2d uv;
      double r = 0;
      proj.Project(J(t, kChest), 0, &uv, &r, &torso_depth);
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

    double min_u = std::numeric_limits<double>::infinity(), min_v = min_u;
    double max_u = -min_u, max_v = -min_u;
    std::vector<cv::Point2f> points;
    std::vector<cv::Point2f> hull;
    std::vector<cv::Point> fixed;
    for (const Part& p : parts) {
      points.clear();
      bool visible = true;
      if (p.ellipse) {
        cv::Point2d c, c_up;
        double r = 0, d = 0;
        visible = proj.Project(p.spheres[0].center, p.half_width_cm, &c, &r, &d) &&
                  proj.Project(p.spheres[0].center + p.up_axis * p.half_height_cm, 0, &c_up, &r, &d);
        if (visible) {
          double scale_px = 0;
          proj.Project(p.spheres[0].center, 1.0, &c, &scale_px, &d);
          cv::Point2d e1 = c_up - c;
          const double len = std::hypot(e1.x, e1.y);
          e1 = len > 1e-9 ? e1 * (1.0 / len) : cv::Point2d(0, -1);
          const cv::Point2d e2(-e1.y, e1.x);
          const double semi_long = p.half_height_cm * scale_px, semi_short = p.half_width_cm * scale_px;
          for (int i = 0; i < kEllipsePoints; ++i) {
            const double th = 2 * kPi * i / kEllipsePoints;
            const cv::Point2d q = c + e1 * (semi_long * std::cos(th)) + e2 * (semi_short * std::sin(th));
            points.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
          }
        }
      } else {
        for (const Sphere& sp : p.spheres) {
          cv::Point2d c;
          double r = 0, d = 0;
          if (!proj.Project(sp.center, sp.radius_cm, &c, &r, &d)) {
            visible = false;
            break;
          }
          for (int i = 0; i < kCirclePoints; ++i) {
            const double th = 2 * kPi * i / kCirclePoints;
            points.emplace_back(static_cast<float>(c.x + r * std::cos(th)), static_cast<float>(c.y + r * std::sin(th)));
          }
        }
      }
      if (!visible || points.empty()) continue;
      cv::convexHull(points, hull);
      fixed.clear();
      for (const cv::Point2f& q : hull) {
        min_u = std::min<double>(min_u, q.x);
        max_u = std::max<double>(max_u, q.x);
        min_v = std::min<double>(min_v, q.y);
        max_v = std::max<double>(max_v, q.y);
        // Corner convention (pixel i covers [i, i+1)) to OpenCV's centre convention.
        fixed.emplace_back(cvRound((q.x - 0.5) * (1 << kDrawShift)), cvRound((q.y - 0.5) * (1 << kDrawShift)));
      }
      double gray = p.gray;
      if (p.limb && o.far_limb_delta_gray > 0) {
        // Weight 0 at the torso's depth, 1 one hip radius behind it.
        const double w = Clamp((p.depth - torso_depth) / std::max(1.0, a.hip_radius_cm), 0, 1);
        gray += (gray >= o.far_limb_delta_gray + 10 ? -1 : 1) * o.far_limb_delta_gray * w;
      }
      cv::fillConvexPoly(frame, fixed, cv::Scalar(Clamp(gray, 0, 255)), cv::LINE_AA, kDrawShift);
    }

    BoxPx box;
    if (max_u > min_u && max_v > min_v) {
      const double x0 = Clamp(min_u, 0, width_px), x1 = Clamp(max_u, 0, width_px);
      const double y0 = Clamp(min_v, 0, height_px), y1 = Clamp(max_v, 0, height_px);
      if (x1 > x0 && y1 > y0) box = BoxPx{x0, y0, x1 - x0, y1 - y0};
    }

    if (o.blur_sigma_px > 0) cv::GaussianBlur(frame, frame, cv::Size(0, 0), o.blur_sigma_px);
    if (a.noise_sigma_gray > 0) {
      cv::Mat noise(size, CV_32F);
      noise_rng.fill(noise, cv::RNG::NORMAL, 0, a.noise_sigma_gray);
      cv::Mat f32;
      frame.convertTo(f32, CV_32F);
      f32 += noise;
      f32.convertTo(frame, CV_8UC1);
    }
    if (o.mirror) {
      cv::flip(frame, frame, 1);
      if (box.w > 0) box.x = width_px - box.Right();
    }
    clip.frames.push_back(frame);
    clip.boxes.push_back(box);
  }
  return clip;
}

}  // namespace vidx
