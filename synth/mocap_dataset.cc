#include "synth/mocap_dataset.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/fnv1a.h"
#include "core/strings.h"
#include "synth/bvh.h"

namespace vidx {

LabelledClip ToLabelledClip(MocapClip&& clip) {
  LabelledClip out;
  out.label = std::move(clip.label);
  out.group = std::move(clip.group);
  out.source = std::move(clip.source);
  out.fps = clip.fps;
  out.frames = std::move(clip.frames);
  out.boxes = std::move(clip.boxes);
  return out;
}
namespace {

// Splits one CSV line; fields may be double-quoted ("" inside quotes is a quote).
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

bool ToDouble(const std::string& s, double* v) {
  try {
    size_t used = 0;
    *v = std::stod(s, &used);
    return used == s.size();
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

Status MocapDatasetOptions::Validate() const {
  if (!(fps > 0 && fps <= 240)) return Status::InvalidArgument("fps must be in (0, 240]");
  if (!(max_seconds >= 0)) return Status::InvalidArgument("max_seconds must be >= 0 (0 = whole take)");
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, ""));
  VIDX_RETURN_IF_ERROR(render.Validate().WithContext("render"));
  VIDX_RETURN_IF_ERROR(appearance.Validate().WithContext("appearance"));
  for (const std::string& pair : SplitList(label_map)) {
    const size_t eq = pair.find('=');
    if (eq == 0 || eq == std::string::npos || eq + 1 == pair.size() || pair.find('=', eq + 1) != std::string::npos) {
      return Status::InvalidArgument("label_map: '" + pair + "' is not FROM=TO");
    }
  }
  return Cameras().status();
}

std::string MocapDatasetOptions::MappedLabel(const std::string& content) const {
  for (const std::string& pair : SplitList(label_map)) {
    const size_t eq = pair.find('=');
    if (pair.compare(0, eq, content) == 0 && eq == content.size()) return pair.substr(eq + 1);
  }
  return content;
}

StatusOr<std::vector<std::pair<double, double>>> MocapDatasetOptions::Cameras() const {
  std::vector<double> azimuths = {render.view_azimuth_offset_deg};
  std::vector<double> elevations = {render.view_elevation_deg};
  if (!SplitList(view_azimuths_deg).empty()) {
    VIDX_ASSIGN_OR_RETURN(azimuths, ParseNumberList("view_azimuths_deg", view_azimuths_deg, -180, 180));
  }
  if (!SplitList(view_elevations_deg).empty()) {
    VIDX_ASSIGN_OR_RETURN(elevations, ParseNumberList("view_elevations_deg", view_elevations_deg, -80, 80));
  }
  std::vector<std::pair<double, double>> cameras;
  for (double elevation : elevations) {
    for (double azimuth : azimuths) cameras.emplace_back(azimuth, elevation);
  }
  return cameras;
}

StatusOr<std::vector<MocapTake>> ReadMocapIndex(const std::string& root_dir) {
  const std::string index_path = (std::filesystem::path(root_dir) / "index.csv").string();
  std::ifstream in(index_path);
  if (!in) return Status::NotFound("cannot open " + index_path + " (is the mocap-bandai folder there?)");
  std::string line;
  if (!std::getline(in, line)) return Status::Corrupt(index_path + ": empty file");
  const std::vector<std::string> header = SplitCsv(line);
  std::map<std::string, size_t> column;
  for (size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  const char* required[] = {"file",   "dataset", "content", "style",      "take",       "recording_group",
                            "frames", "fps",     "seconds", "root_dx_cm", "root_dy_cm", "root_dz_cm"};
  for (const char* name : required) {
    if (!column.count(name)) return Status::Corrupt(index_path + ":1: missing column '" + name + "'");
  }
  std::vector<MocapTake> takes;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> f = SplitCsv(line);
    if (f.size() != header.size()) {
      return Status::Corrupt(index_path + ":" + std::to_string(line_number) + ": " + std::to_string(f.size()) +
                             " fields, the header has " + std::to_string(header.size()));
    }
    auto get = [&](const char* name) -> const std::string& { return f[column[name]]; };
    MocapTake t;
    t.file = get("file");
    t.path = (std::filesystem::path(root_dir) / t.file).string();
    t.content = get("content");
    t.style = get("style");
    t.take = get("take");
    t.recording_group = get("recording_group");
    double dataset = 0, frames = 0;
    if (!ToDouble(get("dataset"), &dataset) || !ToDouble(get("frames"), &frames) || !ToDouble(get("fps"), &t.fps) ||
        !ToDouble(get("seconds"), &t.seconds) || !ToDouble(get("root_dx_cm"), &t.root_dx_cm) ||
        !ToDouble(get("root_dy_cm"), &t.root_dy_cm) || !ToDouble(get("root_dz_cm"), &t.root_dz_cm)) {
      return Status::Corrupt(index_path + ":" + std::to_string(line_number) + ": a numeric column does not parse");
    }
    t.dataset = static_cast<int>(dataset);
    t.frames = static_cast<int>(frames);
    if (t.file.empty() || t.content.empty()) {
      return Status::Corrupt(index_path + ":" + std::to_string(line_number) + ": empty file or content");
    }
    takes.push_back(std::move(t));
  }
  return takes;
}

StatusOr<MocapClip> RenderMocapTake(const MocapTake& take, const MocapDatasetOptions& options, int variant,
                                    const std::vector<cv::Mat>& plates) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(BvhMotion motion, ReadBvhFile(take.path));
  FigureRendererOptions render = options.render;
  render.fps = options.fps;
  VIDX_ASSIGN_OR_RETURN(const auto cameras, options.Cameras());
  const auto& camera = cameras[(Fnv1a(take.file) + static_cast<uint64_t>(variant)) % cameras.size()];
  render.view_azimuth_offset_deg = camera.first;
  render.view_elevation_deg = camera.second;
  const std::vector<std::string> left_view = SplitList(options.left_view_labels);
  if (std::find(left_view.begin(), left_view.end(), take.content) != left_view.end())
    render.side_view_from_right = false;
  const std::vector<std::string> world_view = SplitList(options.world_view_labels);
  if (std::find(world_view.begin(), world_view.end(), take.content) != world_view.end()) render.world_view = true;
  const double length_s = (motion.frame_count() - 1) * motion.frame_time_s;
  if (options.max_seconds > 0 && length_s > options.max_seconds) {
    render.duration_s = options.max_seconds;
    const std::vector<std::string> from_start = SplitList(options.start_window_labels);
    const bool centre =
        options.centre_window && std::find(from_start.begin(), from_start.end(), take.content) == from_start.end();
    render.start_s = centre ? 0.5 * (length_s - options.max_seconds) : 0.0;
  } else {
    render.start_s = 0;
    render.duration_s = 0;
  }
  const uint64_t seed = Fnv1a(take.file + "#" + std::to_string(variant), Fnv1a(std::to_string(options.seed)));
  FigureAppearance appearance = SampleAppearance(seed, options.appearance, !plates.empty());
  const cv::Mat plate = plates.empty() ? cv::Mat() : plates[seed % plates.size()];
  const FigureRenderer renderer(render);
  StatusOr<RenderedFigureClip> rendered = renderer.Render(motion, appearance, plate);
  if (!rendered.ok()) return rendered.status().WithContext(take.path);
  MocapClip clip;
  clip.label = options.MappedLabel(take.content);
  clip.group = take.recording_group;
  clip.style = take.style;
  clip.source = take.file + "#" + std::to_string(variant);
  clip.fps = rendered->fps;
  clip.frames = std::move(rendered->frames);
  clip.boxes = std::move(rendered->boxes);
  clip.view = rendered->view.kind;
  clip.figure_height_px = rendered->figure_height_px;
  clip.baseline_y_px = rendered->baseline_y_px;
  clip.appearance = appearance;
  return clip;
}

Status RemoveExcludedTakes(const std::string& exclude_files, const std::string& root_dir,
                           std::vector<MocapTake>* takes) {
  const std::vector<std::string> excluded = SplitList(exclude_files);
  for (const std::string& file : excluded) {
    if (std::none_of(takes->begin(), takes->end(), [&](const MocapTake& t) { return t.file == file; })) {
      return Status::NotFound("exclude_files: '" + file + "' is not a take of " + root_dir + "/index.csv");
    }
  }
  takes->erase(std::remove_if(takes->begin(), takes->end(),
                              [&](const MocapTake& t) {
                                return std::find(excluded.begin(), excluded.end(), t.file) != excluded.end();
                              }),
               takes->end());
  return Status::Ok();
}

Status ForEachMocapClip(const std::string& root_dir, const MocapDatasetOptions& options,
                        const std::vector<cv::Mat>& plates, const std::function<bool(MocapClip&&)>& sink) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::vector<MocapTake> takes, ReadMocapIndex(root_dir));
  const std::vector<std::string> labels = SplitList(options.labels);
  std::vector<GaitKind> procedural;
  for (const std::string& label : labels) {
    const bool known = std::any_of(takes.begin(), takes.end(), [&](const MocapTake& t) { return t.content == label; });
    GaitKind kind;
    if (!known && ParseGaitKind(label, &kind)) {
      procedural.push_back(kind);
    } else if (!known) {
      return Status::NotFound("label '" + label + "' has no take in " + root_dir +
                              "/index.csv and is not a procedural action");
    }
  }
  VIDX_RETURN_IF_ERROR(RemoveExcludedTakes(options.exclude_files, root_dir, &takes));
  for (const MocapTake& take : takes) {
    if (!labels.empty() && std::find(labels.begin(), labels.end(), take.content) == labels.end()) continue;
    for (int variant = 0; variant < options.variants_per_take; ++variant) {
      VIDX_ASSIGN_OR_RETURN(MocapClip clip, RenderMocapTake(take, options, variant, plates));
      if (!sink(std::move(clip))) return Status::Ok();
    }
  }
  for (GaitKind kind : procedural) {
    for (int performer = 0; performer < options.procedural_performers; ++performer) {
      for (int take = 0; take < options.procedural_takes; ++take) {
        VIDX_ASSIGN_OR_RETURN(MocapClip clip, RenderProceduralClip(kind, performer, take, options, plates));
        if (!sink(std::move(clip))) return Status::Ok();
      }
    }
  }
  return Status::Ok();
}

