#include "cli/dataset_flags.h"

namespace vidx {

void AddDatasetOptions(CLI::App* sub, DatasetOptions* o, bool required) {
  CLI::Option* dataset = sub->add_option("dataset", o->path,
                                         "data set folder: LABEL/clip files (optional clips.csv), a Weizmann-style "
                                         "index.csv, mocap-bandai BVH (rendered), or annotated footage (subfolders "
                                         "with a video, gt_tracks.txt and gt_segments.csv)");
  if (required) dataset->required();
  AddOptionFlags(sub, o->mocap, "mocap.", "Motion-capture rendering (mocap-bandai folders)");
  AddOptionFlags(sub, o->annotated, "annotated.",
                 "Annotated footage (video + gt_tracks.txt + gt_segments.csv folders)");
}

StatusOr<std::vector<LabelledClip>> ReadDatasetForCommand(const DatasetOptions& o, CliContext& ctx, std::string* kind) {
  VIDX_ASSIGN_OR_RETURN(const DatasetKind detected, DetectDataset(o.path));
  *kind = DatasetKindName(detected);
  if (detected == DatasetKind::kAnnotated) {
    ctx.err << "Reading the annotated segments of " << o.path
            << " (labels: " << (o.annotated.labels.empty() ? "all" : o.annotated.labels) << ")...\n";
  } else if (detected == DatasetKind::kMocap) {
    ctx.err << "Rendering motion capture in " << o.path
            << " (labels: " << (o.mocap.labels.empty() ? "all" : o.mocap.labels) << ")...\n";
  }
  return LoadDataset(o, detected);
}

}  // namespace vidx
