// Pedestrian level of the tracker, thesis §3.3: rectangular patches with
// constant-velocity dynamics, related many-to-many to the tracked blobs.
//
// One Update() is one tracking cycle (§3.3.2):
//  1. pedestrian graph (3.5): a pedestrian keeps the blobs its blobs became;
//  2. prediction (3.6) of each Kalman filter;
//  3. positions by relaxation (§3.3.2.3): from the prediction, steps of
//     `relaxation_start_step_px` halved down to `relaxation_end_step_px`, each
//     pedestrian moves to the neighbour position that covers most of its blobs;
//     overlap = box intersection x blob density, divided among the pedestrians
//     whose boxes cover the same part of a shared blob (by default on the
//     blob's pixels instead of its density: pixel_overlap);
//  4. estimation (3.9) / EKF (3.10) with sigma = measurement_sigma_px / cover;
//  5. refinement rules a-e of §3.3.2.5.
// Additions to the thesis, each a PedestrianOptions field (tracker_options.h,
// documented there):
//  - relaxation.pixel_overlap: overlaps count each blob's own pixels, smoothed
//    (Blob::pixel_integral), instead of box intersection x blob density;
//  - relaxation.snap_isolated: a pedestrian alone on blobs of a person's size is measured
//    at their joint box (the relaxation leaves it free inside a larger blob box),
//    and its size adapts to that box's height;
//  - refinement.reacquire_growth_person_h_s: rule b searches a growing box while a
//    pedestrian has had no blobs (its prediction grows uncertain);
//  - refinement.duplicate_iou / duplicate_s: a pedestrian sitting on an older one is
//    deleted (the same person counted twice after rules c/d);
//  - refinement.group_cover_fraction: rule d's cover, stricter than rule c's 30%;
//  - dynamics.measurement_gate_sq_3d/_2d: a validation gate; a relaxed position too
//    far from the prediction (Mahalanobis) is not used;
//  - appearance.*: a colour histogram learnt while a pedestrian is alone; two
//    pedestrians whose histograms differ are two people standing together,
//    not a duplicate;
//    two that come apart on each other's people swap identities, and one
//    left on another person gets a new identity.
// Positions: the patch's reference point is its bottom centre ("foot point").
// 2-D dynamics: state [u, u', v, v'] in image px and px/s. 3-D dynamics: state
// [x, x', y, y'] on the ground in m and m/s, measured through the camera.
//
// Not thread-safe. Blob indices refer to the vector passed to the last Update().
// The cycle and rules are in pedestrian_tracker.cc, steps 3-4 in
// pedestrian_relaxation.cc, the colour appearance in pedestrian_appearance.cc.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/types.h"
#include "tracker/blob_extractor.h"
#include "tracker/blob_graph.h"
#include "tracker/camera.h"
#include "tracker/kalman.h"
#include "tracker/scene.h"
#include "tracker/tracker_params.h"

namespace vidx {

struct Pedestrian {
  int64_t id = 0;
  KalmanFilter filter{KalmanState::Zero(), KalmanCovariance::Identity()};
  Eigen::Vector2d foot_px = Eigen::Vector2d::Zero();   // Bottom centre of the box, px.
  BoxPx box;                                           // Current patch, px.
  std::vector<int> blobs;                              // Current blobs (indices), the pedestrian graph's edges.
  double covered_fraction = 0;                         // Shared overlap / box area, [0, 1].
  double absent_ms = 0;                                // Time since blobs last covered it.
  int age_frames = 0;                                  // Cycles since creation.
  int duplicate_frames = 0;                            // Consecutive cycles spent on top of an older pedestrian.
  double size_scale = 1.0;                             // This person's size relative to the model's average.
  std::optional<Eigen::Vector2d> ground_m;             // Ground position (with a camera).
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // px/s, or m/s with a camera.
  cv::Mat appearance;                  // Normalised HSV histogram (CV_32F), learnt while alone; may be empty.
  int appearance_frames = 0;           // Cycles it was learnt in.
  int appearance_mismatch_frames = 0;  // Cycles in a row alone with a histogram unlike its appearance.
  std::vector<int64_t> grouped_with;   // Ids of the pedestrians whose boxes overlapped it since it was last alone.
};

class PedestrianTracker {
 public:
  // `camera` may be null (then the 2d2d model runs); `scene` may be null.
  PedestrianTracker(const PedestrianParams& params, const Camera* camera, const SceneKnowledge* scene,
                    cv::Size image_size);

