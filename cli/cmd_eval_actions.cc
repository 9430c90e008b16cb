// vidx eval actions DATASET : leave-one-performer-out accuracy, or a parameter
// sweep (thesis Figures 4.9, 4.13, 4.14).
#include <filesystem>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli.h"
#include "cli/dataset_flags.h"
#include "cli/model_spec.h"
#include "cli/output.h"
#include "recognizer/action_model.h"
#include "recognizer/evaluation.h"
#include "recognizer/sweep_plot.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;

struct EvalActionsOptions {
  DatasetOptions dataset;
  RecognizerOptions recognizer;
  std::string protocol = "leave-one-performer-out";
  std::string sweep;
  std::vector<std::string> values;
  std::string out_dir = ".";
  bool json = false;
  // Score this model (a file, or "default" for the shipped one) instead of
  // leave-one-performer-out training.
  std::string model;
  ModelScoreOptions score;
};

// Scores a trained model on the clips (no training): per label, clips and
// 1.5-s windows given the expected label.
int RunScoreModel(const EvalActionsOptions& o, const std::vector<LabelledClip>& clips, const std::string& kind,
                  CliContext& ctx) {
  const std::string path = o.model == "default" ? FindDefaultModelFile() : o.model;
  if (path.empty())
    return ReportError(ctx, Status::NotFound("no default model found (build the vidx_default_model target)"));
  auto model = ReadActionModelFile(path);
  if (!model.ok()) return ReportError(ctx, model.status());
  auto report = ScoreModel(*model, clips, o.score);
  if (!report.ok()) return ReportError(ctx, report.status());
  if (!o.json) {
    ctx.out << o.dataset.path << " (" << kind << "): " << clips.size() << " clips, model " << path << "\n\n";
    ctx.out << FormatModelScoreReport(*report);
    return kExitOk;
  }
  nlohmann::json j = {{"dataset", o.dataset.path},
                      {"kind", kind},
                      {"model", path},
                      {"clips", report->clips},
                      {"clips_correct", report->clips_correct},
                      {"windows", report->windows},
                      {"windows_correct", report->windows_correct}};
  for (const LabelScore& s : report->labels) {
    j["labels"][s.label] = {{"expected", s.expected},
                            {"clips", s.clips},
                            {"clips_correct", s.clips_correct},
                            {"windows", s.windows},
                            {"windows_correct", s.windows_correct},
                            {"window_predictions", s.window_predictions}};
  }
  ctx.out << j.dump(2) << std::endl;
  return kExitOk;
}

void PrintReport(const EvalActionsOptions& o, const std::string& kind, const EvaluationReport& report,
                 CliContext& ctx) {
  if (!o.json) {
    ctx.out << o.dataset.path << " (" << kind << "): " << report.clips.size() << " clips, " << report.labels.size()
            << " labels, " << report.groups.size() << " groups, " << o.protocol << "\n\n";
    ctx.out << FormatEvaluationReport(report);
    return;
  }
  nlohmann::json j = {{"dataset", o.dataset.path},
                      {"kind", kind},
                      {"protocol", o.protocol},
                      {"clips", report.clips.size()},
                      {"labels", report.labels},
                      {"groups", report.groups},
                      {"eigenvectors", report.eigenvectors},
                      {"variance_share", report.variance_share}};
  for (const ClassifierReport& c : report.classifiers) {
    j[NameOf(c.kind)] = {{"accuracy", c.accuracy},
                         {"top2_accuracy", c.top2_accuracy},
                         {"per_class_recall", c.per_class_recall},
                         {"confusion", c.confusion}};
  }
  ctx.out << j.dump(2) << std::endl;
}

// Runs the sweep and writes its CSV and plot into --out.
int RunSweep(const EvalActionsOptions& o, const std::vector<LabelledClip>& clips, const EvaluationProtocol& protocol,
             SweepParameter sweep, CliContext& ctx) {
  std::vector<std::string> values = o.values.empty() ? DefaultSweepValues(sweep) : o.values;
  ctx.err << "Sweeping " << SweepParameterName(sweep) << " over " << values.size() << " values...\n";
  auto rows = Sweep(clips, o.recognizer, protocol, sweep, values);
  if (!rows.ok()) return ReportError(ctx, rows.status());
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  const std::string base = (fs::path(o.out_dir) / ("sweep-" + std::string(SweepParameterName(sweep)))).string();
  OutputPolicy overwrite;
  overwrite.force = true;  // A sweep replaces the previous sweep's files.
  auto csv = CheckOutputPath(base + ".csv", overwrite);
  if (!csv.ok()) return ReportError(ctx, csv.status());
  Status w = WriteFileAtomically(*csv, SweepRowsToCsv(*rows));
  if (!w.ok()) return ReportError(ctx, w);
  const cv::Mat plot = PlotSweep(*rows);
  if (!cv::imwrite(base + ".png", plot)) return ReportError(ctx, Status::IoError("cannot write " + base + ".png"));
  ctx.out << SweepRowsToCsv(*rows);
  ctx.err << "wrote " << base << ".csv and " << base << ".png\n";
  return kExitOk;
}

