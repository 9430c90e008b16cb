// The solid body both renderers draw, FigureRenderer (synth/figure_renderer.h)
// and the composite scenes (synth/composite_scene.h): the joints it is built
// from, its parts (capsules and convex hulls of spheres at the joints, the
// head an ellipse) and their outlines in the image. Each renderer projects,
// orders and paints the parts its own way. Internal to synth/.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/status.h"
#include "synth/bvh.h"
#include "synth/figure_geometry.h"
#include "synth/figure_renderer.h"

namespace vidx::figure_body {

// The joints of FigureSkeleton, in the order of its fields.
enum Joint {
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kShoulderL,
  kUpperArmL,
  kLowerArmL,
  kHandL,
  kShoulderR,
  kUpperArmR,
  kLowerArmR,
  kHandR,
  kUpperLegL,
  kLowerLegL,
  kFootL,
  kToesL,
  kUpperLegR,
  kLowerLegR,
  kFootR,
  kToesR,
  kJointCount
};

using Pose = std::vector<Eigen::Vector3d>;  // kJointCount positions, world cm.

inline Eigen::Vector3d Horizontal(Eigen::Vector3d v) {
  v.y() = 0;
  return v;
}

// The motion's joint index of every Joint. kNotFound, prefixed with `where`,
// when the motion lacks one of the skeleton's joints.
StatusOr<std::vector<int>> JointIndices(const BvhMotion& motion, const FigureSkeleton& skeleton,
                                        const std::string& where);

// The centre of the head: `above_joint_cm` above the Head joint (the skull
// base) along Neck -> Head; `axis` (if given) gets that unit direction.
Eigen::Vector3d HeadCentre(const Pose& p, double above_joint_cm, Eigen::Vector3d* axis);

// A sphere of the figure (part of a capsule or hull), world cm.
struct Sphere {
  Eigen::Vector3d center;
  double radius_cm;
};

// The ankle, the ball of the foot and a toe tip beyond the ball.
std::vector<Sphere> FootSpheres(const Pose& p, int foot, int toes, const FigureAppearance& a);

enum class Paint { kUpper, kLower, kSkin, kShoe };  // Shirt, trousers, skin, shoes.

// One body part: the convex hull of its spheres' projections, or the head ellipse.
struct Part {
  std::vector<Sphere> spheres;
  Paint paint = Paint::kUpper;
  bool limb = false;     // Gets the far-side shading.
  bool ellipse = false;  // Head: spheres[0] is the centre, up_axis the long axis.
  Eigen::Vector3d up_axis = Eigen::Vector3d::UnitY();
  double half_height_cm = 0, half_width_cm = 0;
  double depth = 0;  // Set by the renderer, for painter's order.
};

// The parts of the body in `pose`, widths from `a`: pelvis, chest (the two
// torso hulls first), neck, head, then each arm (upper arm, forearm, hand)
// and each leg (thigh, shin, foot), left before right.
std::vector<Part> BuildParts(const Pose& pose, const FigureAppearance& a, double head_above_joint_cm);

// Where a part's outline lies in the image, px (corner convention).
struct ImageBounds {
  double min_u = std::numeric_limits<double>::infinity(), min_v = min_u;
  double max_u = -min_u, max_v = -min_u;
  // The box, or an empty one when nothing was added.
  BoxPx Box() const;
};

// The outline points of `part` under `project`, a callable
//   bool project(const Eigen::Vector3d& p, double radius_cm, cv::Point2d* uv, double* radius_px)
// that returns false for a point behind the camera: `circle_points` per
// sphere, or `ellipse_points` for the head. False when the part is not visible.
template <typename Project>
bool PartOutline(const Part& part, const Project& project, int circle_points, int ellipse_points,
                 std::vector<cv::Point2f>* points) {
  using figure_geometry::kPi;
  points->clear();
  if (part.ellipse) {
    cv::Point2d c, c_up;
    double r = 0;
    if (!project(part.spheres[0].center, part.half_width_cm, &c, &r) ||
        !project(part.spheres[0].center + part.up_axis * part.half_height_cm, 0, &c_up, &r)) {
      return false;
    }
    double scale_px = 0;
    project(part.spheres[0].center, 1.0, &c, &scale_px);
    cv::Point2d e1 = c_up - c;
    const double len = std::hypot(e1.x, e1.y);
    e1 = len > 1e-9 ? e1 * (1.0 / len) : cv::Point2d(0, -1);
    const cv::Point2d e2(-e1.y, e1.x);
    const double semi_long = part.half_height_cm * scale_px, semi_short = part.half_width_cm * scale_px;
    for (int i = 0; i < ellipse_points; ++i) {
      const double th = 2 * kPi * i / ellipse_points;
      const cv::Point2d q = c + e1 * (semi_long * std::cos(th)) + e2 * (semi_short * std::sin(th));
      points->emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
    }
    return true;
  }
  for (const Sphere& sp : part.spheres) {
    cv::Point2d c;
    double r = 0;
    if (!project(sp.center, sp.radius_cm, &c, &r)) return false;
    for (int i = 0; i < circle_points; ++i) {
      const double th = 2 * kPi * i / circle_points;
      points->emplace_back(static_cast<float>(c.x + r * std::cos(th)), static_cast<float>(c.y + r * std::sin(th)));
    }
  }
  return !points->empty();
}

// The convex hull of `points` as cv::fillConvexPoly wants it (OpenCV's pixel
// centre convention, kDrawShift fractional bits) in `fixed`; `bounds` grows
// to hold it. `hull` is scratch space.
void FixedHull(const std::vector<cv::Point2f>& points, std::vector<cv::Point2f>* hull, std::vector<cv::Point>* fixed,
               ImageBounds* bounds);

}  // namespace vidx::figure_body
