#include "indexer/camera_groups.h"

#include <filesystem>

#include "tracker/self_calibration.h"

namespace vidx {
namespace {

std::string GroupFingerprint(const std::string& group) { return "camera-group:" + group; }

// Estimates the group's camera from the first of its videos that gives one
// and stores it; nullopt (with the reasons in `notes`) when none does.
StatusOr<std::optional<GroupCamera>> EstimateGroupCamera(IndexDb* db, const std::string& group,
                                                         const std::vector<std::string>& videos,
                                                         const IndexOptions& options, const std::atomic<bool>* cancel,
                                                         std::vector<std::string>* notes) {
  const size_t attempts = std::min<size_t>(videos.size(), static_cast<size_t>(options.calibration.group_attempts));
  for (size_t i = 0; i < attempts; ++i) {
    auto estimate = EstimateVideoCamera(videos[i], options, cancel);
    if (!estimate.ok() && estimate.status().code() == Status::Code::kAborted) return estimate.status();
    if (!estimate.ok()) {
      notes->push_back("camera group '" + group + "': " + videos[i] + ": " + estimate.status().message());
      continue;
    }
    GroupCamera g;
    g.calibration_json = CameraEstimateToJson(*estimate, videos[i]);
    VIDX_ASSIGN_OR_RETURN(g.camera_id,
                          db->UpsertCamera("estimated for camera group " + group, videos[i], estimate->width_px,
                                           estimate->height_px, g.calibration_json, GroupFingerprint(group)));
    g.note = "camera of group '" + group + "', estimated from " + std::filesystem::path(videos[i]).filename().string();
    return std::optional<GroupCamera>(std::move(g));
  }
  notes->push_back("camera group '" + group + "': no camera estimated from its first " + std::to_string(attempts) +
                   " video(s); its videos are self-calibrated one by one");
  return std::optional<GroupCamera>();
}

}  // namespace

std::string CameraGroupOf(const std::string& path, const CalibrationOptions& options) {
  if (!options.group.empty()) return options.group;
  if (!options.group_by_folder) return "";
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  return (ec ? std::filesystem::path(path) : absolute).lexically_normal().parent_path().string();
}

StatusOr<std::map<std::string, GroupCamera>> ResolveGroupCameras(IndexDb* db, const std::vector<std::string>& paths,
                                                                 const IndexOptions& options,
                                                                 const std::atomic<bool>* cancel,
                                                                 std::vector<std::string>* notes) {
  std::map<std::string, std::vector<std::string>> members;
  std::vector<std::string> order;
  for (const std::string& p : paths) {
    const std::string group = CameraGroupOf(p, options.calibration);
    if (group.empty()) continue;
    if (members[group].empty()) order.push_back(group);
    members[group].push_back(p);
  }
  std::map<std::string, GroupCamera> cameras;
  for (const std::string& group : order) {
    if (cancel != nullptr && cancel->load()) return Status::Aborted("interrupted");
    VIDX_ASSIGN_OR_RETURN(auto stored, db->FindCamera(GroupFingerprint(group)));
    if (stored && !options.calibration.refresh_groups) {
      cameras[group] = GroupCamera{stored->first, stored->second, "camera of group '" + group + "' (stored)"};
      continue;
    }
    VIDX_ASSIGN_OR_RETURN(auto made, EstimateGroupCamera(db, group, members[group], options, cancel, notes));
    if (made) cameras[group] = std::move(*made);
  }
  return cameras;
}

}  // namespace vidx
