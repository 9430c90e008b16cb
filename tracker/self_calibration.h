// Self-calibration: the camera estimated from the people who walk through the
// view (not in the thesis, which takes a calibrated camera, §1.5).
//
// The regularity used (Hoiem, Efros and Hebert 2006; Lv, Zhao and Nevatia
// 2006): seen by a camera without roll, an upright person's image height
// grows with the image row of their feet and vanishes at the horizon; with
// the person's real height known on average (about 1.7 m), the rows of head
// and feet at many places fix the camera's height, its tilt and, through the
// curvature of that relation, its focal length.
//
// Model: a pinhole camera of focal length f (px) with its principal point at
// the image centre, square pixels, tilted down by theta, rolled by rho, at
// height H above a flat ground. The roll comes first, from how people's sizes
// change along a row (a sloping horizon); the boxes are then turned level and
// fitted without roll. A foot point on row v lies at depression angle
// phi = theta + atan((v - c_y) / f), at ground distance H / tan(phi); the head
// of a person of height P there is at depression atan((1 - P/H) tan(phi)).
//
// Fit: observations are isolated people (boxes of blobs that hold one person,
// wholly in view). A RANSAC line h = a (v - v_horizon) through the
// (foot row, height) pairs removes groups, carried objects and partial boxes;
// the inliers then fix (f, theta, H) by a robust (Huber) least-squares search
// on the relative error of the head row. Far people's silhouettes lose more
// of their edges than near ones', which puts a horizon from sizes alone too
// low; people's lean (the axis of each silhouette points at the vertical
// vanishing point, f / tan(theta) below the principal point) fixes how tilt
// and focal length go together, and the sizes then fix the horizon along that
// constraint. The focal length is known only weakly from either, so among the
// focal lengths that keep that horizon and fit the sizes almost as well the
// one is taken under which people walk as fast towards or away from the
// camera as across it (walking speed does not depend on the direction; a
// wrong focal length stretches the ground in depth). Uncertainties come from
// a bootstrap over the tracks (people are the independent samples, not frames).
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/status.h"
#include "tracker/blob_extractor.h"
#include "tracker/camera.h"

namespace vidx {

// One person in one frame: a blob holding one upright person, px.
struct PersonObservation {
  int64_t track = 0;  // Who it is (observations of one track are not independent).
  double timestamp_ms = 0;
  double foot_x_px = 0;
  double foot_y_px = 0;                                    // Lowest row of the silhouette (the box bottom, or near it).
  double head_y_px = 0;                                    // Highest row (the box top, or near it).
  double lean = std::numeric_limits<double>::quiet_NaN();  // Silhouette::lean; NaN = not measured.
};

struct SelfCalibrationOptions {
  double person_height_m = 1.7;  // Average height of the people seen, m.
  int min_tracks = 4;            // Fewer distinct people: no estimate.
  int min_observations = 60;     // Fewer inlier observations: no estimate.
  // Where the horizon comes from. False: people's sizes against their foot
  // rows. True: the camera whose vertical vanishing point is the one people's
  // lean points at and that fits their sizes best, when that point is found
  // with a bootstrap relative sigma below max_vanishing_relative_sigma (else
  // the sizes alone). Sizes alone put the horizon too low when far people's
  // silhouettes lose their edges (low resolution, blur, compression). Either
  // way the focal length is the one, at that horizon, under which people walk
  // equally fast in every direction.
  bool horizon_from_lean = true;
  double max_vanishing_relative_sigma = 0.4;
  double inlier_relative_error = 0.15;  // RANSAC: |h - line| / h below this is an inlier.
  double min_focal_frame_h = 0.4;       // Focal lengths searched, in frame heights
  double max_focal_frame_h = 6.0;       // (horizontal fields of view of about 150 to 13 degrees at 4:3).
  int bootstrap_rounds = 16;
  uint64_t seed = 1;
};

// The estimate, in the pixels of the image it was made on.
struct CameraEstimate {
  int width_px = 0;
  int height_px = 0;
  double height_m = 0;
  double tilt_deg = 0;
  double roll_deg = 0;  // As HeightTiltCamera::roll_deg.
  double focal_px = 0;
  double horizon_row_px = 0;  // Row of the horizon (may be above the image: negative).
  // Bootstrap standard deviations.
  double height_sigma_m = 0;
  double tilt_sigma_deg = 0;
  double roll_sigma_deg = 0;
  double focal_sigma_px = 0;
  double horizon_sigma_px = 0;
  int tracks = 0;        // Distinct people used.
  int observations = 0;  // Inlier observations used.
  int rejected = 0;      // Observations rejected as outliers.
  // Distance of the vertical vanishing point from the principal point, px,
  // when people's lean gave it (0 = not used: the horizon then comes from
  // people's sizes alone).
  double vanishing_distance_px = 0;

  Camera ToCamera() const;
};

// Estimates the camera from observations made on an image of `image_size`.
// Fails (Unsupported, with the reason) when there are too few people,
// when their sizes do not follow a ground plane seen from the side (e.g. a
// camera looking straight down), or when the fit does not converge.
// Aborted when `cancel` becomes true (checked between bootstrap rounds).
StatusOr<CameraEstimate> EstimateCameraFromPeople(const std::vector<PersonObservation>& observations,
                                                  cv::Size image_size, const SelfCalibrationOptions& options = {},
                                                  const std::atomic<bool>* cancel = nullptr);

// The estimate as the camera JSON that Camera::FromJson reads, with its provenance.
std::string CameraEstimateToJson(const CameraEstimate& estimate, const std::string& source);

}  // namespace vidx
