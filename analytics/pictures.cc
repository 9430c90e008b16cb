#include "analytics/pictures.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "core/track_path.h"

namespace vidx {
namespace {

void Label(cv::Mat* image, const std::string& text, cv::Point at, double scale, const cv::Scalar& color) {
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

// Ground points closer than this in front of the camera are cut away before
// projecting: behind it there is no image, and just in front of it a point
// projects arbitrarily far outside the frame.
constexpr double kNearDepthM = 0.5;

// The part of a ground place at least kNearDepthM in front of the camera:
// Sutherland-Hodgman against that half-plane of the ground (camera depth is
// linear on it). A zone stays one polygon; a line may fall into pieces.
std::vector<std::vector<PlacePoint>> FrontPieces(const Place& place, const Camera& camera) {
  auto depth = [&](const PlacePoint& p) { return camera.DepthM({p.x, p.y, 0}) - kNearDepthM; };
  auto cut = [&](const PlacePoint& a, const PlacePoint& b) {
    const double da = depth(a), s = da / (da - depth(b));
    PlacePoint c = a;
    c.x = a.x + s * (b.x - a.x);
    c.y = a.y + s * (b.y - a.y);
    return c;
  };
  const std::vector<PlacePoint>& points = place.points;
  const size_t n = points.size();
  const size_t edges = place.is_line ? n - 1 : n;
  std::vector<std::vector<PlacePoint>> pieces(1);
  if (place.is_line && depth(points[0]) >= 0) pieces.back().push_back(points[0]);
  for (size_t i = 0; i < edges; ++i) {
    const PlacePoint& a = points[i];
    const PlacePoint& b = points[(i + 1) % n];
    const bool a_in = depth(a) >= 0, b_in = depth(b) >= 0;
    if (a_in != b_in) pieces.back().push_back(cut(a, b));
    if (b_in) {
      pieces.back().push_back(b);
    } else if (a_in && place.is_line) {
      pieces.emplace_back();
    }
  }
  pieces.erase(std::remove_if(pieces.begin(), pieces.end(), [](const auto& p) { return p.size() < 2; }), pieces.end());
  return pieces;
}

// A place's outline in image pixels, as one polygon for a zone or the pieces
// of a line (ground edges sampled, so that a lens's distortion bends them as
// it does the ground); nullopt when nothing of it can be drawn.
std::optional<std::vector<std::vector<cv::Point>>> ImageOutline(const Place& place, PlaceUnits units,
                                                                const std::optional<Camera>& camera) {
  if (units == PlaceUnits::kImagePx) {
    std::vector<cv::Point> out;
    for (const PlacePoint& p : place.points) out.emplace_back(cvRound(p.x), cvRound(p.y));
    return std::vector<std::vector<cv::Point>>{out};
  }
  if (!camera) return std::nullopt;
  std::vector<std::vector<cv::Point>> outlines;
  constexpr int kSteps = 16;
  for (const std::vector<PlacePoint>& piece : FrontPieces(place, *camera)) {
    std::vector<cv::Point> out;
    const size_t n = piece.size();
    const size_t edges = place.is_line ? n - 1 : n;
    for (size_t i = 0; i < edges; ++i) {
      const PlacePoint& a = piece[i];
      const PlacePoint& b = piece[(i + 1) % n];
      for (int k = 0; k <= kSteps; ++k) {
        if (k == kSteps && !(place.is_line && i + 1 == edges)) continue;
        const double s = 1.0 * k / kSteps;
        Eigen::Vector2d px;
        if (camera->WorldToImage({a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), 0}, &px)) {
          out.emplace_back(cvRound(px.x()), cvRound(px.y()));
        }
      }
    }
    if (out.size() >= 2) outlines.push_back(std::move(out));
  }
  if (outlines.empty()) return std::nullopt;
  return outlines;
}

}  // namespace

StatusOr<std::optional<Camera>> LoadVideoCamera(IndexDb* db, const VideoRecord& video) {
  VIDX_ASSIGN_OR_RETURN(std::optional<std::string> stored, db->CameraCalibrationJson(video.id));
  if (!stored) return std::optional<Camera>();
  const auto j = nlohmann::json::parse(*stored, nullptr, false);
  if (!j.is_object()) return Status::Corrupt("the camera stored for " + video.info.path + " is not JSON");
  std::string text = *stored;  // An estimated camera is stored as its vidx-camera JSON.
  for (const char* key : {"json", "xml"}) {
    if (j.contains(key) && j[key].is_string()) text = j[key].get<std::string>();
  }
  VIDX_ASSIGN_OR_RETURN(Camera camera, Camera::FromText(text, "the camera stored for " + video.info.path));
  if (video.info.width > 0 && video.info.height > 0 &&
      (camera.width_px() != video.info.width || camera.height_px() != video.info.height)) {
    camera = camera.Scaled(video.info.width, video.info.height);
  }
  return std::optional<Camera>(camera);
}

bool DrawPlaces(const PlaceSet& places, const std::optional<Camera>& camera, cv::Mat* image) {
  bool all = true;
  const double scale = std::max(0.4, image->cols / 1600.0);
  const int thick = std::max(2, image->cols / 400);
  for (const Place& place : places.places) {
    auto outline = ImageOutline(place, places.units, camera);
    if (!outline) {
      // Out of view is not a failure; ground places without a camera are.
      if (places.units == PlaceUnits::kGroundM && !camera) all = false;
      continue;
    }
    const cv::Scalar color = place.is_line ? cv::Scalar(255, 255, 0) : cv::Scalar(80, 255, 80);
    if (!place.is_line) {
      cv::Mat fill = image->clone();
      cv::fillPoly(fill, *outline, color, cv::LINE_AA);
      cv::addWeighted(fill, 0.15, *image, 0.85, 0, *image);
    }
    cv::polylines(*image, *outline, !place.is_line, color, thick, cv::LINE_AA);
    const std::vector<cv::Point>& first = outline->front();
    if (place.is_line) {
      // An arrow across the middle of the first edge, towards its right: the first direction.
      const cv::Point2d a = first[0], b = first[1];
      const cv::Point2d mid = 0.5 * (a + b), d = b - a;
      const double len = std::max(1.0, std::hypot(d.x, d.y));
      const cv::Point2d right(-d.y / len, d.x / len);
      const double arm = std::max(12.0, 0.08 * len);
      cv::arrowedLine(*image, mid - arm * right, mid + arm * right, color, thick, cv::LINE_AA, 0, 0.3);
      Label(image, place.forward, mid + (arm + 6) * right, 0.9 * scale, color);
    }
    Label(image, place.name, first[0] + cv::Point(4, -6), scale, color);
  }
  return all;
}

Status HeatmapOptions::Validate() const {
  if (!(cell_frame_w > 0.001 && cell_frame_w <= 0.5))
    return Status::InvalidArgument("--cell must be in (0.001, 0.5] of the frame width");
  if (!(blur_cells >= 0 && blur_cells <= 20)) return Status::InvalidArgument("--blur must be in [0, 20] cells");
  if (!(sample_s > 0.001 && sample_s <= 10))
    return Status::InvalidArgument("the sampling step must be in (0.001, 10] s");
  if (!(opacity >= 0 && opacity <= 1)) return Status::InvalidArgument("--opacity must be in [0, 1]");
  return Status::Ok();
}

namespace {

// The colour scale in a panel added to the right of the picture: a bar with
// its ends labelled and the unit above it.
cv::Mat AddScalePanel(const cv::Mat& picture, double top_value, const std::string& unit) {
  const int h = picture.rows, w = picture.cols;
  const int panel_w = std::max(90, w / 6);
  cv::Mat out(h, w + panel_w, CV_8UC3, cv::Scalar(40, 40, 40));
  picture.copyTo(out(cv::Rect(0, 0, w, h)));
  const int bar_w = std::max(10, w / 60), bar_h = h / 2, x0 = w + panel_w / 6, y0 = h / 4;
  cv::Mat ramp(bar_h, 1, CV_8UC1);
  for (int i = 0; i < bar_h; ++i) ramp.at<uchar>(i, 0) = static_cast<uchar>(255 - (255 * i) / std::max(1, bar_h - 1));
  cv::Mat colored;
  cv::applyColorMap(ramp, colored, cv::COLORMAP_INFERNO);
  cv::resize(colored, colored, {bar_w, bar_h}, 0, 0, cv::INTER_NEAREST);
  colored.copyTo(out(cv::Rect(x0, y0, bar_w, bar_h)));
  cv::rectangle(out, cv::Rect(x0, y0, bar_w, bar_h), cv::Scalar(255, 255, 255), 1);
  const double scale = std::max(0.4, w / 1800.0);
  char top[64];
  std::snprintf(top, sizeof top, ">= %.3g", top_value);
  Label(&out, top, {x0 + bar_w + 4, y0 + 10}, scale, cv::Scalar(255, 255, 255));
  Label(&out, "0", {x0 + bar_w + 4, y0 + bar_h}, scale, cv::Scalar(255, 255, 255));
  // The unit on two lines if long ("person-s" / "per cell").
  const size_t cut = unit.find(' ');
  Label(&out, unit.substr(0, cut), {x0 - 4, y0 - 30}, scale, cv::Scalar(255, 255, 255));
  if (cut != std::string::npos) Label(&out, unit.substr(cut + 1), {x0 - 4, y0 - 12}, scale, cv::Scalar(255, 255, 255));
  return out;
}

// The value the colours saturate at: the 98th percentile of the cells that
// were visited, so that one person standing still does not wash out the rest.
double SaturationValue(const cv::Mat& value) {
  std::vector<double> visited;
  for (int y = 0; y < value.rows; ++y) {
    for (int x = 0; x < value.cols; ++x) {
      if (value.at<double>(y, x) > 0) visited.push_back(value.at<double>(y, x));
    }
  }
  if (visited.empty()) return 0;
  const size_t k = static_cast<size_t>(0.98 * (visited.size() - 1));
  std::nth_element(visited.begin(), visited.begin() + k, visited.end());
  return visited[k];
}

}  // namespace

cv::Mat RenderHeatmap(const cv::Mat& background, const std::vector<TrackPathRecord>& paths,
                      const HeatmapOptions& options, const std::string& speed_unit, const std::string& caption,
                      const std::function<void(cv::Mat*)>& overlay) {
  const double cell = std::max(1.0, options.cell_frame_w * background.cols);
  const int gw = std::max(1, static_cast<int>(std::ceil(background.cols / cell)));
  const int gh = std::max(1, static_cast<int>(std::ceil(background.rows / cell)));
  cv::Mat time_s = cv::Mat::zeros(gh, gw, CV_64F), speed_sum = cv::Mat::zeros(gh, gw, CV_64F);
  const double step_ms = 1000 * options.sample_s;
  for (const TrackPathRecord& r : paths) {
    const double t0 = r.points.front().time_ms, t1 = r.points.back().time_ms;
    const int64_t n = std::max<int64_t>(1, static_cast<int64_t>(std::ceil((t1 - t0) / step_ms)));
    for (int64_t k = 0; k <= n; ++k) {
      const TrackPathPoint p = InterpolatePath(r.points, std::min(t1, t0 + k * step_ms));
      const int gx = static_cast<int>(std::floor(p.foot_x_px / cell)),
                gy = static_cast<int>(std::floor(p.foot_y_px / cell));
      if (gx < 0 || gy < 0 || gx >= gw || gy >= gh) continue;
      time_s.at<double>(gy, gx) += options.sample_s;
      speed_sum.at<double>(gy, gx) += options.sample_s * p.speed;
    }
  }
  if (options.blur_cells > 0) {
    cv::GaussianBlur(time_s, time_s, {0, 0}, options.blur_cells);
    cv::GaussianBlur(speed_sum, speed_sum, {0, 0}, options.blur_cells);
  }
  cv::Mat value;
  std::string unit;
  if (options.measure == HeatmapMeasure::kPresence) {
    value = time_s;
    unit = "person-s per cell";
  } else {
    value = cv::Mat::zeros(gh, gw, CV_64F);
    // Cells the smoothing barely reaches have no meaningful mean: at least 5%
    // of the time of a well-visited cell.
    const double floor_s = std::max(0.05 * options.sample_s, 0.05 * SaturationValue(time_s));
    for (int y = 0; y < gh; ++y) {
      for (int x = 0; x < gw; ++x) {
        const double t = time_s.at<double>(y, x);
        if (t > floor_s) value.at<double>(y, x) = speed_sum.at<double>(y, x) / t;
      }
    }
    unit = "mean " + speed_unit;
  }
  const double max_value = SaturationValue(value);
  cv::Mat norm8, colored;
  value.convertTo(norm8, CV_8U, max_value > 0 ? 255.0 / max_value : 0);
  cv::resize(norm8, norm8, background.size(), 0, 0, cv::INTER_LINEAR);
  cv::applyColorMap(norm8, colored, cv::COLORMAP_INFERNO);
  cv::Mat canvas;
  if (background.channels() == 1)
    cv::cvtColor(background, canvas, cv::COLOR_GRAY2BGR);
  else
    canvas = background.clone();
  // Blend: transparent where nobody was, up to `opacity` where the most was.
  for (int y = 0; y < canvas.rows; ++y) {
    for (int x = 0; x < canvas.cols; ++x) {
      const double a =
          options.opacity * std::min(1.0, 0.25 + norm8.at<uchar>(y, x) / 255.0) * (norm8.at<uchar>(y, x) >= 3);
      cv::Vec3b& c = canvas.at<cv::Vec3b>(y, x);
      const cv::Vec3b h = colored.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) c[k] = cv::saturate_cast<uchar>((1 - a) * c[k] + a * h[k]);
    }
  }
  if (overlay) overlay(&canvas);
  Label(&canvas, caption, {10, 22}, std::max(0.5, canvas.cols / 1300.0), cv::Scalar(255, 255, 255));
  return AddScalePanel(canvas, max_value, unit);
}

}  // namespace vidx
