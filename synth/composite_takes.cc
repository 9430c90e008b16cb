#include "synth/composite_takes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Geometry>

#include "synth/bvh.h"
#include "synth/figure_geometry.h"

namespace vidx::composite {

using namespace figure_geometry;  // The body's proportions (synth/figure_geometry.h).
using namespace figure_body;

uint64_t Mix(uint64_t a, uint64_t b) {
  uint64_t x = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ULL;
  x ^= x >> 27;
  return x;
}

Eigen::Matrix3d YawBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d a = Horizontal(from).normalized(), b = Horizontal(to).normalized();
  const double angle = std::atan2(a.cross(b).y(), a.dot(b));
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

double HeadAboveJointCm(const FigureAppearance& a) {
  return kHeadCentreAboveJoint * 0.5 * a.head_height_cm * a.width_scale;
}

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

namespace {

StatusOr<std::unique_ptr<TakeData>> LoadTake(const MocapTake& take, double fps, double in_place_cm,
                                             bool gestures_face_camera) {
  VIDX_ASSIGN_OR_RETURN(BvhMotion motion, ReadBvhFile(take.path));
  VIDX_ASSIGN_OR_RETURN(const std::vector<int> idx, JointIndices(motion, FigureSkeleton(), take.path));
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
    tops.push_back(HeadCentre(p, HeadAboveJointCm(neutral), nullptr).y() + 0.5 * neutral.head_height_cm -
                   data->ground_y);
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

}  // namespace

StatusOr<const TakeData*> TakeLibrary::Pick(const std::string& label, uint64_t seed) {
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

StatusOr<const TakeData*> TakeLibrary::Load(const MocapTake& take) {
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

}  // namespace vidx::composite
