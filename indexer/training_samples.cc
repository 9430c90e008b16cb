#include "indexer/training_samples.h"

#include <cmath>
#include <iterator>
#include <map>

#include <nlohmann/json.hpp>

#include "core/limits.h"
#include "datasets/readers.h"

namespace vidx {

Status ApplySampleBoxes(const SampleRecord& s, double start_s, LabelledClip* clip) {
  const auto boxes = nlohmann::json::parse(s.boxes_json, nullptr, false);
  if (!boxes.is_array() || boxes.empty()) return Status::Corrupt("its boxes are not a list");
  const int width = clip->frames.empty() ? 0 : clip->frames[0].cols;
  const int height = clip->frames.empty() ? 0 : clip->frames[0].rows;
  std::map<int64_t, BoxPx> by_frame;
  for (const auto& b : boxes) {
    if (!b.is_array() || b.size() != 5 || !b[0].is_number_integer())
      return Status::Corrupt("a box is not [frame, x, y, w, h]");
    for (size_t i = 1; i < 5; ++i) {
      if (!b[i].is_number()) return Status::Corrupt("a box holds a value that is not a number");
    }
    const BoxPx box{b[1].get<double>(), b[2].get<double>(), b[3].get<double>(), b[4].get<double>()};
    VIDX_RETURN_IF_ERROR(
        CheckBoxInFrame(box, width, height, "its box for frame " + std::to_string(b[0].get<int64_t>())));
    by_frame[b[0].get<int64_t>()] = box;
  }
  // Clip frame k is video frame first + k (ReadVideoClip: time = index / fps).
  const int64_t first = static_cast<int64_t>(std::ceil(start_s * clip->fps - 1e-9));
  clip->boxes.clear();
  for (size_t k = 0; k < clip->frames.size(); ++k) {
    auto it = by_frame.lower_bound(first + static_cast<int64_t>(k));
    if (by_frame.begin()->first == -1)
      it = by_frame.begin();  // one box for all frames
    else if (it == by_frame.end())
      it = std::prev(by_frame.end());
    clip->boxes.push_back(it->second);
  }
  return Status::Ok();
}

StatusOr<SampleClips> LoadSampleClips(const std::string& db_path, const SkippedSampleFn& on_skipped,
                                      const std::atomic<bool>* cancel) {
  VIDX_ASSIGN_OR_RETURN(auto db, IndexDb::Open(db_path, IndexDb::Mode::kReadOnly));
  VIDX_ASSIGN_OR_RETURN(auto samples, db->ListSamples());
  if (samples.empty())
    return Status::NotFound("no training samples in " + db_path + " (add some with `vidx samples add`)");
  SampleClips out;
  for (const SampleRecord& s : samples) {
    if (cancel && cancel->load()) return Status::Aborted("interrupted");
    Status usable = CheckLabel(s.label, "its label");
    const double start_s = s.start_ms.value_or(0) / 1000.0;
    const double end_s = s.end_ms ? *s.end_ms / 1000.0 + 1e-6 : 0;  // inclusive end frame
    const std::string group = s.performer.empty() ? "sample-" + std::to_string(s.id) : s.performer;
    StatusOr<LabelledClip> clip =
        usable.ok() ? ReadVideoClip(s.source_path, start_s, end_s, s.label, group) : StatusOr<LabelledClip>(usable);
    if (clip.ok() && !s.boxes_json.empty()) usable = ApplySampleBoxes(s, start_s, &*clip);
    if (!clip.ok()) usable = clip.status();
    if (!usable.ok()) {
      if (on_skipped) on_skipped(s.id, usable.message());
      continue;
    }
    clip->source = "sample " + std::to_string(s.id) + " (" + clip->source + ")";
    out.clips.push_back(std::move(clip).value());
    out.ids.push_back(s.id);
  }
  if (out.clips.empty()) return Status::InvalidArgument("no usable training samples in " + db_path);
  return out;
}

}  // namespace vidx
