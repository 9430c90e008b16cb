// Composite evaluation scenes: several people rendered from the mocap-bandai
// motion capture over a real, people-free background plate (the median of
// PETS09 S2.L1 vtest.avi), each performing a sequence of actions (walk, then
// wave, then run, ...) with short transitions, entering and leaving at the
// frame edges and crossing each other, with exact ground truth: a full-body
// box per person and frame, and labelled action segments per person.
//
// Beyond the thesis: chapter 4 recognises actions of one person in clips cut
// around the action; these scenes test the whole chain (tracking, then a
// sliding-window recognizer, §4.3) on continuous multi-person video. Every
// scene is a RENDERING of real motion capture, not real video; the metadata
// written with it says so.
//
// Geometry: the image is the plate's frame (default 768x576 like vtest), the
// camera orthographic per person and looking horizontally; a person walks
// along one image row (the row of their feet, `foot_row_px`), parallel to the
// image plane (the thesis's set-up, §4.3.2), and their standing height in
// pixels follows a linear ground-plane model of the foot row
//   h(row) = far_height_px + (row - far_row_px) * (near_height_px - far_height_px)
//                                               / (near_row_px - far_row_px),
// fitted to the PETS09 S2.L1 ground-truth boxes (61 px tall at row 175, 147 px
// at row 575). Nearer people (larger foot row) are drawn later (occlusion).
//
// Motion: each action of a person uses one take of that label (chosen from
// the seed), looped if the action is longer than the take (an in-place
// gesture loops only the part of its take that moves, gesture_active_share,
// so that a label covers visible motion). The take's hips
// translation is re-based at each piece so the person's ground position is
// continuous, and the body pose cross-fades from the last pose of the
// previous piece over `blend_s` (joint positions relative to the hips).
// Travelling actions (hips move >= in_place_max_displacement_cm over the take:
// walk, run, dash, walk-back, walk-left, walk-right) are turned so that the
// travel runs along the image row in the person's heading (forward actions
// seen from the side; walk-back moves against the heading); in-place gestures
// (wave-right-hand, bow, ...) are turned to face the camera (the recognizer's
// front view of in-place actions, synth/figure_renderer.h) and keep the
// person still. "standing" holds a neutral standing pose (the first frame of an
// in-place take) facing the heading. After the last listed action the person
// goes on with their last travelling action until they are out of view.
//
// Time: frame k (0-based) is at k / fps seconds. A segment's label changes in
// the middle of the transition blend. Ground truth covers the frames in which
// at least `min_visible_fraction` of the person's box is inside the image.
//
// Tracking: the size model matches the PETS09 S2.L1 camera, so `vidx index
// --camera ../shared/data/pets09-s2l1/calibration/View_001.xml` gives the
// tracker's 3-D pedestrian model the right sizes (without a camera it falls
// back to a fixed 32x80 px patch, too small for these people).
//
// Thread-safety: all functions are reentrant; scenes are plain values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/status.h"
#include "core/types.h"
#include "synth/figure_renderer.h"

