// vidx's default action model: the model `vidx index` uses when the user
// gives no --model. It is made at build time from data vidx makes itself
// (no download, no ../shared): procedural walk and run motion
// (synth/procedural_motion.h) by synthetic performers, rendered as
// grayscale video of a solid figure (synth/figure_renderer.h) with varied
// body widths, clothing contrast, plain and textured backgrounds and camera
// noise, at 10 fps, then trained with the thesis's recognizer (chapter 4,
// recognizer/recognizer.h). Everything is deterministic from the seed.
//
// Every clip made here is a rendering of procedural motion, not video of
// real people; models/README.md reports how well the model transfers to
// rendered real motion capture.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "recognizer/action_model.h"
#include "recognizer/labelled_clip.h"
#include "recognizer/recognizer_options.h"
#include "synth/mocap_dataset.h"

namespace vidx {

// How the default model is made. Defaults are the shipped model's.
struct DefaultModelOptions {
  std::string labels = "walk,run";  // Comma-separated procedural actions (GaitKindName), at least one.
  int first_performer = 0;          // Synthetic performers first_performer .. first_performer + performers - 1.
  int performers = 60;              // Performers per label (shared pace and arm use across labels).
  int takes = 2;                    // Takes per performer and label (different pace jitter and appearance).
  // Rendering: frame rate, clip length, camera, appearance ranges and the
  // appearance seed (clips.seed). Its labels / procedural_* fields are unused.
  MocapDatasetOptions clips = DefaultClipOptions();
  // Recognizer options the model is trained with; fps is set to clips.fps.
  RecognizerOptions recognizer = DefaultRecognizerOptions();

  // 10-fps, 3-s clips of an 80-px figure (MocapDatasetOptions' camera).
  static MocapDatasetOptions DefaultClipOptions() {
    MocapDatasetOptions o;
    o.fps = 10;
    o.max_seconds = 3;
    o.seed = 20261214;
    return o;
  }

  // The recognizer's defaults, except MDA centroids "aligned": the
  // synthetic performers' clips start at different phases of their cycles,
  // which the "temporal" centroids assume aligned (measured on rendered real
  // mocap, models/README.md: better accuracy and a much cleaner best-distance
  // gap between walk/run and other actions).
  static RecognizerOptions DefaultRecognizerOptions() {
    RecognizerOptions o;
    o.classifier.mda_centroid = "aligned";
    return o;
  }

  template <typename V>
  void VisitFields(V& v) {
    v.Field("labels", labels, "comma-separated procedural actions to learn (synth/procedural_motion.h names)");
    v.Field("first_performer", first_performer, "first synthetic performer id (held-out sets use other ids)");
    v.Field("performers", performers, "synthetic performers per label");
    v.Field("takes", takes, "takes per performer and label");
    v.Group("clips", clips);
    v.Group("recognizer", recognizer);
  }
  Status Validate() const;
};

// The labels of options.labels as GaitKinds; InvalidArgument naming an
// unknown label.
StatusOr<std::vector<GaitKind>> ParseGaitLabels(const std::string& labels);

// A rendered procedural clip as the recognizer's input (frames and boxes moved).
LabelledClip ToLabelledClip(MocapClip&& clip);

// Renders labels x performers x takes procedural clips (label-major order).
// Fails on invalid options or a clip that does not render.
StatusOr<std::vector<LabelledClip>> RenderProceduralClips(const DefaultModelOptions& options);

// Renders the clips and trains the model (recognizer options with fps =
// clips.fps). Fails as RenderProceduralClips and vidx::Train do.
StatusOr<ActionModel> MakeDefaultModel(const DefaultModelOptions& options);

// How a model was made, as a JSON document: generator, software version,
// labels, performers, takes, fps, seeds, every option (dotted names), the
// model's labels, eigenvectors and reference count.
std::string DefaultModelProvenanceJson(const DefaultModelOptions& options, const ActionModel& model);

// Writes `bytes` to `path` through a temporary file in the same folder and a
// rename, so that readers see the old file or the whole new one. Creates the
// folder. IoError naming the path on failure.
Status WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace vidx
