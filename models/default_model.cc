#include "models/default_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <type_traits>
#include <utility>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "core/fnv1a.h"
#include "core/options.h"
#include "core/strings.h"
#include "core/version.h"
#include "recognizer/recognizer.h"

namespace vidx {
namespace {

// Options as a flat JSON object of dotted names (the provenance form).
template <typename S>
nlohmann::json OptionsJson(S options) {
  nlohmann::json out = nlohmann::json::object();
  ForEachOption(options, [&](const std::string& name, auto& field, const char*) { out[name] = field; });
  return out;
}

// "%g" without trailing zeros, for clip names.
std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", value);
  return buffer;
}

// Person-centred footage (Weizmann's strips) is cropped around the person's
// silhouette in every frame: when an arm goes out or up, or the person jumps,
// the crop moves and the still body moves in the frame. The stable-box clips
// imitate it: each frame is shifted by `follow` times its limb box's centre
// offset from the clip's median centre, and the box is the standing figure's
// (thesis §4.3.2: height h, base line, mid line), fixed in the frame.
constexpr double kPersonCentreFollowMin = 0.0, kPersonCentreFollowMax = 0.4;

void PersonCentre(MocapClip* clip, double follow) {
  std::vector<double> xs, ys;
  for (const BoxPx& b : clip->boxes) {
    xs.push_back(b.CenterX());
    ys.push_back(b.y + 0.5 * b.h);
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double mx = median(xs), my = median(ys);
  for (size_t i = 0; i < clip->frames.size() && i < xs.size(); ++i) {
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -follow * (xs[i] - mx), 0, 1, -follow * (ys[i] - my));
    cv::Mat moved;
    cv::warpAffine(clip->frames[i], moved, shift, clip->frames[i].size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    clip->frames[i] = moved;
  }
  // The standing figure's box on the base line, centred on the look-at
  // point's column (an in-place person's hips), as wide as Weizmann's.
  BoxPx box;
  box.h = clip->figure_height_px;
  box.w = 0.5 * box.h;
  box.x = 0.5 * clip->frames[0].cols - 0.5 * box.w;
  box.y = clip->baseline_y_px - box.h;
  clip->boxes.assign(clip->frames.size(), box);
}

}  // namespace

Status DefaultModelOptions::Validate() const {
  VIDX_ASSIGN_OR_RETURN(std::vector<std::string> kinds, ParseProceduralLabels(labels));
  if (kinds.empty()) return Status::InvalidArgument("labels must name at least one procedural action");
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, ""));
  VIDX_RETURN_IF_ERROR(ParseNumberList("view_azimuths_deg", view_azimuths_deg, -180, 180).status());
  VIDX_RETURN_IF_ERROR(ParseNumberList("view_elevations_deg", view_elevations_deg, 0, 80).status());
  VIDX_RETURN_IF_ERROR(ParseNumberList("capture_fps", capture_fps, 1, std::max(1.0, clips.fps)).status());
  VIDX_RETURN_IF_ERROR(clips.Validate().WithContext("clips"));
  VIDX_RETURN_IF_ERROR(recognizer.Validate().WithContext("recognizer"));
  return Status::Ok();
}

bool IsProceduralGesture(const std::string& action) {
  GestureKind unused;
  return ParseGestureKind(action, &unused);
}

StatusOr<std::vector<std::string>> ParseProceduralLabels(const std::string& labels) {
  std::vector<std::string> actions;
  for (const std::string& item : SplitList(labels)) {
    GaitKind kind;
    if (!ParseGaitKind(item, &kind) && !IsProceduralGesture(item)) {
      std::string known;
      for (GaitKind k : AllGaitKinds()) known += std::string(known.empty() ? "" : ", ") + GaitKindName(k);
      for (GestureKind k : AllGestureKinds()) known += std::string(", ") + GestureKindName(k);
      return Status::InvalidArgument("labels: '" + item + "' is not a procedural action (known: " + known + ")");
    }
    if (std::find(actions.begin(), actions.end(), item) != actions.end()) {
      return Status::InvalidArgument("labels: '" + item + "' is listed twice");
    }
    actions.push_back(item);
  }
  return actions;
}

