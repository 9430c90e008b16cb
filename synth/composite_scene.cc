#include "synth/composite_scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "synth/bvh.h"
#include "synth/figure_geometry.h"
#include "synth/mocap_dataset.h"

namespace vidx {
namespace {

using namespace figure_geometry;  // The body both renderers draw (synth/figure_geometry.h).
constexpr int kCirclePoints = 20;   // Polygon vertices per projected sphere (people are small here).
constexpr int kEllipsePoints = 28;  // Polygon vertices of the head.
// Starting position: the hips this many standing heights outside the frame
// edge, so that the first frame shows nobody.
constexpr double kEntryOffsetHeights = 0.6;
constexpr const char* kStandLabel = "standing";  // As recognizer/track_segmenter.h kStandingLabel.
// Camera noise bank: frames of noise and the room for random offsets in them.
constexpr int kNoiseBankFrames = 4;
constexpr int kNoiseBankMarginPx = 64;
// The take whose first (neutral, standing) frame "standing" holds.
constexpr const char* kStandPoseLabel = "raise-up-both-hands";
constexpr const char* kProvenance =
    "rendered from Bandai-Namco mocap (CC BY-NC 4.0): Bandai-Namco-Research-Motiondataset, (c) 2022 Bandai Namco "
    "Research Inc., arXiv:2306.08861; solid figures drawn by vidx synth/composite_scene over the median background "
    "plate of PETS09 S2.L1 vtest.avi (University of Reading). A rendering, not real video.";

enum {
  kHips, kSpine, kChest, kNeck, kHead, kShoulderL, kUpperArmL, kLowerArmL, kHandL, kShoulderR, kUpperArmR,
  kLowerArmR, kHandR, kUpperLegL, kLowerLegL, kFootL, kToesL, kUpperLegR, kLowerLegR, kFootR, kToesR, kJointCount
};

using Pose = std::vector<Eigen::Vector3d>;  // kJointCount positions, cm.

double Clamp(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }

Eigen::Vector3d Horizontal(Eigen::Vector3d v) {
  v.y() = 0;
  return v;
}

uint64_t Mix(uint64_t a, uint64_t b) {
  uint64_t x = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ULL;
  x ^= x >> 27;
  return x;
}

// Rotation about the vertical (Y) taking horizontal direction `from` to `to`.
Eigen::Matrix3d YawBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d a = Horizontal(from).normalized(), b = Horizontal(to).normalized();
  const double angle = std::atan2(a.cross(b).y(), a.dot(b));
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// One take resampled at the scene's frame rate, with what placement needs.
struct TakeData {
  std::string file;              // Relative to the mocap folder.
  std::vector<Pose> poses;       // Take coordinates, cm, Y up.
  double ground_y = 0;           // Lowest foot point over the take.
  Eigen::Vector3d travel;        // Horizontal hips displacement, first to last frame.
  Eigen::Vector3d facing;        // Horizontal unit facing direction (mean over the take).
  bool in_place = false;
  double stature_cm = 170;       // 95th percentile of head top above the ground.
  // Visible body motion between frames k and k + 1 (poses.size() - 1 values):
  //   m_k = sum_j |P (p_j(k+1) - hips(k+1)) - P (p_j(k) - hips(k))|, cm,
  // where P drops the component along the viewing direction of the take's
  // in-place rendering (the facing direction when gestures face the camera,
  // else the body's left-right axis): motion towards the camera is not seen.
  std::vector<double> body_motion;
  // In-place takes with CompositeSceneOptions::gesture_active_share > 0: the
  // looped frames (ActiveWindow) and their median body motion, cm/s.
  int loop_first = 0, loop_last = 0;
  double loop_motion_cm_s = 0;
};

// The shortest run of frames [*w0, *w1] of `take` whose body motion is at
// least `share` of the take's, widened about its centre to `min_frames`
// (clamped to the take). Two pointers over the prefix sums, O(n).
void ActiveWindow(const TakeData& take, double share, int min_frames, int* w0, int* w1) {
  const int n = static_cast<int>(take.poses.size());
  const std::vector<double>& m = take.body_motion;
  const double total = std::accumulate(m.begin(), m.end(), 0.0);
  *w0 = 0;
  *w1 = n - 1;
  if (total > 0) {
    const double need = share * total;
    double sum = 0;
    int best = n;
    // Frames [a, b + 1] hold the motion m_a ... m_b.
    for (int a = 0, b = 0; b < static_cast<int>(m.size()); ++b) {
      sum += m[b];
      while (a < b && sum - m[a] >= need) sum -= m[a++];
      if (sum >= need && b + 2 - a < best) {
        best = b + 2 - a;
        *w0 = a;
        *w1 = b + 1;
      }
    }
  }
  min_frames = std::min(min_frames, n);
  while (*w1 - *w0 + 1 < min_frames) {
    if (*w0 > 0) --*w0;
    if (*w1 - *w0 + 1 < min_frames && *w1 < n - 1) ++*w1;
  }
}

Eigen::Vector3d HeadCentre(const Pose& p, const FigureAppearance& a, Eigen::Vector3d* axis) {
  Eigen::Vector3d u = p[kHead] - p[kNeck];
  u = u.norm() > 1e-9 ? Eigen::Vector3d(u.normalized()) : Eigen::Vector3d::UnitY();
  if (axis) *axis = u;
  return p[kHead] + u * (kHeadCentreAboveJoint * 0.5 * a.head_height_cm * a.width_scale);
}

StatusOr<std::unique_ptr<TakeData>> LoadTake(const MocapTake& take, double fps, double in_place_cm,
                                             bool gestures_face_camera) {
  VIDX_ASSIGN_OR_RETURN(BvhMotion motion, ReadBvhFile(take.path));
  const FigureSkeleton k;
  const std::vector<const std::string*> names = {
      &k.hips, &k.spine, &k.chest, &k.neck, &k.head, &k.shoulder_l, &k.upper_arm_l, &k.lower_arm_l, &k.hand_l,
      &k.shoulder_r, &k.upper_arm_r, &k.lower_arm_r, &k.hand_r, &k.upper_leg_l, &k.lower_leg_l, &k.foot_l,
      &k.toes_l, &k.upper_leg_r, &k.lower_leg_r, &k.foot_r, &k.toes_r};
  std::vector<int> idx;
  for (const std::string* name : names) {
    const int j = motion.FindJoint(*name);
    if (j < 0) return Status::NotFound(take.path + ": the figure needs joint '" + *name + "', which the motion lacks");
    idx.push_back(j);
  }
  const std::vector<std::vector<Eigen::Vector3d>> all = SampleJointPositions(motion, fps, 0, 0);
  if (all.size() < 2) return Status::Corrupt(take.path + ": fewer than two frames");
  auto data = std::make_unique<TakeData>();
  data->file = take.file;
  data->poses.reserve(all.size());
  for (const auto& joints : all) {
    Pose p(kJointCount);
    for (int j = 0; j < kJointCount; ++j) p[j] = joints[idx[j]];
    data->poses.push_back(std::move(p));
  }
  double ground = std::numeric_limits<double>::infinity();
  Eigen::Vector3d left = Eigen::Vector3d::Zero();
  for (const Pose& p : data->poses) {
    for (int j : {kFootL, kToesL, kFootR, kToesR}) ground = std::min(ground, p[j].y());
    left += Horizontal(p[kUpperLegL] - p[kUpperLegR]) + Horizontal(p[kUpperArmL] - p[kUpperArmR]);
  }
  const FigureAppearance neutral;
  data->ground_y = ground - neutral.foot_radius_cm * kToeRadiusScale;
  left = left.norm() > 1e-9 ? Eigen::Vector3d(left.normalized()) : Eigen::Vector3d::UnitX();
  data->facing = left.cross(Eigen::Vector3d::UnitY()).normalized();  // forward = left x up (Y up, right-handed).
  data->travel = Horizontal(data->poses.back()[kHips] - data->poses.front()[kHips]);
  data->in_place = data->travel.norm() < in_place_cm;
  std::vector<double> tops;
  for (const Pose& p : data->poses) {
    tops.push_back(HeadCentre(p, neutral, nullptr).y() + 0.5 * neutral.head_height_cm - data->ground_y);
  }
  std::sort(tops.begin(), tops.end());
  const Eigen::Vector3d depth = gestures_face_camera ? data->facing : left;
  for (size_t k = 0; k + 1 < data->poses.size(); ++k) {
    const Pose& p = data->poses[k];
    const Pose& q = data->poses[k + 1];
    double m = 0;
    for (int j = 0; j < kJointCount; ++j) {
      const Eigen::Vector3d d = (q[j] - q[kHips]) - (p[j] - p[kHips]);
      m += (d - d.dot(depth) * depth).norm();
    }
    data->body_motion.push_back(m);
  }
  data->stature_cm = std::max(1.0, tops[static_cast<size_t>(std::floor(kStaturePercentile * (tops.size() - 1)))]);
  return data;
}

// How in-place gestures are looped and which takes may play them.
struct GestureRule {
  double active_share = 0;     // CompositeSceneOptions::gesture_active_share.
  int min_loop_frames = 0;     // gesture_min_loop_s in scene frames.
  double min_motion_cm_s = 0;  // gesture_min_motion_cm_s.
  bool face_camera = true;     // gestures_face_camera.
};

// Reads and caches the takes of the mocap folder.
class TakeLibrary {
 public:
  TakeLibrary(std::vector<MocapTake> index, double fps, double in_place_cm, const GestureRule& gesture)
      : index_(std::move(index)), fps_(fps), in_place_cm_(in_place_cm), gesture_(gesture) {}

