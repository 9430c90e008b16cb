// Camera groups: the videos of one static camera share one estimated camera.
// Without --camera, each video is self-calibrated on its own
// (tracker/self_calibration.h). Footage of one camera is usually many files
// (a folder per camera, or a name the site gives); they should not each get a
// slightly different camera, nor pay for a calibration pass each. A group's
// camera is estimated once, from the first of its videos with enough people
// walking alone, stored in the index under the group's name and reused by
// every later video and run of that group.
#pragma once

#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "db/index_db.h"
#include "indexer/indexer.h"
#include "tracker/camera.h"

namespace vidx {

// The group of the video at `path`: options.group when set, else the video's
// folder when options.group_by_folder, else none ("").
std::string CameraGroupOf(const std::string& path, const CalibrationOptions& options);

struct GroupCamera {
  int64_t camera_id = 0;
  std::string calibration_json;  // vidx camera JSON (Camera::FromJson), with its provenance.
  std::string note;              // Where the camera came from, for the user.
};

// The shared camera of every group among `paths` (in order: the first video
// of a group is tried first, at most options.group_attempts of them). Groups
// none of whose tried videos gives an estimate are left out, with the reason
// in `notes`; their videos are self-calibrated one by one. Aborted when
// cancelled.
StatusOr<std::map<std::string, GroupCamera>> ResolveGroupCameras(IndexDb* db, const std::vector<std::string>& paths,
                                                                 const IndexOptions& options,
                                                                 const std::atomic<bool>* cancel,
                                                                 std::vector<std::string>* notes);

}  // namespace vidx
