#include "cli/annotation_io.h"

#include <set>

namespace vidx {

std::vector<ActionSegment> ToActionSegments(const std::vector<SegmentRecord>& records) {
  return std::vector<ActionSegment>(records.begin(), records.end());
}

StatusOr<VideoAnnotation> AnnotationFromIndex(IndexDb* db, const TrackFilter& filter) {
  VIDX_ASSIGN_OR_RETURN(std::vector<Track> tracks, db->LoadTracks(filter));
  VIDX_ASSIGN_OR_RETURN(std::vector<TrackRecord> records, db->ListTracks(filter));
  VIDX_ASSIGN_OR_RETURN(std::vector<VideoRecord> videos, db->ListVideos());
  std::set<int64_t> ids;
  for (const TrackRecord& t : records) ids.insert(t.video_id);
  if (ids.empty() && filter.video_ids.size() == 1) ids.insert(filter.video_ids[0]);
  if (ids.empty() && videos.size() == 1) ids.insert(videos[0].id);
  if (ids.size() != 1) {
    return Status::InvalidArgument("an annotation file holds one video and " + std::to_string(ids.size()) +
                                   " match; choose one with --video");
  }
  const int64_t video_id = *ids.begin();
  VideoAnnotation a;
  for (const VideoRecord& v : videos) {
    if (v.id != video_id) continue;
    a.video = v.info.path;
    a.width = v.info.width;
    a.height = v.info.height;
    a.frame_count = v.info.frame_count;
    a.fps = v.info.fps;
    if (v.camera_id) {
      VIDX_ASSIGN_OR_RETURN(auto estimated, db->VideosWithEstimatedCamera());
      a.camera = estimated.count(video_id) ? "estimated" : "given";
    }
  }
  std::set<int64_t> local_ids;
  for (const Track& t : tracks) local_ids.insert(t.local_id);
  a.tracks = std::move(tracks);
  SegmentFilter sf;
  sf.video_ids = {video_id};
  sf.best_first = false;
  VIDX_ASSIGN_OR_RETURN(auto found, db->SearchSegments(sf));
  for (const ActionSegment& s : ToActionSegments(found)) {
    if (local_ids.count(s.track_local_id)) a.segments.push_back(s);
  }
  return a;
}

bool IsAnnotationFile(const std::string& path) { return AnnotationFormatOf(path) != AnnotationFormat::kNone; }

StatusOr<std::vector<MotBox>> ReadEvalBoxes(const std::string& path) {
  const AnnotationFormat format = AnnotationFormatOf(path);
  if (format == AnnotationFormat::kNone) return ReadMotFile(path);
  if (format == AnnotationFormat::kElan) return Status::InvalidArgument(path + ": an ELAN file holds no boxes");
  VIDX_ASSIGN_OR_RETURN(VideoAnnotation a, ReadAnnotationFile(path));
  if (a.tracks.empty()) {
    return Status::InvalidArgument(path + ": this " + std::string(AnnotationFormatName(format)) +
                                   " file holds no boxes");
  }
  return MotBoxesFromTracks(a.tracks);
}

StatusOr<std::vector<ActionSegment>> ReadEvalSegments(IndexDb* db, int64_t video_id, const std::string& path,
                                                      std::vector<MotBox>* boxes) {
  double fps = 0;
  VIDX_ASSIGN_OR_RETURN(std::vector<VideoRecord> videos, db->ListVideos());
  for (const VideoRecord& v : videos) {
    if (v.id == video_id) fps = v.info.fps;
  }
  VIDX_ASSIGN_OR_RETURN(VideoAnnotation a, ReadAnnotationFile(path, fps));
  if (boxes->empty()) *boxes = MotBoxesFromTracks(a.tracks);
  return a.segments;
}

}  // namespace vidx
