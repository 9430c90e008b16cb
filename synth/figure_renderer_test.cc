#include "synth/figure_renderer.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace vidx {
namespace {

// A rigid standing figure with the mocap-bandai joint names, facing +Z (left
// is +X, Y up), whose hips slide by (vx, 0, vz) cm/s for `seconds` at 30 fps.
// Only Hips has position channels; every joint offset is in world axes.
BvhMotion StandingFigure(double vx, double vz, double seconds) {
  std::ostringstream s;
  auto joint = [&](const char* kind, const char* name, double x, double y, double z) {
    s << kind << " " << name << "\n{\nOFFSET " << x << " " << y << " " << z << "\nCHANNELS 0\n";
  };
  auto end_site = [&]() { s << "End Site\n{\nOFFSET 0 0 0\n}\n"; };
  s << "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n";
  joint("JOINT", "Spine", 0, 15, 0);
  joint("JOINT", "Chest", 0, 10, 0);
  joint("JOINT", "Neck", 0, 16, 0);
  joint("JOINT", "Head", 0, 7, 0);
  end_site();
  s << "}\n}\n";  // Head, Neck
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1 : -1;
    const std::string suffix = side == 0 ? "_L" : "_R";
    joint("JOINT", ("Shoulder" + suffix).c_str(), 5 * x, 12, 0);
    joint("JOINT", ("UpperArm" + suffix).c_str(), 10 * x, 0, 0);
    joint("JOINT", ("LowerArm" + suffix).c_str(), 0, -26, 0);
    joint("JOINT", ("Hand" + suffix).c_str(), 0, -24, 0);
    end_site();
    s << "}\n}\n}\n}\n";
  }
  s << "}\n}\n";  // Chest, Spine
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1 : -1;
    const std::string suffix = side == 0 ? "_L" : "_R";
    joint("JOINT", ("UpperLeg" + suffix).c_str(), 6.5 * x, -3, 0);
    joint("JOINT", ("LowerLeg" + suffix).c_str(), 0, -40, 0);
    joint("JOINT", ("Foot" + suffix).c_str(), 0, -40, 0);
    joint("JOINT", ("Toes" + suffix).c_str(), 0, -6, 11);
    end_site();
    s << "}\n}\n}\n}\n";
  }
  s << "}\n";  // Hips
  const int frames = static_cast<int>(std::lround(seconds * 30)) + 1;
  s << "MOTION\nFrames: " << frames << "\nFrame Time: " << 1.0 / 30 << "\n";
  for (int f = 0; f < frames; ++f) s << vx * f / 30 << " 90 " << vz * f / 30 << "\n";
  return ParseBvh(s.str(), "standing").value();
}

FigureAppearance PlainAppearance() {
  FigureAppearance a;
  a.background = BackgroundKind::kPlain;
  a.background_gray = 200;
  a.upper_gray = 60;
  a.lower_gray = 40;
  a.skin_gray = 120;
  a.shoe_gray = 20;
  a.noise_sigma_gray = 0;
  return a;
}

FigureRendererOptions CleanOptions() {
  FigureRendererOptions o;
  o.image_width_px = 320;
  o.image_height_px = 160;
  o.figure_height_px = 100;
  o.ground_margin_px = 20;
  o.blur_sigma_px = 0;
  return o;
}

