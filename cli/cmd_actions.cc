// vidx train DATASET -o MODEL   : an action model (thesis ch. 4) from labelled clips.
// vidx classify CLIP... --model : ranked labels with distances for each clip.
// vidx eval actions DATASET     : leave-one-performer-out accuracy, or a
//                                 parameter sweep (thesis Figures 4.9, 4.13, 4.14).
#include <cmath>
#include <filesystem>
#include <map>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "core/files.h"
#include "core/limits.h"
#include "core/options.h"
#include "core/version.h"
#include "datasets/readers.h"
#include "db/index_db.h"
#include "indexer/options_json.h"
#include "recognizer/evaluation.h"
#include "recognizer/recognizer.h"
#include "recognizer/sweep_plot.h"
#include "synth/mocap_dataset.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;

// Where the clips of a data set come from.
struct DatasetOptions {
  std::string path;
  MocapDatasetOptions mocap;  // For a mocap-bandai folder (rendered, see synth/).
  AnnotatedVideoOptions annotated;  // For annotated footage (datasets/readers.h).
};

bool IsMocapFolder(const std::string& dir) {
  std::ifstream in(dir + "/index.csv");
  std::string header;
  std::getline(in, header);
  return fs::is_directory(dir + "/bvh") && header.find("recording_group") != std::string::npos;
}

// Reads a data set folder: Weizmann strips, a LABEL/clip folder, or BVH motion
// capture, which is rendered into clips of a figure (a rendering, not video).
StatusOr<std::vector<LabelledClip>> LoadDataset(const DatasetOptions& o, CliContext& ctx, std::string* kind) {
  if (!fs::is_directory(o.path)) return Status::NotFound("no data set folder at " + o.path);
  if (IsAnnotatedVideoFolder(o.path)) {
    *kind = "annotated footage";
    ctx.err << "Reading the annotated segments of " << o.path << " (labels: "
            << (o.annotated.labels.empty() ? "all" : o.annotated.labels) << ")...\n";
    return ReadAnnotatedVideos(o.path, o.annotated);
  }
  if (!IsMocapFolder(o.path)) {
    *kind = "clips";
    return ReadDataset(o.path);
  }
  *kind = "mocap (rendered)";
  ctx.err << "Rendering motion capture in " << o.path << " (labels: " << (o.mocap.labels.empty() ? "all" : o.mocap.labels)
          << ")...\n";
  std::vector<LabelledClip> clips;
  Status s = ForEachMocapClip(o.path, o.mocap, {}, [&](MocapClip&& m) {
    LabelledClip c;
    c.label = m.label;
    c.group = m.group;
    c.source = m.source;
    c.fps = m.fps;
    c.frames = std::move(m.frames);
    c.boxes = std::move(m.boxes);
    clips.push_back(std::move(c));
    return true;
  });
  if (!s.ok()) return s;
  return clips;
}

void AddDatasetOptions(CLI::App* sub, DatasetOptions* o, bool required = true) {
  CLI::Option* dataset = sub->add_option("dataset", o->path,
                                         "data set folder: LABEL/clip files (optional clips.csv), a Weizmann-style "
                                         "index.csv, mocap-bandai BVH (rendered), or annotated footage (subfolders "
                                         "with a video, gt_tracks.txt and gt_segments.csv)");
  if (required) dataset->required();
  AddOptionFlags(sub, o->mocap, "mocap.", "Motion-capture rendering (mocap-bandai folders)");
  AddOptionFlags(sub, o->annotated, "annotated.", "Annotated footage (video + gt_tracks.txt + gt_segments.csv folders)");
}

std::string ReadFile(const std::string& path, Status* status) {
  auto bytes = ReadTextFile(path, "model file", int64_t{1} << 30);
  if (!bytes.ok()) {
    *status = bytes.status();
    return {};
  }
  return std::move(bytes).value();
}

Status WriteBytes(const OutputTarget& target, const std::string& bytes) {
  return WriteFileAtomically(target, [&bytes](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return Status::Ok();
  });
}

// ---------------------------------------------------------------- train

