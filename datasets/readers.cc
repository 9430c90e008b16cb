#include "datasets/readers.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/files.h"
#include "core/limits.h"
#include "core/strings.h"
#include "eval/mot_metrics.h"

namespace vidx {
namespace fs = std::filesystem;
namespace {

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// A CSV with a header row: rows as column-name -> value maps.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<int> line_numbers;
};

StatusOr<CsvTable> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::IoError(path + ": cannot open");
  CsvTable table;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (Trim(line).empty()) continue;
    std::vector<std::string> cells = SplitCsvLine(line);
    if (table.header.empty()) {
      table.header = cells;
      continue;
    }
    if (cells.size() != table.header.size()) {
      return Status::Corrupt(path + ":" + std::to_string(number) + ": " + std::to_string(cells.size()) +
                             " columns, header has " + std::to_string(table.header.size()));
    }
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < cells.size(); ++i) row[table.header[i]] = cells[i];
    table.rows.push_back(std::move(row));
    table.line_numbers.push_back(number);
  }
  if (table.header.empty()) return Status::Corrupt(path + ": empty CSV, expected a header row");
  return table;
}

bool ParseDouble(const std::string& text, double* value) {
  std::istringstream s(text);
  s >> *value;
  return !s.fail() && s.eof();
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool IsVideo(const fs::path& path) {
  static const std::set<std::string> kExtensions = {".avi", ".mp4",  ".mov", ".mkv", ".webm",
                                                    ".mpg", ".mpeg", ".m4v", ".wmv"};
  return kExtensions.count(Lower(path.extension().string())) > 0;
}

bool IsImage(const fs::path& path) {
  static const std::set<std::string> kExtensions = {".jpg", ".jpeg", ".png", ".bmp", ".pgm", ".ppm", ".tif", ".tiff"};
  return kExtensions.count(Lower(path.extension().string())) > 0;
}

cv::Mat ToGray(const cv::Mat& image) {
  cv::Mat gray;
  if (image.channels() == 1)
    gray = image;
  else if (image.channels() == 4)
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  else
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  if (gray.depth() != CV_8U) {
    cv::Mat converted;
    gray.convertTo(converted, CV_8U, gray.depth() == CV_16U ? 1.0 / 256 : 1.0);
    gray = converted;
  }
  return gray;
}

StatusOr<cv::Mat> ReadImage(const std::string& path) {
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) return Status::IoError(path + ": cannot read the image");
  return ToGray(image);
}

// Reads one clip file or frame folder into `clip` (frames, fps).
Status ReadClipFrames(const fs::path& path, const ClipFolderOptions& options, double start_s, double end_s,
                      LabelledClip* clip) {
  if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(path)) {
      if (entry.is_regular_file() && IsImage(entry.path())) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) return Status::NotFound(path.string() + ": folder has no frame images");
    if (static_cast<int>(files.size()) > options.max_frames) {
      return Status::InvalidArgument(path.string() + ": more than max_frames frames");
    }
    for (const fs::path& file : files) {
      VIDX_ASSIGN_OR_RETURN(cv::Mat frame, ReadImage(file.string()));
      if (!clip->frames.empty() && frame.size() != clip->frames.front().size()) {
        return Status::Corrupt(file.string() + ": frame size differs from the folder's first frame");
      }
      clip->frames.push_back(frame);
    }
    clip->fps = options.image_fps;
    return Status::Ok();
  }
  if (IsVideo(path)) {
    VIDX_ASSIGN_OR_RETURN(LabelledClip video,
                          ReadVideoClip(path.string(), start_s, end_s, clip->label, clip->group, options.max_frames));
    clip->frames = std::move(video.frames);
    clip->fps = video.fps;
    return Status::Ok();
  }
  if (IsImage(path)) {
    VIDX_ASSIGN_OR_RETURN(cv::Mat strip, ReadImage(path.string()));
    const int width = options.strip_frame_width_px > 0 ? options.strip_frame_width_px : strip.rows;
    VIDX_ASSIGN_OR_RETURN(clip->frames, SplitStrip(strip, width, path.string()));
    clip->fps = options.image_fps;
    return Status::Ok();
  }
  return Status::Unsupported(path.string() + ": not a video, image strip or frame folder");
}

}  // namespace

