// Positions by relaxation and their measurement (thesis §3.3.2.3): the
// overlap of a pedestrian's box with its blobs, shared among the pedestrians
// covering the same part of a blob; the relaxation that maximises it; and the
// Kalman update with the relaxed (or isolated) position.
#include "tracker/pedestrian_tracker.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "tracker/pedestrian_tracker_internal.h"

namespace vidx {
namespace {

constexpr double kEps = 1e-9;

}  // namespace

using pedestrian_internal::Contains;

bool PedestrianTracker::MeasureIsolated(Pedestrian& p, size_t i, const std::vector<Blob>& blobs,
                                        Eigen::Vector2d* foot) {
  if (!params_.options.relaxation.snap_isolated || p.blobs.empty()) return false;
  for (size_t j = 0; j < pedestrians_.size(); ++j) {
    if (j == i) continue;
    for (int b : pedestrians_[j].blobs) {
      if (std::find(p.blobs.begin(), p.blobs.end(), b) != p.blobs.end()) return false;  // Shared.
    }
  }
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (int b : p.blobs) {
    const BoxPx& box = blobs[static_cast<size_t>(b)].box;
    x0 = std::min(x0, box.x);
    y0 = std::min(y0, box.y);
    x1 = std::max(x1, box.Right());
    y1 = std::max(y1, box.Bottom());
  }
  const Eigen::Vector2d candidate(0.5 * (x0 + x1), y1);
  const BoxPx nominal = BoxAtFoot(candidate, 1.0);
  const double height_ratio = (y1 - y0) / nominal.h;
  const double width_ratio = (x1 - x0) / nominal.w;
  if (height_ratio < params_.options.relaxation.snap_min_height_ratio ||
      height_ratio > params_.options.relaxation.snap_max_height_ratio ||
      width_ratio < params_.options.relaxation.snap_min_width_ratio ||
      width_ratio > params_.options.relaxation.snap_max_width_ratio) {
    return false;
  }
  // The blobs look like this one whole person: their box is the measurement,
  // and their height refines the person's size.
  *foot = candidate;
  p.size_scale += params_.size_adaptation_rate * (height_ratio - p.size_scale);
  return true;
}

double PedestrianTracker::SharedOverlap(const BoxPx& box, const Blob& blob, const std::vector<BoxPx>& others,
                                        bool by_density) {
  if (IntersectionArea(box, blob.box) <= 0) return 0;
  // Cells of the arrangement of all boxes inside BB(blob); each cell is covered
  // by a fixed set of pedestrian boxes.
  // Reused from call to call (the relaxation makes thousands per frame).
  thread_local std::vector<double> xs, ys;
  xs.assign({blob.box.x, blob.box.Right()});
  ys.assign({blob.box.y, blob.box.Bottom()});
  auto add = [&](const BoxPx& b) {
    xs.push_back(std::clamp(b.x, blob.box.x, blob.box.Right()));
    xs.push_back(std::clamp(b.Right(), blob.box.x, blob.box.Right()));
    ys.push_back(std::clamp(b.y, blob.box.y, blob.box.Bottom()));
    ys.push_back(std::clamp(b.Bottom(), blob.box.y, blob.box.Bottom()));
  };
  add(box);
  for (const BoxPx& o : others) add(o);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  double total = 0;
  for (size_t i = 0; i + 1 < xs.size(); ++i) {
    const double cx = 0.5 * (xs[i] + xs[i + 1]);
    if (cx < box.x || cx >= box.Right()) continue;
    for (size_t j = 0; j + 1 < ys.size(); ++j) {
      const double cy = 0.5 * (ys[j] + ys[j + 1]);
      if (cy < box.y || cy >= box.Bottom()) continue;
      int n = 1;
      for (const BoxPx& o : others) n += Contains(o, cx, cy) ? 1 : 0;
      // §3.3.2.3: area x D(b) (or the blob's pixels in the cell), divided by
      // the number of pedestrians covering it.
      total += blob.AreaIn(BoxPx{xs[i], ys[j], xs[i + 1] - xs[i], ys[j + 1] - ys[j]}, by_density) / n;
    }
  }
  return total;
}

double PedestrianTracker::Overlap(const BoxPx& box, const Blob& blob) const {
  return blob.AreaIn(box, !params_.options.relaxation.pixel_overlap);
}

std::vector<BoxPx> PedestrianTracker::BoxesAtFeet(const std::vector<Eigen::Vector2d>& feet) const {
  std::vector<BoxPx> boxes;
  boxes.reserve(feet.size());
  for (size_t j = 0; j < feet.size(); ++j) boxes.push_back(BoxAtFoot(feet[j], pedestrians_[j].size_scale));
  return boxes;
}

double PedestrianTracker::Score(size_t i, const BoxPx& box, const std::vector<BoxPx>& boxes,
                                const std::vector<Blob>& blobs) const {
  double total = 0;
  thread_local std::vector<BoxPx> others;
  for (int b : pedestrians_[i].blobs) {
    others.clear();
    for (size_t j = 0; j < pedestrians_.size(); ++j) {
      if (j == i) continue;
      const auto& jb = pedestrians_[j].blobs;
      if (std::find(jb.begin(), jb.end(), b) != jb.end()) others.push_back(boxes[j]);
    }
    total += SharedOverlap(box, blobs[static_cast<size_t>(b)], others, !params_.options.relaxation.pixel_overlap);
  }
  return total;
}

void PedestrianTracker::Relax(const std::vector<Blob>& blobs, const std::vector<size_t>& active,
                              const std::vector<Eigen::Vector2d>& predicted, std::vector<Eigen::Vector2d>& feet) const {
  // §3.3.2.3: move each pedestrian by the step in the 8 directions, keep the
  // position with the largest overlap (ties: nearest to the prediction), update
  // all at once, halve the step.
  // The boxes at the feet, kept along with them: a box changes only with its
  // foot point (the size scales stay during the relaxation).
  std::vector<BoxPx> boxes = BoxesAtFeet(feet);
  for (int step = params_.relaxation_start_step_px; step >= params_.relaxation_end_step_px; step /= 2) {
    std::vector<Eigen::Vector2d> next = feet;
    std::vector<BoxPx> next_boxes = boxes;  // The others stay put during a step.
    for (size_t i : active) {
      Eigen::Vector2d best = feet[i];
      BoxPx best_box = boxes[i];
      double best_score = Score(i, best_box, boxes, blobs);
      double best_distance = (best - predicted[i]).norm();
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          if (dx == 0 && dy == 0) continue;
          const Eigen::Vector2d candidate = feet[i] + Eigen::Vector2d(dx, dy) * step;
          const BoxPx box = BoxAtFoot(candidate, pedestrians_[i].size_scale);
          const double score = Score(i, box, boxes, blobs);
          const double distance = (candidate - predicted[i]).norm();
          if (score > best_score + kEps || (score > best_score - kEps && distance < best_distance - kEps)) {
            best = candidate;
            best_box = box;
            best_score = score;
            best_distance = distance;
          }
        }
      }
      next[i] = best;
      next_boxes[i] = best_box;
    }
    feet = std::move(next);
    boxes = std::move(next_boxes);
    if (step == 1) break;
  }
}

void PedestrianTracker::Estimate(Pedestrian& p, const Eigen::Vector2d& measured_foot, double cover) {
  // §3.3.2.3: sigma inversely proportional to the covered fraction.
  const double sigma = params_.measurement_sigma_px / std::max(cover, params_.options.dynamics.min_cover_for_sigma);
  bool applied = false;
  const double gate_sq = model_ == PedestrianModel::k3D3D ? params_.options.dynamics.measurement_gate_sq_3d
                                                          : params_.options.dynamics.measurement_gate_sq_2d;
  if (model_ == PedestrianModel::k3D3D) {
    // (3.10): h(x) projects the ground point (x, y) into the image.
    const Camera* camera = camera_;
    applied = p.filter.UpdateExtended(
        measured_foot, sigma,
        [camera](const KalmanState& x, Eigen::Vector2d* z) {
          return camera->WorldToImage({x(0), x(2), 0}, z);
        },
        1e-3, gate_sq);
  } else {
    applied = p.filter.UpdateLinear(measured_foot, sigma, gate_sq);  // (3.9).
  }
  if (!applied && gate_sq > 0 && p.filter.last_innovation_sq() > gate_sq) {
    counters_["measurements_gated"] += 1;
  }
}

}  // namespace vidx