// The boxes of a stored sample, one per clip frame, checked against the
// clip's frames: "[[frame, x, y, w, h], ...]", frame -1 standing for all.
Status SampleBoxes(const SampleRecord& s, double start_s, LabelledClip* clip) {
  const auto boxes = nlohmann::json::parse(s.boxes_json, nullptr, false);
  if (!boxes.is_array() || boxes.empty()) return Status::Corrupt("its boxes are not a list");
  const int width = clip->frames.empty() ? 0 : clip->frames[0].cols;
  const int height = clip->frames.empty() ? 0 : clip->frames[0].rows;
  std::map<int64_t, BoxPx> by_frame;
  for (const auto& b : boxes) {
    if (!b.is_array() || b.size() != 5 || !b[0].is_number_integer()) return Status::Corrupt("a box is not [frame, x, y, w, h]");
    for (size_t i = 1; i < 5; ++i) {
      if (!b[i].is_number()) return Status::Corrupt("a box holds a value that is not a number");
    }
    const BoxPx box{b[1].get<double>(), b[2].get<double>(), b[3].get<double>(), b[4].get<double>()};
    VIDX_RETURN_IF_ERROR(CheckBoxInFrame(box, width, height, "its box for frame " + std::to_string(b[0].get<int64_t>())));
    by_frame[b[0].get<int64_t>()] = box;
  }
  // Clip frame k is video frame first + k (ReadVideoClip: time = index / fps).
  const int64_t first = static_cast<int64_t>(std::ceil(start_s * clip->fps - 1e-9));
  clip->boxes.clear();
  for (size_t k = 0; k < clip->frames.size(); ++k) {
    auto it = by_frame.lower_bound(first + static_cast<int64_t>(k));
    if (by_frame.begin()->first == -1) it = by_frame.begin();  // one box for all frames
    else if (it == by_frame.end()) it = std::prev(by_frame.end());
    clip->boxes.push_back(it->second);
  }
  return Status::Ok();
}

// The clips of the index's training samples (`vidx samples`): each sample's
// stretch of its video, with the person's boxes when they are known. A sample
// that cannot be used (its video unreadable, a bad label or box stored by an
// older vidx) is skipped with a message on `warn`.
StatusOr<std::vector<LabelledClip>> LoadSamples(const std::string& db_path, std::ostream& warn,
                                                std::vector<int64_t>* ids, const std::atomic<bool>* cancel) {
  VIDX_ASSIGN_OR_RETURN(auto db, IndexDb::Open(db_path, IndexDb::Mode::kReadOnly));
  VIDX_ASSIGN_OR_RETURN(auto samples, db->ListSamples());
  if (samples.empty()) return Status::NotFound("no training samples in " + db_path + " (add some with `vidx samples add`)");
  std::vector<LabelledClip> clips;
  for (const SampleRecord& s : samples) {
    if (cancel && cancel->load()) return Status::Aborted("interrupted");
    const std::string name = "sample " + std::to_string(s.id);
    Status usable = CheckLabel(s.label, "its label");
    const double start_s = s.start_ms.value_or(0) / 1000.0;
    const double end_s = s.end_ms ? *s.end_ms / 1000.0 + 1e-6 : 0;  // inclusive end frame
    const std::string group = s.performer.empty() ? "sample-" + std::to_string(s.id) : s.performer;
    StatusOr<LabelledClip> clip =
        usable.ok() ? ReadVideoClip(s.source_path, start_s, end_s, s.label, group) : StatusOr<LabelledClip>(usable);
    if (clip.ok() && !s.boxes_json.empty()) usable = SampleBoxes(s, start_s, &*clip);
    if (!clip.ok()) usable = clip.status();
    if (!usable.ok()) {
      warn << "vidx: skipping " << name << ": " << usable.message() << " (remove it with `vidx samples remove "
           << s.id << "`)\n";
      continue;
    }
    clip->source = name + " (" + clip->source + ")";
    clips.push_back(std::move(clip).value());
    ids->push_back(s.id);
  }
  if (clips.empty()) return Status::InvalidArgument("no usable training samples in " + db_path);
  return clips;
}

struct TrainOptions {
  bool from_samples = false;
  DatasetOptions dataset;
  std::vector<std::string> also;  // More data set folders, read with the same options.
  RecognizerOptions recognizer;
  std::string output;
  std::string name;
  std::string db_path = "vidx.db";
  bool no_db = false;
  bool force = false;  // Replace an existing model file.
};

