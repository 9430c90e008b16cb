#include "models/default_model.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "core/options.h"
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

}  // namespace

Status DefaultModelOptions::Validate() const {
  VIDX_ASSIGN_OR_RETURN(std::vector<GaitKind> kinds, ParseGaitLabels(labels));
  if (kinds.empty()) return Status::InvalidArgument("labels must name at least one procedural action");
  VIDX_RETURN_IF_ERROR(CheckRange("first_performer", first_performer, 0, 1000000));
  VIDX_RETURN_IF_ERROR(CheckRange("performers", performers, 1, 1000));
  VIDX_RETURN_IF_ERROR(CheckRange("takes", takes, 1, 1000));
  VIDX_RETURN_IF_ERROR(clips.Validate().WithContext("clips"));
  VIDX_RETURN_IF_ERROR(recognizer.Validate().WithContext("recognizer"));
  return Status::Ok();
}

StatusOr<std::vector<GaitKind>> ParseGaitLabels(const std::string& labels) {
  std::vector<GaitKind> kinds;
  std::stringstream in(labels);
  std::string item;
  while (std::getline(in, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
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

LabelledClip ToLabelledClip(MocapClip&& clip) {
  LabelledClip out;
  out.label = std::move(clip.label);
  out.group = std::move(clip.group);
  out.source = std::move(clip.source);
  out.fps = clip.fps;
  out.frames = std::move(clip.frames);
  out.boxes = std::move(clip.boxes);
  return out;
}

StatusOr<std::vector<LabelledClip>> RenderProceduralClips(const DefaultModelOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::vector<GaitKind> kinds, ParseGaitLabels(options.labels));
  std::vector<LabelledClip> clips;
  for (GaitKind kind : kinds) {
    for (int p = 0; p < options.performers; ++p) {
      for (int take = 0; take < options.takes; ++take) {
        // No plates: the backgrounds are plain or a noise texture
        // (AppearanceRanges' plain / noise probabilities).
        VIDX_ASSIGN_OR_RETURN(MocapClip clip,
                              RenderProceduralClip(kind, options.first_performer + p, take, options.clips));
        clips.push_back(ToLabelledClip(std::move(clip)));
      }
    }
  }
  return clips;
}

StatusOr<ActionModel> MakeDefaultModel(const DefaultModelOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::vector<GaitKind> kinds, ParseGaitLabels(options.labels));
  RecognizerOptions recognizer = options.recognizer;
  recognizer.fps = options.clips.fps;
  // Features clip by clip, so that only one clip's frames are in memory
  // (the same model as Train on all clips).
  std::vector<LabelledFeatures> samples;
  for (GaitKind kind : kinds) {
    for (int p = 0; p < options.performers; ++p) {
      for (int take = 0; take < options.takes; ++take) {
        VIDX_ASSIGN_OR_RETURN(MocapClip rendered,
                              RenderProceduralClip(kind, options.first_performer + p, take, options.clips));
        const LabelledClip clip = ToLabelledClip(std::move(rendered));
        StatusOr<ActionFeatures> features = ExtractActionFeatures(clip, recognizer);
        if (!features.ok()) return features.status().WithContext(clip.source);
        samples.push_back({clip.label, clip.group, clip.source, *std::move(features)});
      }
    }
  }
  return TrainFromFeatures(samples, recognizer);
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
  doc["clips_per_label"] = options.performers * options.takes;
  doc["fps"] = options.clips.fps;
  doc["clip_seconds"] = options.clips.max_seconds;
  doc["appearance_seed"] = options.clips.seed;
  doc["eigenvectors"] = model.num_eigenvectors();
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