StatusOr<std::vector<MocapClip>> LoadMocapClips(const std::string& root_dir, const MocapDatasetOptions& options,
                                                const std::vector<cv::Mat>& plates) {
  std::vector<MocapClip> clips;
  VIDX_RETURN_IF_ERROR(ForEachMocapClip(root_dir, options, plates, [&](MocapClip&& clip) {
    clips.push_back(std::move(clip));
    return true;
  }));
  return clips;
}

uint64_t ProceduralTakeSeed(const std::string& name, const MocapDatasetOptions& options) {
  return Fnv1a(name, Fnv1a(std::to_string(options.seed)));
}

StatusOr<MocapClip> RenderProceduralMotion(const BvhMotion& motion, FigureRendererOptions render,
                                           const std::string& label, const std::string& name, uint64_t seed,
                                           int performer, const MocapDatasetOptions& options,
                                           const std::vector<cv::Mat>& plates) {
  VIDX_ASSIGN_OR_RETURN(const auto cameras, options.Cameras());
  const auto& camera = cameras[Fnv1a(name) % cameras.size()];
  render.view_azimuth_offset_deg = camera.first;
  render.view_elevation_deg = camera.second;
  const FigureAppearance appearance = SampleAppearance(seed, options.appearance, !plates.empty());
  const cv::Mat plate = plates.empty() ? cv::Mat() : plates[seed % plates.size()];
  StatusOr<RenderedFigureClip> rendered = FigureRenderer(render).Render(motion, appearance, plate);
  if (!rendered.ok()) return rendered.status().WithContext(name);
  MocapClip clip;
  clip.label = label;
  clip.group = "performer-" + std::to_string(performer);
  clip.style = "procedural";
  clip.source = "procedural:" + name;
  clip.fps = rendered->fps;
  clip.frames = std::move(rendered->frames);
  clip.boxes = std::move(rendered->boxes);
  clip.figure_height_px = rendered->figure_height_px;
  clip.baseline_y_px = rendered->baseline_y_px;
  clip.view = rendered->view.kind;
  clip.appearance = appearance;
  return clip;
}

