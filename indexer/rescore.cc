#include "indexer/rescore.h"

#include <chrono>
#include <set>

#include <nlohmann/json.hpp>

#include "core/check.h"
#include "core/options_json.h"
#include "indexer/inputs.h"

namespace vidx {
namespace {

// The stored pedestrian tracks of a video, with their points.
StatusOr<std::vector<Track>> LoadPedestrianTracks(IndexDb* db, int64_t video_id) {
  TrackFilter filter;
  filter.video_ids = {video_id};
  filter.kind = kTrackKindPedestrian;
  return db->LoadTracks(filter);
}

// Why a stored video cannot be rescored as it is on disk, or "".
std::string ChangedSinceIndexing(const VideoRecord& video) {
  auto st = StatFile(video.info.path);
  if (!st.ok()) return "the file is gone or unreadable (" + st.status().message() + ")";
  if (st->size_bytes != video.info.size_bytes) return "the file changed since it was indexed; index it again";
  auto fp = FingerprintFile(video.info.path);
  if (!fp.ok()) return fp.status().message();
  if (*fp != video.info.fingerprint) return "the file changed since it was indexed; index it again";
  return "";
}

// Rescores one video into `out` (kIndexed or kFailed). Returns false when
// `cancel` stopped the decoding (nothing written, `out` not filled).
bool RescoreVideo(IndexDb* db, const VideoRecord& v, const ActionModelSetup& model, const RescoreOptions& options,
                  int64_t run_id, IndexListener& listener, const std::atomic<bool>* cancel, VideoOutcome* out,
                  RescoreReport* report) {
  auto fail = [&](const std::string& message) {
    out->kind = VideoOutcomeKind::kFailed;
    out->message = message;
    ++report->failed;
  };
  const std::string changed = ChangedSinceIndexing(v);
  auto tracks =
      changed.empty() ? LoadPedestrianTracks(db, v.id) : StatusOr<std::vector<Track>>(Status::NotFound(changed));
  if (!tracks.ok()) {
    fail(tracks.status().message());
    return true;
  }
  listener.OnVideoStart(v.info.path, v.info.frame_count, 1);
  auto result = RecognizeVideoActions(v.info.path, *tracks, *model.classifier, options.actions, cancel,
                                      [&](int64_t frames) { listener.OnFrames(v.info.path, frames, 1); });
  if (!result.ok() && result.status().code() == Status::Code::kAborted) {
    listener.OnFrames(v.info.path, 0, 1);
    return false;
  }
  if (!result.ok()) {
    fail(result.status().message());
    return true;
  }
  // One transaction per video: the old segments stay until the new ones are in.
  const Status stored = db->ReplaceSegments(v.id, result->segments, model.model_id, run_id);
  if (!stored.ok()) {
    fail("could not write to the index: " + stored.message());
    return true;
  }
  out->kind = VideoOutcomeKind::kIndexed;
  out->frames = result->frames_decoded;
  out->tracks = static_cast<int64_t>(tracks->size());
  out->segments = static_cast<int64_t>(result->segments.size());
  out->message = result->warning;
  for (const ActionSegment& s : result->segments) ++report->label_counts[s.label];
  return true;
}

}  // namespace

Status RescoreOptions::Validate() const {
  const Status valid = actions.Validate();
  return valid.ok() ? valid : Status::InvalidArgument("actions." + valid.message());
}

int64_t RescoreReport::Segments() const {
  int64_t n = 0;
  for (const VideoOutcome& v : videos) n += v.segments;
  return n;
}

StatusOr<std::vector<VideoRecord>> SelectVideosToRescore(IndexDb* db, const std::vector<std::string>& queries) {
  VIDX_ASSIGN_OR_RETURN(const std::vector<VideoRecord> all, db->ListVideos());
  std::vector<VideoRecord> videos;
  if (queries.empty()) {
    for (const VideoRecord& v : all) {
      if (v.status != kVideoFailed) videos.push_back(v);
    }
    return videos;
  }
  std::map<int64_t, const VideoRecord*> by_id;
  for (const VideoRecord& v : all) by_id[v.id] = &v;
  std::set<int64_t> seen;
  for (const std::string& q : queries) {
    VIDX_ASSIGN_OR_RETURN(const std::vector<int64_t> ids, db->ResolveVideos(q));
    if (ids.empty()) return Status::NotFound("no indexed video matches '" + q + "' (see `vidx videos`)");
    for (int64_t id : ids) {
      if (seen.insert(id).second) videos.push_back(*by_id.at(id));
    }
  }
  return videos;
}

StatusOr<RescoreReport> RescoreVideos(IndexDb* db, const std::vector<VideoRecord>& videos,
                                      const ActionModelSetup& model, const RescoreOptions& options,
                                      IndexListener* listener, const std::atomic<bool>* cancel) {
  VIDX_CHECK(model.classifier != nullptr);
  IndexListener silent;
  IndexListener& progress = listener ? *listener : silent;
  const nlohmann::json run_options = {{"model", model.description}, {"actions", OptionsToJson(options.actions)}};
  RescoreReport report;
  VIDX_ASSIGN_OR_RETURN(report.run_id, db->BeginRun("rescore", run_options.dump(), model.model_id));
  progress.OnBatchStart(static_cast<int64_t>(videos.size()));
  for (const VideoRecord& v : videos) {
    if (cancel && cancel->load()) {
      report.interrupted = true;
      break;
    }
    VideoOutcome out;
    out.path = v.info.path;
    const auto start = std::chrono::steady_clock::now();
    if (!RescoreVideo(db, v, model, options, report.run_id, progress, cancel, &out, &report)) {
      report.interrupted = true;
      break;
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.videos.push_back(out);
    progress.OnVideoDone(out);
  }
  const nlohmann::json summary = {
      {"videos", report.videos.size()}, {"failed", report.failed}, {"labels", report.label_counts}};
  const Status finished = db->FinishRun(
      report.run_id, report.interrupted ? "interrupted" : (report.failed ? "failed" : "finished"), summary.dump());
  if (!finished.ok()) report.warning = "could not record the run: " + finished.message();
  return report;
}

}  // namespace vidx
