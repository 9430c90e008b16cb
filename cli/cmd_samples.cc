// vidx samples add|list|remove : the training set, kept in the index.
// A sample is a labelled stretch of footage: a found segment (confirmed or
// relabelled), a clip the user gives, or each action segment of a CVAT
// annotation (an export corrected in CVAT). `vidx train --from-samples` learns
// from them.
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "core/files.h"
#include "core/limits.h"
#include "db/index_db.h"
#include "formats/annotation.h"
#include "indexer/video_source.h"

namespace vidx {
namespace {

struct SamplesAddOptions {
  std::string db_path = "vidx.db";
  int64_t segment_id = 0;
  std::string clip;
  std::string label;
  std::string performer;
  std::string from;
  std::string to;
  std::vector<double> box;
  std::string cvat;   // A CVAT for video XML file: one sample per action segment.
  std::string video;  // The video the CVAT file annotates; default: its <source> beside the file.
};

StatusOr<SampleRecord> SampleFromSegment(IndexDb* db, const SamplesAddOptions& o) {
  VIDX_ASSIGN_OR_RETURN(auto segment, db->GetSegment(o.segment_id));
  if (!segment) return Status::NotFound("no segment " + std::to_string(o.segment_id) + " (see `vidx search`)");
  SampleRecord r;
  r.label = o.label.empty() ? segment->label : o.label;
  if (r.label != segment->label) r.original_label = segment->label;
  r.performer = o.performer;
  r.source_kind = "segment";
  r.source_path = segment->video_path;
  r.video_id = segment->video_id;
  r.segment_id = segment->id;
  r.track_local_id = segment->track_local_id;
  r.start_ms = segment->start_ms;
  r.end_ms = segment->end_ms;
  // The person's boxes over the segment, so training needs no person search.
  VIDX_ASSIGN_OR_RETURN(auto points, db->LoadTrackPoints(segment->track_id));
  nlohmann::json boxes = nlohmann::json::array();
  for (const TrackPoint& p : points) {
    if (p.frame_index < segment->start_frame || p.frame_index > segment->end_frame) continue;
    boxes.push_back({p.frame_index, p.box.x, p.box.y, p.box.w, p.box.h});
  }
  r.boxes_json = boxes.dump();
  return r;
}

StatusOr<SampleRecord> SampleFromClip(const SamplesAddOptions& o) {
  if (o.label.empty()) return Status::InvalidArgument("a clip needs --label");
  auto source = VideoSource::Open(o.clip);
  if (!source.ok()) return source.status().WithContext(o.clip);
  SampleRecord r;
  r.label = o.label;
  r.performer = o.performer;
  r.source_kind = "clip";
  r.source_path = std::filesystem::absolute(o.clip).lexically_normal().string();
  if (!o.from.empty()) {
    VIDX_ASSIGN_OR_RETURN(double ms, ParseTimeMs(o.from));
    r.start_ms = ms;
  }
  if (!o.to.empty()) {
    VIDX_ASSIGN_OR_RETURN(double ms, ParseTimeMs(o.to));
    r.end_ms = ms;
  }
  if (r.start_ms && r.end_ms && *r.end_ms <= *r.start_ms) return Status::InvalidArgument("--to must be after --from");
  if (!o.box.empty()) {
    if (o.box.size() != 4) return Status::InvalidArgument("--box needs x,y,w,h (image px)");
    const VideoInfo info = (*source)->info();
    VIDX_RETURN_IF_ERROR(CheckBoxInFrame({o.box[0], o.box[1], o.box[2], o.box[3]}, info.width, info.height, "--box"));
    // One box for every frame: frame -1 stands for "all frames".
    r.boxes_json = nlohmann::json::array({{-1, o.box[0], o.box[1], o.box[2], o.box[3]}}).dump();
  }
  return r;
}

// The boxes of track `track` over frames [start, end] as stored sample boxes
// "[[frame, x, y, w, h], ...]", each checked against the frame size.
StatusOr<std::string> TrackBoxesJson(const Track& track, const ActionSegment& s, const VideoInfo& info) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const TrackPoint& p : track.points) {
    if (p.frame_index < s.start_frame || p.frame_index > s.end_frame) continue;
    VIDX_RETURN_IF_ERROR(CheckBoxInFrame(
        p.box, info.width, info.height,
        "the box of track " + std::to_string(track.local_id) + " at frame " + std::to_string(p.frame_index)));
    boxes.push_back({p.frame_index, p.box.x, p.box.y, p.box.w, p.box.h});
  }
  return boxes.dump();
}