Status WeizmannOptions::Validate() const {
  if (frame_width_px < 1) return Status::InvalidArgument("weizmann.frame_width_px must be >= 1");
  if (!(person_height_fraction > 0 && person_height_fraction <= 1)) {
    return Status::InvalidArgument("weizmann.person_height_fraction must be in (0, 1]");
  }
  if (!(fps > 0)) return Status::InvalidArgument("weizmann.fps must be > 0");
  return Status::Ok();
}

Status ClipFolderOptions::Validate() const {
  if (strip_frame_width_px < 0) {
    return Status::InvalidArgument("clip_folder.strip_frame_width_px must be >= 0");
  }
  if (!(image_fps > 0)) return Status::InvalidArgument("clip_folder.image_fps must be > 0");
  if (max_frames < 1) return Status::InvalidArgument("clip_folder.max_frames must be >= 1");
  return Status::Ok();
}

StatusOr<std::vector<cv::Mat>> SplitStrip(const cv::Mat& strip, int frame_width_px, const std::string& source) {
  if (frame_width_px < 1 || strip.cols < frame_width_px || strip.cols % frame_width_px != 0) {
    return Status::Corrupt(source + ": strip width " + std::to_string(strip.cols) +
                           " is not a multiple of the frame width " + std::to_string(frame_width_px));
  }
  const cv::Mat gray = ToGray(strip);
  std::vector<cv::Mat> frames;
  for (int x = 0; x + frame_width_px <= gray.cols; x += frame_width_px) {
    frames.push_back(gray(cv::Rect(x, 0, frame_width_px, gray.rows)).clone());
  }
  return frames;
}

StatusOr<std::vector<LabelledClip>> ReadWeizmannSubset(const std::string& dir, const WeizmannOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  const std::string index_path = (fs::path(dir) / "index.csv").string();
  if (!fs::exists(index_path)) return Status::NotFound(index_path + ": no such file");
  VIDX_ASSIGN_OR_RETURN(CsvTable table, ReadCsv(index_path));
  for (const char* column : {"file", "action", "actor"}) {
    if (std::find(table.header.begin(), table.header.end(), column) == table.header.end()) {
      return Status::Corrupt(index_path + ": no '" + column + "' column");
    }
  }
  std::vector<LabelledClip> clips;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    auto& row = table.rows[r];
    LabelledClip clip;
    clip.label = row["action"];
    clip.group = row["actor"];
    clip.source = (fs::path(dir) / row["file"]).string();
    clip.fps = options.fps;
    VIDX_ASSIGN_OR_RETURN(cv::Mat strip, ReadImage(clip.source));
    VIDX_ASSIGN_OR_RETURN(clip.frames, SplitStrip(strip, options.frame_width_px, clip.source));
    if (row.count("frames") && !row["frames"].empty() && row["frames"] != std::to_string(clip.frames.size())) {
      return Status::Corrupt(index_path + ":" + std::to_string(table.line_numbers[r]) + ": " + row["file"] + " has " +
                             std::to_string(clip.frames.size()) + " frames, index says " + row["frames"]);
    }
    const double w = options.frame_width_px, h = strip.rows;
    BoxPx box;
    box.h = options.person_height_fraction * h;
    box.w = std::min(w, 0.5 * box.h);
    box.x = 0.5 * w - 0.5 * box.w;
    box.y = h - box.h;
    clip.boxes.assign(clip.frames.size(), box);
    clips.push_back(std::move(clip));
  }
  return clips;
}

