#include "tracker/self_calibration.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

namespace vidx {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHuberDelta = 0.05;  // Relative head-row error where the cost turns linear.
// At most this many observations enter the fit (evenly thinned beyond): a
// bound on its cost, which grows in proportion to them.
constexpr size_t kMaxFitObservations = 5000;
// Horizons further above the image than this many image heights: people hardly
// shrink with distance (a camera looking down steeply), no usable horizon.
constexpr double kMaxHorizonHeightsAbove = 4.0;
constexpr int kRansacIterations = 600;
// Rows searched for the vertical vanishing point, image heights below the centre.
constexpr double kMinVanishingHeightsBelow = 0.6;
constexpr double kMaxVanishingHeightsBelow = 60;
constexpr double kLeanResidualCap = 0.05;  // Lean residuals (dx/dy) count at most this much.

struct Sample {
  double foot = 0;    // Foot row, px.
  double head = 0;    // Head row, px.
  double height = 0;  // foot - head.
  double x = 0;       // Foot column, px.
  double t_ms = 0;
  double lean = std::numeric_limits<double>::quiet_NaN();  // PersonObservation::lean (NaN = not measured).
};

// One person's feet at two moments about a second apart.
struct Step {
  Eigen::Vector2d from, to;  // Foot points, px.
  double seconds = 0;
};

struct Line {
  double slope = 0;      // Image height per row.
  double intercept = 0;  // Height at row 0.
  double Horizon() const { return -intercept / slope; }
};

struct Fit {
  double focal = 0;
  double tilt = 0;   // Radians.
  double ratio = 0;  // Person height / camera height.
  double cost = 0;
  double roll = 0;  // Radians, as HeightTiltCamera::roll_deg.
};

double Huber(double e) {
  const double a = std::abs(e);
  return a <= kHuberDelta ? 0.5 * e * e : kHuberDelta * (a - 0.5 * kHuberDelta);
}

// Least-squares line through (foot, height) with relative weights 1/h^2.
Line WeightedLine(const std::vector<Sample>& s) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const Sample& p : s) {
    const double w = 1.0 / (p.height * p.height);
    sw += w;
    sx += w * p.foot;
    sy += w * p.height;
    sxx += w * p.foot * p.foot;
    sxy += w * p.foot * p.height;
  }
  const double det = sw * sxx - sx * sx;
  if (std::abs(det) < 1e-12) return {};
  Line line;
  line.slope = (sw * sxy - sx * sy) / det;
  line.intercept = (sy - line.slope * sx) / sw;
  return line;
}

bool Inlier(const Line& line, const Sample& p, double tolerance) {
  return std::abs(p.height - (line.slope * p.foot + line.intercept)) < tolerance * p.height;
}

// RANSAC over pairs of different people on clearly different rows; returns
// the inliers of the best line (heights growing downwards) and the line.
std::vector<Sample> RansacInliers(const std::vector<Sample>& samples, const std::vector<int64_t>& tracks,
                                  double min_row_gap, double tolerance, std::mt19937_64& rng, Line* best_line) {
  std::uniform_int_distribution<size_t> pick(0, samples.size() - 1);
  size_t best_count = 0;
  Line best;
  for (int it = 0; it < kRansacIterations; ++it) {
    const size_t i = pick(rng), j = pick(rng);
    if (tracks[i] == tracks[j] || std::abs(samples[i].foot - samples[j].foot) < min_row_gap) continue;
    Line line;
    line.slope = (samples[j].height - samples[i].height) / (samples[j].foot - samples[i].foot);
    if (!(line.slope > 0)) continue;
    line.intercept = samples[i].height - line.slope * samples[i].foot;
    size_t count = 0;
    for (const Sample& p : samples) count += Inlier(line, p, tolerance);
    if (count > best_count) {
      best_count = count;
      best = line;
    }
  }
  std::vector<Sample> inliers;
  if (best_count == 0) return inliers;
  for (int round = 0; round < 2; ++round) {  // Refit on the inliers, then take the inliers of the refit.
    inliers.clear();
    for (const Sample& p : samples) {
      if (Inlier(best, p, tolerance)) inliers.push_back(p);
    }
    const Line refit = WeightedLine(inliers);
    if (refit.slope > 0) best = refit;
  }
  *best_line = best;
  return inliers;
}