StatusOr<std::vector<ProceduralClipSpec>> ListProceduralClips(const DefaultModelOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::vector<std::string> actions, ParseProceduralLabels(options.labels));
  VIDX_ASSIGN_OR_RETURN(std::vector<double> azimuths,
                        ParseNumberList("view_azimuths_deg", options.view_azimuths_deg, -180, 180));
  VIDX_ASSIGN_OR_RETURN(std::vector<double> elevations,
                        ParseNumberList("view_elevations_deg", options.view_elevations_deg, 0, 80));
  VIDX_ASSIGN_OR_RETURN(std::vector<double> rates,
                        ParseNumberList("capture_fps", options.capture_fps, 1, options.clips.fps));
  // Cameras: every (azimuth, elevation) pair, elevation-major.
  std::vector<std::pair<double, double>> cameras;
  for (double elevation : elevations) {
    for (double azimuth : azimuths) cameras.emplace_back(azimuth, elevation);
  }
  std::vector<ProceduralClipSpec> specs;
  for (const std::string& action : actions) {
    const bool gesture = IsProceduralGesture(action);
    const int performers = gesture ? options.gesture_performers : options.performers;
    const int renderings = gesture ? options.gesture_renderings_per_take : options.renderings_per_take;
    // Clip k of the label: camera k mod V, rate (k div V) mod F.
    size_t k = 0;
    for (int p = 0; p < performers; ++p) {
      for (int take = 0; take < options.takes; ++take) {
        for (int r = 0; r < renderings; ++r, ++k) {
          ProceduralClipSpec spec;
          spec.action = action;
          spec.performer = options.first_performer + p;
          spec.take = take;
          spec.rendering = r;
          spec.azimuth_deg = cameras[k % cameras.size()].first;
          spec.elevation_deg = cameras[k % cameras.size()].second;
          spec.capture_fps = rates[(k / cameras.size()) % rates.size()];
          const double share = gesture ? options.gesture_stable_box_share : 0;
          spec.stable_box = std::floor((k + 1) * share) > std::floor(k * share);
          specs.push_back(spec);
        }
      }
    }
  }
  return specs;
}

StatusOr<LabelledClip> RenderProceduralClip(const DefaultModelOptions& options, const ProceduralClipSpec& spec) {
  MocapDatasetOptions render = options.clips;
  render.seed = options.clips.seed + static_cast<uint64_t>(spec.rendering);
  render.render.view_azimuth_offset_deg = spec.azimuth_deg;
  render.render.view_elevation_deg = spec.elevation_deg;
  // The motion is sampled at the capture rate and played at clips.fps: a
  // clip of max_seconds * capture_fps frames (no plates: plain or noise
  // backgrounds, AppearanceRanges' probabilities).
  render.fps = spec.capture_fps;
  GaitKind gait;
  GestureKind gesture;
  StatusOr<MocapClip> made = Status::InvalidArgument("'" + spec.action + "' is not a procedural action");
  if (ParseGaitKind(spec.action, &gait)) {
    made = RenderProceduralClip(gait, spec.performer, spec.take, render);
  } else if (ParseGestureKind(spec.action, &gesture)) {
    made = RenderGestureClip(gesture, spec.performer, spec.take, render);
  }
  VIDX_ASSIGN_OR_RETURN(MocapClip rendered, std::move(made));
  const std::string clip_name = spec.action + "/" + std::to_string(spec.performer) + "/" + std::to_string(spec.take) +
                                "/" + std::to_string(spec.rendering);
  if (spec.stable_box && !rendered.frames.empty()) {
    PersonCentre(&rendered, kPersonCentreFollowMin + (kPersonCentreFollowMax - kPersonCentreFollowMin) *
                                                         (static_cast<double>(Fnv1a(clip_name) % 1000) / 999.0));
  }
  LabelledClip clip = ToLabelledClip(std::move(rendered));
  clip.fps = options.clips.fps;
  clip.source +=
      "/az" + Number(spec.azimuth_deg) + "-el" + Number(spec.elevation_deg) + "-" + Number(spec.capture_fps) + "fps";
  if (spec.rendering > 0) clip.source += "-r" + std::to_string(spec.rendering);
  if (spec.stable_box) clip.source += "-stable";
  return clip;
}

