// vidx calibrate : the camera of a video estimated from the people who walk
// through it (tracker/self_calibration.h), written as a vidx camera JSON file
// that `vidx index --camera` reads, with a check picture; optionally compared
// with a reference calibration on ground-truth foot points.
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "core/files.h"
#include "eval/mot_metrics.h"
#include "indexer/indexer.h"
#include "indexer/video_source.h"
#include "tracker/camera_check.h"
#include "tracker/tracker.h"

namespace vidx {
namespace {

struct CalibrateOptions {
  std::string video;
  std::string output = "camera.json";
  std::string picture;    // Check picture (.png); empty = none.
  std::string reference;  // Reference calibration to compare with.
  std::string gt;         // MOTChallenge ground truth: foot points for the comparison.
  IndexOptions index;
  bool json = false;
  bool force = false;  // Replace existing output files.
};

// Compares the estimate with the reference on the ground-truth foot points
// (in the video's pixels; the reference may be for another size of the view).
StatusOr<CameraComparison> Compare(const CalibrateOptions& o, const Camera& estimate) {
  VIDX_ASSIGN_OR_RETURN(std::string text, ReadTextFile(o.reference, "camera file"));
  VIDX_ASSIGN_OR_RETURN(Camera reference, Camera::FromText(text, o.reference));
  std::vector<Eigen::Vector2d> feet;
  if (!o.gt.empty()) {
    VIDX_ASSIGN_OR_RETURN(std::vector<MotBox> gt, ReadMotFile(o.gt));
    VIDX_ASSIGN_OR_RETURN(std::unique_ptr<VideoSource> source, VideoSource::Open(o.video));
    const VideoInfo& info = source->info();
    TrackerSetup setup;  // The same aspect check as for `vidx index --camera`.
    setup.camera = reference;
    setup.pixel_aspect = info.pixel_aspect;
    VIDX_RETURN_IF_ERROR(
        ValidateTrackerSetup(o.index.tracker, setup, info.width, info.height).WithContext(o.reference));
    const double sx = static_cast<double>(reference.width_px()) / info.width;
    const double sy = static_cast<double>(reference.height_px()) / info.height;
    const size_t stride = std::max<size_t>(1, gt.size() / 1500);
    for (size_t i = 0; i < gt.size(); i += stride) {
      feet.emplace_back(sx * gt[i].box.CenterX(), sy * gt[i].box.Bottom());
    }
  } else {
    for (double fy = 0.5; fy < 1.0; fy += 0.05) {
      for (double fx = 0.05; fx < 1.0; fx += 0.1)
        feet.emplace_back(fx * reference.width_px(), fy * reference.height_px());
    }
  }
  return CompareCameras(estimate, reference, feet);
}

void PrintEstimate(const CalibrateOptions& o, const CameraEstimate& e, const CameraComparison* c, CliContext& ctx) {
  if (o.json) {
    nlohmann::json j = nlohmann::json::parse(CameraEstimateToJson(e, o.video));
    if (c) {
      j["comparison"] = {{"reference", o.reference},
                         {"horizon_row_estimate", c->horizon_row_estimate},
                         {"horizon_row_reference", c->horizon_row_reference},
                         {"horizon_error_frame_h", c->horizon_error_frame_h},
                         {"height_estimate_m", c->height_estimate_m},
                         {"height_reference_m", c->height_reference_m},
                         {"median_distance_error", c->median_distance_error},
                         {"pairs", c->pairs}};
    }
    ctx.out << j.dump(2) << "\n";
    return;
  }
  Table t({"", "estimate", "±"});
  t.AddRow({"camera height, m", FormatFixed(e.height_m, 2), FormatFixed(e.height_sigma_m, 2)});
  t.AddRow({"tilt, degrees", FormatFixed(e.tilt_deg, 1), FormatFixed(e.tilt_sigma_deg, 1)});
  t.AddRow({"roll, degrees", FormatFixed(e.roll_deg, 1), FormatFixed(e.roll_sigma_deg, 1)});
  t.AddRow({"focal length, px (from walking speeds)", FormatFixed(e.focal_px, 0), FormatFixed(e.focal_sigma_px, 0)});
  t.AddRow({e.vanishing_distance_px > 0 ? "horizon row, px (from people's lean and sizes)"
                                        : "horizon row, px (from people's sizes)",
            FormatFixed(e.horizon_row_px, 1), FormatFixed(e.horizon_sigma_px, 1)});
  t.AddRow({"people / observations", std::to_string(e.tracks) + " / " + std::to_string(e.observations), ""});
  t.Print(ctx.out);
  if (c) {
    ctx.out << "\nagainst " << o.reference << ": horizon " << FormatFixed(c->horizon_row_estimate, 1) << " vs "
            << FormatFixed(c->horizon_row_reference, 1) << " px (error "
            << FormatFixed(100 * c->horizon_error_frame_h, 1) << "% of the image height); camera height "
            << FormatFixed(c->height_estimate_m, 2) << " vs " << FormatFixed(c->height_reference_m, 2)
            << " m; ground distances: median error " << FormatFixed(100 * c->median_distance_error, 1) << "% over "
            << c->pairs << " pairs\n";
  }
}

int RunCalibrate(const CalibrateOptions& o, CliContext& ctx) {
  OutputPolicy policy;
  policy.force = o.force;
  policy.source_videos = {o.video};
  auto json_target = CheckOutputPath(o.output, policy);
  if (!json_target.ok()) return ReportError(ctx, json_target.status());
  std::optional<OutputTarget> picture_target;
  if (!o.picture.empty()) {
    const Status name = CheckPictureName(o.picture);
    if (!name.ok()) return ReportError(ctx, name);
    auto target = CheckOutputPath(o.picture, policy);
    if (!target.ok()) return ReportError(ctx, target.status());
    picture_target = *target;
  }
  auto estimate = EstimateVideoCamera(o.video, o.index);
  if (!estimate.ok()) return ReportError(ctx, estimate.status().WithContext(o.video));
  const Camera camera = estimate->ToCamera();
  std::optional<CameraComparison> comparison;
  if (!o.reference.empty()) {
    auto c = Compare(o, camera);
    if (!c.ok()) return ReportError(ctx, c.status());
    comparison = *c;
  }
  Status written = WriteFileAtomically(*json_target, CameraEstimateToJson(*estimate, o.video));
  if (!written.ok()) return ReportError(ctx, written);
  if (picture_target) {
    auto background = MedianBackground(o.video, 25);
    if (!background.ok()) return ReportError(ctx, background.status());
    const cv::Mat check = DrawCameraCheck(*background, camera, o.index.calibration.person_height_m);
    written = WritePicture(*picture_target, o.picture, check);
    if (!written.ok()) return ReportError(ctx, written);
  }
  PrintEstimate(o, *estimate, comparison ? &*comparison : nullptr, ctx);
  ctx.err << "wrote " << o.output << (o.picture.empty() ? "" : " and " + o.picture)
          << " (estimated: positions in approximate metres)\n";
  return kExitOk;
}

}  // namespace

CommandFn RegisterCalibrateCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* sub = app.add_subcommand("calibrate", "Estimate a video's camera from the people walking through it");
  sub->footer(
      "The camera (height, tilt, focal length) is fitted to the sizes of people walking alone: their\n"
      "image height grows with the row of their feet and vanishes at the horizon. `vidx index` does the\n"
      "same by itself when no --camera is given; this command writes the estimate to reuse or correct.\n"
      "Examples:\n"
      "  vidx calibrate vtest.avi -o camera.json --picture camera-check.png\n"
      "  vidx index footage/ --camera camera.json\n"
      "  vidx calibrate vtest.avi --reference View_001.xml --gt gt.txt   # compare with a calibration");
  sub->add_option("video", o->video, "the video")->required();
  sub->add_option("-o,--output", o->output, "camera JSON file to write")->capture_default_str();
  sub->add_option("--picture", o->picture, "check picture to write (.png): horizon, metre grid, person boxes");
  sub->add_option("--reference", o->reference,
                  "a calibration of the same view (Tsai XML or camera JSON) to compare with");
  sub->add_option("--gt", o->gt, "MOTChallenge ground truth: its foot points are where distances are compared");
  sub->add_flag("--json", o->json, "print the estimate (and comparison) as JSON");
  AddForceFlag(sub, &o->force);
  AddOptionFlags(sub, o->index.tracker, "tracker.", "Tracker options");
  AddOptionFlags(sub, o->index.calibration, "calibration.", "Self-calibration options");
  auto preset = AddPresetFlag<TrackerPreset>(sub, &o->index.tracker, "tracker.", TrackerPresetOptions,
                                             "tracker options to start from");
  return [o, preset, &ctx]() {
    preset();
    return RunCalibrate(*o, ctx);
  };
}

}  // namespace vidx
