// Bounds on what vidx accepts from outside (videos, scene and calibration
// files, boxes, labels, CLI values), checked where the input is read and
// before anything is allocated from it. The limits are generous: far beyond
// any real footage or scene, small enough that no input can exhaust memory
// or time. docs/reliability.md lists them.
#pragma once

#include <cstdint>
#include <string>

#include "core/status.h"
#include "core/types.h"

namespace vidx {

// Frames: a side of at most 16384 px and at most 2^26 px (67 Mpx, twice 8K UHD).
inline constexpr int kMaxFrameSidePx = 16384;
inline constexpr int64_t kMaxFramePixels = int64_t{1} << 26;
// Image coordinates in scene files and boxes: |value| <= 1e6 px.
inline constexpr double kMaxCoordinatePx = 1e6;
// Scene polygons: at most 10000 vertices each, 100 polygons per list.
inline constexpr size_t kMaxPolygonVertices = 10000;
inline constexpr size_t kMaxPolygons = 100;
// Nesting depth of any JSON document vidx reads, and the items of any one
// array or object in it (a format may set a lower bound, as scene files do).
inline constexpr int kMaxJsonDepth = 64;
inline constexpr size_t kMaxJsonItems = 10000000;
// Labels and performer names: at most 64 bytes.
inline constexpr size_t kMaxLabelBytes = 64;
// Text files read whole (calibration, scene, options, manifests): 64 MB.
inline constexpr int64_t kMaxTextFileBytes = int64_t{64} << 20;
// Action model files (eigenvectors and reference manifolds, tens of MB): 1 GB.
inline constexpr int64_t kMaxModelFileBytes = int64_t{1} << 30;
// Rows of `vidx count`: at most 10^6 buckets over all videos.
inline constexpr int64_t kMaxCountBuckets = 1000000;

// InvalidArgument unless 1 <= width, height <= kMaxFrameSidePx and
// width * height <= kMaxFramePixels. `what` names the source in the message.
Status CheckFrameSize(int64_t width, int64_t height, const std::string& what);

// InvalidArgument unless every field is finite, w and h are > 0, and the box
// overlaps a frame of `frame_width` x `frame_height` px with a side at most
// twice the frame's (a larger box is not a person in that frame).
Status CheckBoxInFrame(const BoxPx& box, int frame_width, int frame_height, const std::string& what);

// InvalidArgument unless `text` is 1..kMaxLabelBytes bytes, not blank, with
// no control characters (tab, newline, ...) and no leading or trailing space.
Status CheckLabel(const std::string& text, const std::string& what);

// `bytes` fit for a message: at most `max_bytes`, control and non-ASCII bytes
// as \xNN, "..." when cut. For echoing what a corrupt file holds.
std::string Printable(const std::string& bytes, size_t max_bytes = 40);

}  // namespace vidx