StatusOr<LabelledClip> ReadVideoClip(const std::string& path, double start_s, double end_s, const std::string& label,
                                     const std::string& group, int max_frames) {
  VIDX_RETURN_IF_ERROR(CheckReadableFile(path, "video"));
  cv::VideoCapture capture(path);
  if (!capture.isOpened()) return Status::IoError(path + ": cannot open the video");
  const auto width = static_cast<int64_t>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  const auto height = static_cast<int64_t>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (width > 0 || height > 0) VIDX_RETURN_IF_ERROR(CheckFrameSize(width, height, path));
  double fps = capture.get(cv::CAP_PROP_FPS);
  if (!(fps > 0 && fps < 1000)) fps = 25;
  LabelledClip clip;
  clip.label = label;
  clip.group = group;
  clip.fps = fps;
  std::ostringstream source;
  source << path;
  if (start_s > 0 || end_s > 0) source << "@" << start_s << "-" << (end_s > 0 ? end_s : 0) << "s";
  clip.source = source.str();
  cv::Mat frame;
  for (int64_t index = 0; capture.read(frame); ++index) {
    const double t = static_cast<double>(index) / fps;
    if (t < start_s) continue;
    if (end_s > 0 && t >= end_s) break;
    if (static_cast<int>(clip.frames.size()) >= max_frames) {
      return Status::InvalidArgument(clip.source + ": more than " + std::to_string(max_frames) +
                                     " frames; give a shorter time range");
    }
    clip.frames.push_back(ToGray(frame).clone());
  }
  if (clip.frames.empty()) {
    return Status::NotFound(clip.source + ": no frame decoded in the requested time range");
  }
  return clip;
}

StatusOr<std::vector<LabelledClip>> ReadClipFolder(const std::string& dir, const ClipFolderOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  const fs::path root(dir);
  if (!fs::is_directory(root)) return Status::NotFound(dir + ": not a folder");

  // Optional clips.csv: per-file performer, box and time range.
  std::map<std::string, std::map<std::string, std::string>> listed;
  const fs::path csv_path = root / "clips.csv";
  if (fs::exists(csv_path)) {
    VIDX_ASSIGN_OR_RETURN(CsvTable table, ReadCsv(csv_path.string()));
    if (std::find(table.header.begin(), table.header.end(), "file") == table.header.end()) {
      return Status::Corrupt(csv_path.string() + ": no 'file' column");
    }
    for (size_t r = 0; r < table.rows.size(); ++r) {
      const std::string file = table.rows[r]["file"];
      if (!fs::exists(root / file)) {
        return Status::NotFound(csv_path.string() + ":" + std::to_string(table.line_numbers[r]) + ": " +
                                (root / file).string() + " does not exist");
      }
      listed[fs::path(file).lexically_normal().generic_string()] = table.rows[r];
    }
  }

  std::vector<std::pair<std::string, fs::path>> entries;  // (label, clip path)
  for (const auto& label_entry : fs::directory_iterator(root)) {
    if (!label_entry.is_directory()) continue;
    const std::string label = label_entry.path().filename().string();
    for (const auto& clip_entry : fs::directory_iterator(label_entry.path())) {
      const fs::path& path = clip_entry.path();
      if (clip_entry.is_directory() || IsVideo(path) || IsImage(path)) {
        entries.emplace_back(label, path);
      }
    }
  }
  std::sort(entries.begin(), entries.end());

  std::vector<LabelledClip> clips;
  for (const auto& [label, path] : entries) {
    const std::string relative = fs::relative(path, root).lexically_normal().generic_string();
    LabelledClip clip;
    clip.label = label;
    clip.group = path.stem().string();
    clip.source = path.string();
    double start_s = 0, end_s = 0;
    BoxPx box;
    bool has_box = false;
    auto it = listed.find(relative);
    if (it != listed.end()) {
      auto& row = it->second;
      if (!row["performer"].empty()) clip.group = row["performer"];
      if (!row["start_s"].empty() && !ParseDouble(row["start_s"], &start_s)) {
        return Status::Corrupt(csv_path.string() + ": " + relative + ": bad start_s '" + row["start_s"] + "'");
      }
      if (!row["end_s"].empty() && !ParseDouble(row["end_s"], &end_s)) {
        return Status::Corrupt(csv_path.string() + ": " + relative + ": bad end_s '" + row["end_s"] + "'");
      }
      if (!row["x"].empty() || !row["y"].empty() || !row["w"].empty() || !row["h"].empty()) {
        if (!ParseDouble(row["x"], &box.x) || !ParseDouble(row["y"], &box.y) || !ParseDouble(row["w"], &box.w) ||
            !ParseDouble(row["h"], &box.h) || box.w <= 0 || box.h <= 0) {
          return Status::Corrupt(csv_path.string() + ": " + relative +
                                 ": the box needs numeric x, y and positive w, h");
        }
        has_box = true;
      }
    }
    VIDX_RETURN_IF_ERROR(ReadClipFrames(path, options, start_s, end_s, &clip));
    if (start_s > 0 || end_s > 0) {
      std::ostringstream source;
      source << path.string() << "@" << start_s << "-" << end_s << "s";
      clip.source = source.str();
    }
    if (has_box) clip.boxes.assign(clip.frames.size(), box);
    clips.push_back(std::move(clip));
  }
  return clips;
}

