// Camera model, thesis §1.5 and §3.3.1: the mapping between image pixels and a
// flat ground plane, and the expected image box of an average pedestrian.
//
// World frame: a right-handed frame whose z = 0 plane is the ground, z up,
// metres. Camera frame: x right, y down, z along the optical axis.
// Image: pixels, origin at the top-left corner, x right, y down.
//
// Two ways to make one:
//  - FromHeightTilt: the thesis's parameters (height, tilt, focal length,
//    resolution); the camera stands at (0, 0, height) looking along +y,
//    pitched down by the tilt; principal point at the image centre.
//  - FromTsaiXml: a Tsai calibration (the PETS 2009 / ETISEO XML form with
//    Geometry, Intrinsic incl. radial distortion kappa1, Extrinsic in mm).
//  - FromJson: vidx's own camera file, the height/tilt parameters as JSON:
//      {"format": "vidx-camera", "version": 1, "image_width": 768,
//       "image_height": 576, "height_m": 10.5, "tilt_deg": 25, "roll_deg": 0,
//       "focal_px": 900, "principal_point_px": [384, 288]}
//    (roll and principal point optional). `vidx calibrate` writes it from the
//    people in a video; values measured on site can be written by hand.
// Immutable after construction; thread-safe.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/status.h"
#include "core/types.h"

namespace vidx {

struct HeightTiltCamera {
  double height_m = 6.0;    // Optical centre above the ground, m.
  double tilt_deg = 30.0;   // Pitch below the horizon, degrees.
  double roll_deg = 0.0;    // Rotation about the optical axis, degrees (clockwise in the image).
  double focal_px = 300.0;  // Focal length, px.
  int width_px = 320;       // Resolution.
  int height_px = 240;
  double principal_x_px = -1;  // Principal point; negative = the image centre.
  double principal_y_px = -1;
};

class Camera {
 public:
  static Camera FromHeightTilt(const HeightTiltCamera& spec);
  // Parses Tsai calibration XML text; `source` (e.g. the file name) prefixes
  // error messages, which also name the element and attribute at fault.
  static StatusOr<Camera> FromTsaiXml(const std::string& xml_text, const std::string& source);
  // Parses a vidx-camera JSON text (above); errors name `source` and the field.
  static StatusOr<Camera> FromJson(const std::string& json_text, const std::string& source);
  // Either form, told apart by the first non-blank character ('{' = JSON).
  static StatusOr<Camera> FromText(const std::string& text, const std::string& source);
  // Whether FromText reads `text` as JSON.
  static bool IsJsonText(const std::string& text);

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }

  // The same camera seen in an image scaled to width_px x height_px: pixel
  // sizes and the principal point scale, the rest is unchanged (as when a
  // calibration is carried to another resolution of the same sensor).
  Camera Scaled(int width_px, int height_px) const;

  // Height of the optical centre above the ground, m.
  double HeightM() const;
  // Row of the ground's horizon at the image's centre column: the image of
  // a ground point far away straight ahead; none for a camera looking
  // straight down or up.
  std::optional<double> HorizonRow() const;

  // Distance of a world point (m) in front of the camera along its optical
  // axis, m (negative behind it). On the ground it is linear in x and y.
  double DepthM(const Eigen::Vector3d& world_m) const;
  // Projects a world point (m) to pixels; false if it is behind the camera.
  bool WorldToImage(const Eigen::Vector3d& world_m, Eigen::Vector2d* pixel) const;
  // Intersects the viewing ray of a pixel with the ground z = 0; false if the
  // ray misses the ground in front of the camera.
  bool ImageToGround(const Eigen::Vector2d& pixel, Eigen::Vector2d* ground_m) const;

  // Image box of an upright person of height_m x width_m standing at the ground
  // point (m): top = projection of the head point, bottom = of the foot point,
  // width = height * width_m / height_m, centred on the foot point.
  std::optional<BoxPx> ExpectedBoxAtGround(const Eigen::Vector2d& ground_m, double height_m, double width_m) const;
  // The same for the person whose foot point is at `foot_px`.
  std::optional<BoxPx> ExpectedBoxAtFoot(const Eigen::Vector2d& foot_px, double height_m, double width_m) const;

 private:
  Camera() = default;
  // Camera frame (m) -> pixels, including radial distortion.
  Eigen::Vector2d CameraToPixel(const Eigen::Vector3d& camera_m) const;
  // Pixel -> direction of its ray in the camera frame (undistorted).
  Eigen::Vector3d PixelToRay(const Eigen::Vector2d& pixel) const;

  int width_px_ = 0;
  int height_px_ = 0;
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();   // World -> camera.
  Eigen::Vector3d translation_m_ = Eigen::Vector3d::Zero();  // x_c = R x_w + t.
  // Tsai's sensor model (for the height/tilt camera: f = focal_px, d = sx = 1, kappa = 0).
  double focal_ = 1;   // Focal length in sensor units (mm for Tsai).
  double kappa1_ = 0;  // Radial distortion, 1 / sensor unit^2.
  double dpx_ = 1;     // Effective pixel size in x, sensor units.
  double dpy_ = 1;     // Pixel size in y, sensor units.
  double sx_ = 1;      // Horizontal scale factor.
  double cx_px_ = 0;   // Principal point, px.
  double cy_px_ = 0;
};

}  // namespace vidx