StatusOr<MocapClip> RenderProceduralClip(GaitKind kind, int performer, int take, const MocapDatasetOptions& options,
                                         const std::vector<cv::Mat>& plates) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  if (performer < 0 || take < 0) return Status::InvalidArgument("performer and take must be >= 0");
  const std::string name =
      std::string(GaitKindName(kind)) + "/performer-" + std::to_string(performer) + "/take-" + std::to_string(take);
  const uint64_t seed = ProceduralTakeSeed(name, options);
  const double seconds = options.max_seconds > 0 ? options.max_seconds : 4.0;
  constexpr double kLeadIn = 0.5;  // Skipped start, s.
  const BvhMotion motion = MakeGaitMotion(kind, SampleGaitParameters(kind, seed, performer), seconds + 1.0);
  FigureRendererOptions render = options.render;
  render.fps = options.fps;
  render.start_s = kLeadIn;
  render.duration_s = seconds;
  // Procedural actions always travel (slow line-walks cover under 1 m), so
  // the view follows their travel, never the in-place rule.
  render.in_place_max_displacement_cm = 0;
  return RenderProceduralMotion(motion, render, GaitKindName(kind), name, seed, performer, options, plates);
}

cv::Mat PerPixelMedian(const std::vector<cv::Mat>& frames) {
  VIDX_CHECK(!frames.empty()) << "no frames";
  const int channels = frames[0].channels();
  cv::Mat median(frames[0].size(), frames[0].type());
  std::vector<uchar> values(frames.size());
  for (int y = 0; y < median.rows; ++y) {
    for (int x = 0; x < median.cols; ++x) {
      for (int c = 0; c < channels; ++c) {
        for (size_t i = 0; i < frames.size(); ++i) values[i] = frames[i].ptr<uchar>(y)[x * channels + c];
        std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
        median.ptr<uchar>(y)[x * channels + c] = values[values.size() / 2];
      }
    }
  }
  return median;
}

