// vidx classify CLIP... --model MODEL : ranked labels with distances for each clip.
#include <cmath>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "core/files.h"
#include "core/limits.h"
#include "datasets/readers.h"
#include "recognizer/recognizer.h"

namespace vidx {
namespace {

struct ClassifyOptions {
  std::vector<std::string> clips;
  std::string model_path;
  std::string from;
  std::string to;
  std::vector<double> box;  // x, y, w, h of the person in every frame; empty: locate (§4.3.2).
  int top = 3;
  bool json = false;
};

// The --box option: none, or finite x,y,w,h with w, h > 0 (the frame is
// checked per clip).
StatusOr<std::optional<BoxPx>> ParseBox(const std::vector<double>& values) {
  if (values.empty()) return std::optional<BoxPx>();
  if (values.size() != 4) return Status::InvalidArgument("--box needs x,y,w,h (image px)");
  for (double v : values) {
    if (!std::isfinite(v)) return Status::InvalidArgument("--box must be finite numbers x,y,w,h (image px)");
  }
  const BoxPx box{values[0], values[1], values[2], values[3]};
  if (!(box.w > 0 && box.h > 0)) return Status::InvalidArgument("--box needs w, h > 0 (image px)");
  return std::optional<BoxPx>(box);
}

// The --from/--to range in seconds (end 0: to the end of each video).
Status ParseRange(const ClassifyOptions& o, double* start_s, double* end_s) {
  if (!o.from.empty()) {
    VIDX_ASSIGN_OR_RETURN(const double ms, ParseTimeMs(o.from));
    *start_s = ms / 1000;
  }
  if (!o.to.empty()) {
    VIDX_ASSIGN_OR_RETURN(const double ms, ParseTimeMs(o.to));
    *end_s = ms / 1000;
    if (*end_s <= *start_s) return Status::InvalidArgument("--to must be after --from");
  }
  return Status::Ok();
}

void PrintRanked(const std::string& path, const Classification& result, const ClassifyOptions& o, CliContext& ctx,
                 nlohmann::json* all) {
  const auto& ranked = result.Ranked();
  if (o.json) {
    nlohmann::json j = {{"clip", path}, {"label", result.BestLabel()}, {"ranked", nlohmann::json::array()}};
    for (size_t i = 0; i < ranked.size() && static_cast<int>(i) < o.top; ++i) {
      j["ranked"].push_back({{"label", ranked[i].label}, {"distance", ranked[i].distance}});
    }
    all->push_back(j);
    return;
  }
  ctx.out << path << ": " << result.BestLabel() << "\n";
  Table t({"RANK", "LABEL", "DISTANCE"});
  t.RightAlign(0);
  t.RightAlign(2);
  for (size_t i = 0; i < ranked.size() && static_cast<int>(i) < o.top; ++i) {
    t.AddRow({std::to_string(i + 1), ranked[i].label, FormatFixed(ranked[i].distance, 4)});
  }
  t.Print(ctx.out);
}

int RunClassify(const ClassifyOptions& o, CliContext& ctx) {
  auto box = ParseBox(o.box);
  if (!box.ok()) return ReportError(ctx, box.status());
  double start_s = 0, end_s = 0;
  Status range = ParseRange(o, &start_s, &end_s);
  if (!range.ok()) return ReportError(ctx, range);
  auto model = ReadActionModelFile(o.model_path);
  if (!model.ok()) return ReportError(ctx, model.status());
  const ActionRecognizer recognizer(std::move(model).value());

  nlohmann::json all = nlohmann::json::array();
  int failures = 0;
  for (const std::string& path : o.clips) {
    auto clip = ReadVideoClip(path, start_s, end_s, "", "");
    if (clip.ok() && *box && !clip->frames.empty()) {
      Status fits = CheckBoxInFrame(**box, clip->frames[0].cols, clip->frames[0].rows, "--box");
      if (!fits.ok()) return ReportError(ctx, fits.WithContext(path));
      clip->boxes.assign(clip->frames.size(), **box);
    }
    StatusOr<Classification> result = clip.ok() ? recognizer.Classify(*clip) : StatusOr<Classification>(clip.status());
    if (!result.ok()) {
      ++failures;
      ctx.err << "vidx: " << path << ": " << result.status().message() << "\n";
      continue;
    }
    PrintRanked(path, *result, o, ctx, &all);
  }
  if (o.json) ctx.out << all.dump(2) << std::endl;
  return failures ? kExitFailure : kExitOk;
}

}  // namespace

CommandFn RegisterClassifyCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<ClassifyOptions>();
  CLI::App* sub = app.add_subcommand("classify", "Classify the action in video clips with a model");
  sub->add_option("clips", o->clips, "video clips, one person each")->required()->check(ReadableFile());
  sub->add_option("-m,--model", o->model_path, "model file from `vidx train`")->required();
  sub->add_option("--from", o->from, "start of the clip inside each video (s, MM:SS or HH:MM:SS.mmm)");
  sub->add_option("--to", o->to, "end of the clip inside each video");
  sub->add_option("--box", o->box,
                  "the person's box x,y,w,h (px) in every frame; default: found by background "
                  "subtraction (§4.3.2)")
      ->delimiter(',');
  sub->add_option("--top", o->top, "labels to list per clip")->capture_default_str();
  sub->add_flag("--json", o->json, "print JSON");
  return [o, &ctx]() { return RunClassify(*o, ctx); };
}

}  // namespace vidx