StatusOr<int64_t> StoreModel(const TrainOptions& o, const ActionModel& model, const std::string& bytes,
                             const std::string& kind, size_t clips, std::set<std::string> groups,
                             const std::vector<int64_t>& sample_ids, int* version) {
  VIDX_ASSIGN_OR_RETURN(auto db, IndexDb::Open(o.db_path));
  std::vector<std::string> also;
  for (const std::string& path : o.also) also.push_back(fs::absolute(path).string());
  nlohmann::json provenance = {{"dataset", o.from_samples ? "samples:" + o.db_path : fs::absolute(o.dataset.path).string()},
                               {"also", also},
                               {"sample_ids", sample_ids},
                               {"dataset_kind", kind},
                               {"clips", clips},
                               {"groups", groups},
                               {"software_version", kVersion},
                               {"file", fs::absolute(o.output).string()}};
  if (kind.find("mocap (rendered)") != std::string::npos) provenance["mocap"] = OptionsToJson(o.dataset.mocap);
  if (kind.find("annotated footage") != std::string::npos) provenance["annotated"] = OptionsToJson(o.dataset.annotated);
  ModelRecord record;
  record.name = o.name.empty() ? fs::path(o.output).stem().string() : o.name;
  record.labels = model.labels;
  record.options_json = OptionsToJson(model.options).dump();
  record.provenance_json = provenance.dump();
  record.data = bytes;
  VIDX_ASSIGN_OR_RETURN(const int64_t id, db->AddModel(&record));
  *version = static_cast<int>(record.version);
  return id;
}

int RunTrain(const TrainOptions& o, CliContext& ctx) {
  Status valid = o.recognizer.Validate();
  if (!valid.ok()) return ReportError(ctx, valid);
  if (o.from_samples == !o.dataset.path.empty()) {
    return ReportError(ctx, Status::InvalidArgument("give either a DATASET folder or --from-samples"));
  }
  auto target = CheckOutputForIndex(o.output, o.db_path, o.force);
  if (!target.ok()) return ReportError(ctx, target.status());
  std::string kind = "samples";
  std::vector<int64_t> sample_ids;
  if (o.from_samples && !o.also.empty()) {
    return ReportError(ctx, Status::InvalidArgument("--also adds to a DATASET folder, not to --from-samples"));
  }
  InterruptScope interrupt;
  auto clips = o.from_samples ? LoadSamples(o.db_path, ctx.err, &sample_ids, interrupt.flag())
                              : LoadDataset(o.dataset, ctx, &kind);
  if (interrupt.interrupted()) return kExitInterrupted;
  if (!clips.ok()) return ReportError(ctx, clips.status());
  for (const std::string& path : o.also) {
    DatasetOptions more = o.dataset;
    more.path = path;
    std::string more_kind;
    auto extra = LoadDataset(more, ctx, &more_kind);
    if (!extra.ok()) return ReportError(ctx, extra.status());
    for (LabelledClip& c : *extra) clips->push_back(std::move(c));
    if (kind.find(more_kind) == std::string::npos) kind += " + " + more_kind;
  }
  std::set<std::string> labels, groups;
  for (const LabelledClip& c : *clips) {
    labels.insert(c.label);
    groups.insert(c.group);
  }
  ctx.err << "Training on " << clips->size() << " clips, " << labels.size() << " labels, " << groups.size()
          << " performers/groups...\n";
  RecognizerOptions recognizer = o.recognizer;
  if (recognizer.fps <= 0) {
    // Record the clips' frame rate (their median) so that indexing samples faster footage down to it.
    std::vector<double> rates;
    for (const LabelledClip& c : *clips) rates.push_back(c.fps);
    std::nth_element(rates.begin(), rates.begin() + rates.size() / 2, rates.end());
    if (!rates.empty()) recognizer.fps = rates[rates.size() / 2];
  }
  if (interrupt.interrupted()) return kExitInterrupted;
  auto model = Train(*clips, recognizer);
  if (interrupt.interrupted()) {
    ctx.err << "vidx: interrupted; nothing written\n";
    return kExitInterrupted;
  }
  if (!model.ok()) return ReportError(ctx, model.status());
  const std::string bytes = SerializeActionModel(*model);
  Status w = WriteBytes(*target, bytes);
  if (!w.ok()) return ReportError(ctx, w);
  ctx.out << "Wrote " << o.output << " (" << FormatBytes(static_cast<int64_t>(bytes.size())) << "): labels";
  for (const std::string& l : model->labels) ctx.out << " " << l;
  ctx.out << "; m = " << model->num_eigenvectors() << " eigenvectors\n";
  if (!o.no_db) {
    int version = 0;
    auto id = StoreModel(o, *model, bytes, kind, clips->size(), groups, sample_ids, &version);
    if (!id.ok()) return ReportError(ctx, id.status().WithContext("storing the model in " + o.db_path));
    ctx.out << "Stored in " << o.db_path << " as model " << *id << " ("
            << (o.name.empty() ? fs::path(o.output).stem().string() : o.name) << " v" << version << ")\n";
  }
  return kExitOk;
}