StatusOr<std::vector<cv::Mat>> SampleVideoFrames(const std::string& video_path, int frame_count, bool gray) {
  if (frame_count < 1) return Status::InvalidArgument("frame_count must be >= 1");
  if (!std::filesystem::exists(video_path)) return Status::IoError("no such video file: " + video_path);
  cv::VideoCapture capture(video_path);
  if (!capture.isOpened()) return Status::IoError("cannot open video " + video_path);
  // Keep every stride-th decoded frame (the container's count only sets the stride).
  const double announced = capture.get(cv::CAP_PROP_FRAME_COUNT);
  const int stride = announced > frame_count ? static_cast<int>(announced / frame_count) : 1;
  std::vector<cv::Mat> frames;
  cv::Mat frame;
  for (int i = 0; static_cast<int>(frames.size()) < frame_count && capture.read(frame); ++i) {
    if (i % stride != 0) continue;
    cv::Mat out;
    if (gray && frame.channels() == 3) {
      cv::cvtColor(frame, out, cv::COLOR_BGR2GRAY);
    } else if (!gray && frame.channels() == 1) {
      cv::cvtColor(frame, out, cv::COLOR_GRAY2BGR);
    } else {
      out = frame.clone();
    }
    frames.push_back(out);
  }
  if (frames.empty()) return Status::Corrupt(video_path + ": no frame decodes");
  return frames;
}

StatusOr<cv::Mat> MedianBackgroundPlate(const std::string& video_path, int frame_count) {
  VIDX_ASSIGN_OR_RETURN(std::vector<cv::Mat> frames, SampleVideoFrames(video_path, frame_count, /*gray=*/true));
  return PerPixelMedian(frames);
}

}  // namespace vidx
