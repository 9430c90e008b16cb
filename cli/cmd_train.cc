// vidx train DATASET -o MODEL : an action model (thesis ch. 4) from labelled
// clips, from the index's training samples (--from-samples), or both joined
// with more folders (--also).
#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/dataset_flags.h"
#include "cli/output.h"
#include "core/options_json.h"
#include "core/version.h"
#include "db/index_db.h"
#include "indexer/training_samples.h"
#include "recognizer/recognizer.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;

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

std::string ModelName(const TrainOptions& o) { return o.name.empty() ? fs::path(o.output).stem().string() : o.name; }

StatusOr<int64_t> StoreModel(const TrainOptions& o, const ActionModel& model, const std::string& bytes,
                             const std::string& kind, size_t clips, std::set<std::string> groups,
                             const std::vector<int64_t>& sample_ids, int* version) {
  VIDX_ASSIGN_OR_RETURN(auto db, IndexDb::Open(o.db_path));
  std::vector<std::string> also;
  for (const std::string& path : o.also) also.push_back(fs::absolute(path).string());
  nlohmann::json provenance = {
      {"dataset", o.from_samples ? "samples:" + o.db_path : fs::absolute(o.dataset.path).string()},
      {"also", also},
      {"sample_ids", sample_ids},
      {"dataset_kind", kind},
      {"clips", clips},
      {"groups", groups},
      {"software_version", kVersion},
      {"file", fs::absolute(o.output).string()}};
  if (kind.find(DatasetKindName(DatasetKind::kMocap)) != std::string::npos) {
    provenance["mocap"] = OptionsToJson(o.dataset.mocap);
  }
  if (kind.find(DatasetKindName(DatasetKind::kAnnotated)) != std::string::npos) {
    provenance["annotated"] = OptionsToJson(o.dataset.annotated);
  }
  ModelRecord record;
  record.name = ModelName(o);
  record.labels = model.labels;
  record.options_json = OptionsToJson(model.options).dump();
  record.provenance_json = provenance.dump();
  record.data = bytes;
  VIDX_ASSIGN_OR_RETURN(const int64_t id, db->AddModel(&record));
  *version = static_cast<int>(record.version);
  return id;
}

// The training clips: the samples, or DATASET and every --also folder.
// *kind names what was read ("samples", "clips + annotated footage", ...).
StatusOr<std::vector<LabelledClip>> ReadTrainingClips(const TrainOptions& o, CliContext& ctx,
                                                      const std::atomic<bool>* cancel, std::string* kind,
                                                      std::vector<int64_t>* sample_ids) {
  if (o.from_samples) {
    *kind = "samples";
    auto on_skipped = [&ctx](int64_t id, const std::string& reason) {
      ctx.err << "vidx: skipping sample " << id << ": " << reason << " (remove it with `vidx samples remove " << id
              << "`)\n";
    };
    VIDX_ASSIGN_OR_RETURN(SampleClips samples, LoadSampleClips(o.db_path, on_skipped, cancel));
    *sample_ids = std::move(samples.ids);
    return std::move(samples.clips);
  }
  VIDX_ASSIGN_OR_RETURN(std::vector<LabelledClip> clips, ReadDatasetForCommand(o.dataset, ctx, kind));
  for (const std::string& path : o.also) {
    DatasetOptions more = o.dataset;
    more.path = path;
    std::string more_kind;
    VIDX_ASSIGN_OR_RETURN(std::vector<LabelledClip> extra, ReadDatasetForCommand(more, ctx, &more_kind));
    for (LabelledClip& c : extra) clips.push_back(std::move(c));
    if (kind->find(more_kind) == std::string::npos) *kind += " + " + more_kind;
  }
  return clips;
}

// The clips' frame rate (their median), recorded in the model so that
// indexing samples faster footage down to it.
double MedianFps(const std::vector<LabelledClip>& clips) {
  std::vector<double> rates;
  for (const LabelledClip& c : clips) rates.push_back(c.fps);
  if (rates.empty()) return 0;
  std::nth_element(rates.begin(), rates.begin() + rates.size() / 2, rates.end());
  return rates[rates.size() / 2];
}

int RunTrain(const TrainOptions& o, CliContext& ctx) {
  Status valid = o.recognizer.Validate();
  if (!valid.ok()) return ReportError(ctx, valid);
  if (o.from_samples == !o.dataset.path.empty()) {
    return ReportError(ctx, Status::InvalidArgument("give either a DATASET folder or --from-samples"));
  }
  auto target = CheckOutputForIndex(o.output, o.db_path, o.force);
  if (!target.ok()) return ReportError(ctx, target.status());
  if (o.from_samples && !o.also.empty()) {
    return ReportError(ctx, Status::InvalidArgument("--also adds to a DATASET folder, not to --from-samples"));
  }
  InterruptScope interrupt;
  std::string kind;
  std::vector<int64_t> sample_ids;
  auto clips = ReadTrainingClips(o, ctx, interrupt.flag(), &kind, &sample_ids);
  if (interrupt.interrupted()) return kExitInterrupted;
  if (!clips.ok()) return ReportError(ctx, clips.status());
  std::set<std::string> labels, groups;
  for (const LabelledClip& c : *clips) {
    labels.insert(c.label);
    groups.insert(c.group);
  }
  ctx.err << "Training on " << clips->size() << " clips, " << labels.size() << " labels, " << groups.size()
          << " performers/groups...\n";
  RecognizerOptions recognizer = o.recognizer;
  if (recognizer.fps <= 0 && !clips->empty()) recognizer.fps = MedianFps(*clips);
  if (interrupt.interrupted()) return kExitInterrupted;
  auto model = Train(*clips, recognizer);
  if (interrupt.interrupted()) {
    ctx.err << "vidx: interrupted; nothing written\n";
    return kExitInterrupted;
  }
  if (!model.ok()) return ReportError(ctx, model.status());
  const std::string bytes = SerializeActionModel(*model);
  Status w = WriteFileAtomically(*target, bytes);
  if (!w.ok()) return ReportError(ctx, w);
  ctx.out << "Wrote " << o.output << " (" << FormatBytes(static_cast<int64_t>(bytes.size())) << "): labels";
  for (const std::string& l : model->labels) ctx.out << " " << l;
  ctx.out << "; m = " << model->num_eigenvectors() << " eigenvectors\n";
  if (!o.no_db) {
    int version = 0;
    auto id = StoreModel(o, *model, bytes, kind, clips->size(), groups, sample_ids, &version);
    if (!id.ok()) return ReportError(ctx, id.status().WithContext("storing the model in " + o.db_path));
    ctx.out << "Stored in " << o.db_path << " as model " << *id << " (" << ModelName(o) << " v" << version << ")\n";
  }
  return kExitOk;
}

}  // namespace

CommandFn RegisterTrainCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* sub = app.add_subcommand("train", "Train an action model from a labelled data set (thesis ch. 4)");
  sub->footer(
      "Each training makes a new model version in the index; earlier ones are kept.\n"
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
  auto preset = AddPresetFlag<RecognizerPreset>(sub, &o->recognizer, "recognizer.", RecognizerPresetOptions,
                                                "recognizer options to start from (--recognizer.* flags still apply)");
  return [o, preset, &ctx]() {
    preset();
    return RunTrain(*o, ctx);
  };
}

}  // namespace vidx
