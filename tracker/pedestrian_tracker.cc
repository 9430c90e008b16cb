#include "tracker/pedestrian_tracker.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "core/check.h"

namespace vidx {
namespace {

constexpr double kEps = 1e-9;

bool Contains(const BoxPx& b, double x, double y) {
  return x >= b.x && x < b.Right() && y >= b.y && y < b.Bottom();
}

// Share of the box inside the image.
double InsideFraction(const BoxPx& box, cv::Size size) {
  if (box.Area() <= 0) return 0;
  const BoxPx image{0, 0, static_cast<double>(size.width), static_cast<double>(size.height)};
  return IntersectionArea(box, image) / box.Area();
}

// Bhattacharyya distance in [0, 1] between two normalised histograms.
double HistogramDistance(const cv::Mat& a, const cv::Mat& b) {
  return cv::compareHist(a, b, cv::HISTCMP_BHATTACHARYYA);
}

// Normalised HSV histogram of the foreground in `box`; empty when too little is seen.
cv::Mat BoxHistogram(const BoxPx& box, const cv::Mat& bgr, const cv::Mat& foreground) {
  const cv::Rect frame_rect(0, 0, bgr.cols, bgr.rows);
  const cv::Rect rect = cv::Rect(static_cast<int>(std::floor(box.x)), static_cast<int>(std::floor(box.y)),
                                 static_cast<int>(std::ceil(box.w)), static_cast<int>(std::ceil(box.h))) &
                        frame_rect;
  if (rect.area() < 16) return cv::Mat();
  const cv::Mat mask = foreground.empty() ? cv::Mat() : foreground(rect);
  if (!mask.empty() && cv::countNonZero(mask) < 16) return cv::Mat();
  cv::Mat hsv;
  cv::cvtColor(bgr(rect), hsv, cv::COLOR_BGR2HSV);
  // Hue x saturation x value: value keeps dark and light clothes of low
  // saturation (and gray video) apart.
  const int channels[] = {0, 1, 2};
  const int bins[] = {8, 4, 4};
  const float hue_range[] = {0, 180};
  const float unit_range[] = {0, 256};
  const float* ranges[] = {hue_range, unit_range, unit_range};
  cv::Mat histogram;
  cv::calcHist(&hsv, 1, channels, mask, histogram, 3, bins, ranges);
  const double total = cv::sum(histogram)[0];
  if (total <= 0) return cv::Mat();
  histogram /= total;
  return histogram;
}

}  // namespace

PedestrianTracker::PedestrianTracker(const PedestrianParams& options, const Camera* camera,
                                     const SceneKnowledge* scene, cv::Size image_size)
    : options_(options), camera_(camera), scene_(scene), image_size_(image_size) {
  model_ = PedestrianModel::k2D2D;
  if (camera_ != nullptr) {
    model_ = options_.model;
  }
  fixed_width_px_ = options_.fixed_width_px;
  fixed_height_px_ = options_.fixed_height_px;
  // 2-D shape with a camera: the projection of an average pedestrian standing
  // near the middle of the scene (§3.3.1, model 1).
  if (camera_ != nullptr) {
    const auto box = camera_->ExpectedBoxAtFoot(
        Eigen::Vector2d(0.5 * image_size.width, 0.5 * image_size.height), options_.object_height_m,
        options_.object_width_m);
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
    const auto box = camera_->ExpectedBoxAtFoot(foot, options_.object_height_m, options_.object_width_m);
    if (box && box->h >= 1 && box->h < 4.0 * image_size_.height) {
      w = box->w;
      h = box->h;
    }
  }
  w *= scale;
  h *= scale;
  return {foot.x() - 0.5 * w, foot.y() - h, w, h};
}

bool PedestrianTracker::MeasureIsolated(Pedestrian& p, size_t i, const std::vector<Blob>& blobs,
                                        Eigen::Vector2d* foot) {
  if (!options_.snap_isolated || p.blobs.empty()) return false;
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
  if (height_ratio < options_.snap_min_height_ratio || height_ratio > options_.snap_max_height_ratio ||
      width_ratio < options_.snap_min_width_ratio || width_ratio > options_.snap_max_width_ratio) {
    return false;
  }
  // The blobs look like this one whole person: their box is the measurement,
  // and their height refines the person's size.
  *foot = candidate;
  p.size_scale += options_.size_adaptation_rate * (height_ratio - p.size_scale);
  return true;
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
  return blob.AreaIn(box, !options_.pixel_overlap);
}

std::vector<BoxPx> PedestrianTracker::BoxesAtFeet(const std::vector<Eigen::Vector2d>& feet) const {
  std::vector<BoxPx> boxes;
  boxes.reserve(feet.size());
  for (size_t j = 0; j < feet.size(); ++j) boxes.push_back(BoxAtFoot(feet[j], pedestrians_[j].size_scale));
  return boxes;
}

double PedestrianTracker::Score(size_t i, const Eigen::Vector2d& foot, const std::vector<BoxPx>& boxes,
                                const std::vector<Blob>& blobs) const {
  const BoxPx box = BoxAtFoot(foot, pedestrians_[i].size_scale);
  double total = 0;
  thread_local std::vector<BoxPx> others;
  for (int b : pedestrians_[i].blobs) {
    others.clear();
    for (size_t j = 0; j < pedestrians_.size(); ++j) {
      if (j == i) continue;
      const auto& jb = pedestrians_[j].blobs;
      if (std::find(jb.begin(), jb.end(), b) != jb.end()) others.push_back(boxes[j]);
    }
    total += SharedOverlap(box, blobs[static_cast<size_t>(b)], others, !options_.pixel_overlap);
  }
  return total;
}

void PedestrianTracker::Relax(const std::vector<Blob>& blobs, const std::vector<size_t>& active,
                              const std::vector<Eigen::Vector2d>& predicted,
                              std::vector<Eigen::Vector2d>& feet) const {
  // §3.3.2.3: move each pedestrian by the step in the 8 directions, keep the
  // position with the largest overlap (ties: nearest to the prediction), update
  // all at once, halve the step.
  for (int step = options_.relaxation_start_step_px; step >= options_.relaxation_end_step_px;
       step /= 2) {
    std::vector<Eigen::Vector2d> next = feet;
    const std::vector<BoxPx> boxes = BoxesAtFeet(feet);  // The others stay put during a step.
    for (size_t i : active) {
      Eigen::Vector2d best = feet[i];
      double best_score = Score(i, best, boxes, blobs);
      double best_distance = (best - predicted[i]).norm();
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          if (dx == 0 && dy == 0) continue;
          const Eigen::Vector2d candidate = feet[i] + Eigen::Vector2d(dx, dy) * step;
          const double score = Score(i, candidate, boxes, blobs);
          const double distance = (candidate - predicted[i]).norm();
          if (score > best_score + kEps ||
              (score > best_score - kEps && distance < best_distance - kEps)) {
            best = candidate;
            best_score = score;
            best_distance = distance;
          }
        }
      }
      next[i] = best;
    }
    feet = std::move(next);
    if (step == 1) break;
  }
}

