#include "synth/composite_scene.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "synth/composite_internal.h"
#include "synth/composite_takes.h"
#include "synth/figure_body.h"
#include "synth/figure_geometry.h"
#include "synth/mocap_dataset.h"

namespace vidx {
namespace composite {
namespace {

using namespace figure_geometry;  // The body both renderers draw (synth/figure_geometry.h).
using namespace figure_body;
constexpr int kCirclePoints = 20;   // Polygon vertices per projected sphere (people are small here).
constexpr int kEllipsePoints = 28;  // Polygon vertices of the head.
// Starting position: the hips this many standing heights outside the frame
// edge, so that the first frame shows nobody.
constexpr double kEntryOffsetHeights = 0.6;
// Camera noise bank: frames of noise and the room for random offsets in them.
constexpr int kNoiseBankFrames = 4;
constexpr int kNoiseBankMarginPx = 64;
// The take whose first (neutral, standing) frame "standing" holds.
constexpr const char* kStandPoseLabel = "raise-up-both-hands";
constexpr const char* kProvenance =
    "rendered from Bandai-Namco mocap (CC BY-NC 4.0): Bandai-Namco-Research-Motiondataset, (c) 2022 Bandai Namco "
    "Research Inc., arXiv:2306.08861; solid figures drawn by vidx synth/composite_scene over the median background "
    "plate of PETS09 S2.L1 vtest.avi (University of Reading). A rendering, not real video.";

// A window of a take played in a fixed orientation.
struct Piece {
  const TakeData* take = nullptr;
  int k0 = 0;         // First take frame.
  int n = 0;          // Scene frames.
  bool hold = false;  // Holds frame k0 (stand).
  Eigen::Matrix3d yaw = Eigen::Matrix3d::Identity();
  int action = 0;  // Index into the person's actions (the exit walk: actions.size()).
  std::string label;
};

// The poses of one person, frame by frame, in scene coordinates: X = image
// right, Y up, Z towards the camera, cm; the feet on Y = 0; X = 0 where the
// person starts.
class PersonMotion {
 public:
  explicit PersonMotion(int blend_frames) : blend_frames_(blend_frames) {}

  // Appends `piece`: the take's hips translation re-based on the current
  // ground position, the first blend_frames cross-faded from the last pose:
  //   p = hips(t) + (1 - a) (p_last - hips_last) + a (p(t) - hips(t)),  a = (i + 1) / (B + 1),
  // with the hips height blended the same way.
  void Append(const Piece& piece) {
    const TakeData& take = *piece.take;
    const Eigen::Vector3d anchor = Horizontal(take.poses[piece.k0][kHips]);
    const bool blend = !poses_.empty();
    const Pose last = blend ? poses_.back() : Pose();
    Pose world(kJointCount);
    for (int i = 0; i < piece.n; ++i) {
      const int k = piece.hold ? piece.k0 : std::min<int>(piece.k0 + i, static_cast<int>(take.poses.size()) - 1);
      const Pose& src = take.poses[k];
      for (int j = 0; j < kJointCount; ++j) {
        Eigen::Vector3d q = src[j] - anchor;
        q.y() = src[j].y() - take.ground_y;
        world[j] = origin_ + piece.yaw * q;
      }
      if (blend && i < blend_frames_) {
        const double a = (i + 1.0) / (blend_frames_ + 1.0);
        Eigen::Vector3d hips = world[kHips];
        hips.y() = (1 - a) * last[kHips].y() + a * world[kHips].y();
        Pose mixed(kJointCount);
        for (int j = 0; j < kJointCount; ++j) {
          mixed[j] = hips + (1 - a) * (last[j] - last[kHips]) + a * (world[j] - world[kHips]);
        }
        poses_.push_back(mixed);
      } else {
        poses_.push_back(world);
      }
      actions_.push_back(piece.action);
      labels_.push_back(piece.label);
    }
    origin_ = Horizontal(poses_.back()[kHips]);
  }

  const std::vector<Pose>& poses() const { return poses_; }
  const std::vector<int>& actions() const { return actions_; }
  const std::vector<std::string>& labels() const { return labels_; }

