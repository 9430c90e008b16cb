// The take library of the composite scenes (synth/composite_scene.h): mocap
// takes resampled at the scene's frame rate, with what placing a person needs
// (ground, facing, travel, stature) and, for in-place gestures, the part of
// the take that moves. Internal to synth/.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/status.h"
#include "synth/figure_body.h"
#include "synth/mocap_dataset.h"

namespace vidx::composite {

using figure_body::Pose;

// A 64-bit mix of two values (take choice and looks from the scene's seed).
uint64_t Mix(uint64_t a, uint64_t b);

// Rotation about the vertical (Y) taking horizontal direction `from` to `to`.
Eigen::Matrix3d YawBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

// How far the head's centre sits above the Head joint for appearance `a`, cm.
double HeadAboveJointCm(const FigureAppearance& a);

// One take resampled at the scene's frame rate, with what placement needs.
struct TakeData {
  std::string file;         // Relative to the mocap folder.
  std::vector<Pose> poses;  // Take coordinates, cm, Y up.
  double ground_y = 0;      // Lowest foot point over the take.
  Eigen::Vector3d travel;   // Horizontal hips displacement, first to last frame.
  Eigen::Vector3d facing;   // Horizontal unit facing direction (mean over the take).
  bool in_place = false;
  double stature_cm = 170;  // 95th percentile of head top above the ground.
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
void ActiveWindow(const TakeData& take, double share, int min_frames, int* w0, int* w1);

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
  StatusOr<const TakeData*> Pick(const std::string& label, uint64_t seed);

 private:
  StatusOr<const TakeData*> Load(const MocapTake& take);

  std::vector<MocapTake> index_;
  double fps_;
  double in_place_cm_;
  GestureRule gesture_;
  std::map<std::string, std::unique_ptr<TakeData>> cache_;
};

}  // namespace vidx::composite