Status AnnotatedVideoOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, "annotated."));
  if (max_seconds > 0 && min_seconds > max_seconds) {
    return Status::InvalidArgument("annotated.min_seconds must not exceed annotated.max_seconds");
  }
  return Status::Ok();
}

namespace {

bool IsAnnotatedScene(const fs::path& folder) {
  return fs::is_regular_file(folder / "gt_segments.csv") && fs::is_regular_file(folder / "gt_tracks.txt");
}

// The folder's video: video.* if there is one, else its only video file.
StatusOr<fs::path> SceneVideo(const fs::path& folder) {
  std::vector<fs::path> videos;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file() || !IsVideo(entry.path())) continue;
    if (entry.path().stem() == "video") return entry.path();
    videos.push_back(entry.path());
  }
  if (videos.size() == 1) return videos.front();
  return Status::NotFound(folder.string() + ": " +
                          (videos.empty() ? "no video file" : "several videos and none named video.*"));
}

// Memory guard: the longest clip cut from annotated footage, frames.
constexpr int64_t kMaxAnnotatedClipFrames = 5000;
// Box coordinates and track or frame numbers beyond these are refused
// before they are cast to integers.
constexpr double kMaxAnnotatedCoordinatePx = 1e6;
constexpr double kMaxAnnotatedIndex = 1e12;

// One clip to cut: a person's frames [first, last] of the video.
struct PendingClip {
  LabelledClip clip;
  int64_t first = 0, last = 0;
  std::vector<BoxPx> boxes;  // Per frame, video coordinates.
  cv::Rect crop;
};

using TrackBoxes = std::map<int64_t, std::map<int64_t, BoxPx>>;  // Track -> 0-based frame -> box.

// The boxes of gt_tracks.txt (MOTChallenge, 1-based frames).
StatusOr<TrackBoxes> ReadTrackBoxes(const std::string& tracks_path) {
  TrackBoxes boxes;
  VIDX_ASSIGN_OR_RETURN(const std::vector<MotBox> mot, ReadMotFile(tracks_path));
  for (const MotBox& b : mot) {
    if (!(b.box.w > 0 && b.box.h > 0)) {
      return Status::Corrupt(tracks_path + ": id " + std::to_string(b.id) + " has an empty box in frame " +
                             std::to_string(b.frame));
    }
    if (!(std::abs(b.box.x) <= kMaxAnnotatedCoordinatePx && std::abs(b.box.y) <= kMaxAnnotatedCoordinatePx &&
          b.box.w <= kMaxAnnotatedCoordinatePx && b.box.h <= kMaxAnnotatedCoordinatePx)) {
      return Status::Corrupt(tracks_path + ": id " + std::to_string(b.id) + " has a box beyond " +
                             std::to_string(static_cast<int64_t>(kMaxAnnotatedCoordinatePx)) + " px in frame " +
                             std::to_string(b.frame));
    }
    boxes[b.id][b.frame - 1] = b.box;
  }
  return boxes;
}

// gt_segments.csv, with the columns a clip needs.
StatusOr<CsvTable> ReadSegmentTable(const std::string& segments_path) {
  VIDX_ASSIGN_OR_RETURN(CsvTable table, ReadCsv(segments_path));
  for (const char* column : {"track", "label", "start_frame", "end_frame"}) {
    if (std::find(table.header.begin(), table.header.end(), column) == table.header.end()) {
      return Status::Corrupt(segments_path + ": no '" + column + "' column");
    }
  }
  return table;
}