// The camera's roll from the inliers: with roll the horizon is a sloping line,
// so a person's height depends on the column as well as the row. Weighted
// least squares of h = a v + b x + c; the horizon's slope is -b / a.
double EstimateRoll(const std::vector<Sample>& s) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Sample& p : s) {
    const Eigen::Vector3d row(p.foot, p.x, 1.0);
    const double w = 1.0 / (p.height * p.height);
    normal += w * row * row.transpose();
    rhs += w * p.height * row;
  }
  const Eigen::Vector3d abc = normal.ldlt().solve(rhs);
  if (!abc.allFinite() || !(abc[0] > 0)) return 0;
  return std::atan(-abc[1] / abc[0]);
}

// The samples in the image rotated by -roll about (cx, cy), where the horizon
// is level and the no-roll model of the size fit applies.
std::vector<Sample> Unrolled(const std::vector<Sample>& s, double roll, double cx, double cy) {
  if (roll == 0) return s;
  const double c = std::cos(roll), sn = std::sin(roll);
  std::vector<Sample> out = s;
  for (Sample& p : out) {
    const double dx = p.x - cx;
    p.foot = cy + c * (p.foot - cy) - sn * dx;
    p.head = cy + c * (p.head - cy) - sn * dx;
    p.height = p.foot - p.head;
  }
  return out;
}

// Robust cost of a camera (focal, tilt) with the best person/camera height
// ratio in closed form (least squares of tan(head depression) = k tan(foot depression)).
Fit Evaluate(const std::vector<Sample>& s, double cy, double focal, double tilt) {
  double stt = 0, sff = 0;
  for (const Sample& p : s) {
    const double tf = std::tan(tilt + std::atan((p.foot - cy) / focal));
    const double th = std::tan(tilt + std::atan((p.head - cy) / focal));
    stt += th * tf;
    sff += tf * tf;
  }
  Fit fit{focal, tilt, 0, std::numeric_limits<double>::infinity()};
  if (!(sff > 0)) return fit;
  const double k = stt / sff;  // 1 - person / camera height.
  if (!(k < 1)) return fit;
  fit.ratio = 1 - k;
  double cost = 0;
  for (const Sample& p : s) {
    const double phi_f = tilt + std::atan((p.foot - cy) / focal);
    if (phi_f <= 1e-3 || phi_f >= kPi / 2) {
      cost += Huber(1.0);  // Feet at or above the horizon: impossible for this camera.
      continue;
    }
    const double head = cy + focal * std::tan(std::atan(k * std::tan(phi_f)) - tilt);
    cost += Huber((p.head - head) / p.height);
  }
  fit.cost = cost / static_cast<double>(s.size());
  return fit;
}

// Finer grids around `best`: focal lengths within +-6% then +-1.2%, tilts
// within +-0.5 then +-0.1 degrees (a wider first pass when `wide`).
Fit RefineCamera(const std::vector<Sample>& s, double cy, Fit best, bool wide) {
  for (int pass = wide ? 0 : 1; pass < 3 && std::isfinite(best.cost); ++pass) {
    const double df = pass == 0 ? 0.3 : pass == 1 ? 0.06 : 0.012;
    const double dt = (pass == 0 ? 2.0 : pass == 1 ? 0.5 : 0.1) * kPi / 180;
    const Fit centre = best;
    for (int i = -8; i <= 8; ++i) {
      for (int j = -8; j <= 8; ++j) {
        const Fit fit = Evaluate(s, cy, centre.focal * std::exp(df * i / 8), centre.tilt + dt * j / 8);
        if (fit.cost < best.cost) best = fit;
      }
    }
  }
  return best;
}