StatusOr<std::vector<LabelledClip>> RenderProceduralClips(const DefaultModelOptions& options) {
  VIDX_ASSIGN_OR_RETURN(std::vector<ProceduralClipSpec> specs, ListProceduralClips(options));
  std::vector<LabelledClip> clips;
  for (const ProceduralClipSpec& spec : specs) {
    VIDX_ASSIGN_OR_RETURN(LabelledClip clip, RenderProceduralClip(options, spec));
    clips.push_back(std::move(clip));
  }
  return clips;
}

StatusOr<ActionModel> MakeDefaultModel(const DefaultModelOptions& options) {
  VIDX_ASSIGN_OR_RETURN(std::vector<ProceduralClipSpec> specs, ListProceduralClips(options));
  RecognizerOptions recognizer = options.recognizer;
  recognizer.fps = options.clips.fps;
  // Features clip by clip, so that only one clip's frames are in memory
  // (the same model as Train on all clips).
  std::vector<LabelledFeatures> samples;
  for (const ProceduralClipSpec& spec : specs) {
    VIDX_ASSIGN_OR_RETURN(const LabelledClip clip, RenderProceduralClip(options, spec));
    StatusOr<ActionFeatures> features = ExtractActionFeatures(clip, recognizer);
    if (!features.ok()) return features.status().WithContext(clip.source);
    samples.push_back({clip.label, clip.group, clip.source, *std::move(features)});
  }
  VIDX_ASSIGN_OR_RETURN(ActionModel model, TrainFromFeatures(samples, recognizer));
  model.reject_distance = options.reject_distance;
  return model;
}

std::string DefaultModelProvenanceJson(const DefaultModelOptions& options, const ActionModel& model) {
  nlohmann::json doc;
  doc["generator"] = "vidx_make_default_model";
  doc["vidx_version"] = kVersion;
  doc["model_format_version"] = kActionModelFormatVersion;
  doc["data"] =
      "procedural motion (synth/procedural_motion.h gaits, synth/procedural_gestures.h gestures) rendered by "
      "synth/figure_renderer.h; no real video or motion capture";
  doc["labels"] = model.labels;
  doc["performers"] = options.performers;
  doc["gesture_performers"] = options.gesture_performers;
  doc["gesture_renderings_per_take"] = options.gesture_renderings_per_take;
  doc["gesture_stable_box_share"] = options.gesture_stable_box_share;
  doc["first_performer"] = options.first_performer;
  doc["takes"] = options.takes;
  doc["renderings_per_take"] = options.renderings_per_take;
  doc["clips_per_gait_label"] = options.performers * options.takes * options.renderings_per_take;
  doc["clips_per_gesture_label"] = options.gesture_performers * options.takes * options.gesture_renderings_per_take;
  doc["view_azimuths_deg"] = options.view_azimuths_deg;
  doc["view_elevations_deg"] = options.view_elevations_deg;
  doc["capture_fps"] = options.capture_fps;
  doc["fps"] = options.clips.fps;
  doc["clip_seconds"] = options.clips.max_seconds;
  doc["appearance_seed"] = options.clips.seed;
  doc["eigenvectors"] = model.num_eigenvectors();
  doc["recommended_reject_distance"] = model.reject_distance;
  doc["reference_manifolds"] = model.references.size();
  doc["options"] = OptionsJson(options);
  doc["model_options"] = OptionsJson(model.options);
  return doc.dump(2) + "\n";
}

Status WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const std::filesystem::path target(path);
  std::error_code error;
  if (target.has_parent_path()) {
    std::filesystem::create_directories(target.parent_path(), error);
    if (error) return Status::IoError("cannot create folder " + target.parent_path().string() + ": " + error.message());
  }
  const std::filesystem::path temp = target.string() + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) return Status::IoError("cannot open " + temp.string() + " for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) return Status::IoError("cannot write " + temp.string() + " (disk full?)");
  }
  std::filesystem::rename(temp, target, error);
  if (error) {
    std::filesystem::remove(temp, error);
    return Status::IoError("cannot rename " + temp.string() + " to " + path);
  }
  return Status::Ok();
}

}  // namespace vidx