  bool HasLabel(const std::string& label) const {
    for (const MocapTake& t : index_) {
      if (t.content == label) return true;
    }
    return false;
  }

  // A take of `label` chosen by `seed`. In-place takes must move enough in
  // their looped part (GestureRule::min_motion_cm_s): some mocap-bandai
  // "wave" takes raise the hand and then hold it still for 5 s. When no take
  // of the label qualifies, every take may play it.
  StatusOr<const TakeData*> Pick(const std::string& label, uint64_t seed) {
    std::vector<const MocapTake*> all;
    for (const MocapTake& t : index_) {
      if (t.content == label) all.push_back(&t);
    }
    if (all.empty()) return Status::InvalidArgument("no mocap take has the label '" + label + "'");
    std::vector<const TakeData*> lively, any;
    for (const MocapTake* t : all) {
      VIDX_ASSIGN_OR_RETURN(const TakeData* data, Load(*t));
      any.push_back(data);
      if (!data->in_place || gesture_.active_share <= 0 || data->loop_motion_cm_s >= gesture_.min_motion_cm_s) {
        lively.push_back(data);
      }
    }
    const std::vector<const TakeData*>& candidates = lively.empty() ? any : lively;
    return candidates[Mix(seed, 77) % candidates.size()];
  }

 private:
  StatusOr<const TakeData*> Load(const MocapTake& take) {
    auto it = cache_.find(take.file);
    if (it == cache_.end()) {
      VIDX_ASSIGN_OR_RETURN(std::unique_ptr<TakeData> data, LoadTake(take, fps_, in_place_cm_, gesture_.face_camera));
      if (data->in_place && gesture_.active_share > 0) {
        ActiveWindow(*data, gesture_.active_share, gesture_.min_loop_frames, &data->loop_first, &data->loop_last);
        // Median body motion over the looped part, cm/s.
        std::vector<double> m(data->body_motion.begin() + data->loop_first,
                              data->body_motion.begin() + std::max(data->loop_first + 1, data->loop_last));
        std::nth_element(m.begin(), m.begin() + m.size() / 2, m.end());
        data->loop_motion_cm_s = m[m.size() / 2] * fps_;
      }
      it = cache_.emplace(take.file, std::move(data)).first;
    }
    return it->second.get();
  }

  std::vector<MocapTake> index_;
  double fps_;
  double in_place_cm_;
  GestureRule gesture_;
  std::map<std::string, std::unique_ptr<TakeData>> cache_;
};

// A window of a take played in a fixed orientation.
struct Piece {
  const TakeData* take = nullptr;
  int k0 = 0;        // First take frame.
  int n = 0;         // Scene frames.
  bool hold = false; // Holds frame k0 (stand).
  Eigen::Matrix3d yaw = Eigen::Matrix3d::Identity();
  int action = 0;    // Index into the person's actions (the exit walk: actions.size()).
  std::string label;
};

// The poses of one person, frame by frame, in scene coordinates: X = image
// right, Y up, Z towards the camera, cm; the feet on Y = 0; X = 0 where the
// person starts.
class PersonMotion {
 public:
  explicit PersonMotion(int blend_frames) : blend_frames_(blend_frames) {}

  // Appends `piece`: the take's hips translation re-based on the current
  // ground position, the first blend_frames cross-faded from the last pose:
  //   p = hips(t) + (1 - a) (p_last - hips_last) + a (p(t) - hips(t)),  a = (i + 1) / (B + 1),
  // with the hips height blended the same way.
  void Append(const Piece& piece) {
    const TakeData& take = *piece.take;
    const Eigen::Vector3d anchor = Horizontal(take.poses[piece.k0][kHips]);
    const bool blend = !poses_.empty();
    const Pose last = blend ? poses_.back() : Pose();
    Pose world(kJointCount);
    for (int i = 0; i < piece.n; ++i) {
      const int k = piece.hold ? piece.k0 : std::min<int>(piece.k0 + i, static_cast<int>(take.poses.size()) - 1);
      const Pose& src = take.poses[k];
      for (int j = 0; j < kJointCount; ++j) {
        Eigen::Vector3d q = src[j] - anchor;
        q.y() = src[j].y() - take.ground_y;
        world[j] = origin_ + piece.yaw * q;
      }
      if (blend && i < blend_frames_) {
        const double a = (i + 1.0) / (blend_frames_ + 1.0);
        Eigen::Vector3d hips = world[kHips];
        hips.y() = (1 - a) * last[kHips].y() + a * world[kHips].y();
        Pose mixed(kJointCount);
        for (int j = 0; j < kJointCount; ++j) {
          mixed[j] = hips + (1 - a) * (last[j] - last[kHips]) + a * (world[j] - world[kHips]);
        }
        poses_.push_back(mixed);
      } else {
        poses_.push_back(world);
      }
      actions_.push_back(piece.action);
      labels_.push_back(piece.label);
    }
    origin_ = Horizontal(poses_.back()[kHips]);
  }

  const std::vector<Pose>& poses() const { return poses_; }
  const std::vector<int>& actions() const { return actions_; }
  const std::vector<std::string>& labels() const { return labels_; }

