#include "analytics/zones_file.h"

#include <cmath>
#include <set>

#include "core/files.h"
#include "core/json.h"
#include "core/limits.h"

namespace vidx {
namespace {

StatusOr<PlacePoint> ParsePosition(const nlohmann::json& j, const std::string& where, PlaceUnits units) {
  if (!j.is_array() || j.size() < 2 || !j[0].is_number() || !j[1].is_number()) {
    return Status::Corrupt(where + " must be a position [x, y] of numbers");
  }
  const double x = j[0].get<double>(), y = j[1].get<double>();
  const double bound = kMaxCoordinatePx;  // Also far beyond any ground extent in metres.
  if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > bound || std::abs(y) > bound) {
    return Status::Corrupt(where + " is out of range (|x|, |y| <= " + std::to_string(static_cast<int64_t>(bound)) +
                           (units == PlaceUnits::kGroundM ? " m)" : " px)"));
  }
  return PlacePoint{x, y};
}

StatusOr<std::vector<PlacePoint>> ParsePositions(const nlohmann::json& j, const std::string& where, PlaceUnits units) {
  if (!j.is_array()) return Status::Corrupt(where + " must be a list of positions");
  if (j.size() > kMaxPolygonVertices) {
    return Status::Corrupt(where + " has " + std::to_string(j.size()) + " positions, more than " +
                           std::to_string(kMaxPolygonVertices));
  }
  std::vector<PlacePoint> points;
  for (size_t i = 0; i < j.size(); ++i) {
    VIDX_ASSIGN_OR_RETURN(PlacePoint p, ParsePosition(j[i], where + " position " + std::to_string(i), units));
    points.push_back(p);
  }
  return points;
}

double RingArea(const std::vector<PlacePoint>& ring) {
  double a = 0;
  for (size_t i = 0; i < ring.size(); ++i) {
    const PlacePoint& p = ring[i];
    const PlacePoint& q = ring[(i + 1) % ring.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * std::abs(a);
}

Status ParseGeometry(const nlohmann::json& g, const std::string& where, PlaceUnits units, Place* place) {
  if (!g.is_object() || !g.contains("type") || !g["type"].is_string()) {
    return Status::Corrupt(where + ": 'geometry' must be an object with a 'type'");
  }
  const std::string type = g["type"].get<std::string>();
  if (!g.contains("coordinates")) return Status::Corrupt(where + ": the geometry has no 'coordinates'");
  const nlohmann::json& c = g["coordinates"];
  if (type == "LineString") {
    place->is_line = true;
    VIDX_ASSIGN_OR_RETURN(place->points, ParsePositions(c, where + " coordinates", units));
    if (place->points.size() < 2) return Status::Corrupt(where + ": a LineString needs at least 2 positions");
    return Status::Ok();
  }
  if (type != "Polygon") {
    return Status::Corrupt(where + ": geometry type '" + Printable(type) +
                           "' is not supported (Polygon or LineString)");
  }
  if (!c.is_array() || c.empty()) return Status::Corrupt(where + ": a Polygon's coordinates must be a list of rings");
  if (c.size() > 1)
    return Status::Corrupt(where + ": polygons with holes are not supported; draw the zone as one ring");
  VIDX_ASSIGN_OR_RETURN(place->points, ParsePositions(c[0], where + " ring", units));
  auto& ring = place->points;
  if (ring.size() >= 2 && ring.front().x == ring.back().x && ring.front().y == ring.back().y) ring.pop_back();
  if (ring.size() < 3) return Status::Corrupt(where + ": a Polygon needs at least 3 distinct vertices");
  if (!(RingArea(ring) > 0)) return Status::Corrupt(where + ": the polygon has no area");
  return Status::Ok();
}

Status ParseFeature(const nlohmann::json& f, const std::string& where, PlaceUnits units, Place* place) {
  if (!f.is_object() || f.value("type", nlohmann::json()) != "Feature") {
    return Status::Corrupt(where + " must be an object with \"type\": \"Feature\"");
  }
  if (!f.contains("properties") || !f["properties"].is_object()) {
    return Status::Corrupt(where + " has no 'properties' object (it must hold the place's \"name\")");
  }
  const nlohmann::json& props = f["properties"];
  if (!props.contains("name") || !props["name"].is_string()) {
    return Status::Corrupt(where + ": properties need a \"name\" string");
  }
  place->name = props["name"].get<std::string>();
  VIDX_RETURN_IF_ERROR(CheckLabel(place->name, where + " name"));
  if (!f.contains("geometry")) return Status::Corrupt(where + " has no 'geometry'");
  VIDX_RETURN_IF_ERROR(ParseGeometry(f["geometry"], where + " ('" + place->name + "')", units, place));
  if (props.contains("directions")) {
    const nlohmann::json& d = props["directions"];
    if (!place->is_line) return Status::Corrupt(where + ": 'directions' is for lines only");
    if (!d.is_array() || d.size() != 2 || !d[0].is_string() || !d[1].is_string()) {
      return Status::Corrupt(where + ": 'directions' must be two names, [left-to-right, right-to-left]");
    }
    place->forward = d[0].get<std::string>();
    place->backward = d[1].get<std::string>();
    VIDX_RETURN_IF_ERROR(CheckLabel(place->forward, where + " direction"));
    VIDX_RETURN_IF_ERROR(CheckLabel(place->backward, where + " direction"));
    if (place->forward == place->backward) return Status::Corrupt(where + ": the two directions need different names");
  }
  return Status::Ok();
}

}  // namespace

const char* PlaceUnitsName(PlaceUnits units) { return units == PlaceUnits::kGroundM ? "m" : "px"; }

std::vector<const Place*> PlaceSet::Zones() const {
  std::vector<const Place*> out;
  for (const Place& p : places) {
    if (!p.is_line) out.push_back(&p);
  }
  return out;
}

std::vector<const Place*> PlaceSet::Lines() const {
  std::vector<const Place*> out;
  for (const Place& p : places) {
    if (p.is_line) out.push_back(&p);
  }
  return out;
}

const Place* PlaceSet::Find(const std::string& name) const {
  for (const Place& p : places) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

StatusOr<PlaceSet> ParsePlacesGeoJson(const std::string& text, const std::string& source) {
  VIDX_ASSIGN_OR_RETURN(nlohmann::json root, ParseJsonText(text, source, kPolygonFileLimits));
  if (!root.is_object() || root.value("type", nlohmann::json()) != "FeatureCollection") {
    return Status::Corrupt(source + ": a zones file is a GeoJSON object with \"type\": \"FeatureCollection\"");
  }
  PlaceSet set;
  set.source = source;
  if (root.contains("units")) {
    const nlohmann::json& u = root["units"];
    if (u == "px") {
      set.units = PlaceUnits::kImagePx;
    } else if (u == "m") {
      set.units = PlaceUnits::kGroundM;
    } else {
      return Status::Corrupt(source + ": 'units' must be \"px\" (image pixels) or \"m\" (ground metres)");
    }
  }
  if (!root.contains("features") || !root["features"].is_array()) {
    return Status::Corrupt(source + ": 'features' must be a list");
  }
  const nlohmann::json& features = root["features"];
  if (features.empty()) return Status::Corrupt(source + ": no features (draw at least one zone or line)");
  if (features.size() > kMaxPolygons) {
    return Status::Corrupt(source + ": " + std::to_string(features.size()) + " features, more than " +
                           std::to_string(kMaxPolygons));
  }
  std::set<std::string> names;
  for (size_t i = 0; i < features.size(); ++i) {
    Place place;
    VIDX_RETURN_IF_ERROR(ParseFeature(features[i], source + ": feature " + std::to_string(i), set.units, &place));
    if (!names.insert(place.name).second) {
      return Status::Corrupt(source + ": two features are named '" + place.name + "'; names must be unique");
    }
    set.places.push_back(std::move(place));
  }
  return set;
}

StatusOr<PlaceSet> ReadPlacesFile(const std::string& path) {
  VIDX_ASSIGN_OR_RETURN(std::string text, ReadTextFile(path, "zones file"));
  return ParsePlacesGeoJson(text, path);
}

}  // namespace vidx
