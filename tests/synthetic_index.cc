#include "tests/synthetic_index.h"

namespace vidx::testing {

VideoIndexData SyntheticIndexData(const SyntheticVideo& video, const std::string& path) {
  VideoIndexData data;
  data.info.path = path;
  data.info.fingerprint = "x";
  data.info.fps = video.fps;
  return data;
}

Status StoreInIndex(const std::string& db_path, const VideoIndexData& data) {
  VIDX_ASSIGN_OR_RETURN(auto index, IndexDb::Open(db_path));
  return index->StoreVideo(data).status();
}

}  // namespace vidx::testing