// The person's box in every frame first..last (a frame the annotation skips
// takes the nearest one), and a crop around them all, `margin_h` of their
// median height wide.
void PersonBoxesAndCrop(const std::map<int64_t, BoxPx>& person, double margin_h, PendingClip* p) {
  std::vector<double> heights;
  for (int64_t k = p->first; k <= p->last; ++k) {
    auto it = person.lower_bound(k);
    if (it == person.end())
      it = std::prev(it);
    else if (it->first != k && it != person.begin() && k - std::prev(it)->first < it->first - k)
      it = std::prev(it);
    p->boxes.push_back(it->second);
    heights.push_back(it->second.h);
  }
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  const double margin = margin_h * heights[heights.size() / 2];
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const BoxPx& b : p->boxes) {
    x0 = std::min(x0, b.x);
    y0 = std::min(y0, b.y);
    x1 = std::max(x1, b.x + b.w);
    y1 = std::max(y1, b.y + b.h);
  }
  p->crop = cv::Rect(cv::Point(static_cast<int>(std::floor(x0 - margin)), static_cast<int>(std::floor(y0 - margin))),
                     cv::Point(static_cast<int>(std::ceil(x1 + margin)), static_cast<int>(std::ceil(y1 + margin))));
}

// The clip one row of gt_segments.csv asks for, or none when its label is
// not kept or it is shorter than min_seconds (centred and cut to max_seconds).
StatusOr<std::optional<PendingClip>> PlanClip(std::map<std::string, std::string>& row, const std::string& where,
                                              const std::set<std::string>& labels, const TrackBoxes& boxes, double fps,
                                              const AnnotatedVideoOptions& options, const std::string& scene_name,
                                              const std::string& video) {
  double track = 0, start = 0, end = 0;
  if (!ParseDouble(row["track"], &track) || !ParseDouble(row["start_frame"], &start) ||
      !ParseDouble(row["end_frame"], &end) || !(std::abs(track) <= kMaxAnnotatedIndex) || !(start >= 0) ||
      !(end >= start) || !(end <= kMaxAnnotatedIndex)) {
    return Status::Corrupt(where + ": expected a numeric track and 0 <= start_frame <= end_frame <= 1e12");
  }
  const std::string label = row["label"];
  if (label.empty()) return Status::Corrupt(where + ": empty label");
  if (!labels.empty() && labels.count(label) == 0) return std::optional<PendingClip>();
  int64_t first = static_cast<int64_t>(start), last = static_cast<int64_t>(end);
  if ((last - first + 1) / fps < options.min_seconds) return std::optional<PendingClip>();
  const int64_t max_frames = static_cast<int64_t>(std::lround(options.max_seconds * fps));
  if (options.max_seconds > 0 && last - first + 1 > max_frames) {
    first += (last - first + 1 - max_frames) / 2;
    last = first + max_frames - 1;
  }
  if (last - first + 1 > kMaxAnnotatedClipFrames) {
    return Status::InvalidArgument(where + ": a clip of " + std::to_string(last - first + 1) + " frames (more than " +
                                   std::to_string(kMaxAnnotatedClipFrames) + "); give a max_seconds");
  }
  auto person = boxes.find(static_cast<int64_t>(track));
  if (person == boxes.end()) return Status::Corrupt(where + ": track " + row["track"] + " has no box in gt_tracks.txt");
  PendingClip p;
  p.first = first;
  p.last = last;
  PersonBoxesAndCrop(person->second, options.margin_h, &p);
  p.clip.label = label;
  p.clip.group = scene_name + "#" + row["track"];
  p.clip.fps = fps;
  std::ostringstream source;
  source << video << "#track" << row["track"] << "@" << first << "-" << last;
  p.clip.source = source.str();
  return std::optional<PendingClip>(std::move(p));
}

