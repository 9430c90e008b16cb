#include "tracker/camera.h"

#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include "core/limits.h"

namespace vidx {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string FormatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':'; }

// Attributes of the first <element ...> in `xml`, or nullopt if it is absent
// or its tag is malformed. A linear scan (a regex would recurse per byte on
// hostile input).
std::optional<std::map<std::string, std::string>> Attributes(const std::string& xml, const std::string& element) {
  size_t at = 0;
  while ((at = xml.find('<', at)) != std::string::npos) {
    size_t i = at + 1;
    while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
    at = i;
    if (xml.compare(i, element.size(), element) != 0) continue;
    i += element.size();
    if (i < xml.size() && IsNameChar(xml[i])) continue;
    std::map<std::string, std::string> out;
    while (i < xml.size()) {
      while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      if (i >= xml.size() || xml[i] == '>' || xml[i] == '/') return out;
      const size_t name_start = i;
      while (i < xml.size() && IsNameChar(xml[i])) ++i;
      const std::string name = xml.substr(name_start, i - name_start);
      while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      if (name.empty() || i >= xml.size() || xml[i] != '=') return std::nullopt;
      ++i;
      while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      if (i >= xml.size() || xml[i] != '"') return std::nullopt;
      const size_t end = xml.find('"', i + 1);
      if (end == std::string::npos) return std::nullopt;
      out[name] = xml.substr(i + 1, end - i - 1);
      i = end + 1;
    }
    return out;
  }
  return std::nullopt;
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
                           Printable(it->second) + "'");
  }
  return Status::Ok();
}

// Tsai parameters as read, for the range checks.
struct TsaiValues {
  double width, height, dpx, dpy, focal, kappa1, cx, cy, sx, tx, ty, tz, rx, ry, rz;
};

// Physically meaningful ranges (generous): positive pixel sizes and focal
// length with a focal length of 1 px to 10^6 px, radial distortion that at
// most doubles the radius at the image corner, a principal point within a
// frame's size of the image, a camera within 100 km of the world origin.
Status CheckTsaiRanges(const TsaiValues& v, const std::string& source) {
  auto bad = [&](const char* element, const char* name, const std::string& range) {
    return Status::Corrupt(source + ": <" + element + "> attribute '" + name + "' is out of range (" + range + ")");
  };
  if (!(v.dpx > 0 && v.dpx <= 1e3)) return bad("Geometry", "dpx", "0 < dpx <= 1000");
  if (!(v.dpy > 0 && v.dpy <= 1e3)) return bad("Geometry", "dpy", "0 < dpy <= 1000");
  if (!(v.sx >= 0.01 && v.sx <= 100)) return bad("Intrinsic", "sx", "0.01 to 100");
  const double focal_px = v.focal / v.dpy;
  if (!(v.focal > 0 && focal_px >= 1 && focal_px <= 1e6))
    return bad("Intrinsic", "focal", "1 to 10^6 px, i.e. focal/dpy");
  const double half_w = 0.5 * v.width * v.dpx / v.sx, half_h = 0.5 * v.height * v.dpy;
  if (!(std::abs(v.kappa1) * (half_w * half_w + half_h * half_h) <= 1)) {
    return bad("Intrinsic", "kappa1", "|kappa1| r^2 <= 1 at the image corner");
  }
  if (!(v.cx >= -v.width && v.cx <= 2 * v.width)) return bad("Intrinsic", "cx", "-width to 2 width");
  if (!(v.cy >= -v.height && v.cy <= 2 * v.height)) return bad("Intrinsic", "cy", "-height to 2 height");
  const char* t_names[] = {"tx", "ty", "tz"};
  const double t[] = {v.tx, v.ty, v.tz};
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(t[i]) <= 1e8)) return bad("Extrinsic", t_names[i], "|t| <= 1e8 mm");
  }
  const char* r_names[] = {"rx", "ry", "rz"};
  const double r[] = {v.rx, v.ry, v.rz};
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(r[i]) <= 10 * kPi)) return bad("Extrinsic", r_names[i], "|angle| <= 10 pi rad");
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
  c.rotation_ << 1, 0, 0,             //
      0, -std::sin(t), -std::cos(t),  //
      0, std::cos(t), -std::sin(t);
  const Eigen::Vector3d centre(0, 0, spec.height_m);
  if (spec.roll_deg != 0) {
    const double r = spec.roll_deg * kPi / 180.0;
    Eigen::Matrix3d roll;
    roll << std::cos(r), -std::sin(r), 0,  //
        std::sin(r), std::cos(r), 0,       //
        0, 0, 1;
    c.rotation_ = roll * c.rotation_;
  }
  c.translation_m_ = -c.rotation_ * centre;
  c.focal_ = spec.focal_px;
  c.cx_px_ = spec.principal_x_px >= 0 ? spec.principal_x_px : 0.5 * spec.width_px;
  c.cy_px_ = spec.principal_y_px >= 0 ? spec.principal_y_px : 0.5 * spec.height_px;
  return c;
}