TEST(FigureRendererTest, FigurePixelsLieInsideTheBoxAndBoxHeightIsFigureHeight) {
  const BvhMotion motion = StandingFigure(0, 100, 2.0);  // Walks 2 m along +Z.
  const FigureRenderer renderer(CleanOptions());
  StatusOr<RenderedFigureClip> clip = renderer.Render(motion, PlainAppearance());
  ASSERT_TRUE(clip.ok()) << clip.status().ToString();
  ASSERT_EQ(clip->frames.size(), 61u);
  ASSERT_EQ(clip->boxes.size(), 61u);
  EXPECT_EQ(clip->view.kind, "side");
  EXPECT_DOUBLE_EQ(clip->figure_height_px, 100.0);
  EXPECT_DOUBLE_EQ(clip->baseline_y_px, 140.0);
  for (size_t t = 0; t < clip->frames.size(); t += 10) {
    const cv::Mat& f = clip->frames[t];
    ASSERT_EQ(f.type(), CV_8UC1);
    const BoxPx& b = clip->boxes[t];
    EXPECT_NEAR(b.h, 100.0, 1.0) << "frame " << t;
    // The feet stand on the ground line, H - ground_margin = 140.
    EXPECT_NEAR(b.Bottom(), 140.0, 1.0) << "frame " << t;
    // Figure pixels (more than 16 gray levels off the background) lie in the
    // box widened by 1 px; faint anti-aliasing fringe within 2 px.
    int figure_pixels = 0, outside = 0, fringe_outside = 0;
    for (int y = 0; y < f.rows; ++y) {
      for (int x = 0; x < f.cols; ++x) {
        const int diff = std::abs(f.at<uchar>(y, x) - 200);
        if (diff == 0) continue;
        // Pixel (x, y) covers [x, x+1) x [y, y+1).
        auto out_by = [&](double m) {
          return x + 1 < b.x - m || x > b.Right() + m || y + 1 < b.y - m || y > b.Bottom() + m;
        };
        if (diff > 16) {
          ++figure_pixels;
          outside += out_by(1.0);
        }
        fringe_outside += out_by(2.0);
      }
    }
    EXPECT_EQ(fringe_outside, 0) << "frame " << t;
    EXPECT_GT(figure_pixels, 1000) << "frame " << t;
    EXPECT_EQ(outside, 0) << "frame " << t;
    // The box is tight: its edges have figure pixels next to them.
    EXPECT_GT(figure_pixels, 0.45 * b.Area()) << "frame " << t;
  }
}

TEST(FigureRendererTest, SideViewTravelsLeftToRightAcrossAFixedCamera) {
  const BvhMotion motion = StandingFigure(0, 100, 2.0);
  const FigureRenderer renderer(CleanOptions());
  const RenderedFigureClip clip = renderer.Render(motion, PlainAppearance()).value();
  // 200 cm at 100 px / stature: the box centre moves right by s * 200 px.
  const double moved = clip.boxes.back().CenterX() - clip.boxes.front().CenterX();
  EXPECT_NEAR(moved, clip.view.pixels_per_cm * 200.0, 1.0);
  EXPECT_GT(moved, 90);
  // The path's midpoint is imaged at the centre column.
  // (The toes reach forward, so the box centre is a little ahead of the hips.)
  EXPECT_NEAR(0.5 * (clip.boxes.front().CenterX() + clip.boxes.back().CenterX()), 160.0, 4.0);
  // Camera looks along +X (it stands on the person's right, -X).
  EXPECT_NEAR(clip.view.look_direction.x(), 1.0, 1e-9);
}

TEST(FigureRendererTest, ViewsDiffer) {
  const BvhMotion motion = StandingFigure(0, 100, 1.0);
  FigureRendererOptions side_options = CleanOptions();
  FigureRendererOptions front_options = CleanOptions();
  front_options.view_azimuth_offset_deg = 90;
  const RenderedFigureClip side = FigureRenderer(side_options).Render(motion, PlainAppearance()).value();
  const RenderedFigureClip front = FigureRenderer(front_options).Render(motion, PlainAppearance()).value();
  // From the front the shoulders and hips are seen across: a wider box, and
  // travel along the optical axis does not move the box sideways.
  EXPECT_GT(front.boxes[0].w, 1.3 * side.boxes[0].w);
  EXPECT_NEAR(front.boxes.back().CenterX(), front.boxes.front().CenterX(), 0.5);
  EXPECT_NEAR(front.boxes[0].h, side.boxes[0].h, 1.0);
  const double diff = cv::norm(side.frames[15], front.frames[15], cv::NORM_L1);
  EXPECT_GT(diff, 255.0 * 500);
}