 private:
  int blend_frames_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  std::vector<Pose> poses_;
  std::vector<int> actions_;
  std::vector<std::string> labels_;
};

// Where and how a person is drawn.
struct PersonLook {
  FigureAppearance shape;
  cv::Scalar shirt, trousers, skin, shoes;
  double px_per_cm = 1;
  double u0 = 0;          // Image column of scene X = 0.
  double foot_row = 0;
};

struct Sphere {
  Eigen::Vector3d center;
  double radius_cm;
};

struct Part {
  std::vector<Sphere> spheres;
  cv::Scalar color;
  bool limb = false;
  bool ellipse = false;  // Head: spheres[0] is the centre, up_axis the long axis.
  Eigen::Vector3d up_axis = Eigen::Vector3d::UnitY();
  double half_height_cm = 0, half_width_cm = 0;
  double depth = 0;      // Scene Z (towards the camera); drawn in increasing order.
};

std::vector<Part> BuildParts(const Pose& p, const PersonLook& look) {
  const FigureAppearance& a = look.shape;
  const double ws = a.width_scale, ts = a.torso_width_scale;
  auto capsule = [&](int j0, double r0, int j1, double r1, const cv::Scalar& color, bool limb) {
    Part part;
    part.spheres = {{p[j0], r0}, {p[j1], r1}};
    part.color = color;
    part.limb = limb;
    return part;
  };
  std::vector<Part> parts;
  Part pelvis;
  pelvis.spheres = {{p[kUpperLegL], a.hip_radius_cm * ts}, {p[kUpperLegR], a.hip_radius_cm * ts},
                    {p[kHips], a.waist_radius_cm * kPelvisCentreScale * ts}, {p[kSpine], a.waist_radius_cm * ts}};
  pelvis.color = look.trousers;
  parts.push_back(pelvis);
  Part chest;
  chest.spheres = {{p[kSpine], a.waist_radius_cm * ts}, {p[kChest], a.chest_radius_cm * ts},
                   {p[kUpperArmL], a.shoulder_radius_cm * ts}, {p[kUpperArmR], a.shoulder_radius_cm * ts},
                   {p[kNeck], a.neck_radius_cm * kNeckBaseScale * ts}};
  chest.color = look.shirt;
  parts.push_back(chest);
  parts.push_back(capsule(kNeck, a.neck_radius_cm * ws, kHead, a.neck_radius_cm * ws, look.skin, false));
  Part head;
  head.ellipse = true;
  head.half_height_cm = 0.5 * a.head_height_cm * ws;
  head.half_width_cm = 0.5 * a.head_width_cm * ws;
  head.spheres = {{HeadCentre(p, a, &head.up_axis), head.half_width_cm}};
  head.color = look.skin;
  parts.push_back(head);
  const int arms[2][3] = {{kUpperArmL, kLowerArmL, kHandL}, {kUpperArmR, kLowerArmR, kHandR}};
  for (const auto& arm : arms) {
    parts.push_back(capsule(arm[0], a.upper_arm_radius_cm * ws, arm[1], a.upper_arm_radius_cm * kUpperArmTaper * ws,
                            look.shirt, true));
    parts.push_back(capsule(arm[1], a.lower_arm_radius_cm * ws, arm[2], a.lower_arm_radius_cm * kForearmTaper * ws,
                            look.skin, true));
    Eigen::Vector3d forearm = p[arm[2]] - p[arm[1]];
    forearm = forearm.norm() > 1e-9 ? Eigen::Vector3d(forearm.normalized()) : Eigen::Vector3d(-Eigen::Vector3d::UnitY());
    Part hand;
    hand.spheres = {{p[arm[2]], a.hand_radius_cm * kHandRootScale * ws},
                    {p[arm[2]] + forearm * kHandLengthCm, a.hand_radius_cm * kHandTipScale * ws}};
    hand.color = look.skin;
    hand.limb = true;
    parts.push_back(hand);
  }
  const int legs[2][4] = {{kUpperLegL, kLowerLegL, kFootL, kToesL}, {kUpperLegR, kLowerLegR, kFootR, kToesR}};
  for (const auto& leg : legs) {
    parts.push_back(capsule(leg[0], a.thigh_radius_cm * ws, leg[1], a.thigh_radius_cm * kThighTaper * ws, look.trousers, true));
    parts.push_back(capsule(leg[1], a.shin_radius_cm * ws, leg[2], a.shin_radius_cm * kShinTaper * ws, look.trousers, true));
    Eigen::Vector3d along = p[leg[3]] - p[leg[2]];
    along = along.norm() > 1e-9 ? Eigen::Vector3d(along.normalized()) : Eigen::Vector3d::UnitX();
    Part foot;
    foot.spheres = {{p[leg[2]], a.foot_radius_cm * ws},
                    {p[leg[3]], a.foot_radius_cm * kToeRadiusScale * ws},
                    {p[leg[3]] + along * kToeTipLengthCm, a.foot_radius_cm * kToeTipScale * ws}};
    foot.color = look.shoes;
    foot.limb = true;
    parts.push_back(foot);
  }
  for (Part& part : parts) {
    double sum = 0;
    for (const Sphere& s : part.spheres) sum += s.center.z();
    part.depth = sum / part.spheres.size();
  }
  // The pelvis and chest share the torso's depth; the chest (after the pelvis,
  // stable sort) covers the waist.
  parts[0].depth = parts[1].depth = p[kChest].z();
  std::stable_sort(parts.begin(), parts.end(), [](const Part& x, const Part& y) { return x.depth < y.depth; });
  return parts;
}

// Draws a person (orthographic: u = u0 + s X, v = foot_row - s Y) into
// `frame` if given, and returns the unclipped full-body box.
BoxPx DrawPerson(const Pose& pose, const PersonLook& look, double far_limb_shade, cv::Mat* frame) {
  const std::vector<Part> parts = BuildParts(pose, look);
  const double s = look.px_per_cm;
  const double torso_depth = pose[kChest].z();
  auto project = [&](const Eigen::Vector3d& q) { return cv::Point2d(look.u0 + s * q.x(), look.foot_row - s * q.y()); };
  double min_u = std::numeric_limits<double>::infinity(), min_v = min_u, max_u = -min_u, max_v = -min_u;
  std::vector<cv::Point2f> points, hull;
  std::vector<cv::Point> fixed;
  for (const Part& part : parts) {
    points.clear();
    if (part.ellipse) {
      const cv::Point2d c = project(part.spheres[0].center);
      const cv::Point2d c_up = project(part.spheres[0].center + part.up_axis * part.half_height_cm);
      cv::Point2d e1 = c_up - c;
      const double len = std::hypot(e1.x, e1.y);
      e1 = len > 1e-9 ? e1 * (1.0 / len) : cv::Point2d(0, -1);
      const cv::Point2d e2(-e1.y, e1.x);
      for (int i = 0; i < kEllipsePoints; ++i) {
        const double th = 2 * kPi * i / kEllipsePoints;
        const cv::Point2d q = c + e1 * (s * part.half_height_cm * std::cos(th)) + e2 * (s * part.half_width_cm * std::sin(th));
        points.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
      }
    } else {
      for (const Sphere& sp : part.spheres) {
        const cv::Point2d c = project(sp.center);
        const double r = s * sp.radius_cm;
        for (int i = 0; i < kCirclePoints; ++i) {
          const double th = 2 * kPi * i / kCirclePoints;
          points.emplace_back(static_cast<float>(c.x + r * std::cos(th)), static_cast<float>(c.y + r * std::sin(th)));
        }
      }
    }
    cv::convexHull(points, hull);
    fixed.clear();
    for (const cv::Point2f& q : hull) {
      min_u = std::min<double>(min_u, q.x);
      max_u = std::max<double>(max_u, q.x);
      min_v = std::min<double>(min_v, q.y);
      max_v = std::max<double>(max_v, q.y);
      // Corner convention (pixel i covers [i, i + 1)) to OpenCV's centre convention.
      fixed.emplace_back(cvRound((q.x - 0.5) * (1 << kDrawShift)), cvRound((q.y - 0.5) * (1 << kDrawShift)));
    }
    if (frame == nullptr) continue;
    cv::Scalar color = part.color;
    if (part.limb && far_limb_shade > 0) {
      // Weight 0 at the torso's depth, 1 one hip radius behind it.
      const double w = Clamp((torso_depth - part.depth) / std::max(1.0, look.shape.hip_radius_cm), 0, 1);
      color *= 1 - far_limb_shade * w;
    }
    cv::fillConvexPoly(*frame, fixed, color, cv::LINE_AA, kDrawShift);
  }
  if (!(max_u > min_u && max_v > min_v)) return BoxPx{};
  return BoxPx{min_u, min_v, max_u - min_u, max_v - min_v};
}

BoxPx ClipBox(const BoxPx& b, int width, int height) {
  const double x0 = Clamp(b.x, 0, width), x1 = Clamp(b.Right(), 0, width);
  const double y0 = Clamp(b.y, 0, height), y1 = Clamp(b.Bottom(), 0, height);
  if (!(x1 > x0 && y1 > y0)) return BoxPx{};
  return BoxPx{x0, y0, x1 - x0, y1 - y0};
}

// A clothing colour whose largest channel difference from `mean` is at least `contrast`.
cv::Scalar ContrastingColor(std::mt19937_64& rng, const cv::Scalar& mean, double contrast) {
  std::uniform_real_distribution<double> u01(0, 1);
  cv::Scalar best;
  double best_diff = -1;
  for (int attempt = 0; attempt < 64; ++attempt) {
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(u01(rng) * 180, 90 + u01(rng) * 165, 40 + u01(rng) * 215));
    cv::Mat bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    double diff = 0;
    for (int ch = 0; ch < 3; ++ch) diff = std::max(diff, std::abs(c[ch] - mean[ch]));
    if (diff > best_diff) {
      best_diff = diff;
      best = cv::Scalar(c[0], c[1], c[2]);
    }
    if (diff >= contrast) break;
  }
  return best;
}

// Splits on `sep` and trims blanks.
std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) {
    const size_t b = item.find_first_not_of(" \t\r\n");
    const size_t e = item.find_last_not_of(" \t\r\n");
    out.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
  }
  return out;
}

