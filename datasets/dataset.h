// Any training data set folder, detected by its layout and read into
// LabelledClips: Weizmann strips or a LABEL/clip folder (datasets/readers.h),
// annotated footage (video + gt_tracks.txt + gt_segments.csv subfolders), or
// mocap-bandai motion capture rendered into clips of a figure (synth/; a
// rendering, not video). Nothing is printed.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"
#include "datasets/labelled_clip.h"
#include "datasets/readers.h"
#include "synth/mocap_dataset.h"

namespace vidx {

// Where the clips of a data set come from.
struct DatasetOptions {
  std::string path;
  MocapDatasetOptions mocap;        // For a mocap-bandai folder (rendered, see synth/).
  AnnotatedVideoOptions annotated;  // For annotated footage (datasets/readers.h).
};

enum class DatasetKind {
  kClips,      // Weizmann-style index.csv or LABEL/clip files (ReadDataset).
  kAnnotated,  // Annotated footage (ReadAnnotatedVideos).
  kMocap,      // mocap-bandai BVH, rendered (ForEachMocapClip).
};

// "clips", "annotated footage" or "mocap (rendered)": the name stored in a
// model's provenance.
const char* DatasetKindName(DatasetKind kind);

// True when `dir` holds bvh/ and an index.csv with a recording_group column.
bool IsMocapFolder(const std::string& dir);

// The kind of the folder at `path`; kNotFound when it is not a folder.
StatusOr<DatasetKind> DetectDataset(const std::string& path);

// Reads the data set at options.path as `kind` (from DetectDataset).
StatusOr<std::vector<LabelledClip>> LoadDataset(const DatasetOptions& options, DatasetKind kind);

}  // namespace vidx