// ---------------------------------------------------------------- classify

struct ClassifyOptions {
  std::vector<std::string> clips;
  std::string model_path;
  std::string from;
  std::string to;
  std::vector<double> box;  // x, y, w, h of the person in every frame; empty: locate (§4.3.2).
  int top = 3;
  bool json = false;
};

int RunClassify(const ClassifyOptions& o, CliContext& ctx) {
  std::optional<BoxPx> box;
  if (!o.box.empty()) {
    if (o.box.size() != 4) return ReportError(ctx, Status::InvalidArgument("--box needs x,y,w,h (image px)"));
    box = BoxPx{o.box[0], o.box[1], o.box[2], o.box[3]};
    // The frame is checked per clip; first what needs no clip.
    for (double v : o.box) {
      if (!std::isfinite(v)) return ReportError(ctx, Status::InvalidArgument("--box must be finite numbers x,y,w,h (image px)"));
    }
    if (!(box->w > 0 && box->h > 0)) return ReportError(ctx, Status::InvalidArgument("--box needs w, h > 0 (image px)"));
  }
  double start_s = 0, end_s = 0;
  if (!o.from.empty()) {
    auto ms = ParseTimeMs(o.from);
    if (!ms.ok()) return ReportError(ctx, ms.status());
    start_s = *ms / 1000;
  }
  if (!o.to.empty()) {
    auto ms = ParseTimeMs(o.to);
    if (!ms.ok()) return ReportError(ctx, ms.status());
    end_s = *ms / 1000;
    if (end_s <= start_s) return ReportError(ctx, Status::InvalidArgument("--to must be after --from"));
  }
  Status read;
  const std::string bytes = ReadFile(o.model_path, &read);
  if (!read.ok()) return ReportError(ctx, read);
  auto model = ParseActionModel(bytes);
  if (!model.ok()) return ReportError(ctx, model.status().WithContext(o.model_path));
  const ActionRecognizer recognizer(std::move(model).value());

  nlohmann::json all = nlohmann::json::array();
  int failures = 0;
  for (const std::string& path : o.clips) {
    auto clip = ReadVideoClip(path, start_s, end_s, "", "");
    if (clip.ok() && box && !clip->frames.empty()) {
      Status fits = CheckBoxInFrame(*box, clip->frames[0].cols, clip->frames[0].rows, "--box");
      if (!fits.ok()) return ReportError(ctx, fits.WithContext(path));
      clip->boxes.assign(clip->frames.size(), *box);
    }
    StatusOr<Classification> result = clip.ok() ? recognizer.Classify(*clip) : StatusOr<Classification>(clip.status());
    if (!result.ok()) {
      ++failures;
      ctx.err << "vidx: " << path << ": " << result.status().message() << "\n";
      continue;
    }
    const auto& ranked = result->Ranked();
    if (o.json) {
      nlohmann::json j = {{"clip", path}, {"label", result->BestLabel()}, {"ranked", nlohmann::json::array()}};
      for (size_t i = 0; i < ranked.size() && static_cast<int>(i) < o.top; ++i) {
        j["ranked"].push_back({{"label", ranked[i].label}, {"distance", ranked[i].distance}});
      }
      all.push_back(j);
      continue;
    }
    ctx.out << path << ": " << result->BestLabel() << "\n";
    Table t({"RANK", "LABEL", "DISTANCE"});
    t.RightAlign(0);
    t.RightAlign(2);
    for (size_t i = 0; i < ranked.size() && static_cast<int>(i) < o.top; ++i) {
      t.AddRow({std::to_string(i + 1), ranked[i].label, FormatFixed(ranked[i].distance, 4)});
    }
    t.Print(ctx.out);
  }
  if (o.json) ctx.out << all.dump(2) << std::endl;
  return failures ? kExitFailure : kExitOk;
}