// One sample per action segment of a CVAT file (of --label only, if given):
// the stretch of the video the segment covers, with its person's boxes.
StatusOr<std::vector<SampleRecord>> SamplesFromCvat(const SamplesAddOptions& o, std::ostream& warn) {
  if (AnnotationFormatOf(o.cvat) != AnnotationFormat::kCvatXml) {
    return Status::InvalidArgument("--cvat needs a CVAT for video XML file (.xml)");
  }
  VIDX_ASSIGN_OR_RETURN(const VideoAnnotation a, ReadAnnotationFile(o.cvat));
  namespace fs = std::filesystem;
  std::string video = o.video;
  if (video.empty()) {
    if (a.video.empty()) return Status::InvalidArgument(o.cvat + " names no video; give it with --video");
    video = (fs::path(o.cvat).parent_path() / fs::path(a.video).filename()).string();
  }
  VIDX_RETURN_IF_ERROR(CheckReadableFile(video, "video"));
  auto source = VideoSource::Open(video);
  if (!source.ok()) return source.status().WithContext(video);
  const VideoInfo info = (*source)->info();
  if (!(info.fps > 0)) return Status::InvalidArgument(video + ": the video states no frame rate");
  if (a.width > 0 && (a.width != info.width || a.height != info.height)) {
    return Status::InvalidArgument(o.cvat + " annotates a " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                   " video and " + video + " is " + std::to_string(info.width) + "x" +
                                   std::to_string(info.height) + "; give the right one with --video");
  }
  std::map<int64_t, const Track*> tracks;
  for (const Track& t : a.tracks) tracks[t.local_id] = &t;
  std::vector<SampleRecord> out;
  for (const ActionSegment& s : a.segments) {
    if (!o.label.empty() && s.label != o.label) continue;
    SampleRecord r;
    r.label = s.label;
    r.performer = o.performer;
    r.source_kind = "clip";
    r.source_path = fs::absolute(video).lexically_normal().string();
    r.track_local_id = s.track_local_id;
    r.start_ms = static_cast<double>(s.start_frame) * 1000.0 / info.fps;
    r.end_ms = static_cast<double>(s.end_frame) * 1000.0 / info.fps;
    VIDX_ASSIGN_OR_RETURN(r.boxes_json, TrackBoxesJson(*tracks.at(s.track_local_id), s, info));
    if (r.boxes_json == "[]") {
      warn << "vidx: skipping the " << s.label << " segment of track " << s.track_local_id << " at frame "
           << s.start_frame << ": the person is outside the frame throughout\n";
      continue;
    }
    out.push_back(std::move(r));
  }
  if (out.empty()) {
    return Status::NotFound("no action segments" + (o.label.empty() ? std::string() : " labelled " + o.label) + " in " +
                            o.cvat + " (the boxes' 'action' attribute)");
  }
  return out;
}

int RunSamplesAddCvat(const SamplesAddOptions& o, CliContext& ctx) {
  auto samples = SamplesFromCvat(o, ctx.err);
  if (!samples.ok()) return ReportError(ctx, samples.status());
  auto db = IndexDb::Open(o.db_path, IndexDb::Mode::kReadWrite);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto ids = (*db)->AddSamples(*samples);
  if (!ids.ok()) return ReportError(ctx, ids.status());
  std::map<std::string, int> per_label;
  for (const SampleRecord& r : *samples) ++per_label[r.label];
  ctx.out << "Added " << ids->size() << " samples from " << BaseName(o.cvat) << " (" << ids->front() << "-"
          << ids->back() << "):";
  for (const auto& [label, n] : per_label) ctx.out << " " << label << " " << n;
  ctx.out << "\n";
  return kExitOk;
}