bool ParseDouble(const std::string& s, double* v) {
  try {
    size_t used = 0;
    *v = std::stod(s, &used);
    return used == s.size() && std::isfinite(*v);
  } catch (const std::exception&) {
    return false;
  }
}

// JSON of an options struct through its VisitFields.
class JsonVisitor {
 public:
  explicit JsonVisitor(nlohmann::json* out) : out_(out) {}
  template <typename T>
  void Field(const char* name, T& value, const char*) {
    (*out_)[name] = value;
  }
  template <typename S>
  void Group(const char* name, S& sub) {
    nlohmann::json inner = nlohmann::json::object();
    JsonVisitor v(&inner);
    sub.VisitFields(v);
    (*out_)[name] = inner;
  }

 private:
  nlohmann::json* out_;
};

std::string FormatNumber(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

}  // namespace

StatusOr<std::vector<CompositePerson>> ParseCompositePeople(const std::string& text) {
  std::vector<CompositePerson> people;
  const std::vector<std::string> persons = Split(text, ';');
  for (size_t i = 0; i < persons.size(); ++i) {
    if (persons[i].empty()) continue;
    const std::string where = "person " + std::to_string(people.size() + 1) + " ('" + persons[i] + "')";
    const size_t colon = persons[i].find(':');
    if (colon == std::string::npos) return Status::InvalidArgument(where + ": expected '<left|right> <start_s> <foot_row_px>: ...'");
    std::istringstream head(persons[i].substr(0, colon));
    std::string side, start, row, extra;
    head >> side >> start >> row;
    CompositePerson p;
    if (side != "left" && side != "right") return Status::InvalidArgument(where + ": side must be left or right, not '" + side + "'");
    p.enter_from_left = side == "left";
    if (!ParseDouble(start, &p.start_s)) return Status::InvalidArgument(where + ": bad start_s '" + start + "'");
    if (!ParseDouble(row, &p.foot_row_px)) return Status::InvalidArgument(where + ": bad foot_row_px '" + row + "'");
    if (head >> extra) return Status::InvalidArgument(where + ": unexpected '" + extra + "' before ':'");
    for (const std::string& item : Split(persons[i].substr(colon + 1), ',')) {
      std::istringstream is(item);
      CompositeAction a;
      std::string seconds;
      is >> a.label >> seconds;
      if (a.label.empty() || !ParseDouble(seconds, &a.duration_s) || (is >> extra)) {
        return Status::InvalidArgument(where + ": expected '<label> <seconds>', got '" + item + "'");
      }
      p.actions.push_back(a);
    }
    people.push_back(p);
  }
  return people;
}

std::string FormatCompositePeople(const std::vector<CompositePerson>& people) {
  std::string out;
  for (size_t i = 0; i < people.size(); ++i) {
    const CompositePerson& p = people[i];
    if (i > 0) out += "; ";
    out += std::string(p.enter_from_left ? "left " : "right ") + FormatNumber(p.start_s) + " " +
           FormatNumber(p.foot_row_px) + ":";
    for (size_t j = 0; j < p.actions.size(); ++j) {
      out += (j > 0 ? ", " : " ") + p.actions[j].label + " " + FormatNumber(p.actions[j].duration_s);
    }
  }
  return out;
}