TEST(FigureRendererTest, AutomaticViewIsPerpendicularToTravel) {
  const FigureRenderer renderer(CleanOptions());
  // In place: front view, the camera looks along -Z at the person facing +Z.
  const RenderedFigureClip still = renderer.Render(StandingFigure(0, 0, 1.0), PlainAppearance()).value();
  EXPECT_EQ(still.view.kind, "in-place-front");
  EXPECT_NEAR(still.view.look_direction.z(), -1.0, 1e-9);
  // Side-stepping to the person's left (+X): front view, moving left to right.
  const RenderedFigureClip step = renderer.Render(StandingFigure(100, 0, 2.0), PlainAppearance()).value();
  EXPECT_EQ(step.view.kind, "front");
  EXPECT_NEAR(step.view.look_direction.z(), -1.0, 1e-9);
  EXPECT_GT(step.boxes.back().CenterX() - step.boxes.front().CenterX(), 90);
  // Walking backwards (-Z, facing +Z): side view from the person's right, moving right to left.
  const RenderedFigureClip back = renderer.Render(StandingFigure(0, -100, 2.0), PlainAppearance()).value();
  EXPECT_EQ(back.view.kind, "side");
  EXPECT_LT(back.boxes.back().CenterX() - back.boxes.front().CenterX(), -90);
}

TEST(FigureRendererTest, PerspectiveCameraScalesWithDepth) {
  FigureRendererOptions o = CleanOptions();
  o.perspective = true;
  o.camera_distance_m = 6;
  const BvhMotion motion = StandingFigure(0, 100, 2.0);
  // Side view: the walk stays at one depth, so the height stays ~100 px
  // (a little less off-centre, where the figure is farther than the look-at depth).
  const RenderedFigureClip side = FigureRenderer(o).Render(motion, PlainAppearance()).value();
  EXPECT_NEAR(side.boxes[30].h, 100.0, 1.5);
  EXPECT_NEAR(side.boxes[0].h, side.boxes[60].h, 1.0);
  // Seen from the front, walking 2 m towards a camera 6 m away: the figure grows by about 6/5 : 6/7.
  o.view_azimuth_offset_deg = 90;
  const RenderedFigureClip front = FigureRenderer(o).Render(motion, PlainAppearance()).value();
  const double growth = front.boxes.back().h / front.boxes.front().h;
  EXPECT_GT(growth, 1.25);
  EXPECT_LT(growth, 1.55);
}

TEST(FigureRendererTest, FollowingCameraKeepsThePersonCentred) {
  FigureRendererOptions o = CleanOptions();
  o.follow = true;
  const RenderedFigureClip clip = FigureRenderer(o).Render(StandingFigure(0, 150, 2.0), PlainAppearance()).value();
  // Away from the ends of the smoothing window the pan matches the walk exactly.
  EXPECT_NEAR(clip.boxes[15].CenterX(), 160.0, 4.0);  // Toes reach forward of the hips.
  for (size_t t = 15; t + 15 < clip.boxes.size(); ++t) {
    EXPECT_NEAR(clip.boxes[t].CenterX(), clip.boxes[15].CenterX(), 0.05) << t;
  }
}

TEST(FigureRendererTest, FitWidthToPathKeepsTheWholeWalkInView) {
  FigureRendererOptions o = CleanOptions();
  o.image_width_px = 120;
  o.fit_width_to_path = true;
  const RenderedFigureClip clip = FigureRenderer(o).Render(StandingFigure(0, 100, 3.0), PlainAppearance()).value();
  const int width = clip.frames[0].cols;
  EXPECT_GT(width, 120);
  EXPECT_EQ(width % 4, 0);
  EXPECT_GT(clip.boxes.front().x, 0.0);
  EXPECT_LT(clip.boxes.back().Right(), width);
}

