#include "tracker/camera.h"

#include <cmath>
#include <map>
#include <regex>

#include <Eigen/Dense>

namespace vidx {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Attributes of the first <element ...> in `xml`, or nullopt if it is absent.
std::optional<std::map<std::string, std::string>> Attributes(const std::string& xml,
                                                             const std::string& element) {
  const std::regex tag("<\\s*" + element + "\\b([^>]*)>");
  std::smatch match;
  if (!std::regex_search(xml, match, tag)) return std::nullopt;
  std::map<std::string, std::string> out;
  const std::string body = match[1].str();
  const std::regex attribute("([A-Za-z_][A-Za-z0-9_]*)\\s*=\\s*\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), attribute); it != std::sregex_iterator();
       ++it) {
    out[(*it)[1].str()] = (*it)[2].str();
  }
  return out;
}

// Reads a finite number attribute or names the element and attribute that fail.
Status ReadNumber(const std::map<std::string, std::string>& attributes, const std::string& source,
                  const std::string& element, const std::string& name, double* value) {
  auto it = attributes.find(name);
  if (it == attributes.end()) {
    return Status::Corrupt(source + ": <" + element + "> has no attribute '" + name + "'");
  }
  char* end = nullptr;
  *value = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || end == nullptr || *end != '\0' || !std::isfinite(*value)) {
    return Status::Corrupt(source + ": <" + element + "> attribute '" + name + "' is not a number: '" +
                           it->second + "'");
  }
  return Status::Ok();
}

}  // namespace

Camera Camera::FromHeightTilt(const HeightTiltCamera& spec) {
  Camera c;
  c.width_px_ = spec.width_px;
  c.height_px_ = spec.height_px;
  const double t = spec.tilt_deg * kPi / 180.0;
  // Rows: camera x (right), y (down), z (forward) in world coordinates.
  c.rotation_ << 1, 0, 0,               //
      0, -std::sin(t), -std::cos(t),    //
      0, std::cos(t), -std::sin(t);
  const Eigen::Vector3d centre(0, 0, spec.height_m);
  c.translation_m_ = -c.rotation_ * centre;
  c.focal_ = spec.focal_px;
  c.cx_px_ = 0.5 * spec.width_px;
  c.cy_px_ = 0.5 * spec.height_px;
  return c;
}

StatusOr<Camera> Camera::FromTsaiXml(const std::string& xml_text, const std::string& source) {
  const auto geometry = Attributes(xml_text, "Geometry");
  const auto intrinsic = Attributes(xml_text, "Intrinsic");
  const auto extrinsic = Attributes(xml_text, "Extrinsic");
  if (!geometry) return Status::Corrupt(source + ": no <Geometry> element (Tsai calibration)");
  if (!intrinsic) return Status::Corrupt(source + ": no <Intrinsic> element (Tsai calibration)");
  if (!extrinsic) return Status::Corrupt(source + ": no <Extrinsic> element (Tsai calibration)");
  double width, height, dpx, dpy, focal, kappa1, cx, cy, sx, tx, ty, tz, rx, ry, rz;
  VIDX_RETURN_IF_ERROR(ReadNumber(*geometry, source, "Geometry", "width", &width));
  VIDX_RETURN_IF_ERROR(ReadNumber(*geometry, source, "Geometry", "height", &height));
  VIDX_RETURN_IF_ERROR(ReadNumber(*geometry, source, "Geometry", "dpx", &dpx));
  VIDX_RETURN_IF_ERROR(ReadNumber(*geometry, source, "Geometry", "dpy", &dpy));
  VIDX_RETURN_IF_ERROR(ReadNumber(*intrinsic, source, "Intrinsic", "focal", &focal));
  VIDX_RETURN_IF_ERROR(ReadNumber(*intrinsic, source, "Intrinsic", "kappa1", &kappa1));
  VIDX_RETURN_IF_ERROR(ReadNumber(*intrinsic, source, "Intrinsic", "cx", &cx));
  VIDX_RETURN_IF_ERROR(ReadNumber(*intrinsic, source, "Intrinsic", "cy", &cy));
  VIDX_RETURN_IF_ERROR(ReadNumber(*intrinsic, source, "Intrinsic", "sx", &sx));
  VIDX_RETURN_IF_ERROR(ReadNumber(*extrinsic, source, "Extrinsic", "tx", &tx));
  VIDX_RETURN_IF_ERROR(ReadNumber(*extrinsic, source, "Extrinsic", "ty", &ty));
  VIDX_RETURN_IF_ERROR(ReadNumber(*extrinsic, source, "Extrinsic", "tz", &tz));
  VIDX_RETURN_IF_ERROR(ReadNumber(*extrinsic, source, "Extrinsic", "rx", &rx));
  VIDX_RETURN_IF_ERROR(ReadNumber(*extrinsic, source, "Extrinsic", "ry", &ry));
  VIDX_RETURN_IF_ERROR(ReadNumber(*extrinsic, source, "Extrinsic", "rz", &rz));
  if (width < 1 || height < 1 || width != std::floor(width) || height != std::floor(height)) {
    return Status::Corrupt(source + ": <Geometry> width/height must be positive integers");
  }
  if (dpx <= 0) return Status::Corrupt(source + ": <Geometry> attribute 'dpx' must be > 0");
  if (dpy <= 0) return Status::Corrupt(source + ": <Geometry> attribute 'dpy' must be > 0");
  if (focal <= 0) return Status::Corrupt(source + ": <Intrinsic> attribute 'focal' must be > 0");
  if (sx <= 0) return Status::Corrupt(source + ": <Intrinsic> attribute 'sx' must be > 0");

  Camera c;
  c.width_px_ = static_cast<int>(width);
  c.height_px_ = static_cast<int>(height);
  // Tsai: R = Rz(rz) Ry(ry) Rx(rx); x_c = R x_w + T with T in mm (here m).
  const double sa = std::sin(rx), ca = std::cos(rx), sb = std::sin(ry), cb = std::cos(ry),
               sg = std::sin(rz), cg = std::cos(rz);
  c.rotation_ << cb * cg, cg * sa * sb - ca * sg, sa * sg + ca * cg * sb,  //
      cb * sg, sa * sb * sg + ca * cg, ca * sb * sg - cg * sa,               //
      -sb, cb * sa, ca * cb;
  c.translation_m_ = Eigen::Vector3d(tx, ty, tz) / 1000.0;
  c.focal_ = focal;
  c.kappa1_ = kappa1;
  c.dpx_ = dpx;
  c.dpy_ = dpy;
  c.sx_ = sx;
  c.cx_px_ = cx;
  c.cy_px_ = cy;
  return c;
}