// Grid search over focal lengths (log-spaced) and tilts around the ones that
// put the horizon where the line says, then a finer grid around the best.
Fit SearchCamera(const std::vector<Sample>& s, double cy, double image_h, double horizon,
                 const SelfCalibrationOptions& o, const std::atomic<bool>* cancel) {
  Fit best;
  best.cost = std::numeric_limits<double>::infinity();
  const int focal_steps = 40, tilt_steps = 48;
  const double lo = std::log(o.min_focal_frame_h * image_h), hi = std::log(o.max_focal_frame_h * image_h);
  for (int i = 0; i < focal_steps; ++i) {
    if (cancel != nullptr && cancel->load()) return best;
    const double focal = std::exp(lo + (hi - lo) * i / (focal_steps - 1));
    const double tilt0 = std::atan((cy - horizon) / focal);
    for (int j = 0; j < tilt_steps; ++j) {
      const double tilt = tilt0 + (j - tilt_steps / 2) * (0.5 * kPi / 180);
      if (tilt < -0.2 || tilt > 0.5 * kPi - 0.01) continue;
      const Fit fit = Evaluate(s, cy, focal, tilt);
      if (fit.cost < best.cost) best = fit;
    }
  }
  return RefineCamera(s, cy, best, false);
}

double StdDev(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

// Distance from the image centre (the principal point) to the vertical
// vanishing point below the image, from people's lean: for a candidate row v
// of the point, a person at (x, foot) leans by (x - u) / (foot - v), u in
// closed form; v on a log grid, residuals capped (legs, arms and carried
// things lean too). None when too few leans are measured or the best row is
// at an end of the grid (the lean does not change across the view).
std::optional<double> VanishingDistance(const std::vector<Sample>& s, cv::Size size, int min_samples) {
  std::vector<const Sample*> measured;
  for (const Sample& p : s) {
    if (std::isfinite(p.lean)) measured.push_back(&p);
  }
  if (static_cast<int>(measured.size()) < min_samples) return std::nullopt;
  const double cx = 0.5 * size.width, cy = 0.5 * size.height, h = size.height;
  const int steps = 400;
  const double lo = std::log(kMinVanishingHeightsBelow * h), hi = std::log(kMaxVanishingHeightsBelow * h);
  double best_cost = std::numeric_limits<double>::infinity(), best_u = 0, best_v = 0;
  int best_step = -1;
  for (int i = 0; i < steps; ++i) {
    const double v = cy + std::exp(lo + (hi - lo) * i / (steps - 1));
    double suu = 0, sub = 0;  // b = w x - w u with w = 1 / (foot - v): u = sum w (w x - b) / sum w^2.
    for (const Sample* p : measured) {
      const double w = 1 / (p->foot - v);
      suu += w * w;
      sub += w * (w * p->x - p->lean);
    }
    const double u = sub / suu;
    double cost = 0;
    for (const Sample* p : measured) {
      const double r = p->lean - (p->x - u) / (p->foot - v);
      cost += std::min(r * r, kLeanResidualCap * kLeanResidualCap);
    }
    if (cost < best_cost) {
      best_cost = cost;
      best_u = u;
      best_v = v;
      best_step = i;
    }
  }
  if (best_step <= 0 || best_step >= steps - 1) return std::nullopt;
  return std::hypot(best_u - cx, best_v - cy);
}

// The vanishing distance of the inliers of `line`, kept only when at least
// half of a bootstrap over people find one, with a relative sigma of at most
// SelfCalibrationOptions::max_vanishing_relative_sigma.
std::optional<double> ReliableVanishingDistance(const std::map<int64_t, std::vector<Sample>>& by_track,
                                                const Line& line, cv::Size size, const SelfCalibrationOptions& o,
                                                std::mt19937_64& rng) {
  std::vector<const std::vector<Sample>*> tracks;
  for (const auto& [id, samples] : by_track) tracks.push_back(&samples);
  auto inliers_of = [&](const std::vector<const std::vector<Sample>*>& chosen) {
    std::vector<Sample> out;
    for (const std::vector<Sample>* t : chosen) {
      for (const Sample& p : *t) {
        if (Inlier(line, p, o.inlier_relative_error)) out.push_back(p);
      }
    }
    return out;
  };
  const std::optional<double> d = VanishingDistance(inliers_of(tracks), size, o.min_observations);
  if (!d) return std::nullopt;
  std::uniform_int_distribution<size_t> pick(0, tracks.size() - 1);
  std::vector<double> rounds;
  for (int round = 0; round < o.bootstrap_rounds; ++round) {
    std::vector<const std::vector<Sample>*> chosen;
    for (size_t k = 0; k < tracks.size(); ++k) chosen.push_back(tracks[pick(rng)]);
    const std::optional<double> r = VanishingDistance(inliers_of(chosen), size, o.min_observations);
    if (r) rounds.push_back(*r);
  }
  if (2 * static_cast<int>(rounds.size()) < o.bootstrap_rounds) return std::nullopt;
  if (StdDev(rounds) > o.max_vanishing_relative_sigma * *d) return std::nullopt;
  return d;
}

// The camera whose vertical vanishing point lies `vanishing` px below the
// principal point (tilt = atan(focal / vanishing)) that fits the sizes best.
Fit SearchCameraOnVertical(const std::vector<Sample>& s, double cy, double image_h, double vanishing,
                           const SelfCalibrationOptions& o) {
  Fit best;
  best.cost = std::numeric_limits<double>::infinity();
  const double lo = std::log(o.min_focal_frame_h * image_h), hi = std::log(o.max_focal_frame_h * image_h);
  auto consider = [&](double focal) {
    const Fit fit = Evaluate(s, cy, focal, std::atan(focal / vanishing));
    if (fit.cost < best.cost) best = fit;
  };
  const int steps = 160;
  for (int i = 0; i < steps; ++i) consider(std::exp(lo + (hi - lo) * i / (steps - 1)));
  for (const double span : {0.03, 0.006}) {
    const double centre = best.focal;
    if (!(centre > 0)) break;
    for (int i = -8; i <= 8; ++i) consider(centre * std::exp(span * i / 8));
  }
  return best;
}

// Observations grouped by track, at most kMaxFitObservations in all. Each
// frame's silhouette adds noise of its own to the rows and the lean, so every
// observation is kept up to that bound.
std::map<int64_t, std::vector<Sample>> GroupByTrack(const std::vector<PersonObservation>& observations) {
  const size_t stride = std::max<size_t>(1, (observations.size() + kMaxFitObservations - 1) / kMaxFitObservations);
  std::map<int64_t, std::vector<Sample>> by_track;
  for (size_t i = 0; i < observations.size(); i += stride) {
    const PersonObservation& o = observations[i];
    const double h = o.foot_y_px - o.head_y_px;
    if (!(h > 1) || !std::isfinite(o.foot_y_px)) continue;
    by_track[o.track].push_back({o.foot_y_px, o.head_y_px, h, o.foot_x_px, o.timestamp_ms, o.lean});
  }
  return by_track;
}

// Steps of 1 to 2 s along each track (observations in time order), where the
// feet moved by at least a tenth of the person's height.
std::vector<Step> WalkingSteps(const std::map<int64_t, std::vector<Sample>>& by_track) {
  std::vector<Step> steps;
  for (const auto& [track, samples] : by_track) {
    size_t j = 0;
    for (size_t i = 0; i < samples.size(); i = j) {
      j = i + 1;
      while (j < samples.size() && samples[j].t_ms - samples[i].t_ms < 1000) ++j;
      if (j >= samples.size() || samples[j].t_ms - samples[i].t_ms > 2000) continue;
      const Eigen::Vector2d a(samples[i].x, samples[i].foot), b(samples[j].x, samples[j].foot);
      if ((b - a).norm() < 0.1 * samples[i].height) continue;
      steps.push_back({a, b, (samples[j].t_ms - samples[i].t_ms) / 1000.0});
    }
  }
  return steps;
}

double Median(std::vector<double> v) {
  auto middle = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), middle, v.end());
  return *middle;
}