  // `bgr` (CV_8UC3) and `foreground` (CV_8UC1, non-zero = foreground) are
  // the frame the blobs come from, for the appearance model; either may be
  // empty (no appearance is learnt, the duplicate rule goes by boxes alone).
  void Update(const std::vector<Blob>& blobs, const BlobGraph& graph, double dt_s, const cv::Mat& bgr = cv::Mat(),
              const cv::Mat& foreground = cv::Mat());

  // Bhattacharyya distance in [0, 1] between two pedestrians' appearances, or
  // nullopt when either has fewer than appearance_min_frames of learning.
  std::optional<double> AppearanceDistance(const Pedestrian& a, const Pedestrian& b) const;

  const std::vector<Pedestrian>& pedestrians() const { return pedestrians_; }
  PedestrianModel model() const { return model_; }
  // Counters: pedestrians_created, pedestrians_created_group, deleted_absent, deleted_outside.
  const Summary& counters() const { return counters_; }

  // Shared overlap (§3.3.2.3) of a box with one blob when `others` are the boxes
  // of the other pedestrians that share the blob: integral over
  // box ∩ BB(blob) of D(blob) / (number of pedestrian boxes covering the point),
  // or, unless `by_density` (and when the blob has its pixel_integral), of the
  // blob's own pixels / that number.
  static double SharedOverlap(const BoxPx& box, const Blob& blob, const std::vector<BoxPx>& others,
                              bool by_density = false);

 private:
  // Patch standing at the foot point, its model size times `scale`.
  BoxPx BoxAtFoot(const Eigen::Vector2d& foot_px, double scale = 1.0) const;
  // Isolated pedestrians (§ extension): measure the foot point on the blobs'
  // box when it has a person's size; true if it did.
  bool MeasureIsolated(Pedestrian& p, size_t i, const std::vector<Blob>& blobs, Eigen::Vector2d* foot);
  Eigen::Vector2d FootFromState(const KalmanState& x) const;
  // Velocity of the foot point in the image, px/s.
  Eigen::Vector2d ImageVelocity(const Pedestrian& p) const;
  // Unshared overlap of §3.3.2.3, X(box, BB(b)) x D(b), or with pixel_overlap
  // the blob's smoothed pixels inside `box`.
  double Overlap(const BoxPx& box, const Blob& blob) const;
  // The box of every pedestrian j at feet[j].
  std::vector<BoxPx> BoxesAtFeet(const std::vector<Eigen::Vector2d>& feet) const;
  // Overlap of pedestrian i with its blobs when its box is `box` (BoxAtFoot of
  // a foot point at its size scale), sharing with the others in their `boxes`
  // (BoxesAtFeet).
  double Score(size_t i, const BoxPx& box, const std::vector<BoxPx>& boxes, const std::vector<Blob>& blobs) const;
  void Relax(const std::vector<Blob>& blobs, const std::vector<size_t>& active,
             const std::vector<Eigen::Vector2d>& predicted, std::vector<Eigen::Vector2d>& feet) const;
  void Estimate(Pedestrian& p, const Eigen::Vector2d& measured_foot, double cover);
  void SetOutputs(Pedestrian& p);
  void Refine(const std::vector<Blob>& blobs, double dt_s);
  // Learns the appearance of every pedestrian whose box no other one covers,
  // after the identity rules (swap, change) that the appearances call for.
  void UpdateAppearance(const cv::Mat& bgr, const cv::Mat& foreground);
  bool CreateFromFreeBlobs(const std::vector<Blob>& blobs);
  bool CreateInGroupBlob(const std::vector<Blob>& blobs);
  // A pedestrian standing at `foot`; with 3-D dynamics the foot point must be on
  // the ground (callers check ImageToGround before keeping it).
  Pedestrian NewPedestrian(const Eigen::Vector2d& foot, const Eigen::Vector2d& velocity_px) const;
  // The foot point where `candidate` settles when it is relaxed alone among
  // the pedestrians, who stay where they are; it is not kept.
  Eigen::Vector2d RelaxCandidate(const std::vector<Blob>& blobs, const Pedestrian& candidate);
  // false when 3-D dynamics need the foot point on the ground and it is not.
  bool CanStandAt(const Eigen::Vector2d& foot) const;
  // Adds a pedestrian standing at `foot` on `blobs` with a new identity,
  // counted under `counter`.
  void AddNewPedestrian(const Eigen::Vector2d& foot, const Eigen::Vector2d& velocity_px, std::vector<int> blobs,
                        const char* counter);

  PedestrianParams params_;
  const Camera* camera_;
  const SceneKnowledge* scene_;
  cv::Size image_size_;
  PedestrianModel model_;
  double fixed_width_px_;
  double fixed_height_px_;
  std::vector<Pedestrian> pedestrians_;
  int64_t next_id_ = 1;
  Summary counters_;
};

}  // namespace vidx