 private:
  int blend_frames_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  std::vector<Pose> poses_;
  std::vector<int> actions_;
  std::vector<std::string> labels_;
};

// Where and how a person is drawn.
struct PersonLook {
  FigureAppearance shape;
  cv::Scalar shirt, trousers, skin, shoes;
  double px_per_cm = 1;
  double u0 = 0;  // Image column of scene X = 0.
  double foot_row = 0;
};

// Draws a person (orthographic: u = u0 + s X, v = foot_row - s Y) into
// `frame` if given, far to near (scene Z grows towards the camera), and
// returns the unclipped full-body box.
BoxPx DrawPerson(const Pose& pose, const PersonLook& look, double far_limb_shade, cv::Mat* frame) {
  std::vector<Part> parts = BuildParts(pose, look.shape, HeadAboveJointCm(look.shape));
  for (Part& part : parts) {
    double sum = 0;
    for (const Sphere& s : part.spheres) sum += s.center.z();
    part.depth = sum / part.spheres.size();
  }
  // The pelvis and chest share the torso's depth; the chest (after the pelvis,
  // stable sort) covers the waist.
  const double torso_depth = pose[kChest].z();
  parts[0].depth = parts[1].depth = torso_depth;
  std::stable_sort(parts.begin(), parts.end(), [](const Part& x, const Part& y) { return x.depth < y.depth; });

  const double s = look.px_per_cm;
  auto project = [&](const Eigen::Vector3d& q, double radius_cm, cv::Point2d* uv, double* radius_px) {
    *uv = cv::Point2d(look.u0 + s * q.x(), look.foot_row - s * q.y());
    *radius_px = s * radius_cm;
    return true;
  };
  ImageBounds bounds;
  std::vector<cv::Point2f> points, hull;
  std::vector<cv::Point> fixed;
  for (const Part& part : parts) {
    PartOutline(part, project, kCirclePoints, kEllipsePoints, &points);
    FixedHull(points, &hull, &fixed, &bounds);
    if (frame == nullptr) continue;
    cv::Scalar color = part.paint == Paint::kUpper   ? look.shirt
                       : part.paint == Paint::kLower ? look.trousers
                       : part.paint == Paint::kSkin  ? look.skin
                                                     : look.shoes;
    if (part.limb && far_limb_shade > 0) {
      // Weight 0 at the torso's depth, 1 one hip radius behind it.
      const double w = std::clamp((torso_depth - part.depth) / std::max(1.0, look.shape.hip_radius_cm), 0.0, 1.0);
      color *= 1 - far_limb_shade * w;
    }
    cv::fillConvexPoly(*frame, fixed, color, cv::LINE_AA, kDrawShift);
  }
  return bounds.Box();
}

BoxPx ClipBox(const BoxPx& b, int width, int height) {
  const double x0 = std::clamp<double>(b.x, 0, width), x1 = std::clamp<double>(b.Right(), 0, width);
  const double y0 = std::clamp<double>(b.y, 0, height), y1 = std::clamp<double>(b.Bottom(), 0, height);
  if (!(x1 > x0 && y1 > y0)) return BoxPx{};
  return BoxPx{x0, y0, x1 - x0, y1 - y0};
}

// A clothing colour whose largest channel difference from `mean` is at least `contrast`.
cv::Scalar ContrastingColor(std::mt19937_64& rng, const cv::Scalar& mean, double contrast) {
  std::uniform_real_distribution<double> u01(0, 1);
  cv::Scalar best;
  double best_diff = -1;
  for (int attempt = 0; attempt < 64; ++attempt) {
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(u01(rng) * 180, 90 + u01(rng) * 165, 40 + u01(rng) * 215));
    cv::Mat bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    double diff = 0;
    for (int ch = 0; ch < 3; ++ch) diff = std::max(diff, std::abs(c[ch] - mean[ch]));
    if (diff > best_diff) {
      best_diff = diff;
      best = cv::Scalar(c[0], c[1], c[2]);
    }
    if (diff >= contrast) break;
  }
  return best;
}

// The plate as 8-bit BGR at the scene's frame size.
StatusOr<cv::Mat> ScenePlate(const CompositeSceneOptions& o, const cv::Mat& plate_in) {
  if (plate_in.empty() || plate_in.depth() != CV_8U || (plate_in.channels() != 1 && plate_in.channels() != 3)) {
    return Status::InvalidArgument("the plate must be a non-empty 8-bit gray or BGR image");
  }
  cv::Mat plate;
  if (plate_in.channels() == 1) {
    cv::cvtColor(plate_in, plate, cv::COLOR_GRAY2BGR);
  } else {
    plate = plate_in;
  }
  if (plate.cols != o.image_width_px || plate.rows != o.image_height_px) {
    cv::resize(plate, plate, cv::Size(o.image_width_px, o.image_height_px), 0, 0, cv::INTER_AREA);
  }
  return plate;
}

// The takes the scene may play: the mocap folder's, less options.exclude_files
// (e.g. an evaluation set's, when rendering training scenes).
StatusOr<std::unique_ptr<TakeLibrary>> OpenTakeLibrary(const CompositeSceneOptions& o, const std::string& mocap_root) {
  VIDX_ASSIGN_OR_RETURN(std::vector<MocapTake> index, ReadMocapIndex(mocap_root));
  VIDX_RETURN_IF_ERROR(RemoveExcludedTakes(o.exclude_files, mocap_root, &index));
  GestureRule gesture;
  gesture.active_share = o.gesture_active_share;
  gesture.min_loop_frames = static_cast<int>(std::lround(o.gesture_min_loop_s * o.fps));
  gesture.min_motion_cm_s = o.gesture_min_motion_cm_s;
  gesture.face_camera = o.gestures_face_camera;
  return std::make_unique<TakeLibrary>(std::move(index), o.fps, o.in_place_max_displacement_cm, gesture);
}

// The pieces of a person's listed actions, and the travelling take the person
// walks out with.
struct ActionPlan {
  std::vector<Piece> pieces;
  const TakeData* last_travel = nullptr;
  std::string last_travel_label;
  double stature_cm = 0;  // Of the first travelling take.
};

// The orientation of `take` for a person heading along `heading_dir`:
// forward travel along the heading, backward travel (walk-back) against it.
Eigen::Matrix3d TravelYaw(const TakeData& take, const Eigen::Vector3d& heading_dir) {
  const double sign = take.travel.dot(take.facing) >= 0 ? 1.0 : -1.0;
  return YawBetween(take.travel, sign * heading_dir);
}

// "standing": the neutral first frame of an in-place take, held.
StatusOr<Piece> StandingPiece(TakeLibrary& library, uint64_t take_seed, int frames, int action,
                              const Eigen::Vector3d& heading_dir) {
  VIDX_ASSIGN_OR_RETURN(const TakeData* take, library.Pick(kStandPoseLabel, take_seed));
  Piece piece;
  piece.take = take;
  piece.k0 = 0;
  piece.n = frames;
  piece.hold = true;
  piece.yaw = YawBetween(take->facing, heading_dir);
  piece.action = action;
  piece.label = kStandLabel;
  return piece;
}

StatusOr<ActionPlan> PlanActions(const CompositeSceneOptions& o, const CompositePerson& person, uint64_t person_seed,
                                 const std::string& where, TakeLibrary& library) {
  const int trim = static_cast<int>(std::lround(o.take_trim_s * o.fps));
  const Eigen::Vector3d heading_dir(person.enter_from_left ? 1.0 : -1.0, 0, 0);
  ActionPlan plan;
  for (size_t ai = 0; ai < person.actions.size(); ++ai) {
    const CompositeAction& action = person.actions[ai];
    const int frames = std::max(1, static_cast<int>(std::lround(action.duration_s * o.fps)));
    const uint64_t take_seed = Mix(person_seed, ai + 1000);
    if (action.label == kStandLabel) {
      VIDX_ASSIGN_OR_RETURN(Piece piece, StandingPiece(library, take_seed, frames, static_cast<int>(ai), heading_dir));
      plan.pieces.push_back(piece);
      continue;
    }
    if (!library.HasLabel(action.label)) {
      return Status::InvalidArgument(where + ": no mocap take has the label '" + action.label +
                                     "' (use a mocap-bandai content label or 'standing')");
    }
    VIDX_ASSIGN_OR_RETURN(const TakeData* take, library.Pick(action.label, take_seed));
    if (ai == 0 && take->in_place) {
      return Status::InvalidArgument(where + ": the first action ('" + action.label +
                                     "') must be a travelling one (the person walks in)");
    }
    if (plan.stature_cm == 0 && !take->in_place) plan.stature_cm = take->stature_cm;
    Eigen::Matrix3d yaw;
    if (take->in_place) {
      yaw = o.gestures_face_camera ? YawBetween(take->facing, Eigen::Vector3d::UnitZ())
                                   : YawBetween(take->facing, heading_dir);
    } else {
      yaw = TravelYaw(*take, heading_dir);
      plan.last_travel = take;
      plan.last_travel_label = action.label;
    }
    const int count = static_cast<int>(take->poses.size());
    int w0 = trim, w1 = count - 1 - trim;
    if (take->in_place && o.gesture_active_share > 0) {
      // Loop the part of the gesture that moves, so that the whole
      // labelled action shows it (a take may wave for 0.4 s of 2.5 s).
      w0 = take->loop_first;
      w1 = take->loop_last;
    } else if (w1 - w0 + 1 < static_cast<int>(o.fps)) {
      w0 = 0;
      w1 = count - 1;
    }
    for (int remaining = frames; remaining > 0;) {
      Piece piece;
      piece.take = take;
      piece.k0 = w0;
      piece.n = std::min(remaining, w1 - w0 + 1);
      piece.yaw = yaw;
      piece.action = static_cast<int>(ai);
      piece.label = action.label;
      plan.pieces.push_back(piece);
      remaining -= piece.n;
    }
  }
  return plan;
}

// The person's body shape, size, starting column and clothing (contrasting
// with the plate's mean over the rows the person covers).
StatusOr<PersonLook> ChooseLook(const CompositeSceneOptions& o, const CompositePerson& person, uint64_t person_seed,
                                double stature_cm, const cv::Mat& plate, const std::string& where) {
  const int width = o.image_width_px, height = o.image_height_px;
  PersonLook look;
  AppearanceRanges shape_ranges = o.appearance;
  look.shape = SampleAppearance(person_seed, shape_ranges, false);
  look.foot_row = person.foot_row_px;
  // h(row), the linear ground-plane size model (header).
  const double h_px = (o.far_height_px + (person.foot_row_px - o.far_row_px) * (o.near_height_px - o.far_height_px) /
                                             (o.near_row_px - o.far_row_px)) *
                      look.shape.height_scale;
  if (!(h_px >= 8))
    return Status::InvalidArgument(where + ": foot_row_px " + FormatNumber(person.foot_row_px) +
                                   " gives a figure under 8 px tall");
  look.px_per_cm = h_px / stature_cm;
  look.u0 = person.enter_from_left ? -kEntryOffsetHeights * h_px : width + kEntryOffsetHeights * h_px;
  std::mt19937_64 rng(person_seed);
  const int band_top = static_cast<int>(std::clamp<double>(person.foot_row_px - h_px, 0, height - 1));
  const int band_bottom = static_cast<int>(std::clamp<double>(person.foot_row_px, band_top + 1, height));
  const cv::Scalar mean = cv::mean(plate(cv::Range(band_top, band_bottom), cv::Range::all()));
  look.shirt = ContrastingColor(rng, mean, o.min_contrast_gray);
  look.trousers = ContrastingColor(rng, mean, o.min_contrast_gray);
  static const cv::Scalar kSkin[] = {{175, 195, 235}, {140, 170, 215}, {100, 135, 190}, {70, 100, 150}, {45, 65, 100}};
  look.skin = kSkin[rng() % 5];
  const double shoe = std::uniform_real_distribution<double>(20, 70)(rng);
  look.shoes = cv::Scalar(shoe, shoe, shoe);
  return look;
}

// A person placed in the scene.
struct Placed {
  int id = 0;
  int64_t first_frame = 0;
  PersonMotion motion{0};
  PersonLook look;
  std::vector<BoxPx> boxes;  // Unclipped, per motion frame.
  int last_in_view = 0;      // Last motion frame with any of the person in view.
};

// Plays the plan's pieces, then walks the person out with the last travelling
// action until nothing of them is in view; records the pieces in `scene`.
Status PlayAndWalkOut(const CompositeSceneOptions& o, const ActionPlan& plan, const CompositePerson& person,
                      const std::string& where, Placed* p, CompositeScene* scene) {
  const int width = o.image_width_px, height = o.image_height_px;
  const int trim = static_cast<int>(std::lround(o.take_trim_s * o.fps));
  for (const Piece& piece : plan.pieces) {
    p->motion.Append(piece);
    scene->pieces.push_back({p->id, piece.label, piece.take->file, piece.k0 / o.fps, piece.n / o.fps,
                             p->first_frame + static_cast<int64_t>(p->motion.poses().size()) - piece.n,
                             p->first_frame + static_cast<int64_t>(p->motion.poses().size()) - 1});
  }
  for (const Pose& pose : p->motion.poses()) p->boxes.push_back(DrawPerson(pose, p->look, 0, nullptr));
  const int max_exit_frames = static_cast<int>(std::lround(o.max_exit_s * o.fps));
  const TakeData* last_travel = plan.last_travel;
  const int window = static_cast<int>(last_travel->poses.size());
  const Eigen::Vector3d heading_dir(person.enter_from_left ? 1.0 : -1.0, 0, 0);
  int exit_frames = 0;
  while (ClipBox(p->boxes.back(), width, height).Area() > 0) {
    if (exit_frames > max_exit_frames) {
      return Status::InvalidArgument(where + " is still in view " + FormatNumber(o.max_exit_s) +
                                     " s after the last action; end with a travelling action or raise max_exit_s");
    }
    Piece piece;
    piece.take = last_travel;
    const bool trimmed = window - 2 * trim >= static_cast<int>(o.fps);
    piece.k0 = trimmed ? trim : 0;
    piece.n = trimmed ? window - 2 * trim : window;
    piece.yaw = TravelYaw(*last_travel, heading_dir);
    piece.action = static_cast<int>(person.actions.size());
    piece.label = plan.last_travel_label;
    const size_t before = p->motion.poses().size();
    p->motion.Append(piece);
    for (size_t f = before; f < p->motion.poses().size(); ++f) {
      p->boxes.push_back(DrawPerson(p->motion.poses()[f], p->look, 0, nullptr));
    }
    exit_frames += piece.n;
    scene->pieces.push_back({p->id, piece.label, piece.take->file, piece.k0 / o.fps, piece.n / o.fps,
                             p->first_frame + static_cast<int64_t>(before),
                             p->first_frame + static_cast<int64_t>(p->motion.poses().size()) - 1});
  }
  return Status::Ok();
}

// The person's ground truth: present in the frames [first, last] where at
// least min_visible_fraction of the box is in view, which must be one
// interval, and each listed action mostly inside it.
Status Presence(const CompositeSceneOptions& o, const CompositePerson& person, const std::string& where, Placed* p,
                int* first, int* last) {
  const int width = o.image_width_px, height = o.image_height_px;
  const int n = static_cast<int>(p->boxes.size());
  *first = -1;
  *last = -1;
  for (int f = 0; f < n; ++f) {
    const BoxPx& b = p->boxes[f];
    const bool present = b.Area() > 0 && ClipBox(b, width, height).Area() >= o.min_visible_fraction * b.Area();
    if (present) {
      if (*first < 0) *first = f;
      if (*last >= 0 && *last != f - 1) {
        return Status::InvalidArgument(where + " leaves the view at " +
                                       FormatNumber((p->first_frame + *last + 1) / o.fps) +
                                       " s and comes back; shorten the travelling actions");
      }
      *last = f;
    }
  }
  if (*first < 0) return Status::InvalidArgument(where + " never comes into view");
  for (int f = 0; f < n; ++f) {
    if (ClipBox(p->boxes[f], width, height).Area() > 0) p->last_in_view = f;
  }
  const std::vector<int>& actions = p->motion.actions();
  for (size_t ai = 0; ai < person.actions.size(); ++ai) {
    // Frames before the person first comes into view (walking in) do not count.
    int total = 0, shown = 0;
    for (int f = *first; f < n; ++f) {
      if (actions[f] != static_cast<int>(ai)) continue;
      ++total;
      if (f >= *first && f <= *last) ++shown;
    }
    if (2 * shown < total) {
      return Status::InvalidArgument(where + ": action " + std::to_string(ai + 1) + " ('" + person.actions[ai].label +
                                     "') is mostly out of view (" + std::to_string(shown) + " of " +
                                     std::to_string(total) + " frames); shorten the travelling actions before it");
    }
  }
  return Status::Ok();
}

// The person's segments and boxes over the frames [first, last]: the label
// changes in the middle of the blend that starts each action.
void AddGroundTruth(const CompositeSceneOptions& o, const Placed& p, int first, int last, CompositeScene* scene) {
  const int blend_frames = static_cast<int>(std::lround(o.blend_s * o.fps));
  const int n = static_cast<int>(p.boxes.size());
  const std::vector<int>& actions = p.motion.actions();
  const std::vector<std::string>& labels = p.motion.labels();
  std::vector<std::string> shown_label(n);
  for (int f = 0; f < n; ++f) {
    const int g = std::max(0, f - blend_frames / 2);
    shown_label[f] = (f > 0 && actions[g] != actions[f]) ? labels[g] : labels[f];
  }
  for (int f = first; f <= last; ++f) {
    const int64_t frame = p.first_frame + f;
    if (f == first || shown_label[f] != shown_label[f - 1]) {
      ActionSegment s;
      s.track_local_id = p.id;
      s.label = shown_label[f];
      s.start_frame = frame;
      s.score = 1;
      scene->segments.push_back(s);
    }
    scene->segments.back().end_frame = frame;
    scene->boxes.push_back({frame, p.id, ClipBox(p.boxes[f], o.image_width_px, o.image_height_px)});
  }
}

// Places person `index` of the scene: actions, look, motion, ground truth.
StatusOr<Placed> PlacePerson(const CompositeSceneOptions& o, const CompositePerson& person, size_t index,
                             const cv::Mat& plate, TakeLibrary& library, CompositeScene* scene) {
  const int id = static_cast<int>(index) + 1;
  const std::string where = "person " + std::to_string(id);
  const uint64_t person_seed = Mix(o.seed, id);
  VIDX_ASSIGN_OR_RETURN(const ActionPlan plan, PlanActions(o, person, person_seed, where, library));
  Placed p;
  p.id = id;
  p.first_frame = std::lround(person.start_s * o.fps);
  p.motion = PersonMotion(static_cast<int>(std::lround(o.blend_s * o.fps)));
  VIDX_ASSIGN_OR_RETURN(p.look, ChooseLook(o, person, person_seed, plan.stature_cm, plate, where));
  VIDX_RETURN_IF_ERROR(PlayAndWalkOut(o, plan, person, where, &p, scene));
  int first = -1, last = -1;
  VIDX_RETURN_IF_ERROR(Presence(o, person, where, &p, &first, &last));
  AddGroundTruth(o, p, first, last, scene);
  scene->appearances.push_back(p.look.shape);
  scene->shirt_bgr.push_back(p.look.shirt);
  scene->trousers_bgr.push_back(p.look.trousers);
  return p;
}

// The frames: the plate, the people far to near (by foot row), blur, camera
// noise; to `sink` when given, else into scene.frames.
Status RenderFrames(const CompositeSceneOptions& o, const std::vector<Placed>& placed, const cv::Mat& plate,
                    const std::function<Status(const cv::Mat&)>* sink, CompositeScene* scene) {
  const int width = o.image_width_px, height = o.image_height_px;
  int64_t frame_count = 0;
  for (const Placed& p : placed) frame_count = std::max<int64_t>(frame_count, p.first_frame + p.last_in_view + 1);
  frame_count += std::lround(o.tail_s * o.fps);
  std::vector<const Placed*> order;
  for (const Placed& p : placed) order.push_back(&p);
  std::stable_sort(order.begin(), order.end(),
                   [](const Placed* a, const Placed* b) { return a->look.foot_row < b->look.foot_row; });
  // Camera noise: a few frames of Gaussian noise larger than the image, of
  // which each frame adds a window at a random offset (thousands of distinct
  // patterns, no visible repetition; drawing 1.3 M normal deviates per frame
  // would cost more than the rendering).
  cv::RNG noise_rng(Mix(o.seed, 0xC0FFEE));
  std::vector<cv::Mat> noise_bank;
  if (o.noise_sigma_gray > 0) {
    for (int i = 0; i < kNoiseBankFrames; ++i) {
      cv::Mat n(height + kNoiseBankMarginPx, width + kNoiseBankMarginPx, CV_16SC3);
      noise_rng.fill(n, cv::RNG::NORMAL, 0, o.noise_sigma_gray);
      noise_bank.push_back(n);
    }
  }
  scene->frame_count = frame_count;
  if (sink == nullptr) scene->frames.reserve(static_cast<size_t>(frame_count));
  for (int64_t t = 0; t < frame_count; ++t) {
    cv::Mat frame = plate.clone();
    for (const Placed* p : order) {
      const int64_t f = t - p->first_frame;
      if (f < 0 || f > p->last_in_view) continue;
      if (ClipBox(p->boxes[f], width, height).Area() <= 0) continue;
      DrawPerson(p->motion.poses()[f], p->look, o.far_limb_shade, &frame);
    }
    if (o.blur_sigma_px > 0) cv::GaussianBlur(frame, frame, cv::Size(0, 0), o.blur_sigma_px);
    if (!noise_bank.empty()) {
      const cv::Mat& n = noise_bank[noise_rng.uniform(0, kNoiseBankFrames)];
      const cv::Rect window(noise_rng.uniform(0, kNoiseBankMarginPx), noise_rng.uniform(0, kNoiseBankMarginPx), width,
                            height);
      cv::add(frame, n(window), frame, cv::noArray(), CV_8UC3);
    }
    if (sink != nullptr) {
      VIDX_RETURN_IF_ERROR((*sink)(frame));
    } else {
      scene->frames.push_back(frame);
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<CompositeScene> RenderScene(const CompositeSceneOptions& o, const cv::Mat& plate_in,
                                     const std::string& mocap_root, const std::function<Status(const cv::Mat&)>* sink) {
  VIDX_RETURN_IF_ERROR(o.Validate());
  VIDX_ASSIGN_OR_RETURN(const cv::Mat plate, ScenePlate(o, plate_in));
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<TakeLibrary> library, OpenTakeLibrary(o, mocap_root));
  VIDX_ASSIGN_OR_RETURN(std::vector<CompositePerson> people, ParseCompositePeople(o.people));
  CompositeScene scene;
  scene.options = o;
  scene.fps = o.fps;
  scene.provenance = kProvenance;
  std::vector<Placed> placed;
  for (size_t pi = 0; pi < people.size(); ++pi) {
    VIDX_ASSIGN_OR_RETURN(Placed p, PlacePerson(o, people[pi], pi, plate, *library, &scene));
    placed.push_back(std::move(p));
  }
  for (ActionSegment& s : scene.segments) {
    s.start_ms = s.start_frame * 1000.0 / o.fps;
    s.end_ms = s.end_frame * 1000.0 / o.fps;
  }
  std::stable_sort(scene.boxes.begin(), scene.boxes.end(), [](const CompositeGtBox& a, const CompositeGtBox& b) {
    return a.frame_index != b.frame_index ? a.frame_index < b.frame_index : a.id < b.id;
  });
  VIDX_RETURN_IF_ERROR(RenderFrames(o, placed, plate, sink, &scene));
  return scene;
}

}  // namespace composite

StatusOr<CompositeScene> RenderCompositeScene(const CompositeSceneOptions& options, const cv::Mat& plate,
                                              const std::string& mocap_root) {
  return composite::RenderScene(options, plate, mocap_root, nullptr);
}

}  // namespace vidx