namespace vidx {

// One action of a person's sequence.
struct CompositeAction {
  std::string label;      // mocap-bandai `content` (walk, run, bow, ...) or "standing".
  double duration_s = 0;  // Length of the action, s (> 0).
};

// One person of a scene.
struct CompositePerson {
  bool enter_from_left = true;           // Enters at the left edge heading right (false: right edge, heading left).
  double start_s = 0;                    // When the person starts walking in, just outside the frame, s.
  double foot_row_px = 450;              // Image row of the feet (sets depth order and size).
  std::vector<CompositeAction> actions;  // In order; the first must be a travelling action.
};

// Parses people written as
//   "<left|right> <start_s> <foot_row_px>: <label> <seconds>, <label> <seconds>, ...; <next person>"
// e.g. "left 1 470: walk 4, wave-right-hand 4, run 3; right 2 420: walk 5, bow 3".
// kInvalidArgument naming the person and the bad token.
StatusOr<std::vector<CompositePerson>> ParseCompositePeople(const std::string& text);
// The inverse of ParseCompositePeople.
std::string FormatCompositePeople(const std::vector<CompositePerson>& people);

struct CompositeSceneOptions {
  int image_width_px = 768;   // Frame width (vtest's); the plate is resized to it if it differs.
  int image_height_px = 576;  // Frame height (vtest's).
  double fps = 25;            // Frame rate, Hz (vtest's container says 10; 25 matches the recognizer's training clips).
  // The people, in ParseCompositePeople's syntax; person i gets track id i + 1.
  std::string people = "left 1 470: walk 4, wave-right-hand 4, walk 3; right 2 430: walk 4, bow 3, run 2";
  // Ground-plane size model, fitted to PETS09 S2.L1 gt.txt (mean box height per foot row).
  double far_row_px = 175;                    // A foot row far from the camera, px.
  double far_height_px = 61;                  // Standing height of a person there, px.
  double near_row_px = 575;                   // A foot row near the camera, px.
  double near_height_px = 147;                // Standing height there, px.
  double blend_s = 0.4;                       // Pose cross-fade between pieces (action changes and take loops), s.
  double take_trim_s = 0.5;                   // Skipped at both ends of every take (starting / stopping), s.
  double in_place_max_displacement_cm = 100;  // A take whose hips move less is an in-place gesture, cm.
  bool gestures_face_camera = true;  // In-place gestures turned to the camera (false: keep the heading, side view).
  // An in-place gesture loops the shortest part of its take that holds this
  // share of the take's body motion (joint movement relative to the hips),
  // so the labelled time shows the gesture, not the still lead-in and
  // lead-out; 0 = loop the take less take_trim_s at both ends.
  double gesture_active_share = 0.9;
  double gesture_min_loop_s = 1.0;  // The looped part is widened to at least this, s.
  // Takes whose looped part moves less (median over its frames of the summed
  // joint speeds relative to the hips, in the image plane of the gesture's
  // rendering: motion towards the camera is not seen) do not play gestures,
  // cm/s. E.g. the feminine waves (about 20 cm/s: the hand is raised and
  // held) and the elderly waves (about 40 cm/s: small flaps of a raised
  // hand) are out; so are the shallowest bows seen from the front (sad,
  // proud, not-confident: 38-48 cm/s), while every raise-up (52 cm/s and up)
  // is in.
  double gesture_min_motion_cm_s = 50;
  double min_visible_fraction = 0.5;  // Ground truth only where this share of the box is in the image.
  double max_exit_s = 30;             // Longest walk-out after the last action before it is an error, s.
  double tail_s = 1;                  // Frames after the last person has left, s.
  double min_contrast_gray = 50;  // Least largest-channel difference of clothing from the plate's mean, gray levels.
  double noise_sigma_gray = 2;    // Camera noise per channel, standard deviation, gray levels.
  double blur_sigma_px = 0.5;     // Gaussian blur of the people (optics), px; 0 = none.
  double far_limb_shade = 0.2;    // Limbs behind the torso are darkened by this share (depth cue), [0, 1).
  uint64_t seed = 1;              // Seeds take choice, appearance and noise.
  // Comma-separated BVH files (index.csv `file`, e.g.
  // "bvh/dataset-1_walk_normal_001.bvh") the scene may not play, e.g. the
  // takes of an evaluation set when rendering scenes to train on. A name not
  // in index.csv is kNotFound; a label left without takes is kInvalidArgument.
  std::string exclude_files;
  // Body widths and size spread drawn by SampleAppearance (only its width,
  // torso and height scale ranges are used; clothing colours are drawn here,
  // against the plate, and the background is always the plate).
  AppearanceRanges appearance;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("image_width_px", image_width_px, "frame width, px (vtest: 768)");
    v.Field("image_height_px", image_height_px, "frame height, px (vtest: 576)");
    v.Field("fps", fps, "frame rate, Hz");
    v.Field("people", people, "people: '<left|right> <start_s> <foot_row_px>: <label> <s>, ...; ...'");
    v.Field("far_row_px", far_row_px, "far foot row of the size model, px");
    v.Field("far_height_px", far_height_px, "person height at the far row, px");
    v.Field("near_row_px", near_row_px, "near foot row of the size model, px");
    v.Field("near_height_px", near_height_px, "person height at the near row, px");
    v.Field("blend_s", blend_s, "pose cross-fade at action changes and take loops, s");
    v.Field("take_trim_s", take_trim_s, "skipped at both ends of each take, s");
    v.Field("in_place_max_displacement_cm", in_place_max_displacement_cm,
            "hips travel below which a take is an in-place gesture, cm");
    v.Field("gestures_face_camera", gestures_face_camera, "turn in-place gestures to face the camera");
    v.Field("gesture_active_share", gesture_active_share,
            "in-place gestures loop the shortest part of the take holding this share of its body motion; 0 = whole "
            "take less take_trim_s");
    v.Field("gesture_min_loop_s", gesture_min_loop_s, "least length of the looped part of a gesture, s");
    v.Field("exclude_files", exclude_files,
            "comma-separated BVH files (relative to the mocap folder, as in index.csv) the scene may not play");
    v.Field("gesture_min_motion_cm_s", gesture_min_motion_cm_s,
            "least median visible body motion (summed joint speed relative to the hips, in the rendering's image "
            "plane) of a gesture's looped part, cm/s");
    v.Field("min_visible_fraction", min_visible_fraction, "ground truth where this share of the box is in view");
    v.Field("max_exit_s", max_exit_s, "longest walk-out after the last action, s");
    v.Field("tail_s", tail_s, "frames after the last person left, s");
    v.Field("min_contrast_gray", min_contrast_gray, "least clothing/plate contrast (largest channel), gray levels");
    v.Field("noise_sigma_gray", noise_sigma_gray, "camera noise per channel, gray levels");
    v.Field("blur_sigma_px", blur_sigma_px, "blur of the rendered people, px; 0 = none");
    v.Field("far_limb_shade", far_limb_shade, "darkening of limbs behind the torso, share");
    v.Field("seed", seed, "seed of takes, appearance and noise");
    v.Group("appearance", appearance);
  }
  // kInvalidArgument naming the field and its allowed range (people: the parse error).
  Status Validate() const;
};