Status CompositeSceneOptions::Validate() const {
  if (image_width_px < 64 || image_width_px > 4096) return Status::InvalidArgument("image_width_px must be in [64, 4096]");
  if (image_height_px < 64 || image_height_px > 4096) return Status::InvalidArgument("image_height_px must be in [64, 4096]");
  if (!(fps >= 1 && fps <= 120)) return Status::InvalidArgument("fps must be in [1, 120]");
  if (!(far_row_px < near_row_px)) return Status::InvalidArgument("far_row_px must be < near_row_px");
  if (!(far_height_px >= 8 && near_height_px >= 8 && far_height_px <= 4.0 * image_height_px &&
        near_height_px <= 4.0 * image_height_px)) {
    return Status::InvalidArgument("far_height_px and near_height_px must be in [8, 4 * image_height_px]");
  }
  if (!(blend_s >= 0 && blend_s <= 2)) return Status::InvalidArgument("blend_s must be in [0, 2]");
  if (!(take_trim_s >= 0 && take_trim_s <= 5)) return Status::InvalidArgument("take_trim_s must be in [0, 5]");
  if (!(in_place_max_displacement_cm >= 0)) return Status::InvalidArgument("in_place_max_displacement_cm must be >= 0");
  if (!(gesture_active_share >= 0 && gesture_active_share <= 1)) {
    return Status::InvalidArgument("gesture_active_share must be in [0, 1]");
  }
  if (!(gesture_min_loop_s >= 0 && gesture_min_loop_s <= 10)) {
    return Status::InvalidArgument("gesture_min_loop_s must be in [0, 10]");
  }
  if (!(gesture_min_motion_cm_s >= 0)) return Status::InvalidArgument("gesture_min_motion_cm_s must be >= 0");
  if (!(min_visible_fraction > 0 && min_visible_fraction <= 1)) return Status::InvalidArgument("min_visible_fraction must be in (0, 1]");
  if (!(max_exit_s > 0 && max_exit_s <= 600)) return Status::InvalidArgument("max_exit_s must be in (0, 600]");
  if (!(tail_s >= 0 && tail_s <= 60)) return Status::InvalidArgument("tail_s must be in [0, 60]");
  if (!(min_contrast_gray >= 0 && min_contrast_gray <= 200)) return Status::InvalidArgument("min_contrast_gray must be in [0, 200]");
  if (!(noise_sigma_gray >= 0 && noise_sigma_gray <= 50)) return Status::InvalidArgument("noise_sigma_gray must be in [0, 50]");
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 10)) return Status::InvalidArgument("blur_sigma_px must be in [0, 10]");
  if (!(far_limb_shade >= 0 && far_limb_shade < 1)) return Status::InvalidArgument("far_limb_shade must be in [0, 1)");
  VIDX_RETURN_IF_ERROR(appearance.Validate());
  auto parsed = ParseCompositePeople(people);
  if (!parsed.ok()) return Status::InvalidArgument("people: " + parsed.status().message());
  if (parsed->empty()) return Status::InvalidArgument("people: at least one person is needed");
  for (size_t i = 0; i < parsed->size(); ++i) {
    const CompositePerson& p = (*parsed)[i];
    const std::string where = "people: person " + std::to_string(i + 1);
    if (!(p.start_s >= 0)) return Status::InvalidArgument(where + ": start_s must be >= 0");
    if (!(p.foot_row_px > 0 && p.foot_row_px <= image_height_px)) {
      return Status::InvalidArgument(where + ": foot_row_px must be in (0, image_height_px]");
    }
    if (p.actions.empty()) return Status::InvalidArgument(where + ": no actions");
    for (const CompositeAction& a : p.actions) {
      if (!(a.duration_s > 0 && a.duration_s <= 600)) {
        return Status::InvalidArgument(where + ": action '" + a.label + "' needs a duration in (0, 600] s");
      }
    }
    if (p.actions.front().label == kStandLabel) {
      return Status::InvalidArgument(where + ": the first action must be a travelling one (the person walks in)");
    }
  }
  return Status::Ok();
}

