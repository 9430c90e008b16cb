#include "tracker/scene.h"

#include <cmath>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "core/json.h"
#include "core/limits.h"

namespace vidx {
namespace {

Status ParsePolygons(const nlohmann::json& root, const std::string& key, const std::string& source,
                     std::vector<std::vector<cv::Point2d>>* out) {
  if (!root.contains(key)) return Status::Ok();
  const nlohmann::json& list = root.at(key);
  if (!list.is_array()) return Status::Corrupt(source + ": '" + key + "' must be a list of polygons");
  if (list.size() > kMaxPolygons) {
    return Status::Corrupt(source + ": '" + key + "' has " + std::to_string(list.size()) + " polygons, more than " +
                           std::to_string(kMaxPolygons));
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = source + ": " + key + "[" + std::to_string(i) + "]";
    if (!list[i].is_array() || list[i].size() < 3) {
      return Status::Corrupt(where + " must be a polygon of at least 3 [x, y] points");
    }
    if (list[i].size() > kMaxPolygonVertices) {
      return Status::Corrupt(where + " has " + std::to_string(list[i].size()) + " points, more than " +
                             std::to_string(kMaxPolygonVertices));
    }
    std::vector<cv::Point2d> polygon;
    for (size_t j = 0; j < list[i].size(); ++j) {
      const nlohmann::json& p = list[i][j];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        return Status::Corrupt(where + "[" + std::to_string(j) + "] must be [x, y] numbers (px)");
      }
      const double x = p[0].get<double>(), y = p[1].get<double>();
      if (!(std::abs(x) <= kMaxCoordinatePx) || !(std::abs(y) <= kMaxCoordinatePx)) {
        return Status::Corrupt(where + "[" + std::to_string(j) + "] is beyond +-1e6 px");
      }
      polygon.emplace_back(x, y);
    }
    out->push_back(std::move(polygon));
  }
  return Status::Ok();
}

}  // namespace

bool SceneKnowledge::AllowsEntryAt(double x_px, double y_px) const {
  if (entry_zones.empty()) return true;
  for (const auto& zone : entry_zones) {
    std::vector<cv::Point2f> contour(zone.begin(), zone.end());
    if (cv::pointPolygonTest(contour, cv::Point2f(static_cast<float>(x_px), static_cast<float>(y_px)), false) >= 0) {
      return true;
    }
  }
  return false;
}

cv::Mat SceneKnowledge::IgnoreMask(cv::Size size) const {
  cv::Mat mask(size, CV_8UC1, cv::Scalar(0));
  for (const auto& region : ignore_regions) {
    std::vector<cv::Point> contour;
    for (const cv::Point2d& p : region) contour.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{contour}, cv::Scalar(255));
  }
  return mask;
}

StatusOr<SceneKnowledge> ParseSceneJson(const std::string& json_text, const std::string& source) {
  VIDX_ASSIGN_OR_RETURN(const nlohmann::json root, ParseJsonText(json_text, source, kPolygonFileLimits));
  if (!root.is_object()) return Status::Corrupt(source + ": the scene file must be a JSON object");
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (it.key() != "entry_zones" && it.key() != "ignore") {
      return Status::Corrupt(source + ": unknown field '" + Printable(it.key()) +
                             "' (expected 'entry_zones' or 'ignore')");
    }
  }
  SceneKnowledge scene;
  VIDX_RETURN_IF_ERROR(ParsePolygons(root, "entry_zones", source, &scene.entry_zones));
  VIDX_RETURN_IF_ERROR(ParsePolygons(root, "ignore", source, &scene.ignore_regions));
  return scene;
}

SceneKnowledge SceneKnowledge::Scaled(double kx, double ky) const {
  SceneKnowledge out = *this;
  for (auto* polygons : {&out.entry_zones, &out.ignore_regions}) {
    for (std::vector<cv::Point2d>& polygon : *polygons) {
      for (cv::Point2d& p : polygon) p = {p.x * kx, p.y * ky};
    }
  }
  return out;
}

}  // namespace vidx