int RunSamplesAdd(const SamplesAddOptions& o, CliContext& ctx) {
  if ((o.segment_id > 0) + !o.clip.empty() + !o.cvat.empty() != 1) {
    return ReportError(ctx, Status::InvalidArgument("give one of --segment ID, --clip FILE or --cvat FILE"));
  }
  if (!o.video.empty() && o.cvat.empty()) return ReportError(ctx, Status::InvalidArgument("--video goes with --cvat"));
  if (!o.label.empty()) {
    Status label = CheckLabel(o.label, "--label");
    if (!label.ok()) return ReportError(ctx, label);
  }
  if (!o.cvat.empty()) {
    if (!o.performer.empty()) {
      Status performer = CheckLabel(o.performer, "--performer");
      if (!performer.ok()) return ReportError(ctx, performer);
    }
    return RunSamplesAddCvat(o, ctx);
  }
  if (!o.label.empty() || !o.clip.empty()) {
    Status label = CheckLabel(o.label, "--label");
    if (!label.ok()) return ReportError(ctx, label);
  }
  if (!o.performer.empty()) {
    Status performer = CheckLabel(o.performer, "--performer");
    if (!performer.ok()) return ReportError(ctx, performer);
  }
  auto db = IndexDb::Open(o.db_path, IndexDb::Mode::kReadWrite);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto sample = o.segment_id > 0 ? SampleFromSegment(db->get(), o) : SampleFromClip(o);
  if (!sample.ok()) return ReportError(ctx, sample.status());
  auto id = (*db)->AddSample(*sample);
  if (!id.ok()) return ReportError(ctx, id.status());
  ctx.out << "Added sample " << *id << ": " << sample->label
          << (sample->original_label.empty() ? "" : " (was " + sample->original_label + ")") << ", "
          << BaseName(sample->source_path);
  if (sample->start_ms || sample->end_ms) {
    ctx.out << " " << FormatHms(sample->start_ms.value_or(0)) << "-"
            << (sample->end_ms ? FormatHms(*sample->end_ms) : std::string("end"));
  }
  ctx.out << "\n";
  return kExitOk;
}

struct SamplesListOptions {
  std::string db_path = "vidx.db";
  std::string label;
  bool json = false;
};

int RunSamplesList(const SamplesListOptions& o, CliContext& ctx) {
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto samples = (*db)->ListSamples(o.label);
  if (!samples.ok()) return ReportError(ctx, samples.status());
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const SampleRecord& s : *samples) {
      j.push_back({{"id", s.id},
                   {"label", s.label},
                   {"performer", s.performer},
                   {"source", s.source_kind},
                   {"path", s.source_path},
                   {"start_ms", s.start_ms ? nlohmann::json(*s.start_ms) : nlohmann::json()},
                   {"end_ms", s.end_ms ? nlohmann::json(*s.end_ms) : nlohmann::json()},
                   {"segment", s.segment_id ? nlohmann::json(*s.segment_id) : nlohmann::json()},
                   {"original_label", s.original_label},
                   {"created_at", s.created_at}});
    }
    ctx.out << j.dump(2) << std::endl;
    return kExitOk;
  }
  if (samples->empty()) {
    ctx.out << "No training samples" << (o.label.empty() ? "" : " labelled " + o.label) << ".\n";
    return kExitOk;
  }
  Table t({"ID", "LABEL", "FROM", "START", "END", "PERFORMER", "FILE"});
  t.RightAlign(0);
  for (const SampleRecord& s : *samples) {
    std::string from = s.source_kind;
    if (s.segment_id) from += " " + std::to_string(*s.segment_id);
    if (!s.original_label.empty()) from += " (was " + s.original_label + ")";
    t.AddRow({std::to_string(s.id), s.label, from, s.start_ms ? FormatHms(*s.start_ms) : "start",
              s.end_ms ? FormatHms(*s.end_ms) : "end", s.performer.empty() ? "-" : s.performer,
              BaseName(s.source_path)});
  }
  t.Print(ctx.out);
  return kExitOk;
}