// |log| of the ratio of median walking speeds towards or away from the camera
// and across its view, through this camera; NaN with too few steps of either.
double SpeedAnisotropy(const std::vector<Step>& steps, const Camera& camera) {
  std::vector<double> depth, across;
  for (const Step& s : steps) {
    Eigen::Vector2d g0, g1;
    if (!camera.ImageToGround(s.from, &g0) || !camera.ImageToGround(s.to, &g1)) continue;
    const Eigen::Vector2d d = g1 - g0;
    const double speed = d.norm() / s.seconds;
    if (!(speed > 0)) continue;
    const double towards = std::abs(d.y()) / d.norm();  // The camera looks along +y.
    if (towards > 0.8) depth.push_back(std::log(speed));
    if (towards < 0.5) across.push_back(std::log(speed));
  }
  if (depth.size() < 5 || across.size() < 5) return std::numeric_limits<double>::quiet_NaN();
  return std::abs(Median(depth) - Median(across));
}

Camera HeightTiltOf(double height_m, double tilt_deg, double roll_deg, double focal_px, cv::Size size) {
  HeightTiltCamera spec;
  spec.height_m = height_m;
  spec.tilt_deg = tilt_deg;
  spec.roll_deg = roll_deg;
  spec.focal_px = focal_px;
  spec.width_px = size.width;
  spec.height_px = size.height;
  return Camera::FromHeightTilt(spec);
}