namespace {

// A finite number field of a camera JSON object within [lo, hi].
Status ReadJsonNumber(const nlohmann::json& j, const std::string& source, const char* key, double lo, double hi,
                      double* value, bool required = true) {
  if (!j.contains(key)) {
    return required ? Status::Corrupt(source + ": camera JSON has no \"" + key + "\"") : Status::Ok();
  }
  if (!j[key].is_number()) return Status::Corrupt(source + ": camera JSON \"" + key + "\" is not a number");
  *value = j[key].get<double>();
  if (!std::isfinite(*value) || *value < lo || *value > hi) {
    return Status::Corrupt(source + ": camera JSON \"" + key + "\" must be in [" + FormatNumber(lo) + ", " +
                           FormatNumber(hi) + "], got " + FormatNumber(*value));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<Camera> Camera::FromJson(const std::string& json_text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    return Status::Corrupt(source + ": not valid JSON (" + e.what() + ")");
  }
  // A "format" of another JSON type is not a camera file either (value() would throw).
  if (!j.is_object() || !j.contains("format") || j["format"] != "vidx-camera") {
    return Status::Corrupt(source + ": not a vidx camera file (\"format\": \"vidx-camera\" missing)");
  }
  HeightTiltCamera spec;
  double width = 0, height = 0;
  VIDX_RETURN_IF_ERROR(ReadJsonNumber(j, source, "image_width", 1, 100000, &width));
  VIDX_RETURN_IF_ERROR(ReadJsonNumber(j, source, "image_height", 1, 100000, &height));
  VIDX_RETURN_IF_ERROR(ReadJsonNumber(j, source, "height_m", 0.1, 10000, &spec.height_m));
  VIDX_RETURN_IF_ERROR(ReadJsonNumber(j, source, "tilt_deg", -89, 90, &spec.tilt_deg));
  VIDX_RETURN_IF_ERROR(ReadJsonNumber(j, source, "roll_deg", -90, 90, &spec.roll_deg, false));
  VIDX_RETURN_IF_ERROR(ReadJsonNumber(j, source, "focal_px", 1, 1e6, &spec.focal_px));
  spec.width_px = static_cast<int>(width);
  spec.height_px = static_cast<int>(height);
  if (j.contains("principal_point_px")) {
    const nlohmann::json& p = j["principal_point_px"];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      return Status::Corrupt(source + ": camera JSON \"principal_point_px\" must be [x, y]");
    }
    spec.principal_x_px = p[0].get<double>();
    spec.principal_y_px = p[1].get<double>();
    if (!(spec.principal_x_px >= 0 && spec.principal_x_px <= width && spec.principal_y_px >= 0 &&
          spec.principal_y_px <= height)) {
      return Status::Corrupt(source + ": camera JSON \"principal_point_px\" must lie in the image");
    }
  }
  return FromHeightTilt(spec);
}

bool Camera::IsJsonText(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string::npos && text[first] == '{';
}

StatusOr<Camera> Camera::FromText(const std::string& text, const std::string& source) {
  return IsJsonText(text) ? FromJson(text, source) : FromTsaiXml(text, source);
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
  Status size = CheckFrameSize(static_cast<int64_t>(std::min(width, 1e9)), static_cast<int64_t>(std::min(height, 1e9)),
                               source + ": <Geometry> 'width' x 'height'");
  if (!size.ok()) return Status::Corrupt(size.message());
  VIDX_RETURN_IF_ERROR(
      CheckTsaiRanges({width, height, dpx, dpy, focal, kappa1, cx, cy, sx, tx, ty, tz, rx, ry, rz}, source));

  Camera c;
  c.width_px_ = static_cast<int>(width);
  c.height_px_ = static_cast<int>(height);
  // Tsai: R = Rz(rz) Ry(ry) Rx(rx); x_c = R x_w + T with T in mm (here m).
  const double sa = std::sin(rx), ca = std::cos(rx), sb = std::sin(ry), cb = std::cos(ry), sg = std::sin(rz),
               cg = std::cos(rz);
  c.rotation_ << cb * cg, cg * sa * sb - ca * sg, sa * sg + ca * cg * sb,  //
      cb * sg, sa * sb * sg + ca * cg, ca * sb * sg - cg * sa,             //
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

Camera Camera::Scaled(int width_px, int height_px) const {
  const double kx = static_cast<double>(width_px) / width_px_;
  const double ky = static_cast<double>(height_px) / height_px_;
  Camera c = *this;
  c.width_px_ = width_px;
  c.height_px_ = height_px;
  c.dpx_ = dpx_ / kx;
  c.dpy_ = dpy_ / ky;
  c.cx_px_ = cx_px_ * kx;
  c.cy_px_ = cy_px_ * ky;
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

double Camera::HeightM() const { return (-rotation_.transpose() * translation_m_).z(); }

std::optional<double> Camera::HorizonRow() const {
  const Eigen::Vector3d centre = -rotation_.transpose() * translation_m_;
  const Eigen::Vector3d axis = rotation_.row(2).transpose();  // Optical axis in world coordinates.
  Eigen::Vector3d ahead(axis.x(), axis.y(), 0);
  if (ahead.norm() < 1e-6) return std::nullopt;
  ahead.normalize();
  // Far enough that the head-to-foot angle is below a thousandth of a pixel.
  const double distance = 1e6 * std::max(1.0, std::abs(centre.z()));
  Eigen::Vector2d pixel;
  if (!WorldToImage(Eigen::Vector3d(centre.x(), centre.y(), 0) + distance * ahead, &pixel)) return std::nullopt;
  return pixel.y();
}

double Camera::DepthM(const Eigen::Vector3d& world_m) const {
  return rotation_.row(2).dot(world_m) + translation_m_.z();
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

std::optional<BoxPx> Camera::ExpectedBoxAtFoot(const Eigen::Vector2d& foot_px, double height_m, double width_m) const {
  Eigen::Vector2d ground;
  if (!ImageToGround(foot_px, &ground)) return std::nullopt;
  return ExpectedBoxAtGround(ground, height_m, width_m);
}

}  // namespace vidx
