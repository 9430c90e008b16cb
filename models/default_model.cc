#include "models/default_model.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <type_traits>
#include <utility>

#include <nlohmann/json.hpp>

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

}  // namespace

Status DefaultModelOptions::Validate() const {
  VIDX_ASSIGN_OR_RETURN(std::vector<GaitKind> kinds, ParseGaitLabels(labels));
  if (kinds.empty()) return Status::InvalidArgument("labels must name at least one procedural action");
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, ""));
  VIDX_RETURN_IF_ERROR(ParseNumberList("view_azimuths_deg", view_azimuths_deg, -180, 180).status());
  VIDX_RETURN_IF_ERROR(ParseNumberList("view_elevations_deg", view_elevations_deg, 0, 80).status());
  VIDX_RETURN_IF_ERROR(ParseNumberList("capture_fps", capture_fps, 1, std::max(1.0, clips.fps)).status());
  VIDX_RETURN_IF_ERROR(clips.Validate().WithContext("clips"));
  VIDX_RETURN_IF_ERROR(recognizer.Validate().WithContext("recognizer"));
  return Status::Ok();
}

StatusOr<std::vector<GaitKind>> ParseGaitLabels(const std::string& labels) {
  std::vector<GaitKind> kinds;
  for (const std::string& item : SplitList(labels)) {
    GaitKind kind;
    if (!ParseGaitKind(item, &kind)) {
      std::string known;
      for (GaitKind k : AllGaitKinds()) known += std::string(known.empty() ? "" : ", ") + GaitKindName(k);
      return Status::InvalidArgument("labels: '" + item + "' is not a procedural action (known: " + known + ")");
    }
    kinds.push_back(kind);
  }
  return kinds;
}

StatusOr<std::vector<ProceduralClipSpec>> ListProceduralClips(const DefaultModelOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::vector<GaitKind> kinds, ParseGaitLabels(options.labels));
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
  for (GaitKind kind : kinds) {
    // Clip k of the label: camera k mod V, rate (k div V) mod F.
    size_t k = 0;
    for (int p = 0; p < options.performers; ++p) {
      for (int take = 0; take < options.takes; ++take) {
        for (int r = 0; r < options.renderings_per_take; ++r, ++k) {
          ProceduralClipSpec spec;
          spec.kind = kind;
          spec.performer = options.first_performer + p;
          spec.take = take;
          spec.rendering = r;
          spec.azimuth_deg = cameras[k % cameras.size()].first;
          spec.elevation_deg = cameras[k % cameras.size()].second;
          spec.capture_fps = rates[(k / cameras.size()) % rates.size()];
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
  VIDX_ASSIGN_OR_RETURN(MocapClip rendered, RenderProceduralClip(spec.kind, spec.performer, spec.take, render));
  LabelledClip clip = ToLabelledClip(std::move(rendered));
  clip.fps = options.clips.fps;
  clip.source +=
      "/az" + Number(spec.azimuth_deg) + "-el" + Number(spec.elevation_deg) + "-" + Number(spec.capture_fps) + "fps";
  if (spec.rendering > 0) clip.source += "-r" + std::to_string(spec.rendering);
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
      "procedural motion (synth/procedural_motion.h) rendered by synth/figure_renderer.h; no real video or "
      "motion capture";
  doc["labels"] = model.labels;
  doc["performers"] = options.performers;
  doc["first_performer"] = options.first_performer;
  doc["takes"] = options.takes;
  doc["renderings_per_take"] = options.renderings_per_take;
  doc["clips_per_label"] = options.performers * options.takes * options.renderings_per_take;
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