// ---------------------------------------------------------------- eval actions

struct EvalActionsOptions {
  DatasetOptions dataset;
  RecognizerOptions recognizer;
  std::string protocol = "leave-one-performer-out";
  std::string sweep;
  std::vector<std::string> values;
  std::string out_dir = ".";
  bool json = false;
};

int RunEvalActions(const EvalActionsOptions& o, CliContext& ctx) {
  Status valid = o.recognizer.Validate();
  if (!valid.ok()) return ReportError(ctx, valid);
  if (o.protocol != "leave-one-performer-out" && o.protocol != "leave-one-group-out") {
    return ReportError(ctx, Status::InvalidArgument("--protocol must be leave-one-performer-out or leave-one-group-out"));
  }
  std::optional<SweepParameter> sweep;
  if (!o.sweep.empty()) {
    auto p = ParseSweepParameter(o.sweep);
    if (!p.ok()) return ReportError(ctx, Status::InvalidArgument(p.status().message()));
    sweep = *p;
  }
  std::string kind;
  auto clips = LoadDataset(o.dataset, ctx, &kind);
  if (!clips.ok()) return ReportError(ctx, clips.status());
  EvaluationProtocol protocol{o.protocol};

  if (!sweep) {
    auto report = Evaluate(*clips, o.recognizer, protocol);
    if (!report.ok()) return ReportError(ctx, report.status());
    if (o.json) {
      nlohmann::json j = {{"dataset", o.dataset.path}, {"kind", kind}, {"protocol", o.protocol},
                          {"clips", report->clips.size()}, {"labels", report->labels}, {"groups", report->groups},
                          {"eigenvectors", report->eigenvectors}, {"variance_share", report->variance_share}};
      for (const ClassifierReport& c : report->classifiers) {
        const char* name = c.kind == ClassifierKind::kMinimumDistance          ? "md"
                           : c.kind == ClassifierKind::kMinimumAverageDistance ? "mad"
                                                                                : "mda";
        j[name] = {{"accuracy", c.accuracy}, {"top2_accuracy", c.top2_accuracy},
                   {"per_class_recall", c.per_class_recall}, {"confusion", c.confusion}};
      }
      ctx.out << j.dump(2) << std::endl;
    } else {
      ctx.out << o.dataset.path << " (" << kind << "): " << report->clips.size() << " clips, " << report->labels.size()
              << " labels, " << report->groups.size() << " groups, " << o.protocol << "\n\n";
      ctx.out << FormatEvaluationReport(*report);
    }
    return kExitOk;
  }

  std::vector<std::string> values = o.values.empty() ? DefaultSweepValues(*sweep) : o.values;
  ctx.err << "Sweeping " << SweepParameterName(*sweep) << " over " << values.size() << " values...\n";
  auto rows = Sweep(*clips, o.recognizer, protocol, *sweep, values);
  if (!rows.ok()) return ReportError(ctx, rows.status());
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  const std::string base = (fs::path(o.out_dir) / ("sweep-" + std::string(SweepParameterName(*sweep)))).string();
  OutputPolicy overwrite;
  overwrite.force = true;  // A sweep replaces the previous sweep's files.
  auto csv = CheckOutputPath(base + ".csv", overwrite);
  if (!csv.ok()) return ReportError(ctx, csv.status());
  Status w = WriteBytes(*csv, SweepRowsToCsv(*rows));
  if (!w.ok()) return ReportError(ctx, w);
  const cv::Mat plot = PlotSweep(*rows);
  if (!cv::imwrite(base + ".png", plot)) return ReportError(ctx, Status::IoError("cannot write " + base + ".png"));
  ctx.out << SweepRowsToCsv(*rows);
  ctx.err << "wrote " << base << ".csv and " << base << ".png\n";
  return kExitOk;
}

}  // namespace

