#include "analytics/place_query.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>

#include "core/limits.h"

namespace vidx {
namespace {

struct VideoBuckets {
  const VideoRecord* video = nullptr;
  double bucket_ms = 0;
  int64_t count = 0;

  int64_t IndexOf(double t) const {
    if (count <= 1) return 0;
    return std::clamp<int64_t>(static_cast<int64_t>(std::floor(std::max(0.0, t) / bucket_ms)), 0, count - 1);
  }
  double Start(int64_t i) const { return i * bucket_ms; }
  double End(int64_t i) const {
    const double d = std::max(0.0, video->info.duration_ms);
    return count <= 1 ? d : std::min((i + 1) * bucket_ms, d);
  }
};

StatusOr<std::vector<VideoBuckets>> SelectVideos(IndexDb* db, const std::vector<VideoRecord>& videos,
                                                 const PlaceSet& places, const PlaceQuery& query) {
  std::vector<VideoBuckets> out;
  double total = 0;  // Counted before any bucket is made: a tiny bucket would fill memory.
  for (const VideoRecord& v : videos) {
    const auto& ids = query.filter.video_ids;
    if (!ids.empty() && std::find(ids.begin(), ids.end(), v.id) == ids.end()) continue;
    if (v.status == kVideoFailed) continue;
    if (places.units == PlaceUnits::kGroundM) {
      VIDX_ASSIGN_OR_RETURN(auto camera, db->CameraCalibrationJson(v.id));
      if (!camera) {
        return Status::InvalidArgument(places.source + " is in ground metres, but " + v.info.path +
                                       " was indexed without a camera (index it with --camera, or let vidx "
                                       "estimate one)");
      }
    }
    VideoBuckets b;
    b.video = &v;
    const double duration = std::max(0.0, v.info.duration_ms);
    b.bucket_ms = query.bucket_s > 0 ? 1000.0 * query.bucket_s : std::max(duration, 1.0);
    const double n = std::max(1.0, std::ceil(duration / b.bucket_ms));
    total += n * static_cast<double>(places.places.size());
    if (!(total <= static_cast<double>(kMaxCountBuckets))) {
      return Status::InvalidArgument("--bucket " + std::to_string(query.bucket_s) + " s makes more than " +
                                     std::to_string(kMaxCountBuckets) + " rows; choose a longer bucket");
    }
    b.count = static_cast<int64_t>(n);
    out.push_back(b);
  }
  return out;
}

// Per-bucket accumulation of one zone in one video.
struct ZoneAccumulator {
  std::vector<ZoneBucketRow> rows;
  std::vector<std::vector<double>> dwell_s;
  std::vector<double> inside_ms;
};

void AddVisit(const VideoBuckets& vb, const ZoneVisit& v, ZoneAccumulator* acc, std::set<int64_t>* present_buckets) {
  const int64_t first = vb.IndexOf(v.enter_ms), last = vb.IndexOf(v.exit_ms);
  ++acc->rows[first].entries;
  ++acc->rows[last].exits;
  acc->dwell_s[first].push_back((v.exit_ms - v.enter_ms) / 1000.0);
  for (int64_t i = first; i <= last; ++i) {
    present_buckets->insert(i);
    const double lo = std::max(v.enter_ms, vb.Start(i));
    const double hi = i == last ? v.exit_ms : std::min(v.exit_ms, vb.Start(i + 1));
    acc->inside_ms[i] += std::max(0.0, hi - lo);
  }
}

}  // namespace

DwellStats ComputeDwell(std::vector<double> seconds) {
  DwellStats d;
  d.visits = static_cast<int64_t>(seconds.size());
  if (seconds.empty()) return d;
  std::sort(seconds.begin(), seconds.end());
  double sum = 0;
  for (double s : seconds) sum += s;
  d.mean_s = sum / seconds.size();
  auto quantile = [&](double q) {  // Linear interpolation between order statistics.
    const double pos = q * (seconds.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(pos));
    const size_t hi = std::min(seconds.size() - 1, lo + 1);
    return seconds[lo] + (pos - lo) * (seconds[hi] - seconds[lo]);
  };
  d.median_s = quantile(0.5);
  d.p90_s = quantile(0.9);
  return d;
}

StatusOr<PlaceReport> QueryPlaces(IndexDb* db, const PlaceSet& places, const PlaceQuery& query) {
  VIDX_RETURN_IF_ERROR(query.events.Validate());
  if (!(query.bucket_s >= 0) || !std::isfinite(query.bucket_s)) {
    return Status::InvalidArgument("--bucket must be a positive duration");
  }
  VIDX_ASSIGN_OR_RETURN(const std::vector<VideoRecord> videos, db->ListVideos());
  VIDX_ASSIGN_OR_RETURN(const std::vector<VideoBuckets> selected, SelectVideos(db, videos, places, query));
  std::vector<PlaceShape> shapes;
  for (const Place& p : places.places) shapes.emplace_back(p);

  PlaceReport report;
  report.units = places.units;
  for (const VideoBuckets& vb : selected) {
    TrackFilter filter = query.filter;
    filter.video_ids = {vb.video->id};
    VIDX_ASSIGN_OR_RETURN(const std::vector<TrackPathRecord> paths, db->LoadTrackPaths(filter));
    report.tracks += static_cast<int64_t>(paths.size());
    for (const TrackPathRecord& p : paths) report.path_points += static_cast<int64_t>(p.points.size());
    for (const PlaceShape& shape : shapes) {
      const Place& place = shape.place();
      if (place.is_line) {
        std::vector<LineBucketRow> rows(vb.count);
        for (int64_t i = 0; i < vb.count; ++i) {
          rows[i] = {vb.video->id,
                     vb.video->info.path,
                     place.name,
                     vb.Start(i),
                     vb.End(i),
                     place.forward,
                     place.backward,
                     0,
                     0};
        }
        for (const TrackPathRecord& p : paths) {
          for (const LineCrossing& c : LineCrossings(shape, places.units, p.points, query.events)) {
            ++(c.forward ? rows[vb.IndexOf(c.time_ms)].forward : rows[vb.IndexOf(c.time_ms)].backward);
          }
        }
        report.lines.insert(report.lines.end(), rows.begin(), rows.end());
        continue;
      }
      ZoneAccumulator acc;
      acc.rows.resize(vb.count);
      acc.dwell_s.resize(vb.count);
      acc.inside_ms.assign(vb.count, 0);
      for (int64_t i = 0; i < vb.count; ++i) {
        acc.rows[i].video_id = vb.video->id;
        acc.rows[i].video = vb.video->info.path;
        acc.rows[i].zone = place.name;
        acc.rows[i].start_ms = vb.Start(i);
        acc.rows[i].end_ms = vb.End(i);
      }
      for (const TrackPathRecord& p : paths) {
        std::set<int64_t> present;
        for (const ZoneVisit& v : ZoneVisits(shape, places.units, p.points, query.events))
          AddVisit(vb, v, &acc, &present);
        for (int64_t i : present) ++acc.rows[i].present;
      }
      for (int64_t i = 0; i < vb.count; ++i) {
        const double span = acc.rows[i].end_ms - acc.rows[i].start_ms;
        acc.rows[i].mean_inside = span > 0 ? acc.inside_ms[i] / span : 0;
        acc.rows[i].dwell = ComputeDwell(std::move(acc.dwell_s[i]));
      }
      report.zones.insert(report.zones.end(), acc.rows.begin(), acc.rows.end());
    }
  }
  return report;
}

StatusOr<std::vector<SegmentRecord>> SegmentsInZone(IndexDb* db, const PlaceSet& places, const std::string& zone_name,
                                                    const std::vector<SegmentRecord>& segments,
                                                    const PlaceEventOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  const Place* zone = places.Find(zone_name);
  if (!zone || zone->is_line) {
    std::string names;
    for (const Place* z : places.Zones()) names += (names.empty() ? "" : ", ") + z->name;
    return Status::NotFound("no zone '" + zone_name + "' in " + places.source +
                            " (zones: " + (names.empty() ? "none" : names) + ")");
  }
  const PlaceShape shape(*zone);
  std::set<int64_t> video_ids;
  for (const SegmentRecord& s : segments) video_ids.insert(s.video_id);
  std::map<int64_t, std::vector<ZoneVisit>> visits;  // By track id.
  for (int64_t video_id : video_ids) {
    if (places.units == PlaceUnits::kGroundM) {
      VIDX_ASSIGN_OR_RETURN(auto camera, db->CameraCalibrationJson(video_id));
      if (!camera) continue;  // No ground positions: nothing of it is in a ground zone.
    }
    TrackFilter filter;
    filter.video_ids = {video_id};
    VIDX_ASSIGN_OR_RETURN(const std::vector<TrackPathRecord> paths, db->LoadTrackPaths(filter));
    for (const TrackPathRecord& p : paths) visits[p.track_id] = ZoneVisits(shape, places.units, p.points, options);
  }
  std::vector<SegmentRecord> out;
  for (const SegmentRecord& s : segments) {
    auto it = visits.find(s.track_id);
    if (it == visits.end()) continue;
    for (const ZoneVisit& v : it->second) {
      if (s.start_ms <= v.exit_ms && s.end_ms >= v.enter_ms) {
        out.push_back(s);
        break;
      }
    }
  }
  return out;
}

StatusOr<double> ParseDurationSeconds(const std::string& text) {
  size_t end = 0;
  double value = 0;
  try {
    value = std::stod(text, &end);
  } catch (const std::exception&) {
    end = 0;
  }
  const std::string unit = text.substr(end);
  double scale = 0;
  if (unit.empty() || unit == "s")
    scale = 1;
  else if (unit == "min" || unit == "m")
    scale = 60;
  else if (unit == "h")
    scale = 3600;
  if (end == 0 || scale == 0 || !std::isfinite(value) || value <= 0 || value > 1e9 ||
      std::isspace(static_cast<unsigned char>(text[0]))) {
    return Status::InvalidArgument("'" + Printable(text) +
                                   "' is not a duration: a positive number of seconds, or "
                                   "with a unit, e.g. 90s, 15min, 1h");
  }
  return value * scale;
}

}  // namespace vidx