// Decodes the video once and cuts every pending clip's frames and boxes.
Status CutClips(cv::VideoCapture& capture, const std::string& video, const std::string& segments_path,
                std::vector<PendingClip>* pending) {
  int64_t needed = 0;
  for (const PendingClip& p : *pending) needed = std::max(needed, p.last);
  cv::Mat frame;
  int64_t index = 0;
  for (; index <= needed && capture.read(frame); ++index) {
    cv::Mat gray;
    for (PendingClip& p : *pending) {
      if (index < p.first || index > p.last) continue;
      if (gray.empty()) gray = ToGray(frame);
      if (p.clip.frames.empty()) p.crop &= cv::Rect(0, 0, gray.cols, gray.rows);
      if (p.crop.area() <= 0) {
        return Status::Corrupt(p.clip.source + ": the person's boxes lie outside the " + std::to_string(gray.cols) +
                               "x" + std::to_string(gray.rows) + " frame");
      }
      p.clip.frames.push_back(gray(p.crop).clone());
      BoxPx b = p.boxes[static_cast<size_t>(index - p.first)];
      b.x -= p.crop.x;
      b.y -= p.crop.y;
      p.clip.boxes.push_back(b);
    }
  }
  if (index <= needed) {
    return Status::Corrupt(video + ": " + std::to_string(index) + " frames, but " + segments_path +
                           " has a segment up to frame " + std::to_string(needed));
  }
  return Status::Ok();
}

}  // namespace

bool IsAnnotatedVideoFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_directory() && IsAnnotatedScene(entry.path())) return true;
  }
  return false;
}

StatusOr<std::vector<LabelledClip>> ReadAnnotatedVideos(const std::string& dir, const AnnotatedVideoOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  const std::vector<std::string> kept = SplitList(options.labels);
  const std::set<std::string> labels(kept.begin(), kept.end());
  std::vector<fs::path> scenes;
  if (fs::is_directory(dir)) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.is_directory() && IsAnnotatedScene(entry.path())) scenes.push_back(entry.path());
    }
  }
  if (scenes.empty()) return Status::NotFound(dir + ": no subfolder with gt_segments.csv and gt_tracks.txt");
  std::sort(scenes.begin(), scenes.end());

  std::vector<LabelledClip> clips;
  for (const fs::path& scene : scenes) {
    VIDX_ASSIGN_OR_RETURN(const fs::path video, SceneVideo(scene));
    VIDX_ASSIGN_OR_RETURN(const TrackBoxes boxes, ReadTrackBoxes((scene / "gt_tracks.txt").string()));
    const std::string segments_path = (scene / "gt_segments.csv").string();
    VIDX_ASSIGN_OR_RETURN(CsvTable table, ReadSegmentTable(segments_path));
    cv::VideoCapture capture(video.string());
    if (!capture.isOpened()) return Status::IoError(video.string() + ": cannot open the video");
    double fps = capture.get(cv::CAP_PROP_FPS);
    if (!(fps > 0 && fps < 1000)) fps = 25;
    std::vector<PendingClip> pending;
    for (size_t r = 0; r < table.rows.size(); ++r) {
      const std::string where = segments_path + ":" + std::to_string(table.line_numbers[r]);
      VIDX_ASSIGN_OR_RETURN(std::optional<PendingClip> p, PlanClip(table.rows[r], where, labels, boxes, fps, options,
                                                                   scene.filename().string(), video.string()));
      if (p) pending.push_back(std::move(*p));
    }
    if (pending.empty()) continue;
    VIDX_RETURN_IF_ERROR(CutClips(capture, video.string(), segments_path, &pending));
    for (PendingClip& p : pending) clips.push_back(std::move(p.clip));
  }
  if (clips.empty()) return Status::NotFound(dir + ": no annotated segment with a kept label");
  return clips;
}

StatusOr<std::vector<LabelledClip>> ReadDataset(const std::string& dir, const ClipFolderOptions& options) {
  const fs::path index = fs::path(dir) / "index.csv";
  if (fs::exists(index)) {
    VIDX_ASSIGN_OR_RETURN(CsvTable table, ReadCsv(index.string()));
    auto has = [&](const char* column) {
      return std::find(table.header.begin(), table.header.end(), column) != table.header.end();
    };
    if (has("file") && has("action") && has("actor")) return ReadWeizmannSubset(dir);
  }
  return ReadClipFolder(dir, options);
}

}  // namespace vidx