namespace {

// Renders the scene; frames go to `sink` when given (and are not kept), else into scene.frames.
StatusOr<CompositeScene> RenderScene(const CompositeSceneOptions& o, const cv::Mat& plate_in,
                                     const std::string& mocap_root,
                                     const std::function<Status(const cv::Mat&)>* sink) {
  VIDX_RETURN_IF_ERROR(o.Validate());
  if (plate_in.empty() || plate_in.depth() != CV_8U || (plate_in.channels() != 1 && plate_in.channels() != 3)) {
    return Status::InvalidArgument("the plate must be a non-empty 8-bit gray or BGR image");
  }
  cv::Mat plate;
  if (plate_in.channels() == 1) {
    cv::cvtColor(plate_in, plate, cv::COLOR_GRAY2BGR);
  } else {
    plate = plate_in;
  }
  if (plate.cols != o.image_width_px || plate.rows != o.image_height_px) {
    cv::resize(plate, plate, cv::Size(o.image_width_px, o.image_height_px), 0, 0, cv::INTER_AREA);
  }
  VIDX_ASSIGN_OR_RETURN(std::vector<MocapTake> index, ReadMocapIndex(mocap_root));
  // Takes the scene may not play (e.g. an evaluation set's, when rendering
  // training scenes).
  VIDX_RETURN_IF_ERROR(RemoveExcludedTakes(o.exclude_files, mocap_root, &index));
  GestureRule gesture;
  gesture.active_share = o.gesture_active_share;
  gesture.min_loop_frames = static_cast<int>(std::lround(o.gesture_min_loop_s * o.fps));
  gesture.min_motion_cm_s = o.gesture_min_motion_cm_s;
  gesture.face_camera = o.gestures_face_camera;
  TakeLibrary library(std::move(index), o.fps, o.in_place_max_displacement_cm, gesture);
  VIDX_ASSIGN_OR_RETURN(std::vector<CompositePerson> people, ParseCompositePeople(o.people));

  CompositeScene scene;
  scene.options = o;
  scene.fps = o.fps;
  scene.provenance = kProvenance;
  const int blend_frames = static_cast<int>(std::lround(o.blend_s * o.fps));
  const int trim = static_cast<int>(std::lround(o.take_trim_s * o.fps));
  const int width = o.image_width_px, height = o.image_height_px;

  struct Placed {
    int id = 0;
    int64_t first_frame = 0;
    PersonMotion motion{0};
    PersonLook look;
    std::vector<BoxPx> boxes;  // Unclipped, per motion frame.
    int last_in_view = 0;      // Last motion frame with any of the person in view.
  };
  std::vector<Placed> placed;
  for (size_t pi = 0; pi < people.size(); ++pi) {
    const CompositePerson& person = people[pi];
    const int id = static_cast<int>(pi) + 1;
    const std::string where = "person " + std::to_string(id);
    const uint64_t person_seed = Mix(o.seed, id);
    const double heading = person.enter_from_left ? 1.0 : -1.0;
    const Eigen::Vector3d heading_dir(heading, 0, 0);

    // The pieces of every listed action.
    std::vector<Piece> pieces;
    const TakeData* last_travel = nullptr;
    std::string last_travel_label;
    double stature_cm = 0;
    for (size_t ai = 0; ai < person.actions.size(); ++ai) {
      const CompositeAction& action = person.actions[ai];
      const int frames = std::max(1, static_cast<int>(std::lround(action.duration_s * o.fps)));
      const uint64_t take_seed = Mix(person_seed, ai + 1000);
      if (action.label == kStandLabel) {
        VIDX_ASSIGN_OR_RETURN(const TakeData* take, library.Pick(kStandPoseLabel, take_seed));
        Piece piece;
        piece.take = take;
        piece.k0 = 0;
        piece.n = frames;
        piece.hold = true;
        piece.yaw = YawBetween(take->facing, heading_dir);
        piece.action = static_cast<int>(ai);
        piece.label = action.label;
        pieces.push_back(piece);
        continue;
      }
      if (!library.HasLabel(action.label)) {
        return Status::InvalidArgument(where + ": no mocap take has the label '" + action.label +
                                       "' (use a mocap-bandai content label or 'standing')");
      }
      VIDX_ASSIGN_OR_RETURN(const TakeData* take, library.Pick(action.label, take_seed));
      if (ai == 0 && take->in_place) {
        return Status::InvalidArgument(where + ": the first action ('" + action.label +
                                       "') must be a travelling one (the person walks in)");
      }
      if (stature_cm == 0 && !take->in_place) stature_cm = take->stature_cm;
      Eigen::Matrix3d yaw;
      if (take->in_place) {
        yaw = o.gestures_face_camera ? YawBetween(take->facing, Eigen::Vector3d::UnitZ())
                                     : YawBetween(take->facing, heading_dir);
      } else {
        // Forward travel along the heading; backward travel (walk-back) against it.
        const double sign = take->travel.dot(take->facing) >= 0 ? 1.0 : -1.0;
        yaw = YawBetween(take->travel, sign * heading_dir);
        last_travel = take;
        last_travel_label = action.label;
      }
      const int count = static_cast<int>(take->poses.size());
      int w0 = trim, w1 = count - 1 - trim;
      if (take->in_place && o.gesture_active_share > 0) {
        // Loop the part of the gesture that moves, so that the whole
        // labelled action shows it (a take may wave for 0.4 s of 2.5 s).
        w0 = take->loop_first;
        w1 = take->loop_last;
      } else if (w1 - w0 + 1 < static_cast<int>(o.fps)) {
        w0 = 0;
        w1 = count - 1;
      }
      for (int remaining = frames; remaining > 0;) {
        Piece piece;
        piece.take = take;
        piece.k0 = w0;
        piece.n = std::min(remaining, w1 - w0 + 1);
        piece.yaw = yaw;
        piece.action = static_cast<int>(ai);
        piece.label = action.label;
        pieces.push_back(piece);
        remaining -= piece.n;
      }
    }

    Placed p;
    p.id = id;
    p.first_frame = std::lround(person.start_s * o.fps);
    p.motion = PersonMotion(blend_frames);
    PersonLook& look = p.look;
    AppearanceRanges shape_ranges = o.appearance;
    look.shape = SampleAppearance(person_seed, shape_ranges, false);
    look.foot_row = person.foot_row_px;
    // h(row), the linear ground-plane size model (header).
    const double h_px = (o.far_height_px + (person.foot_row_px - o.far_row_px) * (o.near_height_px - o.far_height_px) /
                                               (o.near_row_px - o.far_row_px)) *
                        look.shape.height_scale;
    if (!(h_px >= 8)) return Status::InvalidArgument(where + ": foot_row_px " + FormatNumber(person.foot_row_px) +
                                                     " gives a figure under 8 px tall");
    look.px_per_cm = h_px / stature_cm;
    look.u0 = person.enter_from_left ? -kEntryOffsetHeights * h_px : width + kEntryOffsetHeights * h_px;
    {
      std::mt19937_64 rng(person_seed);
      const int band_top = static_cast<int>(Clamp(person.foot_row_px - h_px, 0, height - 1));
      const int band_bottom = static_cast<int>(Clamp(person.foot_row_px, band_top + 1, height));
      const cv::Scalar mean = cv::mean(plate(cv::Range(band_top, band_bottom), cv::Range::all()));
      look.shirt = ContrastingColor(rng, mean, o.min_contrast_gray);
      look.trousers = ContrastingColor(rng, mean, o.min_contrast_gray);
      static const cv::Scalar kSkin[] = {{175, 195, 235}, {140, 170, 215}, {100, 135, 190}, {70, 100, 150}, {45, 65, 100}};
      look.skin = kSkin[rng() % 5];
      const double shoe = std::uniform_real_distribution<double>(20, 70)(rng);
      look.shoes = cv::Scalar(shoe, shoe, shoe);
    }

    for (const Piece& piece : pieces) {
      p.motion.Append(piece);
      scene.pieces.push_back({id, piece.label, piece.take->file, piece.k0 / o.fps, piece.n / o.fps,
                              p.first_frame + static_cast<int64_t>(p.motion.poses().size()) - piece.n,
                              p.first_frame + static_cast<int64_t>(p.motion.poses().size()) - 1});
    }
    for (const Pose& pose : p.motion.poses()) p.boxes.push_back(DrawPerson(pose, look, 0, nullptr));
    // Walk out with the last travelling action until nothing of the person is in view.
    const int max_exit_frames = static_cast<int>(std::lround(o.max_exit_s * o.fps));
    const int window = static_cast<int>(last_travel->poses.size());
    int exit_frames = 0;
    auto in_view = [&](const BoxPx& b) { return ClipBox(b, width, height).Area() > 0; };
    while (in_view(p.boxes.back())) {
      if (exit_frames > max_exit_frames) {
        return Status::InvalidArgument(where + " is still in view " + FormatNumber(o.max_exit_s) +
                                       " s after the last action; end with a travelling action or raise max_exit_s");
      }
      Piece piece;
      piece.take = last_travel;
      const bool trimmed = window - 2 * trim >= static_cast<int>(o.fps);
      piece.k0 = trimmed ? trim : 0;
      piece.n = trimmed ? window - 2 * trim : window;
      const double sign = last_travel->travel.dot(last_travel->facing) >= 0 ? 1.0 : -1.0;
      piece.yaw = YawBetween(last_travel->travel, sign * heading_dir);
      piece.action = static_cast<int>(person.actions.size());
      piece.label = last_travel_label;
      const size_t before = p.motion.poses().size();
      p.motion.Append(piece);
      for (size_t f = before; f < p.motion.poses().size(); ++f) {
        p.boxes.push_back(DrawPerson(p.motion.poses()[f], look, 0, nullptr));
      }
      exit_frames += piece.n;
      scene.pieces.push_back({id, piece.label, piece.take->file, piece.k0 / o.fps, piece.n / o.fps,
                              p.first_frame + static_cast<int64_t>(before),
                              p.first_frame + static_cast<int64_t>(p.motion.poses().size()) - 1});
    }

    // Presence: frames with at least min_visible_fraction of the box in view; must be one interval.
    const int n = static_cast<int>(p.boxes.size());
    int first = -1, last = -1;
    for (int f = 0; f < n; ++f) {
      const BoxPx& b = p.boxes[f];
      const bool present = b.Area() > 0 && ClipBox(b, width, height).Area() >= o.min_visible_fraction * b.Area();
      if (present) {
        if (first < 0) first = f;
        if (last >= 0 && last != f - 1) {
          return Status::InvalidArgument(where + " leaves the view at " + FormatNumber((p.first_frame + last + 1) / o.fps) +
                                         " s and comes back; shorten the travelling actions");
        }
        last = f;
      }
    }
    if (first < 0) return Status::InvalidArgument(where + " never comes into view");
    for (int f = 0; f < n; ++f) {
      if (ClipBox(p.boxes[f], width, height).Area() > 0) p.last_in_view = f;
    }
    const std::vector<int>& actions = p.motion.actions();
    for (size_t ai = 0; ai < person.actions.size(); ++ai) {
      // Frames before the person first comes into view (walking in) do not count.
      int total = 0, shown = 0;
      for (int f = first; f < n; ++f) {
        if (actions[f] != static_cast<int>(ai)) continue;
        ++total;
        if (f >= first && f <= last) ++shown;
      }
      if (2 * shown < total) {
        return Status::InvalidArgument(where + ": action " + std::to_string(ai + 1) + " ('" + person.actions[ai].label +
                                       "') is mostly out of view (" + std::to_string(shown) + " of " +
                                       std::to_string(total) + " frames); shorten the travelling actions before it");
      }
    }
    // Segments: the label changes in the middle of the blend that starts each action.
    const std::vector<std::string>& labels = p.motion.labels();
    std::vector<std::string> shown_label(n);
    for (int f = 0; f < n; ++f) {
      const int g = std::max(0, f - blend_frames / 2);
      shown_label[f] = (f > 0 && actions[g] != actions[f]) ? labels[g] : labels[f];
    }
    for (int f = first; f <= last; ++f) {
      const int64_t frame = p.first_frame + f;
      if (f == first || shown_label[f] != shown_label[f - 1]) {
        ActionSegment s;
        s.track_local_id = id;
        s.label = shown_label[f];
        s.start_frame = frame;
        s.score = 1;
        scene.segments.push_back(s);
      }
      scene.segments.back().end_frame = frame;
      scene.boxes.push_back({frame, id, ClipBox(p.boxes[f], width, height)});
    }
    scene.appearances.push_back(look.shape);
    scene.shirt_bgr.push_back(look.shirt);
    scene.trousers_bgr.push_back(look.trousers);
    placed.push_back(std::move(p));
  }
  for (ActionSegment& s : scene.segments) {
    s.start_ms = s.start_frame * 1000.0 / o.fps;
    s.end_ms = s.end_frame * 1000.0 / o.fps;
  }
  std::stable_sort(scene.boxes.begin(), scene.boxes.end(), [](const CompositeGtBox& a, const CompositeGtBox& b) {
    return a.frame_index != b.frame_index ? a.frame_index < b.frame_index : a.id < b.id;
  });

  // Frames: the plate, the people far to near (by foot row), blur, camera noise.
  int64_t frame_count = 0;
  for (const Placed& p : placed) frame_count = std::max<int64_t>(frame_count, p.first_frame + p.last_in_view + 1);
  frame_count += std::lround(o.tail_s * o.fps);
  std::vector<const Placed*> order;
  for (const Placed& p : placed) order.push_back(&p);
  std::stable_sort(order.begin(), order.end(),
                   [](const Placed* a, const Placed* b) { return a->look.foot_row < b->look.foot_row; });
  // Camera noise: a few frames of Gaussian noise larger than the image, of
  // which each frame adds a window at a random offset (thousands of distinct
  // patterns, no visible repetition; drawing 1.3 M normal deviates per frame
  // would cost more than the rendering).
  cv::RNG noise_rng(Mix(o.seed, 0xC0FFEE));
  std::vector<cv::Mat> noise_bank;
  if (o.noise_sigma_gray > 0) {
    for (int i = 0; i < kNoiseBankFrames; ++i) {
      cv::Mat n(height + kNoiseBankMarginPx, width + kNoiseBankMarginPx, CV_16SC3);
      noise_rng.fill(n, cv::RNG::NORMAL, 0, o.noise_sigma_gray);
      noise_bank.push_back(n);
    }
  }
  scene.frame_count = frame_count;
  if (sink == nullptr) scene.frames.reserve(static_cast<size_t>(frame_count));
  for (int64_t t = 0; t < frame_count; ++t) {
    cv::Mat frame = plate.clone();
    for (const Placed* p : order) {
      const int64_t f = t - p->first_frame;
      if (f < 0 || f > p->last_in_view) continue;
      if (ClipBox(p->boxes[f], width, height).Area() <= 0) continue;
      DrawPerson(p->motion.poses()[f], p->look, o.far_limb_shade, &frame);
    }
    if (o.blur_sigma_px > 0) cv::GaussianBlur(frame, frame, cv::Size(0, 0), o.blur_sigma_px);
    if (!noise_bank.empty()) {
      const cv::Mat& n = noise_bank[noise_rng.uniform(0, kNoiseBankFrames)];
      const cv::Rect window(noise_rng.uniform(0, kNoiseBankMarginPx), noise_rng.uniform(0, kNoiseBankMarginPx), width,
                            height);
      cv::add(frame, n(window), frame, cv::noArray(), CV_8UC3);
    }
    if (sink != nullptr) {
      VIDX_RETURN_IF_ERROR((*sink)(frame));
    } else {
      scene.frames.push_back(frame);
    }
  }
  return scene;
}

StatusOr<std::unique_ptr<cv::VideoWriter>> OpenVideo(const std::string& folder, double fps, cv::Size size) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Status::IoError("cannot create folder " + folder + ": " + ec.message());
  const std::string video = (std::filesystem::path(folder) / "video.avi").string();
  auto writer = std::make_unique<cv::VideoWriter>();
  const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  if (!writer->open(video, cv::CAP_FFMPEG, fourcc, fps, size, true) &&
      !writer->open(video, cv::CAP_ANY, fourcc, fps, size, true)) {
    return Status::IoError("cannot open an MJPG video writer for " + video);
  }
  return writer;
}

}  // namespace

