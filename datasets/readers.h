// Readers that turn data on disk into LabelledClips (recognizer/labelled_clip.h):
//  - the Weizmann subset of ../shared/data/weizmann-subset (JPEG strips of
//    64x64 frames, index.csv: file, action, actor, frames, source_path);
//  - a folder a user makes by hand: DATASET/LABEL/clip.ext, where a clip is a
//    video file, an image strip (frames side by side) or a folder of frame
//    images, with an optional DATASET/clips.csv;
//  - a clip given by a time range inside a longer video.
// Frames are returned as CV_8UC1 gray. Every failure is a Status that names
// the file; nothing is printed.
#pragma once

#include <string>
#include <vector>

#include "core/options.h"
#include "core/status.h"
#include "core/types.h"
#include "datasets/labelled_clip.h"

namespace vidx {

struct WeizmannOptions {
  int frame_width_px = 64;  // Width of one frame in a strip (frame i = columns w*i .. w*i+w-1).
  // The person box of every frame: the clips are cropped around the person,
  // so the person is the frame's centre column and its bottom row, and its
  // height is this fraction of the frame height (1/1.1 makes the 1.1h feature
  // box of §4.1 exactly the frame).
  double person_height_fraction = 1.0 / 1.1;
  double fps = 25;  // Capture rate of the Weizmann set.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("frame_width_px", frame_width_px, "width of one frame in a strip, px");
    v.Field("person_height_fraction", person_height_fraction, "person height as a fraction of the frame height");
    v.Field("fps", fps, "frames per second of the clips");
  }
  Status Validate() const;
};

// Reads DIR/index.csv and every strip it lists. label = action, group = actor.
StatusOr<std::vector<LabelledClip>> ReadWeizmannSubset(const std::string& dir, const WeizmannOptions& options = {});

// Splits a strip image (frames side by side, each frame_width_px wide) into
// gray frames. Fails when the width is not a multiple of frame_width_px.
StatusOr<std::vector<cv::Mat>> SplitStrip(const cv::Mat& strip, int frame_width_px, const std::string& source);

struct ClipFolderOptions {
  // Width of one frame of an image strip, px; 0 = square frames (the strip's height).
  int strip_frame_width_px = 0;
  double image_fps = 25;  // Frames per second of strips and frame folders.
  int max_frames = 5000;  // A clip longer than this fails (memory guard).

  template <typename V>
  void VisitFields(V& v) {
    v.Field("strip_frame_width_px", strip_frame_width_px, "frame width of image strips, px, 0 = square frames");
    v.Field("image_fps", image_fps, "frames per second of image strips and frame folders");
    v.Field("max_frames", max_frames, "longest clip accepted, frames");
  }
  Status Validate() const;
};

// Reads DATASET/LABEL/CLIP for every label folder: CLIP is a video file
// (.avi .mp4 .mov .mkv .webm .mpg .mpeg .m4v .wmv), an image strip (.jpg
// .jpeg .png .bmp .pgm .ppm .tif .tiff) or a folder of frame images (sorted
// by name). Optional DATASET/clips.csv, with a header row naming its
// columns: `file` (path relative to DATASET, e.g. walk/anna1.avi) and any of
// `performer` (the group; default: the clip's name), `x,y,w,h` (a constant
// person box in px; default: located, §4.3.2) and `start_s,end_s` (a time
// range of a video). A listed file that does not exist is an error; clips
// are returned sorted by label and file.
StatusOr<std::vector<LabelledClip>> ReadClipFolder(const std::string& dir, const ClipFolderOptions& options = {});

// Annotated footage: every subfolder DIR/NAME that holds gt_segments.csv
// (columns track,label,start_frame,end_frame: 0-based decoded frame indices,
// inclusive; the format of the composite scenes and of `vidx export
// segments --format csv`), gt_tracks.txt (MOTChallenge boxes: frame
// (1-based), id, left, top, width, height, ...) and one video (video.* or the
// folder's only video file). Every segment of a kept label becomes a clip of
// that person: the video's frames cropped around the person's boxes, with
// the boxes. Group (the leave-one-out unit) = "NAME#track".
struct AnnotatedVideoOptions {
  std::string labels;        // Comma-separated labels kept; empty = all.
  double max_seconds = 3;    // A longer segment gives its central max_seconds, s; 0 = all of it.
  double min_seconds = 0.5;  // Shorter segments are skipped, s.
  double margin_h = 0.75;    // Crop margin around the union of a clip's boxes, person heights.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("labels", labels, "comma-separated labels of annotated footage to train on; empty = all");
    v.Field("max_seconds", max_seconds, "longest clip from an annotated segment (its centre), s; 0 = whole segment",
            Range(0, 600));
    v.Field("min_seconds", min_seconds, "annotated segments shorter than this are skipped, s", Range(0, 600));
    v.Field("margin_h", margin_h, "crop margin around the person's boxes, person heights", Range(0, 10));
  }
  Status Validate() const;
};

// True when `dir` has a subfolder holding gt_segments.csv and gt_tracks.txt.
bool IsAnnotatedVideoFolder(const std::string& dir);

// Reads the annotated footage under `dir` (see AnnotatedVideoOptions), each
// video decoded once. kNotFound when no subfolder is annotated or a video is
// missing, kCorrupt naming the file and line for a bad row, a segment whose
// person has no box, or a segment past the end of its video.
StatusOr<std::vector<LabelledClip>> ReadAnnotatedVideos(const std::string& dir,
                                                        const AnnotatedVideoOptions& options = {});

// Reads any data set folder: a Weizmann-style folder (index.csv with file,
// action and actor columns) by ReadWeizmannSubset, anything else by
// ReadClipFolder.
StatusOr<std::vector<LabelledClip>> ReadDataset(const std::string& dir, const ClipFolderOptions& options = {});

// Decodes the frames of `path` with presentation time in [start_s, end_s)
// (end_s <= 0: to the end; time = frame index / fps). Fails when the video
// does not open or the range holds no frame.
StatusOr<LabelledClip> ReadVideoClip(const std::string& path, double start_s, double end_s, const std::string& label,
                                     const std::string& group, int max_frames = 5000);

}  // namespace vidx
