// Annotation files (formats/) meet the index: one indexed video's tracks and
// segments as a VideoAnnotation for export, and ground truth read from any
// annotation format or MOTChallenge text for `vidx eval`.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"
#include "db/index_db.h"
#include "eval/mot_metrics.h"
#include "formats/annotation.h"

namespace vidx {

// The tracks `filter` selects, which must all be of one video (else
// InvalidArgument asking for --video), with their action segments, the
// video's size, frame count and rate, and its camera ("given", "estimated"
// or none). A filter that selects no track still names the video when it has
// one video id, or the index holds one video.
StatusOr<VideoAnnotation> AnnotationFromIndex(IndexDb* db, const TrackFilter& filter);

// Segments found in the index as annotation segments (their ActionSegment part).
std::vector<ActionSegment> ToActionSegments(const std::vector<SegmentRecord>& records);

// True when `path` names an annotation file by its extension (formats/annotation.h).
bool IsAnnotationFile(const std::string& path);

// Boxes for `vidx eval tracks` (--gt, --hyp): from an annotation file's tracks
// (CVAT XML, KW18, GeoJSON), else from MOTChallenge text. InvalidArgument for
// an annotation without boxes (ELAN).
StatusOr<std::vector<MotBox>> ReadEvalBoxes(const std::string& path);

// Ground-truth segments for `vidx eval segments` from an annotation file
// about the indexed video `video_id` (its frame rate turns ELAN's times into
// frames). When the file has boxes and `boxes` is empty, they go to `boxes`
// (MOT frames, 1-based) so that found tracks can be paired with its people.
StatusOr<std::vector<ActionSegment>> ReadEvalSegments(IndexDb* db, int64_t video_id, const std::string& path,
                                                      std::vector<MotBox>* boxes);

}  // namespace vidx
