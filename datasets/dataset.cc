#include "datasets/dataset.h"

#include <filesystem>
#include <fstream>
#include <utility>

#include "core/enum_names.h"

namespace vidx {

namespace fs = std::filesystem;

const char* DatasetKindName(DatasetKind kind) {
  static constexpr EnumName<DatasetKind> kNames[] = {{DatasetKind::kClips, "clips"},
                                                     {DatasetKind::kAnnotated, "annotated footage"},
                                                     {DatasetKind::kMocap, "mocap (rendered)"}};
  return NameIn(kNames, kind, "clips");
}

bool IsMocapFolder(const std::string& dir) {
  std::ifstream in(dir + "/index.csv");
  std::string header;
  std::getline(in, header);
  return fs::is_directory(dir + "/bvh") && header.find("recording_group") != std::string::npos;
}

StatusOr<DatasetKind> DetectDataset(const std::string& path) {
  if (!fs::is_directory(path)) return Status::NotFound("no data set folder at " + path);
  if (IsAnnotatedVideoFolder(path)) return DatasetKind::kAnnotated;
  if (IsMocapFolder(path)) return DatasetKind::kMocap;
  return DatasetKind::kClips;
}

StatusOr<std::vector<LabelledClip>> LoadDataset(const DatasetOptions& options, DatasetKind kind) {
  switch (kind) {
    case DatasetKind::kAnnotated:
      return ReadAnnotatedVideos(options.path, options.annotated);
    case DatasetKind::kClips:
      return ReadDataset(options.path);
    case DatasetKind::kMocap:
      break;
  }
  std::vector<LabelledClip> clips;
  VIDX_RETURN_IF_ERROR(ForEachMocapClip(options.path, options.mocap, {}, [&clips](MocapClip&& m) {
    clips.push_back(ToLabelledClip(std::move(m)));
    return true;
  }));
  return clips;
}

}  // namespace vidx