void PedestrianTracker::Estimate(Pedestrian& p, const Eigen::Vector2d& measured_foot, double cover) {
  // §3.3.2.3: sigma inversely proportional to the covered fraction.
  const double sigma = options_.measurement_sigma_px / std::max(cover, options_.min_cover_for_sigma);
  bool applied = false;
  const double gate_sq =
      model_ == PedestrianModel::k3D3D ? options_.measurement_gate_sq_3d : options_.measurement_gate_sq_2d;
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

Pedestrian PedestrianTracker::NewPedestrian(const Eigen::Vector2d& foot,
                                            const Eigen::Vector2d& velocity_px) const {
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
    const double sp = options_.initial_position_sigma_m, sv = options_.initial_velocity_sigma_m;
    cov.diagonal() << sp * sp, sv * sv, sp * sp, sv * sv;
  } else {
    x << foot.x(), velocity_px.x(), foot.y(), velocity_px.y();
    const double sp = options_.initial_position_sigma_px, sv = options_.initial_velocity_sigma_px;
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
  const double q = model_ == PedestrianModel::k3D3D ? options_.acceleration_variance_m
                                                    : options_.acceleration_variance_px;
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
  for (size_t i : active) {
    Pedestrian& p = pedestrians_[i];
    Eigen::Vector2d isolated_foot;
    if (MeasureIsolated(p, i, blobs, &isolated_foot)) {
      Estimate(p, isolated_foot, 1.0);
      continue;
    }
    const double area = BoxAtFoot(feet[i], p.size_scale).Area();
    const double cover = area > 0 ? Score(i, feet[i], BoxesAtFeet(feet), blobs) / area : 0;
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
    p.covered_fraction = area > 0 ? std::min(1.0, Score(i, p.foot_px, final_boxes, blobs) / area) : 0;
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
      const bool release = overlap < options_.release_fraction * p.box.Area() &&
                           overlap < options_.release_fraction * blob.area_px;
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
        const double grow = options_.reacquire_growth_px_per_s * (p.absent_ms + dt_s * 1000.0) / 1000.0;
        search = {p.box.x - grow, p.box.y - grow, p.box.w + 2 * grow, p.box.h + 2 * grow};
      }
      const double overlap = Overlap(search, blobs[b]);
      if (overlap > options_.acquire_fraction * p.box.Area() ||
          overlap > options_.acquire_fraction * blobs[b].area_px) {
        p.blobs.push_back(static_cast<int>(b));
        std::sort(p.blobs.begin(), p.blobs.end());
      }
    }
  }

  // c. New pedestrians from clusters of free, old-enough blobs.
  while (CreateFromFreeBlobs(blobs)) {
  }
  // d. One extra pedestrian for a group blob that can hold more.
  if (options_.group_split) CreateInGroupBlob(blobs);

  // Not in the thesis: a pedestrian sitting on an older one for duplicate_frames
  // cycles is the same person twice.
  for (size_t i = 0; i < pedestrians_.size(); ++i) {
    bool on_older = false;
    for (size_t j = 0; j < pedestrians_.size(); ++j) {
      if (j != i && pedestrians_[j].id < pedestrians_[i].id &&
          IoU(pedestrians_[i].box, pedestrians_[j].box) > options_.duplicate_iou &&
          (ImageVelocity(pedestrians_[i]) - ImageVelocity(pedestrians_[j])).norm() <
              options_.duplicate_max_speed_px_s) {
        // Two people who each looked different while alone are not one.
        const std::optional<double> distance = AppearanceDistance(pedestrians_[i], pedestrians_[j]);
        if (distance && *distance > options_.duplicate_min_appearance_distance) {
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
    if (p.duplicate_frames >= options_.duplicate_frames) {
      counters_["pedestrians_deleted_duplicate"] += 1;
    } else if (InsideFraction(p.box, image_size_) < options_.min_inside_fraction) {
      counters_["pedestrians_deleted_outside"] += 1;
    } else if (absent_ms > options_.max_absence_ms) {
      counters_["pedestrians_deleted_absent"] += 1;
    } else {
      kept.push_back(std::move(p));
    }
  }
  pedestrians_ = std::move(kept);
}

void PedestrianTracker::UpdateAppearance(const cv::Mat& bgr, const cv::Mat& foreground) {
  VIDX_CHECK(bgr.type() == CV_8UC3) << "appearance needs a BGR frame";
  VIDX_CHECK(foreground.empty() || (foreground.type() == CV_8UC1 && foreground.size() == bgr.size()))
      << "foreground mask must be CV_8UC1 of the frame's size";
  const size_t n = pedestrians_.size();
  auto learnt = [&](const Pedestrian& p) { return p.appearance_frames >= options_.appearance_min_frames; };
  // 1. Who is alone, and the frame's histogram of each pedestrian alone;
  //    the others note whom they are grouped with.
  std::vector<cv::Mat> histogram(n);
  std::vector<bool> alone(n, false);
  std::vector<bool> in_view(n, false);  // Alone with its box wholly in view: the identity rules apply.
  for (size_t i = 0; i < n; ++i) {
    Pedestrian& p = pedestrians_[i];
    if (p.blobs.empty() || p.box.Area() <= 0) continue;
    double covered_by_others = 0;
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double shared = IntersectionArea(p.box, pedestrians_[j].box);
      covered_by_others += shared;
      if (shared > 0 && std::find(p.grouped_with.begin(), p.grouped_with.end(), pedestrians_[j].id) ==
                            p.grouped_with.end()) {
        p.grouped_with.push_back(pedestrians_[j].id);
      }
    }
    if (covered_by_others > options_.appearance_max_overlap * p.box.Area()) continue;
    alone[i] = true;
    histogram[i] = BoxHistogram(p.box, bgr, foreground);
    in_view[i] = !histogram[i].empty() && InsideFraction(p.box, image_size_) >= 0.999;
  }
  // 2. Pedestrians that were grouped and are apart again: swapped identities?
  for (size_t i = 0; i < n; ++i) {
    Pedestrian& p = pedestrians_[i];
    if (!alone[i]) continue;
    for (int64_t other : p.grouped_with) {
      size_t j = 0;
      while (j < n && pedestrians_[j].id != other) ++j;
      if (j == n || !alone[j] || !in_view[i] || !in_view[j]) continue;
      Pedestrian& q = pedestrians_[j];
      q.grouped_with.erase(std::remove(q.grouped_with.begin(), q.grouped_with.end(), p.id), q.grouped_with.end());
      if (!learnt(p) || !learnt(q)) continue;
      const double keep = HistogramDistance(p.appearance, histogram[i]) + HistogramDistance(q.appearance, histogram[j]);
      const double swap = HistogramDistance(p.appearance, histogram[j]) + HistogramDistance(q.appearance, histogram[i]);
      if (keep - swap <= options_.appearance_swap_margin) continue;
      std::swap(p.id, q.id);
      std::swap(p.appearance, q.appearance);
      std::swap(p.appearance_frames, q.appearance_frames);
      std::swap(p.age_frames, q.age_frames);
      std::swap(p.size_scale, q.size_scale);
      p.appearance_mismatch_frames = q.appearance_mismatch_frames = 0;
      counters_["identity_swaps"] += 1;
      break;  // At most one swap per pedestrian and cycle.
    }
    p.grouped_with.clear();
  }
  // 3. Learning, unless the pedestrian no longer looks like itself.
  for (size_t i = 0; i < n; ++i) {
    Pedestrian& p = pedestrians_[i];
    if (!alone[i] || histogram[i].empty()) continue;
    if (in_view[i] && learnt(p) && HistogramDistance(p.appearance, histogram[i]) > options_.appearance_change_distance) {
      if (++p.appearance_mismatch_frames < options_.appearance_change_frames) continue;  // Not learnt meanwhile.
      p.id = next_id_++;
      p.age_frames = 0;
      p.appearance = cv::Mat();
      p.appearance_frames = 0;
      counters_["identity_changes"] += 1;
    }
    p.appearance_mismatch_frames = 0;
    if (p.appearance.empty()) {
      p.appearance = histogram[i];
    } else {
      // Running mean over the first cycles, then an exponential average.
      const double rate = std::max(options_.appearance_rate, 1.0 / (p.appearance_frames + 1));
      cv::addWeighted(p.appearance, 1.0 - rate, histogram[i], rate, 0.0, p.appearance);
    }
    ++p.appearance_frames;
  }
}

std::optional<double> PedestrianTracker::AppearanceDistance(const Pedestrian& a, const Pedestrian& b) const {
  if (a.appearance_frames < options_.appearance_min_frames || b.appearance_frames < options_.appearance_min_frames) {
    return std::nullopt;
  }
  return HistogramDistance(a.appearance, b.appearance);
}

bool PedestrianTracker::CreateFromFreeBlobs(const std::vector<Blob>& blobs) {
  std::vector<bool> owned(blobs.size(), false);
  for (const Pedestrian& p : pedestrians_) {
    for (int b : p.blobs) owned[static_cast<size_t>(b)] = true;
  }
  std::vector<int> free_blobs;
  for (size_t b = 0; b < blobs.size(); ++b) {
    if (!owned[b] && blobs[b].age_frames >= options_.min_blob_age_frames) {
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
    pedestrians_.push_back(candidate);
    const size_t i = pedestrians_.size() - 1;
    std::vector<Eigen::Vector2d> feet;
    for (const Pedestrian& p : pedestrians_) feet.push_back(p.foot_px);
    const std::vector<Eigen::Vector2d> start = feet;
    Relax(blobs, {i}, start, feet);
    const BoxPx box = BoxAtFoot(feet[i]);
    double overlap = 0;
    std::vector<int> members;
    Eigen::Vector2d velocity(0, 0);
    for (int b : free_blobs) {
      const Blob& fb = blobs[static_cast<size_t>(b)];
      const double o = Overlap(box, fb);
      overlap += o;
      if (o > options_.acquire_fraction * box.Area() || o > options_.acquire_fraction * fb.area_px) {
        members.push_back(b);
        velocity += Eigen::Vector2d(fb.velocity_x, fb.velocity_y);
      }
    }
    pedestrians_.pop_back();
    const bool allowed = scene_ == nullptr || scene_->AllowsEntryAt(feet[i].x(), feet[i].y());
    if (members.empty() || !allowed || box.Area() <= 0 ||
        overlap < options_.create_cover_fraction * box.Area() ||
        InsideFraction(box, image_size_) < options_.min_inside_fraction) {
      continue;
    }
    Eigen::Vector2d ground;
    if (model_ == PedestrianModel::k3D3D && !camera_->ImageToGround(feet[i], &ground)) continue;
    // Initial velocity: the average of the blobs' velocities (rule c).
    velocity /= static_cast<double>(members.size());
    Pedestrian p = NewPedestrian(feet[i], velocity);
    p.id = next_id_++;
    p.blobs = members;
    SetOutputs(p);
    pedestrians_.push_back(std::move(p));
    counters_["pedestrians_created"] += 1;
    return true;
  }
  return false;
}

bool PedestrianTracker::CreateInGroupBlob(const std::vector<Blob>& blobs) {
  for (size_t b = 0; b < blobs.size(); ++b) {
    const Blob& blob = blobs[b];
    if (blob.age_frames < options_.min_blob_age_frames) continue;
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
      pedestrians_.push_back(candidate);
      const size_t i = pedestrians_.size() - 1;
      std::vector<Eigen::Vector2d> feet;
      for (const Pedestrian& p : pedestrians_) feet.push_back(p.foot_px);
      const std::vector<Eigen::Vector2d> start = feet;
      Relax(blobs, {i}, start, feet);
      pedestrians_.pop_back();
      const BoxPx box = BoxAtFoot(feet[i]);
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
        best_foot = feet[i];
      }
    }
    if (best_cover < std::max(options_.create_cover_fraction, options_.group_cover_fraction)) continue;
    Eigen::Vector2d ground;
    if (model_ == PedestrianModel::k3D3D && !camera_->ImageToGround(best_foot, &ground)) continue;
    Pedestrian p = NewPedestrian(best_foot, {blob.velocity_x, blob.velocity_y});
    p.id = next_id_++;
    p.blobs = {static_cast<int>(b)};
    SetOutputs(p);
    pedestrians_.push_back(std::move(p));
    counters_["pedestrians_created_group"] += 1;
    return true;  // One per cycle (rule d selects one blob).
  }
  return false;
}

}  // namespace vidx