struct SamplesRemoveOptions {
  std::string db_path = "vidx.db";
  std::vector<int64_t> ids;
};

int RunSamplesRemove(const SamplesRemoveOptions& o, CliContext& ctx) {
  auto db = IndexDb::Open(o.db_path, IndexDb::Mode::kReadWrite);
  if (!db.ok()) return ReportError(ctx, db.status());
  int missing = 0;
  for (int64_t id : o.ids) {
    auto removed = (*db)->RemoveSample(id);
    if (!removed.ok()) return ReportError(ctx, removed.status());
    if (*removed) {
      ctx.out << "Removed sample " << id << "\n";
    } else {
      ctx.err << "vidx: no sample " << id << "\n";
      ++missing;
    }
  }
  return missing ? kExitFailure : kExitOk;
}

}  // namespace

CommandFn RegisterSamplesCommand(CLI::App& app, CliContext& ctx) {
  CLI::App* sub = app.add_subcommand("samples", "The training set: add found segments or clips, list, remove");
  sub->require_subcommand(1);
  auto add = std::make_shared<SamplesAddOptions>();
  CLI::App* a = sub->add_subcommand("add", "Add a training sample from a found segment or a clip");
  a->footer(
      "Examples:\n  vidx samples add --segment 42                 # confirm what vidx found\n"
      "  vidx samples add --segment 43 --label run     # correct it\n"
      "  vidx samples add --clip jog.mp4 --label run --performer ana --from 0:02 --to 0:05\n"
      "  vidx samples add --cvat corrected.xml --video vtest.avi   # every segment of a CVAT annotation");
  AddDbOption(a, &add->db_path);
  a->add_option("--segment", add->segment_id, "a segment id from `vidx search`");
  a->add_option("--clip", add->clip, "a video file holding one person")->check(ReadableFile());
  a->add_option("--label", add->label, "the action (for a segment: a correction of its label)");
  a->add_option("--performer", add->performer, "who performs it (the leave-one-out group)");
  a->add_option("--from", add->from, "start within the clip (s, MM:SS or HH:MM:SS.mmm)");
  a->add_option("--to", add->to, "end within the clip");
  a->add_option("--box", add->box, "the person's box x,y,w,h (px) in every frame of the clip")->delimiter(',');
  a->add_option("--cvat", add->cvat,
                "a CVAT for video XML file (`vidx export tracks --format cvat`, corrected): "
                "one sample per action segment, with its boxes (--label: only that label)")
      ->check(ReadableFile());
  a->add_option("--video", add->video, "the video the --cvat file annotates (default: its source beside the file)")
      ->check(ReadableFile());

  auto list = std::make_shared<SamplesListOptions>();
  CLI::App* l = sub->add_subcommand("list", "List the training samples");
  AddDbOption(l, &list->db_path);
  l->add_option("--label", list->label, "only this label");
  l->add_flag("--json", list->json, "print JSON");

  auto remove = std::make_shared<SamplesRemoveOptions>();
  CLI::App* r = sub->add_subcommand("remove", "Remove training samples by id");
  AddDbOption(r, &remove->db_path);
  r->add_option("ids", remove->ids, "sample ids")->required();

  return [add, list, remove, a, l, r, &ctx]() {
    if (a->parsed()) return RunSamplesAdd(*add, ctx);
    if (l->parsed()) return RunSamplesList(*list, ctx);
    if (r->parsed()) return RunSamplesRemove(*remove, ctx);
    return kExitUsage;
  };
}

}  // namespace vidx
