// vidx's default action model: the model `vidx index` uses when the user
// gives no --model. It is made at build time from data vidx makes itself
// (no download, no ../shared): procedural walk and run motion
// (synth/procedural_motion.h) by synthetic performers, rendered as
// grayscale video of a solid figure (synth/figure_renderer.h) from several
// cameras (side, oblique, towards/away, level and elevated; thesis §5.3.3)
// with varied body widths, clothing contrast, plain and textured backgrounds
// and camera noise, played at 10 fps (motion sampled at 10 or 7 fps), then
// trained with the thesis's recognizer (chapter 4, recognizer/recognizer.h).
// Everything is deterministic from the seed.
//
// Every clip made here is a rendering of procedural motion, not video of
// real people; models/README.md reports how well the model transfers to
// rendered real motion capture.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/options.h"
#include "core/status.h"
#include "recognizer/action_model.h"
#include "recognizer/labelled_clip.h"
#include "recognizer/recognizer_options.h"
#include "synth/mocap_dataset.h"
#include "synth/procedural_gestures.h"

namespace vidx {

// How the default model is made. Defaults are the shipped model's.
struct DefaultModelOptions {
  // Comma-separated procedural actions, at least one: gaits (GaitKindName,
  // synth/procedural_motion.h) and stationary gestures (GestureKindName,
  // synth/procedural_gestures.h).
  std::string labels = "walk,run";
  int first_performer = 0;  // Synthetic performers first_performer .. first_performer + performers - 1.
  int performers = 60;      // Performers per gait label (shared pace and arm use across labels).
  // Performers per gesture label (first_performer ..), and renderings of each
  // of their takes: gestures are seen from the front and vary less with the
  // camera than travel does, and every reference manifold costs model size and
  // indexing time (the window distances are computed against each).
  int gesture_performers = 24;
  int gesture_renderings_per_take = 3;
  // Share of each gesture label's clips whose person box is the thesis's
  // stable box (§4.3.2: the standing height h, the base line, the body's mid
  // line; as person-centred footage such as Weizmann's gives it) instead of
  // the renderer's box around every limb (as a tracker's blob gives it, taller
  // and off-centre when the arms go up or out). Clip k of a label has it when
  // floor((k + 1) share) > floor(k share). [0, 1].
  double gesture_stable_box_share = 0.5;
  int takes = 2;  // Takes per performer and label (different pace jitter and appearance).
  // Views (thesis §5.3.3: "considering actions performed at different viewing
  // angles"), folded into each label (walk from any of these cameras is
  // `walk`): every (azimuth, elevation) pair of these lists is a camera.
  // Azimuth: rotation about the vertical from the side view, degrees (0 =
  // perpendicular to travel, +-90 = travel straight away from / towards the
  // camera); elevation: camera above the horizontal, looking down, degrees.
  // Defaults: surveillance-like views (vtest.avi's camera is 12.7 m up, people
  // are seen 15-40 degrees from above, walking in all directions).
  std::string view_azimuths_deg = "0,30,-30,60,-60,90,-90";
  std::string view_elevations_deg = "0,15,30";
  // Rates at which the motion is sampled while the clips are played, and
  // recorded in the model, at clips.fps: footage captured slower than its
  // container says (vtest.avi: about 7 fps in a 10-fps file) shows more motion
  // per frame. Hz, comma-separated, each in [1, clips.fps].
  std::string capture_fps = "10,7";
  // Renderings of each performer's take. Clip k of a label (k counts takes
  // and renderings, performer-major) gets camera k mod V and capture rate
  // (k div V) mod F (V cameras, F rates), so that each label sees every
  // camera and rate about equally often; rendering r > 0 of a take uses
  // appearance and pace seed clips.seed + r.
  int renderings_per_take = 6;
  // Rendering: frame rate, clip length, camera, appearance ranges and the
  // appearance seed (clips.seed). Its labels / procedural_* fields are unused.
  MocapDatasetOptions clips = DefaultClipOptions();
  // Recognizer options the model is trained with; fps is set to clips.fps.
  RecognizerOptions recognizer = DefaultRecognizerOptions();
  // Recorded in the model as its recommended window rejection distance
  // (ActionModel::reject_distance). With the travel gate (recognizer.
  // travel_gate) ruling walk and run out for windows that barely travel,
  // rejection no longer has to keep in-place actions out; vtest.avi's
  // oblique, slow-capture walkers sit at window distances 2.0-2.4
  // (models/README.md).
  double reject_distance = 2.6;