StatusOr<CompositeScene> RenderCompositeScene(const CompositeSceneOptions& options, const cv::Mat& plate,
                                              const std::string& mocap_root) {
  return RenderScene(options, plate, mocap_root, nullptr);
}

StatusOr<CompositeScene> RenderCompositeSceneToFolder(const CompositeSceneOptions& options, const cv::Mat& plate,
                                                      const std::string& mocap_root, const std::string& folder) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<cv::VideoWriter> writer,
                        OpenVideo(folder, options.fps, cv::Size(options.image_width_px, options.image_height_px)));
  const std::function<Status(const cv::Mat&)> sink = [&](const cv::Mat& frame) {
    writer->write(frame);
    return Status::Ok();
  };
  VIDX_ASSIGN_OR_RETURN(CompositeScene scene, RenderScene(options, plate, mocap_root, &sink));
  writer->release();
  VIDX_RETURN_IF_ERROR(WriteCompositeGroundTruth(scene, folder));
  return scene;
}

Status WriteCompositeScene(const CompositeScene& scene, const std::string& folder) {
  if (scene.frames.empty()) return Status::InvalidArgument("the scene holds no frames (rendered to a folder?)");
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<cv::VideoWriter> writer, OpenVideo(folder, scene.fps, scene.frames[0].size()));
  for (const cv::Mat& f : scene.frames) writer->write(f);
  writer->release();
  return WriteCompositeGroundTruth(scene, folder);
}

Status WriteCompositeGroundTruth(const CompositeScene& scene, const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Status::IoError("cannot create folder " + folder + ": " + ec.message());
  const std::filesystem::path dir(folder);
  auto write_text = [&](const std::string& name, const std::string& text) -> Status {
    const std::string path = (dir / name).string();
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) return Status::IoError("cannot write " + path);
    return Status::Ok();
  };
  std::ostringstream tracks;
  tracks.precision(10);
  for (const CompositeGtBox& b : scene.boxes) {
    tracks << b.frame_index + 1 << ',' << b.id << ',' << b.box.x << ',' << b.box.y << ',' << b.box.w << ','
           << b.box.h << ",1,-1,-1,-1\n";
  }
  VIDX_RETURN_IF_ERROR(write_text("gt_tracks.txt", tracks.str()));
  std::ostringstream segments;
  segments.precision(10);
  segments << "track,label,start_frame,end_frame,start_ms,end_ms\n";
  for (const ActionSegment& s : scene.segments) {
    segments << s.track_local_id << ',' << s.label << ',' << s.start_frame << ',' << s.end_frame << ','
             << s.start_ms << ',' << s.end_ms << '\n';
  }
  VIDX_RETURN_IF_ERROR(write_text("gt_segments.csv", segments.str()));

  nlohmann::json j;
  CompositeSceneOptions options = scene.options;
  nlohmann::json options_json = nlohmann::json::object();
  JsonVisitor visitor(&options_json);
  options.VisitFields(visitor);
  j["options"] = options_json;
  j["seed"] = scene.options.seed;
  j["fps"] = scene.fps;
  j["frames"] = scene.frame_count;
  j["width"] = scene.options.image_width_px;
  j["height"] = scene.options.image_height_px;
  j["frames_in_gt_tracks"] = "MOTChallenge, 1-based (decoded frame index + 1)";
  j["frames_in_gt_segments"] = "0-based decoded frame index, inclusive, as vidx export segments";
  j["suggested_camera"] = "../shared/data/pets09-s2l1/calibration/View_001.xml (the size model is fitted to it)";
  j["provenance"] = scene.provenance;
  j["rendering"] = true;
  nlohmann::json people = nlohmann::json::array();
  for (size_t i = 0; i < scene.appearances.size(); ++i) {
    nlohmann::json p;
    const int id = static_cast<int>(i) + 1;
    p["id"] = id;
    const FigureAppearance& a = scene.appearances[i];
    p["width_scale"] = a.width_scale;
    p["torso_width_scale"] = a.torso_width_scale;
    p["height_scale"] = a.height_scale;
    const cv::Scalar& s = scene.shirt_bgr[i];
    const cv::Scalar& t = scene.trousers_bgr[i];
    p["shirt_bgr"] = {s[0], s[1], s[2]};
    p["trousers_bgr"] = {t[0], t[1], t[2]};
    nlohmann::json takes = nlohmann::json::array();
    for (const CompositePiece& piece : scene.pieces) {
      if (piece.id != id) continue;
      takes.push_back({{"label", piece.label},
                       {"bvh", piece.file},
                       {"take_start_s", piece.take_start_s},
                       {"take_duration_s", piece.take_duration_s},
                       {"first_frame", piece.first_frame + 1},
                       {"last_frame", piece.last_frame + 1}});
    }
    p["takes"] = takes;
    people.push_back(p);
  }
  j["people"] = people;
  return write_text("scene.json", j.dump(2) + "\n");
}