TEST(FigureRendererTest, MirrorFlipsFramesAndBoxes) {
  FigureRendererOptions o = CleanOptions();
  const BvhMotion motion = StandingFigure(0, 100, 1.0);
  const RenderedFigureClip plain = FigureRenderer(o).Render(motion, PlainAppearance()).value();
  o.mirror = true;
  const RenderedFigureClip mirrored = FigureRenderer(o).Render(motion, PlainAppearance()).value();
  cv::Mat flipped;
  cv::flip(plain.frames[7], flipped, 1);
  EXPECT_EQ(cv::norm(flipped, mirrored.frames[7], cv::NORM_INF), 0.0);
  EXPECT_NEAR(mirrored.boxes[7].x, 320 - plain.boxes[7].Right(), 1e-9);
}

TEST(FigureRendererTest, ResamplesToTheRequestedFrameRate) {
  FigureRendererOptions o = CleanOptions();
  o.fps = 25;
  o.start_s = 0.5;
  o.duration_s = 1.0;
  const RenderedFigureClip clip = FigureRenderer(o).Render(StandingFigure(0, 100, 2.0), PlainAppearance()).value();
  EXPECT_EQ(clip.frames.size(), 26u);  // t = 0.5, 0.54, ..., 1.5 s.
  EXPECT_DOUBLE_EQ(clip.fps, 25.0);
  // Hips positions are interpolated: 0.04 s at 100 cm/s is 4 cm a frame.
  const double step = clip.boxes[1].CenterX() - clip.boxes[0].CenterX();
  EXPECT_NEAR(step, clip.view.pixels_per_cm * 4.0, 0.05);
}

TEST(FigureRendererTest, AppearanceIsDeterministicPerSeedAndVaries) {
  const AppearanceRanges ranges;
  const FigureAppearance a1 = SampleAppearance(42, ranges, true);
  const FigureAppearance a2 = SampleAppearance(42, ranges, true);
  const FigureAppearance b = SampleAppearance(43, ranges, true);
  EXPECT_EQ(a1.upper_gray, a2.upper_gray);
  EXPECT_EQ(a1.noise_seed, a2.noise_seed);
  EXPECT_NE(a1.upper_gray, b.upper_gray);
  int plates = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const FigureAppearance a = SampleAppearance(seed, ranges, true);
    EXPECT_GE(std::abs(a.upper_gray - a.background_gray), ranges.min_contrast_gray);
    EXPECT_GE(a.width_scale, ranges.width_scale_min);
    EXPECT_LE(a.width_scale, ranges.width_scale_max);
    plates += a.background == BackgroundKind::kPlate;
    EXPECT_NE(SampleAppearance(seed, ranges, false).background, BackgroundKind::kPlate);
  }
  EXPECT_GT(plates, 40);  // 30% expected.
  EXPECT_LT(plates, 85);

  const BvhMotion motion = StandingFigure(0, 100, 0.5);
  FigureAppearance noisy = PlainAppearance();
  noisy.background = BackgroundKind::kNoise;
  noisy.texture_contrast_gray = 20;
  noisy.noise_sigma_gray = 4;
  const FigureRenderer renderer(CleanOptions());
  const RenderedFigureClip c1 = renderer.Render(motion, noisy).value();
  const RenderedFigureClip c2 = renderer.Render(motion, noisy).value();
  EXPECT_EQ(cv::norm(c1.frames[3], c2.frames[3], cv::NORM_INF), 0.0);
  noisy.noise_seed = 99;
  const RenderedFigureClip c3 = renderer.Render(motion, noisy).value();
  EXPECT_GT(cv::norm(c1.frames[3], c3.frames[3], cv::NORM_L1), 0.0);
  // The texture has about the requested contrast (plus camera noise).
  cv::Scalar mean, stddev;
  cv::meanStdDev(c1.frames[0](cv::Rect(0, 0, 60, 60)), mean, stddev);
  EXPECT_NEAR(stddev[0], std::sqrt(20.0 * 20.0 + 4.0 * 4.0), 6.0);
}