  // 10-fps, 3-s clips of an 80-px figure (MocapDatasetOptions' camera),
  // frames made taller where an elevated camera sees travel in depth.
  static MocapDatasetOptions DefaultClipOptions() {
    MocapDatasetOptions o;
    o.fps = 10;
    o.max_seconds = 3;
    o.seed = 20261214;
    o.render.fit_height_to_path = true;
    return o;
  }

  // The recognizer's defaults, except MDA centroids "aligned": the
  // synthetic performers' clips start at different phases of their cycles,
  // which the "temporal" centroids assume aligned (measured on rendered real
  // mocap, models/README.md: better accuracy and a much cleaner best-distance
  // gap between walk/run and other actions).
  static RecognizerOptions DefaultRecognizerOptions() {
    RecognizerOptions o;
    o.classifier.mda_centroid = CentroidMethod::kAligned;
    o.travel_gate = 0.5;
    return o;
  }

  template <typename V>
  void VisitFields(V& v) {
    v.Field("labels", labels,
            "comma-separated procedural actions to learn (gaits of synth/procedural_motion.h, gestures of "
            "synth/procedural_gestures.h)");
    v.Field("first_performer", first_performer, "first synthetic performer id (held-out sets use other ids)",
            Range(0, 1000000));
    v.Field("performers", performers, "synthetic performers per label", Range(1, 1000));
    v.Field("gesture_performers", gesture_performers, "synthetic performers per gesture label", Range(1, 1000));
    v.Field("takes", takes, "takes per performer and label", Range(1, 1000));
    v.Field("view_azimuths_deg", view_azimuths_deg,
            "comma-separated camera azimuths from the side view, degrees (thesis §5.3.3 views)");
    v.Field("view_elevations_deg", view_elevations_deg, "comma-separated camera elevations, degrees (looking down)");
    v.Field("capture_fps", capture_fps,
            "comma-separated rates the motion is sampled at, Hz, each played at clips.fps (slow-capture footage)");
    v.Field("renderings_per_take", renderings_per_take, "renderings (cameras / rates) of each performer's take",
            Range(1, 100));
    v.Field("gesture_renderings_per_take", gesture_renderings_per_take,
            "renderings (cameras / rates) of each take of a gesture", Range(1, 100));
    v.Field("gesture_stable_box_share", gesture_stable_box_share,
            "share of gesture clips boxed by the stable standing-height box (§4.3.2) instead of the limbs' box",
            Range(0.0, 1.0));
    v.Field("reject_distance", reject_distance,
            "window rejection distance (4.10) recorded in the model as its recommendation, (0, 4]", Range(0.01, 4.0));
    v.Group("clips", clips);
    v.Group("recognizer", recognizer);
  }
  Status Validate() const;
};

// The labels of options.labels, each a gait or a gesture; InvalidArgument
// naming an unknown label.
StatusOr<std::vector<std::string>> ParseProceduralLabels(const std::string& labels);

// True if `action` is a stationary gesture (synth/procedural_gestures.h).
bool IsProceduralGesture(const std::string& action);

// One training clip of the default model: whose motion, which camera and
// capture rate (DefaultModelOptions' views).
struct ProceduralClipSpec {
  std::string action = "walk";  // A gait or gesture name.
  int performer = 0;
  int take = 0;
  int rendering = 0;         // 0 .. renderings_per_take - 1.
  double azimuth_deg = 0;    // FigureRendererOptions::view_azimuth_offset_deg.
  double elevation_deg = 0;  // FigureRendererOptions::view_elevation_deg.
  double capture_fps = 10;   // Motion sampling rate, Hz (the clip is played at clips.fps).
  bool stable_box = false;   // The thesis's stable box instead of the renderer's (gesture_stable_box_share).
};

// Every clip the options make, label-major, then performer, take, rendering.
// InvalidArgument naming the field on invalid options.
StatusOr<std::vector<ProceduralClipSpec>> ListProceduralClips(const DefaultModelOptions& options);

// Renders one clip of the list; its fps is options.clips.fps and its source
// names performer, take, camera and capture rate.
StatusOr<LabelledClip> RenderProceduralClip(const DefaultModelOptions& options, const ProceduralClipSpec& spec);

// Renders every clip of ListProceduralClips. Fails on invalid options or a
// clip that does not render.
StatusOr<std::vector<LabelledClip>> RenderProceduralClips(const DefaultModelOptions& options);

// Renders the clips of ListProceduralClips and trains the model (recognizer
// options with fps = clips.fps). Fails as RenderProceduralClips and vidx::Train do.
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