// One ground-truth box.
struct CompositeGtBox {
  int64_t frame_index = 0;  // 0-based frame.
  int id = 0;               // Person id, 1-based (person i of the options -> i + 1).
  BoxPx box;                // Full-body box (raised arms included), clipped to the image.
};

// Which take played where (for scene.json).
struct CompositePiece {
  int id = 0;               // Person id.
  std::string label;        // The action's label.
  std::string file;         // BVH file relative to the mocap folder (stand: the take whose first frame is held).
  double take_start_s = 0;  // Window in the take, s.
  double take_duration_s = 0;
  int64_t first_frame = 0;  // 0-based scene frames the piece plays in (before clipping to the view).
  int64_t last_frame = 0;
};

struct CompositeScene {
  CompositeSceneOptions options;
  double fps = 0;
  int64_t frame_count = 0;  // Frames of the video.
  // BGR CV_8UC3, image_height_px x image_width_px (1.3 MB each at 768x576);
  // empty after RenderCompositeSceneToFolder.
  std::vector<cv::Mat> frames;
  std::vector<CompositeGtBox> boxes;  // Sorted by frame, then id.
  // Per person, in time order, tiling the frames the person is in view:
  // track_local_id = person id, 0-based inclusive frames, start_ms/end_ms =
  // frame / fps of the first/last frame, score 1.
  std::vector<ActionSegment> segments;
  std::vector<CompositePiece> pieces;
  std::vector<FigureAppearance> appearances;        // Per person (body shape).
  std::vector<cv::Scalar> shirt_bgr, trousers_bgr;  // Per person.
  std::string provenance;                           // "rendered from Bandai-Namco mocap (CC BY-NC 4.0) ..."
};

// Renders the scene. `plate`: the background, 8-bit BGR or gray (then
// replicated to 3 channels), resized to the options' frame size if needed.
// `mocap_root`: the mocap-bandai folder (index.csv, bvh/). Errors:
// kInvalidArgument for bad options, an unknown label, or a person who leaves
// the view before their listed actions are done (shorten the travelling
// actions) or never gets in view; kNotFound / kIoError / kCorrupt from
// reading the mocap data.
StatusOr<CompositeScene> RenderCompositeScene(const CompositeSceneOptions& options, const cv::Mat& plate,
                                              const std::string& mocap_root);

// The same, but streams the frames into `folder`/video.avi instead of keeping
// them (a 30-s scene would hold about 1 GB), then writes the ground truth
// (WriteCompositeGroundTruth). The returned scene has no frames.
StatusOr<CompositeScene> RenderCompositeSceneToFolder(const CompositeSceneOptions& options, const cv::Mat& plate,
                                                      const std::string& mocap_root, const std::string& folder);

// Writes into `folder` (created if needed):
//   video.avi        MJPG, options.fps;
//   gt_tracks.txt    MOTChallenge: frame,id,left,top,width,height,1,-1,-1,-1 (frame 1-based);
//   gt_segments.csv  track,label,start_frame,end_frame,start_ms,end_ms: frames are 0-based decoded
//                    frame indices, inclusive (as `vidx export segments` and ActionSegment; the
//                    same frame is index + 1 in gt_tracks.txt), ms = frame * 1000 / fps (the
//                    stream's timestamps); track = the person's id in gt_tracks.txt;
//   scene.json       options, people, seed, takes per person, appearance, provenance.
// kIoError naming the file when something cannot be written (or no MJPG writer opens).
// kInvalidArgument if the scene holds no frames.
Status WriteCompositeScene(const CompositeScene& scene, const std::string& folder);
// Only the text files (gt_tracks.txt, gt_segments.csv, scene.json).
Status WriteCompositeGroundTruth(const CompositeScene& scene, const std::string& folder);

// A contact sheet: `count` evenly spaced frames with the ground-truth boxes,
// ids and current labels drawn (frame numbers 0-based), `columns` across, each frame scaled by `scale`.
cv::Mat CompositeContactSheet(const CompositeScene& scene, int count = 12, int columns = 4, double scale = 0.4);
// The same from the scene's written video (after RenderCompositeSceneToFolder); kIoError / kCorrupt
// when the video does not open or is shorter than the scene.
StatusOr<cv::Mat> CompositeContactSheetFromVideo(const CompositeScene& scene, const std::string& video_path,
                                                 int count = 12, int columns = 4, double scale = 0.4);

// The benchmark set: 4 scenes of 3-4 people, 20-40 s each, covering walk,
// run, walk-back, stand, wave-right-hand, wave-both-hands, bow and
// raise-up-both-hands, with transitions and crossings. Scene i has seed
// seed * 1000 + i. Names "composite-1" ... in `names` if given.
std::vector<CompositeSceneOptions> MakeDefaultCompositeSet(uint64_t seed = 1,
                                                           std::vector<std::string>* names = nullptr);

// Colour version of MedianBackgroundPlate (synth/mocap_dataset.h): per-pixel,
// per-channel median of `frame_count` frames spread over the video, BGR.
StatusOr<cv::Mat> MedianBackgroundPlateBgr(const std::string& video_path, int frame_count = 25);

}  // namespace vidx