Camera CameraOf(const Fit& fit, cv::Size size, double person_height_m) {
  return HeightTiltOf(person_height_m / fit.ratio, fit.tilt * 180 / kPi, fit.roll * 180 / kPi, fit.focal, size);
}

// Among the focal lengths whose best fit to the sizes costs at most 25% more
// than the best one, the one under which walking speed is most isotropic.
// Each focal length keeps `best`'s horizon: exactly when `hold_horizon` (it
// came from people's lean), else within about a degree of tilt where the
// sizes fit best. Returns `best` itself when the steps cannot tell.
Fit ChooseFocalBySpeed(const std::vector<Sample>& s, const std::vector<Step>& steps, double cy, cv::Size size,
                       const Fit& best, bool hold_horizon, const SelfCalibrationOptions& o,
                       const std::atomic<bool>* cancel) {
  const double lo = std::log(o.min_focal_frame_h * size.height), hi = std::log(o.max_focal_frame_h * size.height);
  Fit chosen = best;
  double chosen_anisotropy = SpeedAnisotropy(steps, CameraOf(best, size, o.person_height_m));
  const int focal_steps = 32;
  for (int i = 0; i < focal_steps; ++i) {
    if (cancel != nullptr && cancel->load()) return chosen;
    Fit f = best;
    f.focal = std::exp(lo + (hi - lo) * i / (focal_steps - 1));
    f.cost = std::numeric_limits<double>::infinity();
    const double same_horizon_tilt = std::atan(std::tan(best.tilt) * best.focal / f.focal);
    const int span = hold_horizon ? 0 : 10;
    for (int j = -span; j <= span; ++j) {
      const Fit g = Evaluate(s, cy, f.focal, same_horizon_tilt + j * 0.002);
      if (g.cost < f.cost) f = g;
    }
    f.roll = best.roll;
    if (!(f.cost <= 1.25 * best.cost) || !(f.ratio > 0)) continue;
    const double a = SpeedAnisotropy(steps, CameraOf(f, size, o.person_height_m));
    if (std::isfinite(a) && (!std::isfinite(chosen_anisotropy) || a < chosen_anisotropy)) {
      chosen = f;
      chosen_anisotropy = a;
    }
  }
  return chosen;
}