int RunEvalActions(const EvalActionsOptions& o, CliContext& ctx) {
  Status valid = o.recognizer.Validate();
  if (!valid.ok()) return ReportError(ctx, valid);
  if (o.protocol != "leave-one-performer-out" && o.protocol != "leave-one-group-out") {
    return ReportError(ctx,
                       Status::InvalidArgument("--protocol must be leave-one-performer-out or leave-one-group-out"));
  }
  std::optional<SweepParameter> sweep;
  if (!o.sweep.empty()) {
    auto p = ParseSweepParameter(o.sweep);
    if (!p.ok()) return ReportError(ctx, Status::InvalidArgument(p.status().message()));
    sweep = *p;
  }
  std::string kind;
  auto clips = ReadDatasetForCommand(o.dataset, ctx, &kind);
  if (!clips.ok()) return ReportError(ctx, clips.status());
  if (!o.model.empty()) return RunScoreModel(o, *clips, kind, ctx);
  const EvaluationProtocol protocol{o.protocol};
  if (sweep) return RunSweep(o, *clips, protocol, *sweep, ctx);
  auto report = Evaluate(*clips, o.recognizer, protocol);
  if (!report.ok()) return ReportError(ctx, report.status());
  PrintReport(o, kind, *report, ctx);
  return kExitOk;
}

}  // namespace

CLI::App* AddEvalActionsCommand(CLI::App* eval, CliContext& ctx, CommandFn* run) {
  auto o = std::make_shared<EvalActionsOptions>();
  // mocap-bandai's labels defined by motion: walk-left/right are walks in
  // other directions, dash is a run (7 labels; bye/byebye left out).
  // `--mocap.label_map ''` scores the takes' own labels.
  o->dataset.mocap.labels =
      "walk,walk-left,walk-right,run,dash,walk-back,wave-right-hand,wave-both-hands,raise-up-both-hands,bow";
  o->dataset.mocap.label_map = "walk-left=walk,walk-right=walk,dash=run";
  CLI::App* sub =
      eval->add_subcommand("actions", "Recognition accuracy by leave-one-performer-out, or a parameter sweep");
  sub->footer(
      "Examples:\n  vidx eval actions ../shared/data/weizmann-subset\n"
      "  vidx eval actions ../shared/data/weizmann-subset --sweep m --out sweeps/\n"
      "  vidx eval actions ../shared/data/mocap-bandai --mocap.labels walk,run,dash,bow\n"
      "  vidx eval actions ../shared/data/weizmann-subset --model default   # the shipped model, no training");
  AddDatasetOptions(sub, &o->dataset);
  sub->add_option("--protocol", o->protocol, "leave-one-performer-out (alias leave-one-group-out)")
      ->capture_default_str();
  sub->add_option("--sweep", o->sweep, "repeat for each value of m, L or resolution (thesis Figs. 4.9, 4.14, 4.13)");
  sub->add_option("--values", o->values, "sweep values (default: the thesis's)")->delimiter(',');
  sub->add_option("--out", o->out_dir, "folder for the sweep's CSV and PNG")->capture_default_str();
  sub->add_flag("--json", o->json, "print JSON");
  sub->add_option("--model", o->model,
                  "score this trained model on the clips instead of leave-one-performer-out training (a model file, "
                  "or 'default' for the one that ships with vidx)");
  sub->add_option("--expect", o->score.expect,
                  "with --model: comma-separated FROM=TO pairs, clips labelled FROM should get the model's label TO")
      ->capture_default_str();
  sub->add_option("--classifier", o->score.classifier,
                  "with --model: md, mad or mda (thesis §4.2.3.2; default the model's primary classifier)");
  sub->add_option("--window-s", o->score.window_s, "with --model: sliding window length, s")->capture_default_str();
  sub->add_option("--stride-s", o->score.stride_s, "with --model: time between window starts, s")
      ->capture_default_str();
  AddOptionFlags(sub, o->recognizer, "recognizer.", "Recognizer options");
  auto preset = AddPresetFlag<RecognizerPreset>(sub, &o->recognizer, "recognizer.", RecognizerPresetOptions,
                                                "recognizer options to start from (--recognizer.* flags still apply)");
  *run = [o, preset, &ctx]() {
    preset();
    return RunEvalActions(*o, ctx);
  };
  return sub;
}

}  // namespace vidx
