#include "tracker/pedestrian_tracker.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "tracker/pedestrian_tracker_internal.h"

namespace vidx {

using pedestrian_internal::Contains;
using pedestrian_internal::InsideFraction;

PedestrianTracker::PedestrianTracker(const PedestrianParams& params, const Camera* camera, const SceneKnowledge* scene,
                                     cv::Size image_size)
    : params_(params), camera_(camera), scene_(scene), image_size_(image_size) {
  model_ = PedestrianModel::k2D2D;
  if (camera_ != nullptr) {
    model_ = params_.options.model;
  }
  fixed_width_px_ = params_.fixed_width_px;
  fixed_height_px_ = params_.fixed_height_px;
  // 2-D shape with a camera: the projection of an average pedestrian standing
  // near the middle of the scene (§3.3.1, model 1).
  if (camera_ != nullptr) {
    const auto box = camera_->ExpectedBoxAtFoot(Eigen::Vector2d(0.5 * image_size.width, 0.5 * image_size.height),
                                                params_.options.object_height_m, params_.options.object_width_m);
    if (box && box->h > 1) {
      fixed_width_px_ = box->w;
      fixed_height_px_ = box->h;
    }
  }
}

BoxPx PedestrianTracker::BoxAtFoot(const Eigen::Vector2d& foot, double scale) const {
  double w = fixed_width_px_, h = fixed_height_px_;
  if (model_ != PedestrianModel::k2D2D) {
    // 3-D shape: the projection of an average pedestrian standing there.
    const auto box = camera_->ExpectedBoxAtFoot(foot, params_.options.object_height_m, params_.options.object_width_m);
    if (box && box->h >= 1 && box->h < 4.0 * image_size_.height) {
      w = box->w;
      h = box->h;
    }
  }
  w *= scale;
  h *= scale;
  return {foot.x() - 0.5 * w, foot.y() - h, w, h};
}

Eigen::Vector2d PedestrianTracker::FootFromState(const KalmanState& x) const {
  if (model_ == PedestrianModel::k3D3D) {
    Eigen::Vector2d pixel;
    if (camera_->WorldToImage({x(0), x(2), 0}, &pixel)) return pixel;
    return {-1e6, -1e6};  // Behind the camera: out of view, deleted by rule (e).
  }
  return {x(0), x(2)};
}

Eigen::Vector2d PedestrianTracker::ImageVelocity(const Pedestrian& p) const {
  const KalmanState& x = p.filter.state();
  if (model_ != PedestrianModel::k3D3D) return {x(1), x(3)};
  constexpr double kDt = 0.1;
  return (FootFromState(TransitionMatrix(kDt) * x) - FootFromState(x)) / kDt;
}

void PedestrianTracker::SetOutputs(Pedestrian& p) {
  const KalmanState& x = p.filter.state();
  p.foot_px = FootFromState(x);
  p.box = BoxAtFoot(p.foot_px, p.size_scale);
  p.ground_m.reset();
  if (model_ == PedestrianModel::k3D3D) {
    p.ground_m = Eigen::Vector2d(x(0), x(2));
    p.velocity = Eigen::Vector2d(x(1), x(3));
  } else if (camera_ != nullptr) {
    // Ground position of the foot point; ground velocity from the image velocity
    // by back-projecting the point reached in 0.1 s.
    Eigen::Vector2d g0, g1;
    const Eigen::Vector2d v(x(1), x(3));
    if (camera_->ImageToGround(p.foot_px, &g0) && camera_->ImageToGround(p.foot_px + 0.1 * v, &g1)) {
      p.ground_m = g0;
      p.velocity = (g1 - g0) / 0.1;
    } else {
      p.velocity = v;
    }
  } else {
    p.velocity = Eigen::Vector2d(x(1), x(3));
  }
}

Pedestrian PedestrianTracker::NewPedestrian(const Eigen::Vector2d& foot, const Eigen::Vector2d& velocity_px) const {
  Pedestrian p;
  p.id = 0;
  KalmanState x;
  KalmanCovariance cov = KalmanCovariance::Zero();
  Eigen::Vector2d ground;
  if (model_ == PedestrianModel::k3D3D && camera_->ImageToGround(foot, &ground)) {
    Eigen::Vector2d ahead = ground;
    camera_->ImageToGround(foot + 0.1 * velocity_px, &ahead);
    const Eigen::Vector2d v = (ahead - ground) / 0.1;
    x << ground.x(), v.x(), ground.y(), v.y();
    const double sp = params_.options.dynamics.initial_position_sigma_m,
                 sv = params_.options.dynamics.initial_velocity_sigma_m;
    cov.diagonal() << sp * sp, sv * sv, sp * sp, sv * sv;
  } else {
    x << foot.x(), velocity_px.x(), foot.y(), velocity_px.y();
    const double sp = params_.initial_position_sigma_px, sv = params_.initial_velocity_sigma_px;
    cov.diagonal() << sp * sp, sv * sv, sp * sp, sv * sv;
  }
  p.filter = KalmanFilter(x, cov);
  p.foot_px = foot;
  p.box = BoxAtFoot(foot);
  return p;
}

void PedestrianTracker::Update(const std::vector<Blob>& blobs, const BlobGraph& graph, double dt_s, const cv::Mat& bgr,
                               const cv::Mat& foreground) {
  // 1. Pedestrian graph (3.5): EP_i = {(p, u) | (u, v) in E_i and (p, v) in EP_{i-1}}.
  for (Pedestrian& p : pedestrians_) {
    std::vector<int> next;
    for (int previous : p.blobs) {
      if (previous < 0 || static_cast<size_t>(previous) >= graph.previous_neighbors.size()) continue;
      for (int v : graph.previous_neighbors[static_cast<size_t>(previous)]) next.push_back(v);
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    p.blobs = std::move(next);
  }

  // 2. Prediction (3.6).
  const double q = model_ == PedestrianModel::k3D3D ? params_.options.dynamics.acceleration_variance_m
                                                    : params_.acceleration_variance_px;
  std::vector<Eigen::Vector2d> predicted(pedestrians_.size());
  for (size_t i = 0; i < pedestrians_.size(); ++i) {
    pedestrians_[i].filter.Predict(dt_s, q);
    predicted[i] = FootFromState(pedestrians_[i].filter.state());
  }

  // 3. Positions by relaxation (§3.3.2.3), for pedestrians that have blobs.
  std::vector<size_t> active;
  for (size_t i = 0; i < pedestrians_.size(); ++i) {
    if (!pedestrians_[i].blobs.empty()) active.push_back(i);
  }
  std::vector<Eigen::Vector2d> feet = predicted;
  Relax(blobs, active, predicted, feet);

  // 4. Estimation (3.9)/(3.10).
  std::vector<BoxPx> boxes = BoxesAtFeet(feet);
  for (size_t i : active) {
    Pedestrian& p = pedestrians_[i];
    Eigen::Vector2d isolated_foot;
    if (MeasureIsolated(p, i, blobs, &isolated_foot)) {
      Estimate(p, isolated_foot, 1.0);
      boxes[i] = BoxAtFoot(feet[i], p.size_scale);  // Its size scale changed.
      continue;
    }
    const double area = boxes[i].Area();
    const double cover = area > 0 ? Score(i, boxes[i], boxes, blobs) / area : 0;
    Estimate(p, feet[i], cover);
  }
  for (Pedestrian& p : pedestrians_) {
    SetOutputs(p);
    ++p.age_frames;
  }

  // Not in the thesis: colour appearance of the pedestrians that are alone.
  if (!bgr.empty()) UpdateAppearance(bgr, foreground);

  // 5. Refinement (§3.3.2.5).
  Refine(blobs, dt_s);

  // Covered fraction and absence, with the final boxes.
  std::vector<Eigen::Vector2d> final_feet;
  for (const Pedestrian& p : pedestrians_) final_feet.push_back(p.foot_px);
  const std::vector<BoxPx> final_boxes = BoxesAtFeet(final_feet);
  for (size_t i = 0; i < pedestrians_.size(); ++i) {
    Pedestrian& p = pedestrians_[i];
    const double area = p.box.Area();
    p.covered_fraction = area > 0 ? std::min(1.0, Score(i, final_boxes[i], final_boxes, blobs) / area) : 0;
    if (p.blobs.empty()) {
      p.absent_ms += dt_s * 1000.0;
    } else {
      p.absent_ms = 0;
    }
  }
}

void PedestrianTracker::Refine(const std::vector<Blob>& blobs, double dt_s) {
  // a. Release blobs whose overlap fell below release_fraction of both sizes.
  for (Pedestrian& p : pedestrians_) {
    std::vector<int> kept;
    for (int b : p.blobs) {
      const Blob& blob = blobs[static_cast<size_t>(b)];
      const double overlap = Overlap(p.box, blob);
      const bool release = overlap < params_.options.refinement.release_fraction * p.box.Area() &&
                           overlap < params_.options.refinement.release_fraction * blob.area_px;
      if (!release) kept.push_back(b);
    }
    p.blobs = std::move(kept);
  }

  // b. Re-acquire free blobs that overlap a pedestrian by more than acquire_fraction of either.
  std::vector<int> owners(blobs.size(), 0);
  for (const Pedestrian& p : pedestrians_) {
    for (int b : p.blobs) ++owners[static_cast<size_t>(b)];
  }
  for (size_t b = 0; b < blobs.size(); ++b) {
    if (owners[b] > 0) continue;
    for (Pedestrian& p : pedestrians_) {
      // A pedestrian lost for a while searches a larger box (not in the thesis).
      BoxPx search = p.box;
      if (p.blobs.empty() && p.absent_ms > 0) {
        const double grow = params_.reacquire_growth_px_per_s * (p.absent_ms + dt_s * 1000.0) / 1000.0;
        search = {p.box.x - grow, p.box.y - grow, p.box.w + 2 * grow, p.box.h + 2 * grow};
      }
      const double overlap = Overlap(search, blobs[b]);
      if (overlap > params_.options.refinement.acquire_fraction * p.box.Area() ||
          overlap > params_.options.refinement.acquire_fraction * blobs[b].area_px) {
        p.blobs.push_back(static_cast<int>(b));
        std::sort(p.blobs.begin(), p.blobs.end());
      }
    }
  }

  // c. New pedestrians from clusters of free, old-enough blobs.
  while (CreateFromFreeBlobs(blobs)) {
  }
  // d. One extra pedestrian for a group blob that can hold more.
  if (params_.options.refinement.group_split) CreateInGroupBlob(blobs);

  // Not in the thesis: a pedestrian sitting on an older one for duplicate_frames
  // cycles is the same person twice.
  for (size_t i = 0; i < pedestrians_.size(); ++i) {
    bool on_older = false;
    for (size_t j = 0; j < pedestrians_.size(); ++j) {
      if (j != i && pedestrians_[j].id < pedestrians_[i].id &&
          IoU(pedestrians_[i].box, pedestrians_[j].box) > params_.options.refinement.duplicate_iou &&
          (ImageVelocity(pedestrians_[i]) - ImageVelocity(pedestrians_[j])).norm() < params_.duplicate_max_speed_px_s) {
        // Two people who each looked different while alone are not one.
        const std::optional<double> distance = AppearanceDistance(pedestrians_[i], pedestrians_[j]);
        if (distance && *distance > params_.options.appearance.duplicate_min_distance) {
          counters_["duplicates_kept_by_appearance"] += 1;
          continue;
        }
        on_older = true;
      }
    }
    pedestrians_[i].duplicate_frames = on_older ? pedestrians_[i].duplicate_frames + 1 : 0;
  }

  // e. Delete pedestrians that left the view or were not covered for too long.
  std::vector<Pedestrian> kept;
  for (Pedestrian& p : pedestrians_) {
    const double absent_ms = p.blobs.empty() ? p.absent_ms + dt_s * 1000.0 : 0.0;
    if (p.duplicate_frames >= params_.duplicate_frames) {
      counters_["pedestrians_deleted_duplicate"] += 1;
    } else if (InsideFraction(p.box, image_size_) < params_.options.refinement.min_inside_fraction) {
      counters_["pedestrians_deleted_outside"] += 1;
    } else if (absent_ms > params_.max_absence_ms) {
      counters_["pedestrians_deleted_absent"] += 1;
    } else {
      kept.push_back(std::move(p));
    }
  }
  pedestrians_ = std::move(kept);
}

bool PedestrianTracker::CreateFromFreeBlobs(const std::vector<Blob>& blobs) {
  std::vector<bool> owned(blobs.size(), false);
  for (const Pedestrian& p : pedestrians_) {
    for (int b : p.blobs) owned[static_cast<size_t>(b)] = true;
  }
  std::vector<int> free_blobs;
  for (size_t b = 0; b < blobs.size(); ++b) {
    if (!owned[b] && blobs[b].age_frames >= params_.min_blob_age_frames) {
      free_blobs.push_back(static_cast<int>(b));
    }
  }
  std::sort(free_blobs.begin(), free_blobs.end(), [&](int a, int b) {
    return blobs[static_cast<size_t>(a)].area_px > blobs[static_cast<size_t>(b)].area_px;
  });
  for (int seed : free_blobs) {
    const Blob& blob = blobs[static_cast<size_t>(seed)];
    // A candidate standing on the seed blob's bottom centre, relaxed alone over
    // the cluster of free blobs, then tested for the 30% cover of rule c.
    Pedestrian candidate = NewPedestrian({blob.box.CenterX(), blob.box.Bottom()}, {0, 0});
    candidate.blobs = free_blobs;
    const Eigen::Vector2d foot = RelaxCandidate(blobs, candidate);
    const BoxPx box = BoxAtFoot(foot);
    double overlap = 0;
    std::vector<int> members;
    Eigen::Vector2d velocity(0, 0);
    for (int b : free_blobs) {
      const Blob& fb = blobs[static_cast<size_t>(b)];
      const double o = Overlap(box, fb);
      overlap += o;
      if (o > params_.options.refinement.acquire_fraction * box.Area() ||
          o > params_.options.refinement.acquire_fraction * fb.area_px) {
        members.push_back(b);
        velocity += Eigen::Vector2d(fb.velocity_x, fb.velocity_y);
      }
    }
    const bool allowed = scene_ == nullptr || scene_->AllowsEntryAt(foot.x(), foot.y());
    if (members.empty() || !allowed || box.Area() <= 0 ||
        overlap < params_.options.refinement.create_cover_fraction * box.Area() ||
        InsideFraction(box, image_size_) < params_.options.refinement.min_inside_fraction || !CanStandAt(foot)) {
      continue;
    }
    // Initial velocity: the average of the blobs' velocities (rule c).
    velocity /= static_cast<double>(members.size());
    AddNewPedestrian(foot, velocity, members, "pedestrians_created");
    return true;
  }
  return false;
}

Eigen::Vector2d PedestrianTracker::RelaxCandidate(const std::vector<Blob>& blobs, const Pedestrian& candidate) {
  pedestrians_.push_back(candidate);
  const size_t i = pedestrians_.size() - 1;
  std::vector<Eigen::Vector2d> feet;
  for (const Pedestrian& p : pedestrians_) feet.push_back(p.foot_px);
  const std::vector<Eigen::Vector2d> start = feet;
  Relax(blobs, {i}, start, feet);
  pedestrians_.pop_back();
  return feet[i];
}

bool PedestrianTracker::CanStandAt(const Eigen::Vector2d& foot) const {
  Eigen::Vector2d ground;
  return model_ != PedestrianModel::k3D3D || camera_->ImageToGround(foot, &ground);
}

void PedestrianTracker::AddNewPedestrian(const Eigen::Vector2d& foot, const Eigen::Vector2d& velocity_px,
                                         std::vector<int> blobs, const char* counter) {
  Pedestrian p = NewPedestrian(foot, velocity_px);
  p.id = next_id_++;
  p.blobs = std::move(blobs);
  SetOutputs(p);
  pedestrians_.push_back(std::move(p));
  counters_[counter] += 1;
}

bool PedestrianTracker::CreateInGroupBlob(const std::vector<Blob>& blobs) {
  for (size_t b = 0; b < blobs.size(); ++b) {
    const Blob& blob = blobs[b];
    if (blob.age_frames < params_.min_blob_age_frames) continue;
    std::vector<size_t> sharing;
    for (size_t j = 0; j < pedestrians_.size(); ++j) {
      const auto& jb = pedestrians_[j].blobs;
      if (std::find(jb.begin(), jb.end(), static_cast<int>(b)) != jb.end()) sharing.push_back(j);
    }
    if (sharing.empty()) continue;
    // Try a new patch at the blob's left and right ends; keep the better one.
    const BoxPx probe = BoxAtFoot({blob.box.CenterX(), blob.box.Bottom()});
    const double half_w = 0.5 * probe.w;
    std::vector<BoxPx> others;
    for (size_t j : sharing) others.push_back(pedestrians_[j].box);
    double best_cover = 0;
    Eigen::Vector2d best_foot;
    for (double fx : {blob.box.x + half_w, blob.box.Right() - half_w}) {
      Pedestrian candidate = NewPedestrian({fx, blob.box.Bottom()}, {0, 0});
      candidate.blobs = {static_cast<int>(b)};
      const Eigen::Vector2d foot = RelaxCandidate(blobs, candidate);
      const BoxPx box = BoxAtFoot(foot);
      // The new patch must be covered by the part of the blob the others leave free.
      double free_overlap = 0;
      {
        std::vector<double> xs = {box.x, box.Right()}, ys = {box.y, box.Bottom()};
        for (const BoxPx& o : others) {
          xs.push_back(std::clamp(o.x, box.x, box.Right()));
          xs.push_back(std::clamp(o.Right(), box.x, box.Right()));
          ys.push_back(std::clamp(o.y, box.y, box.Bottom()));
          ys.push_back(std::clamp(o.Bottom(), box.y, box.Bottom()));
        }
        std::sort(xs.begin(), xs.end());
        std::sort(ys.begin(), ys.end());
        for (size_t ix = 0; ix + 1 < xs.size(); ++ix) {
          for (size_t iy = 0; iy + 1 < ys.size(); ++iy) {
            const double cx = 0.5 * (xs[ix] + xs[ix + 1]), cy = 0.5 * (ys[iy] + ys[iy + 1]);
            if (!Contains(blob.box, cx, cy)) continue;
            bool covered = false;
            for (const BoxPx& o : others) covered = covered || Contains(o, cx, cy);
            if (!covered) {
              free_overlap += Overlap(BoxPx{xs[ix], ys[iy], xs[ix + 1] - xs[ix], ys[iy + 1] - ys[iy]}, blob);
            }
          }
        }
      }
      const double cover = box.Area() > 0 ? free_overlap / box.Area() : 0;
      if (cover > best_cover) {
        best_cover = cover;
        best_foot = foot;
      }
    }
    if (best_cover <
        std::max(params_.options.refinement.create_cover_fraction, params_.options.refinement.group_cover_fraction))
      continue;
    if (!CanStandAt(best_foot)) continue;
    AddNewPedestrian(best_foot, {blob.velocity_x, blob.velocity_y}, {static_cast<int>(b)}, "pedestrians_created_group");
    return true;  // One per cycle (rule d selects one blob).
  }
  return false;
}

}  // namespace vidx
