#include "synth/figure_body.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace vidx::figure_body {

using namespace figure_geometry;  // The body's proportions (synth/figure_geometry.h).

StatusOr<std::vector<int>> JointIndices(const BvhMotion& motion, const FigureSkeleton& k, const std::string& where) {
  const std::vector<const std::string*> names = {
      &k.hips,        &k.spine,  &k.chest,      &k.neck,        &k.head,        &k.shoulder_l, &k.upper_arm_l,
      &k.lower_arm_l, &k.hand_l, &k.shoulder_r, &k.upper_arm_r, &k.lower_arm_r, &k.hand_r,     &k.upper_leg_l,
      &k.lower_leg_l, &k.foot_l, &k.toes_l,     &k.upper_leg_r, &k.lower_leg_r, &k.foot_r,     &k.toes_r};
  std::vector<int> idx;
  for (const std::string* name : names) {
    const int j = motion.FindJoint(*name);
    if (j < 0) return Status::NotFound(where + ": the figure needs joint '" + *name + "', which the motion lacks");
    idx.push_back(j);
  }
  return idx;
}

Eigen::Vector3d HeadCentre(const Pose& p, double above_joint_cm, Eigen::Vector3d* axis) {
  Eigen::Vector3d u = p[kHead] - p[kNeck];
  u = u.norm() > 1e-9 ? Eigen::Vector3d(u.normalized()) : Eigen::Vector3d::UnitY();
  if (axis) *axis = u;
  return p[kHead] + u * above_joint_cm;
}

std::vector<Sphere> FootSpheres(const Pose& p, int foot, int toes, const FigureAppearance& a) {
  const double ws = a.width_scale;
  Eigen::Vector3d along = p[toes] - p[foot];
  along = along.norm() > 1e-9 ? Eigen::Vector3d(along.normalized()) : Eigen::Vector3d::UnitZ();
  return {{p[foot], a.foot_radius_cm * ws},
          {p[toes], a.foot_radius_cm * kToeRadiusScale * ws},
          {p[toes] + along * kToeTipLengthCm, a.foot_radius_cm * kToeTipScale * ws}};
}

std::vector<Part> BuildParts(const Pose& p, const FigureAppearance& a, double head_above_joint_cm) {
  const double ws = a.width_scale, ts = a.torso_width_scale;
  auto capsule = [&](int j0, double r0, int j1, double r1, Paint paint, bool limb) {
    Part part;
    part.spheres = {{p[j0], r0}, {p[j1], r1}};
    part.paint = paint;
    part.limb = limb;
    return part;
  };
  std::vector<Part> parts;
  Part pelvis;
  pelvis.spheres = {{p[kUpperLegL], a.hip_radius_cm * ts},
                    {p[kUpperLegR], a.hip_radius_cm * ts},
                    {p[kHips], a.waist_radius_cm * kPelvisCentreScale * ts},
                    {p[kSpine], a.waist_radius_cm * ts}};
  pelvis.paint = Paint::kLower;
  parts.push_back(pelvis);
  Part chest;
  chest.spheres = {{p[kSpine], a.waist_radius_cm * ts},
                   {p[kChest], a.chest_radius_cm * ts},
                   {p[kUpperArmL], a.shoulder_radius_cm * ts},
                   {p[kUpperArmR], a.shoulder_radius_cm * ts},
                   {p[kNeck], a.neck_radius_cm * kNeckBaseScale * ts}};
  chest.paint = Paint::kUpper;
  parts.push_back(chest);
  parts.push_back(capsule(kNeck, a.neck_radius_cm * ws, kHead, a.neck_radius_cm * ws, Paint::kSkin, false));
  Part head;
  head.ellipse = true;
  head.half_height_cm = 0.5 * a.head_height_cm * ws;
  head.half_width_cm = 0.5 * a.head_width_cm * ws;
  head.spheres = {{HeadCentre(p, head_above_joint_cm, &head.up_axis), head.half_width_cm}};
  head.paint = Paint::kSkin;
  parts.push_back(head);
  const int arms[2][3] = {{kUpperArmL, kLowerArmL, kHandL}, {kUpperArmR, kLowerArmR, kHandR}};
  for (const auto& arm : arms) {
    parts.push_back(capsule(arm[0], a.upper_arm_radius_cm * ws, arm[1], a.upper_arm_radius_cm * kUpperArmTaper * ws,
                            Paint::kUpper, true));
    parts.push_back(capsule(arm[1], a.lower_arm_radius_cm * ws, arm[2], a.lower_arm_radius_cm * kForearmTaper * ws,
                            Paint::kSkin, true));
    // The hand extends past the wrist along the forearm.
    Eigen::Vector3d forearm = p[arm[2]] - p[arm[1]];
    forearm =
        forearm.norm() > 1e-9 ? Eigen::Vector3d(forearm.normalized()) : Eigen::Vector3d(-Eigen::Vector3d::UnitY());
    Part hand;
    hand.spheres = {{p[arm[2]], a.hand_radius_cm * kHandRootScale * ws},
                    {p[arm[2]] + forearm * kHandLengthCm, a.hand_radius_cm * kHandTipScale * ws}};
    hand.paint = Paint::kSkin;
    hand.limb = true;
    parts.push_back(hand);
  }
  const int legs[2][4] = {{kUpperLegL, kLowerLegL, kFootL, kToesL}, {kUpperLegR, kLowerLegR, kFootR, kToesR}};
  for (const auto& leg : legs) {
    parts.push_back(
        capsule(leg[0], a.thigh_radius_cm * ws, leg[1], a.thigh_radius_cm * kThighTaper * ws, Paint::kLower, true));
    parts.push_back(
        capsule(leg[1], a.shin_radius_cm * ws, leg[2], a.shin_radius_cm * kShinTaper * ws, Paint::kLower, true));
    Part foot;
    foot.spheres = FootSpheres(p, leg[2], leg[3], a);
    foot.paint = Paint::kShoe;
    foot.limb = true;
    parts.push_back(foot);
  }
  return parts;
}

BoxPx ImageBounds::Box() const {
  if (!(max_u > min_u && max_v > min_v)) return BoxPx{};
  return BoxPx{min_u, min_v, max_u - min_u, max_v - min_v};
}

void FixedHull(const std::vector<cv::Point2f>& points, std::vector<cv::Point2f>* hull, std::vector<cv::Point>* fixed,
               ImageBounds* b) {
  cv::convexHull(points, *hull);
  fixed->clear();
  for (const cv::Point2f& q : *hull) {
    b->min_u = std::min<double>(b->min_u, q.x);
    b->max_u = std::max<double>(b->max_u, q.x);
    b->min_v = std::min<double>(b->min_v, q.y);
    b->max_v = std::max<double>(b->max_v, q.y);
    // Corner convention (pixel i covers [i, i + 1)) to OpenCV's centre convention.
    fixed->emplace_back(cvRound((q.x - 0.5) * (1 << kDrawShift)), cvRound((q.y - 0.5) * (1 << kDrawShift)));
  }
}

}  // namespace vidx::figure_body