CommandFn RegisterTrainCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* sub = app.add_subcommand("train", "Train an action model from a labelled data set (thesis ch. 4)");
  sub->footer("Each training makes a new model version in the index; earlier ones are kept.\n"
              "Examples:\n  vidx train ../shared/data/weizmann-subset -o weizmann.vidxmodel\n"
              "  vidx train ../shared/data/mocap-bandai --mocap.labels walk,run,bow -o mocap.vidxmodel\n"
              "  vidx train --from-samples -o mine.vidxmodel      # the samples added with `vidx samples add`\n"
              "  vidx train ../shared/data/mocap-bandai --also scenes/ -o mixed.vidxmodel  # + annotated footage");
  AddDatasetOptions(sub, &o->dataset, /*required=*/false);
  sub->add_flag("--from-samples", o->from_samples, "train on the index's training samples (`vidx samples`)");
  sub->add_option("--also", o->also, "another data set folder whose clips join DATASET's (repeatable)")
      ->check(CLI::ExistingDirectory);
  sub->add_option("-o,--output", o->output, "model file to write")->required();
  AddForceFlag(sub, &o->force);
  sub->add_option("--name", o->name, "model name in the index (default: the file name)");
  AddDbOption(sub, &o->db_path);
  sub->add_flag("--no-db", o->no_db, "do not store the model in the index");
  AddOptionFlags(sub, o->recognizer, "recognizer.", "Recognizer options");
  return [o, &ctx]() { return RunTrain(*o, ctx); };
}

CommandFn RegisterClassifyCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<ClassifyOptions>();
  CLI::App* sub = app.add_subcommand("classify", "Classify the action in video clips with a model");
  sub->add_option("clips", o->clips, "video clips, one person each")->required()->check(ReadableFile());
  sub->add_option("-m,--model", o->model_path, "model file from `vidx train`")->required();
  sub->add_option("--from", o->from, "start of the clip inside each video (s, MM:SS or HH:MM:SS.mmm)");
  sub->add_option("--to", o->to, "end of the clip inside each video");
  sub->add_option("--box", o->box, "the person's box x,y,w,h (px) in every frame; default: found by background "
                  "subtraction (§4.3.2)")->delimiter(',');
  sub->add_option("--top", o->top, "labels to list per clip")->capture_default_str();
  sub->add_flag("--json", o->json, "print JSON");
  return [o, &ctx]() { return RunClassify(*o, ctx); };
}

CLI::App* AddEvalActionsCommand(CLI::App* eval, CliContext& ctx, std::function<int()>* run) {
  auto o = std::make_shared<EvalActionsOptions>();
  // mocap-bandai's labels defined by motion: walk-left/right are walks in
  // other directions, dash is a run (7 labels; bye/byebye left out).
  // `--mocap.label_map ''` scores the takes' own labels.
  o->dataset.mocap.labels =
      "walk,walk-left,walk-right,run,dash,walk-back,wave-right-hand,wave-both-hands,raise-up-both-hands,bow";
  o->dataset.mocap.label_map = "walk-left=walk,walk-right=walk,dash=run";
  CLI::App* sub = eval->add_subcommand("actions", "Recognition accuracy by leave-one-performer-out, or a parameter sweep");
  sub->footer("Examples:\n  vidx eval actions ../shared/data/weizmann-subset\n"
              "  vidx eval actions ../shared/data/weizmann-subset --sweep m --out sweeps/\n"
              "  vidx eval actions ../shared/data/mocap-bandai --mocap.labels walk,run,dash,bow");
  AddDatasetOptions(sub, &o->dataset);
  sub->add_option("--protocol", o->protocol, "leave-one-performer-out (alias leave-one-group-out)")->capture_default_str();
  sub->add_option("--sweep", o->sweep, "repeat for each value of m, L or resolution (thesis Figs. 4.9, 4.14, 4.13)");
  sub->add_option("--values", o->values, "sweep values (default: the thesis's)")->delimiter(',');
  sub->add_option("--out", o->out_dir, "folder for the sweep's CSV and PNG")->capture_default_str();
  sub->add_flag("--json", o->json, "print JSON");
  AddOptionFlags(sub, o->recognizer, "recognizer.", "Recognizer options");
  *run = [o, &ctx]() { return RunEvalActions(*o, ctx); };
  return sub;
}

}  // namespace vidx
