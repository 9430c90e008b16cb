#include "cli/track_query.h"

#include "cli/output.h"

namespace vidx {

void AddTrackQueryOptions(CLI::App* sub, TrackQueryOptions* o) {
  AddVideoOption(sub, &o->video);
  sub->add_option("--min-duration", o->min_duration_s, "only tracks lasting at least this long, seconds")
      ->check(FiniteNumber())
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--from", o->from, "only tracks present at or after this time (s, MM:SS or HH:MM:SS.mmm)")
      ->check(TimeValue());
  sub->add_option("--to", o->to, "only tracks present at or before this time")->check(TimeValue());
  sub->add_option("--kind", o->kind, "only tracks of this kind: blob, pedestrian, vehicle")
      ->check(CLI::IsMember({kTrackKindBlob, kTrackKindPedestrian, kTrackKindVehicle}));
  sub->add_option("--limit", o->limit, "at most this many tracks")
      ->check(CLI::Range(int64_t{0}, int64_t{1000000000000}));
}

Status ValidateTrackQuery(const TrackQueryOptions& o) {
  if (!o.from.empty()) VIDX_RETURN_IF_ERROR(ParseTimeMs(o.from).status());
  if (!o.to.empty()) VIDX_RETURN_IF_ERROR(ParseTimeMs(o.to).status());
  if (!o.from.empty() && !o.to.empty() && *ParseTimeMs(o.from) > *ParseTimeMs(o.to)) {
    return Status::InvalidArgument("--from " + o.from + " is after --to " + o.to);
  }
  return Status::Ok();
}

StatusOr<TrackFilter> BuildTrackFilter(IndexDb* db, const TrackQueryOptions& o) {
  TrackFilter f;
  f.min_duration_ms = o.min_duration_s * 1000.0;
  f.kind = o.kind;
  f.limit = o.limit;
  if (!o.from.empty()) {
    VIDX_ASSIGN_OR_RETURN(double ms, ParseTimeMs(o.from));
    f.from_ms = ms;
  }
  if (!o.to.empty()) {
    VIDX_ASSIGN_OR_RETURN(double ms, ParseTimeMs(o.to));
    f.to_ms = ms;
  }
  if (f.from_ms && f.to_ms && *f.from_ms > *f.to_ms) {
    return Status::InvalidArgument("--from " + o.from + " is after --to " + o.to);
  }
  if (!o.video.empty()) {
    VIDX_ASSIGN_OR_RETURN(f.video_ids, db->ResolveVideos(o.video));
    if (f.video_ids.empty()) {
      return Status::NotFound("no indexed video matches '" + o.video + "' (see `vidx videos`)");
    }
  }
  return f;
}

StatusOr<TrackFilter> BuildPeopleFilter(IndexDb* db, const TrackQueryOptions& o) {
  TrackQueryOptions people = o;
  if (people.kind.empty()) people.kind = kTrackKindPedestrian;
  return BuildTrackFilter(db, people);
}

}  // namespace vidx