Eigen::Vector2d Camera::CameraToPixel(const Eigen::Vector3d& p) const {
  // Undistorted sensor coordinates Xu = f x / z, Yu = f y / z.
  const double xu = focal_ * p.x() / p.z();
  const double yu = focal_ * p.y() / p.z();
  // Tsai's distortion maps distorted to undistorted: Xu = Xd (1 + kappa1 rd^2).
  // Solve ru = rd (1 + kappa1 rd^2) for rd by Newton's method.
  const double ru = std::hypot(xu, yu);
  double scale = 1.0;  // rd / ru.
  if (kappa1_ != 0 && ru > 0) {
    double rd = ru;
    for (int i = 0; i < 20; ++i) {
      const double f = rd + kappa1_ * rd * rd * rd - ru;
      const double df = 1 + 3 * kappa1_ * rd * rd;
      if (std::abs(df) < 1e-12) break;
      const double step = f / df;
      rd -= step;
      if (std::abs(step) < 1e-12 * (1 + ru)) break;
    }
    scale = rd / ru;
  }
  const double xd = xu * scale, yd = yu * scale;
  return {sx_ * xd / dpx_ + cx_px_, yd / dpy_ + cy_px_};
}

Eigen::Vector3d Camera::PixelToRay(const Eigen::Vector2d& pixel) const {
  const double xd = (pixel.x() - cx_px_) * dpx_ / sx_;
  const double yd = (pixel.y() - cy_px_) * dpy_;
  const double k = 1 + kappa1_ * (xd * xd + yd * yd);
  return {xd * k, yd * k, focal_};
}

bool Camera::WorldToImage(const Eigen::Vector3d& world_m, Eigen::Vector2d* pixel) const {
  const Eigen::Vector3d p = rotation_ * world_m + translation_m_;
  if (p.z() <= 1e-9) return false;
  *pixel = CameraToPixel(p);
  return true;
}

bool Camera::ImageToGround(const Eigen::Vector2d& pixel, Eigen::Vector2d* ground_m) const {
  // World ray: x_w(s) = R^T (s d - t), s > 0; solve z_w(s) = 0.
  const Eigen::Vector3d d = rotation_.transpose() * PixelToRay(pixel);
  const Eigen::Vector3d o = -rotation_.transpose() * translation_m_;  // Optical centre.
  if (std::abs(d.z()) < 1e-12) return false;
  const double s = -o.z() / d.z();
  if (s <= 0) return false;
  *ground_m = (o + s * d).head<2>();
  return true;
}

std::optional<BoxPx> Camera::ExpectedBoxAtGround(const Eigen::Vector2d& ground_m, double height_m,
                                                 double width_m) const {
  Eigen::Vector2d foot, head;
  if (!WorldToImage({ground_m.x(), ground_m.y(), 0}, &foot) ||
      !WorldToImage({ground_m.x(), ground_m.y(), height_m}, &head)) {
    return std::nullopt;
  }
  const double h = (foot - head).norm();
  if (!(h > 0)) return std::nullopt;
  const double w = h * width_m / height_m;
  return BoxPx{foot.x() - 0.5 * w, foot.y() - h, w, h};
}

std::optional<BoxPx> Camera::ExpectedBoxAtFoot(const Eigen::Vector2d& foot_px, double height_m,
                                               double width_m) const {
  Eigen::Vector2d ground;
  if (!ImageToGround(foot_px, &ground)) return std::nullopt;
  return ExpectedBoxAtGround(ground, height_m, width_m);
}

}  // namespace vidx