// The estimate's standard deviations by a bootstrap over people: tracks
// resampled with replacement, their inliers of `line` refitted from `sizes_fit`.
Status BootstrapSigmas(const std::map<int64_t, std::vector<Sample>>& by_track, const Line& line, const Fit& sizes_fit,
                       cv::Size image_size, const SelfCalibrationOptions& options, std::mt19937_64& rng,
                       const std::atomic<bool>* cancel, CameraEstimate* e) {
  const double cy = 0.5 * image_size.height;
  std::vector<int64_t> ids;
  for (const auto& [track, s] : by_track) ids.push_back(track);
  std::uniform_int_distribution<size_t> pick(0, ids.size() - 1);
  std::vector<double> heights, tilts, rolls, focals, horizons;
  for (int round = 0; round < options.bootstrap_rounds; ++round) {
    if (cancel != nullptr && cancel->load()) return Status::Aborted("interrupted");
    std::vector<Sample> resampled;
    std::map<int64_t, std::vector<Sample>> resampled_tracks;
    for (size_t k = 0; k < ids.size(); ++k) {
      const std::vector<Sample>& track = by_track.at(ids[pick(rng)]);
      resampled_tracks[static_cast<int64_t>(k)] = track;
      for (const Sample& p : track) {
        if (Inlier(line, p, options.inlier_relative_error)) resampled.push_back(p);
      }
    }
    if (resampled.size() < 10) continue;
    const double round_roll = EstimateRoll(resampled);
    const std::vector<Sample> round_level = Unrolled(resampled, round_roll, 0.5 * image_size.width, cy);
    const bool from_lean = e->vanishing_distance_px > 0;
    Fit local;
    if (from_lean) {
      const std::optional<double> d = VanishingDistance(resampled, image_size, options.min_observations);
      if (!d) continue;
      local = SearchCameraOnVertical(round_level, cy, image_size.height, *d, options);
    } else {
      local = RefineCamera(round_level, cy, sizes_fit, true);
    }
    local.roll = round_roll;
    const Fit b = ChooseFocalBySpeed(round_level, WalkingSteps(resampled_tracks), cy, image_size, local, from_lean,
                                     options, cancel);
    if (!std::isfinite(b.cost) || !(b.ratio > 0)) continue;
    heights.push_back(options.person_height_m / b.ratio);
    tilts.push_back(b.tilt * 180 / kPi);
    rolls.push_back(b.roll * 180 / kPi);
    focals.push_back(b.focal);
    horizons.push_back(cy - b.focal * std::tan(b.tilt));
  }
  e->height_sigma_m = StdDev(heights);
  e->tilt_sigma_deg = StdDev(tilts);
  e->roll_sigma_deg = StdDev(rolls);
  e->focal_sigma_px = StdDev(focals);
  e->horizon_sigma_px = StdDev(horizons);
  return Status::Ok();
}

}  // namespace

Camera CameraEstimate::ToCamera() const {
  return HeightTiltOf(height_m, tilt_deg, roll_deg, focal_px, {width_px, height_px});
}