namespace {

// Frame numbers (0-based) of a contact sheet of `count` evenly spaced frames out of `n`.
std::vector<int64_t> SheetFrames(int64_t n, int count) {
  std::vector<int64_t> out;
  count = static_cast<int>(std::min<int64_t>(count, n));
  for (int i = 0; i < count; ++i) out.push_back(count > 1 ? static_cast<int64_t>(i) * (n - 1) / (count - 1) : 0);
  return out;
}

cv::Mat Sheet(const CompositeScene& scene, const std::vector<int64_t>& picks, const std::vector<cv::Mat>& frames,
              int columns, double scale) {
  if (frames.empty()) return cv::Mat();
  const cv::Size tile(static_cast<int>(frames[0].cols * scale), static_cast<int>(frames[0].rows * scale));
  const int count = static_cast<int>(frames.size());
  const int rows = (count + columns - 1) / columns;
  cv::Mat sheet(rows * tile.height, std::min(count, columns) * tile.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < count; ++i) {
    const int64_t f = picks[i];
    cv::Mat big = frames[i].clone();
    for (const CompositeGtBox& b : scene.boxes) {
      if (b.frame_index != f) continue;
      std::string label;
      for (const ActionSegment& s : scene.segments) {
        if (s.track_local_id == b.id && s.start_frame <= f && f <= s.end_frame) label = s.label;
      }
      cv::rectangle(big, cv::Rect(cvRound(b.box.x), cvRound(b.box.y), cvRound(b.box.w), cvRound(b.box.h)),
                    cv::Scalar(0, 255, 255), 2);
      cv::putText(big, std::to_string(b.id) + " " + label, cv::Point(cvRound(b.box.x), std::max(12, cvRound(b.box.y) - 4)),
                  cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 255, 255), 2);
    }
    cv::putText(big, "frame " + std::to_string(f), cv::Point(8, 28), cv::FONT_HERSHEY_SIMPLEX, 0.9,
                cv::Scalar(255, 255, 255), 2);
    cv::Mat small;
    cv::resize(big, small, tile, 0, 0, cv::INTER_AREA);
    small.copyTo(sheet(cv::Rect((i % columns) * tile.width, (i / columns) * tile.height, tile.width, tile.height)));
  }
  return sheet;
}

}  // namespace

cv::Mat CompositeContactSheet(const CompositeScene& scene, int count, int columns, double scale) {
  VIDX_CHECK(count >= 1 && columns >= 1 && scale > 0);
  const std::vector<int64_t> picks = SheetFrames(static_cast<int64_t>(scene.frames.size()), count);
  std::vector<cv::Mat> frames;
  for (int64_t f : picks) frames.push_back(scene.frames[f]);
  return Sheet(scene, picks, frames, columns, scale);
}

StatusOr<cv::Mat> CompositeContactSheetFromVideo(const CompositeScene& scene, const std::string& video_path, int count,
                                                 int columns, double scale) {
  VIDX_CHECK(count >= 1 && columns >= 1 && scale > 0);
  cv::VideoCapture capture(video_path);
  if (!capture.isOpened()) return Status::IoError("cannot open video " + video_path);
  const std::vector<int64_t> picks = SheetFrames(scene.frame_count, count);
  std::vector<cv::Mat> frames;
  cv::Mat frame;
  for (int64_t f = 0; frames.size() < picks.size() && capture.read(frame); ++f) {
    if (f == picks[frames.size()]) frames.push_back(frame.clone());
  }
  if (frames.size() != picks.size()) return Status::Corrupt(video_path + ": fewer frames than the scene has");
  return Sheet(scene, picks, frames, columns, scale);
}

std::vector<CompositeSceneOptions> MakeDefaultCompositeSet(uint64_t seed, std::vector<std::string>* names) {
  // A person h px tall walks about 0.8 h px/s and runs about 1.8 h px/s (the
  // 768-px frame is 5.4 h to 7.4 h wide at rows 560 to 380); the listed
  // travel stays under about 70% of the width so that every action is in
  // view whatever the take's pace, and the exit extends the last action.
  const char* const kPeople[] = {
      "left 1 470: walk 3, wave-right-hand 5, walk 1.5, run 0.8; "
      "right 2 420: walk 4, bow 4, walk 1; "
      "left 9 540: run 2, raise-up-both-hands 3, walk 1",
      "right 1 500: walk 4, wave-both-hands 4, walk-back 1.5, walk 1; "
      "left 2 440: walk 5, standing 3, walk 1; "
      "right 10 380: run 2, wave-right-hand 4, run 1; "
      "left 13 480: walk 3, bow 3, walk 1",
      "left 1 430: run 1.8, bow 3, walk 2, raise-up-both-hands 3, walk 1; "
      "right 1.5 480: walk 3.5, wave-right-hand 4, run 1; "
      "left 6 530: walk 3, wave-both-hands 4, walk 1; "
      "right 12 400: walk 4, standing 2, walk 1",
      "right 1 450: walk 3, raise-up-both-hands 3, walk 2, wave-both-hands 4, run 1; "
      "left 1 520: walk 2.5, bow 3, run 1; "
      "left 8 390: walk 4, wave-right-hand 4, walk 1; "
      "right 9 560: run 1.8, standing 2, walk 1",
  };
  std::vector<CompositeSceneOptions> out;
  if (names) names->clear();
  for (int i = 0; i < 4; ++i) {
    CompositeSceneOptions o;
    o.people = kPeople[i];
    o.seed = seed * 1000 + i + 1;
    out.push_back(o);
    if (names) names->push_back("composite-" + std::to_string(i + 1));
  }
  return out;
}

StatusOr<cv::Mat> MedianBackgroundPlateBgr(const std::string& video_path, int frame_count) {
  VIDX_ASSIGN_OR_RETURN(std::vector<cv::Mat> frames, SampleVideoFrames(video_path, frame_count, /*gray=*/false));
  return PerPixelMedian(frames);
}

}  // namespace vidx