TEST(FigureRendererTest, PlateBackgroundIsUsed) {
  cv::Mat plate(100, 400, CV_8UC1);
  for (int x = 0; x < plate.cols; ++x) plate.col(x).setTo(cv::Scalar(x % 256 < 128 ? 30 : 220));
  FigureAppearance a = PlainAppearance();
  a.background = BackgroundKind::kPlate;
  const FigureRenderer renderer(CleanOptions());
  const RenderedFigureClip clip = renderer.Render(StandingFigure(0, 100, 0.5), a, plate).value();
  double lo = 255, hi = 0;
  cv::minMaxLoc(clip.frames[0].row(2), &lo, &hi);
  EXPECT_LT(lo, 60);
  EXPECT_GT(hi, 190);
  StatusOr<RenderedFigureClip> missing = renderer.Render(StandingFigure(0, 100, 0.5), a);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), Status::Code::kInvalidArgument);
}

TEST(FigureRendererTest, MissingJointAndEmptyWindowAreErrors) {
  FigureSkeleton skeleton;
  skeleton.head = "Skull";
  const FigureRenderer renderer(CleanOptions(), skeleton);
  StatusOr<RenderedFigureClip> r = renderer.Render(StandingFigure(0, 0, 0.5), PlainAppearance());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kNotFound);
  EXPECT_NE(r.status().message().find("'Skull'"), std::string::npos);
  FigureRendererOptions o = CleanOptions();
  o.start_s = 5;
  StatusOr<RenderedFigureClip> late = FigureRenderer(o).Render(StandingFigure(0, 0, 0.5), PlainAppearance());
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.status().code(), Status::Code::kInvalidArgument);
}

TEST(FigureRendererTest, OptionsValidateNamesTheField) {
  FigureRendererOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.figure_height_px = 2;
  EXPECT_NE(o.Validate().message().find("figure_height_px"), std::string::npos);
  o = FigureRendererOptions();
  o.view_elevation_deg = 85;
  EXPECT_NE(o.Validate().message().find("view_elevation_deg"), std::string::npos);
  AppearanceRanges r;
  EXPECT_TRUE(r.Validate().ok());
  r.plain_probability = 0.8;
  EXPECT_NE(r.Validate().message().find("plain_probability"), std::string::npos);
  EXPECT_THROW(FigureRenderer{o}, CheckError);
}

TEST(FigureRendererTest, RendersARealWalkFromTheSide) {
  const std::filesystem::path path =
      std::filesystem::path(VIDX_SHARED_DATA_DIR) / "mocap-bandai" / "bvh" / "dataset-1_walk_normal_001.bvh";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "mocap-bandai not found at " << path;
  const BvhMotion motion = ReadBvhFile(path.string()).value();
  FigureRendererOptions o = CleanOptions();
  o.fps = 25;
  o.start_s = 2;
  o.duration_s = 2;
  o.fit_width_to_path = true;
  const RenderedFigureClip clip = FigureRenderer(o).Render(motion, PlainAppearance()).value();
  EXPECT_EQ(clip.view.kind, "side");
  ASSERT_EQ(clip.frames.size(), 51u);
  int tall = 0;
  double min_w = 1e9, max_w = 0;
  for (size_t t = 0; t < clip.boxes.size(); ++t) {
    const BoxPx& b = clip.boxes[t];
    tall += (b.h > 90 && b.h < 104);
    min_w = std::min(min_w, b.w);
    max_w = std::max(max_w, b.w);
    if (t > 0) {
      EXPECT_GT(b.CenterX(), clip.boxes[t - 1].CenterX() - 3) << "walks left to right, frame " << t;
    }
  }
  EXPECT_GE(tall, 45);
  // Legs together vs a full stride: the side-view box width swings by a factor > 1.6.
  EXPECT_GT(max_w / min_w, 1.6);
  EXPECT_GT(clip.boxes.back().CenterX() - clip.boxes.front().CenterX(), 150);  // ~2.7 m at 0.6 px/cm.
}

}  // namespace
}  // namespace vidx