StatusOr<CameraEstimate> EstimateCameraFromPeople(const std::vector<PersonObservation>& observations,
                                                  cv::Size image_size, const SelfCalibrationOptions& options,
                                                  const std::atomic<bool>* cancel) {
  const std::map<int64_t, std::vector<Sample>> by_track = GroupByTrack(observations);
  if (static_cast<int>(by_track.size()) < options.min_tracks) {
    return Status::Unsupported("too few people walking alone to estimate the camera (" +
                               std::to_string(by_track.size()) + " seen, " + std::to_string(options.min_tracks) +
                               " needed)");
  }
  std::vector<Sample> samples;
  std::vector<int64_t> tracks;
  for (const auto& [track, s] : by_track) {
    samples.insert(samples.end(), s.begin(), s.end());
    tracks.insert(tracks.end(), s.size(), track);
  }
  std::mt19937_64 rng(options.seed);
  const double cy = 0.5 * image_size.height;
  Line line;
  const std::vector<Sample> inliers =
      RansacInliers(samples, tracks, 0.05 * image_size.height, options.inlier_relative_error, rng, &line);
  if (static_cast<int>(inliers.size()) < options.min_observations || 2 * inliers.size() < samples.size()) {
    return Status::Unsupported("people's image sizes do not shrink towards a horizon (" +
                               std::to_string(inliers.size()) + " of " + std::to_string(samples.size()) +
                               " observations fit one; a camera looking straight down, or too few people alone)");
  }
  if (line.Horizon() < -kMaxHorizonHeightsAbove * image_size.height) {
    return Status::Unsupported(
        "people's image sizes hardly change with their distance: no horizon to estimate (a camera "
        "looking straight down?)");
  }
  const double cx = 0.5 * image_size.width;
  const double roll = EstimateRoll(inliers);
  const std::vector<Sample> level = Unrolled(inliers, roll, cx, cy);
  const std::optional<double> vanishing =
      options.horizon_from_lean ? ReliableVanishingDistance(by_track, line, image_size, options, rng) : std::nullopt;
  Fit sizes_fit, fit;
  if (vanishing) {
    sizes_fit = SearchCameraOnVertical(level, cy, image_size.height, *vanishing, options);
  } else {
    sizes_fit = SearchCamera(level, cy, image_size.height, line.Horizon(), options, cancel);
  }
  sizes_fit.roll = roll;
  fit = ChooseFocalBySpeed(level, WalkingSteps(by_track), cy, image_size, sizes_fit, vanishing.has_value(), options,
                           cancel);
  if (cancel != nullptr && cancel->load()) return Status::Aborted("interrupted");
  if (!std::isfinite(fit.cost) || !(fit.ratio > 0)) {
    return Status::Unsupported("no camera fits the people's sizes");
  }
  CameraEstimate e;
  e.width_px = image_size.width;
  e.height_px = image_size.height;
  e.focal_px = fit.focal;
  e.tilt_deg = fit.tilt * 180 / kPi;
  e.roll_deg = fit.roll * 180 / kPi;
  e.height_m = options.person_height_m / fit.ratio;
  e.horizon_row_px = cy - fit.focal * std::tan(fit.tilt);
  e.tracks = static_cast<int>(by_track.size());
  e.observations = static_cast<int>(inliers.size());
  e.rejected = static_cast<int>(samples.size() - inliers.size());
  e.vanishing_distance_px = vanishing.value_or(0);

  VIDX_RETURN_IF_ERROR(BootstrapSigmas(by_track, line, sizes_fit, image_size, options, rng, cancel, &e));
  return e;
}

std::string CameraEstimateToJson(const CameraEstimate& e, const std::string& source) {
  nlohmann::json j = {
      {"format", "vidx-camera"},
      {"version", 1},
      {"image_width", e.width_px},
      {"image_height", e.height_px},
      {"height_m", e.height_m},
      {"tilt_deg", e.tilt_deg},
      {"roll_deg", e.roll_deg},
      {"focal_px", e.focal_px},
      {"principal_point_px", {0.5 * e.width_px, 0.5 * e.height_px}},
      {"provenance",
       {{"kind", "estimated"},
        {"source", source},
        {"people", e.tracks},
        {"observations", e.observations},
        {"rejected", e.rejected},
        {"horizon_from", e.vanishing_distance_px > 0 ? "people's lean and sizes" : "people's sizes"},
        {"focal_length_from", "walking speeds"}}},
      {"horizon_row_px", e.horizon_row_px},
      {"uncertainty",
       {{"height_m", e.height_sigma_m},
        {"tilt_deg", e.tilt_sigma_deg},
        {"roll_deg", e.roll_sigma_deg},
        {"focal_px", e.focal_sigma_px},
        {"horizon_row_px", e.horizon_sigma_px}}},
  };
  return j.dump(2) + "\n";
}

}  // namespace vidx
