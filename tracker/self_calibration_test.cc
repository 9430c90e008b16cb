#include "tracker/self_calibration.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace vidx {
namespace {

struct Scene {
  HeightTiltCamera camera;
  int people = 30;
  double box_noise_px = 1.5;   // Box edge noise, px.
  double outlier_share = 0.0;  // Observations whose box is a group or a part of a person.
  double lean_noise = 0.03;    // Silhouette lean (dx/dy) noise: legs and arms.
  uint64_t seed = 7;
};

// People of heights N(1.7, 0.07) m walking across the ground in view, each
// seen 40 times; boxes from the projected head and foot points plus noise.
std::vector<PersonObservation> Observe(const Scene& scene) {
  const Camera camera = Camera::FromHeightTilt(scene.camera);
  std::mt19937_64 rng(scene.seed);
  std::normal_distribution<double> height(1.7, 0.07), noise(0, scene.box_noise_px), lean_noise(0, scene.lean_noise);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<PersonObservation> out;
  const double w = scene.camera.width_px, h = scene.camera.height_px;
  for (int person = 0; person < scene.people; ++person) {
    const double p_height = height(rng);
    // A straight walk between two random image points on the lower part of the view.
    Eigen::Vector2d a, b;
    if (!camera.ImageToGround({unit(rng) * w, (0.35 + 0.6 * unit(rng)) * h}, &a) ||
        !camera.ImageToGround({unit(rng) * w, (0.35 + 0.6 * unit(rng)) * h}, &b)) {
      continue;
    }
    const double step_s = (b - a).norm() / 39 / 1.35;  // Walking at 1.35 m/s.
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector2d g = a + (b - a) * (k / 39.0);
      Eigen::Vector2d foot, head;
      if (!camera.WorldToImage({g.x(), g.y(), 0}, &foot) || !camera.WorldToImage({g.x(), g.y(), p_height}, &head)) {
        continue;
      }
      if (head.y() < 0 || foot.y() > h || foot.x() < 0 || foot.x() > w) continue;
      PersonObservation o{person, 1000.0 * step_s * k, foot.x(), foot.y() + noise(rng), head.y() + noise(rng)};
      o.lean = (head.x() - foot.x()) / (head.y() - foot.y()) + lean_noise(rng);
      if (unit(rng) < scene.outlier_share) {
        const double scale = unit(rng) < 0.5 ? 0.55 : 1.6;  // Half a person, or two stacked.
        o.head_y_px = o.foot_y_px - scale * (o.foot_y_px - o.head_y_px);
      }
      out.push_back(o);
    }
  }
  return out;
}

double HorizonRow(const HeightTiltCamera& c) {
  return 0.5 * c.height_px - c.focal_px * std::tan(c.tilt_deg * M_PI / 180);
}

// `horizon_tolerance`: of the image height.
void ExpectRecovers(const Scene& scene, double horizon_tolerance = 0.05) {
  const HeightTiltCamera& truth = scene.camera;
  auto estimate = EstimateCameraFromPeople(Observe(scene), {truth.width_px, truth.height_px});
  ASSERT_TRUE(estimate.ok()) << estimate.status().ToString();
  const CameraEstimate& e = *estimate;
  EXPECT_NEAR(e.horizon_row_px, HorizonRow(truth), horizon_tolerance * truth.height_px);
  // The truth lies within three standard deviations of the estimate.
  EXPECT_LT(std::abs(e.horizon_row_px - HorizonRow(truth)), 3 * e.horizon_sigma_px + 2);
  EXPECT_NEAR(e.height_m, truth.height_m, 0.12 * truth.height_m);
  EXPECT_NEAR(e.tilt_deg, truth.tilt_deg, 4.0);
  EXPECT_NEAR(e.focal_px, truth.focal_px, 0.25 * truth.focal_px);
  EXPECT_GT(e.horizon_sigma_px, 0);
  EXPECT_LT(e.horizon_sigma_px, 0.1 * truth.height_px);
  // Ground distances through the estimate against the truth.
  const Camera est = e.ToCamera(), real = Camera::FromHeightTilt(truth);
  Eigen::Vector2d a0, b0, a1, b1;
  const Eigen::Vector2d pa(0.3 * truth.width_px, 0.7 * truth.height_px),
      pb(0.8 * truth.width_px, 0.9 * truth.height_px);
  ASSERT_TRUE(real.ImageToGround(pa, &a0) && real.ImageToGround(pb, &b0));
  ASSERT_TRUE(est.ImageToGround(pa, &a1) && est.ImageToGround(pb, &b1));
  EXPECT_NEAR((b1 - a1).norm(), (b0 - a0).norm(), 0.12 * (b0 - a0).norm());
}

TEST(SelfCalibrationTest, RecoversHighSteepCamera) {
  Scene s;
  s.camera = {6.0, 30.0, 0.0, 300.0, 320, 240};
  ExpectRecovers(s, 0.06);  // People only 20 to 50 px tall.
}

TEST(SelfCalibrationTest, RecoversTallShallowCamera) {
  Scene s;
  s.camera = {10.0, 15.0, 0.0, 800.0, 768, 576};
  ExpectRecovers(s);
}

TEST(SelfCalibrationTest, RecoversLowWideCamera) {
  Scene s;
  s.camera = {3.0, 12.0, 0.0, 450.0, 640, 480};
  ExpectRecovers(s);
}

TEST(SelfCalibrationTest, RecoversRolledCameras) {
  for (double roll_deg : {-3.0, 2.0}) {
    Scene s;
    s.camera = {7.0, 17.0, roll_deg, 1190.0, 768, 576};
    ExpectRecovers(s);
    auto e = EstimateCameraFromPeople(Observe(s), {768, 576});
    ASSERT_TRUE(e.ok());
    EXPECT_NEAR(e->roll_deg, roll_deg, 0.75);
    EXPECT_GT(e->roll_sigma_deg, 0);
  }
}

TEST(SelfCalibrationTest, NoiseAndOutliersInTheBoxes) {
  Scene s;
  s.camera = {8.0, 25.0, 0.0, 700.0, 768, 576};
  s.box_noise_px = 3;
  s.outlier_share = 0.25;
  ExpectRecovers(s, 0.08);
  auto e = EstimateCameraFromPeople(Observe(s), {768, 576});
  ASSERT_TRUE(e.ok());
  EXPECT_GT(e->rejected, 0);
}

TEST(SelfCalibrationTest, TooFewPeopleIsRefusedWithTheReason) {
  Scene s;
  s.camera = {6.0, 30.0, 0.0, 300.0, 320, 240};
  s.people = 2;
  auto e = EstimateCameraFromPeople(Observe(s), {320, 240});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.status().code(), Status::Code::kUnsupported);
  EXPECT_NE(e.status().message().find("too few people"), std::string::npos) << e.status().message();
}

TEST(SelfCalibrationTest, CameraLookingStraightDownIsRefused) {
  // Seen from above a person's box is about as tall everywhere: no horizon.
  std::vector<PersonObservation> top_down;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int person = 0; person < 20; ++person) {
    for (int k = 0; k < 30; ++k) {
      const double y = 40 + 400 * unit(rng);
      top_down.push_back({person, 100.0 * k, 320 * unit(rng), y, y - 40 * (0.8 + 0.4 * unit(rng))});
    }
  }
  auto e = EstimateCameraFromPeople(top_down, {640, 480});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("horizon"), std::string::npos) << e.status().message();
}

// A 12 x 100 px body (label 3) with a 1 px wide, 8 px long tail below its
// feet (a shadow tip or a stray pixel run), and another blob beside it.
struct BodyWithTail {
  cv::Mat labels = cv::Mat::zeros(200, 100, CV_32SC1);
  Blob blob;
  BodyWithTail() {
    labels(cv::Rect(40, 50, 12, 100)).setTo(3);
    labels(cv::Rect(45, 150, 1, 8)).setTo(3);
    labels(cv::Rect(52, 60, 10, 120)).setTo(4);  // Touches the box, other label.
    blob.label = 3;
    blob.box = {40, 50, 12, 108};
  }
};

TEST(SelfCalibrationTest, HorizonFromPeoplesLean) {
  for (const HeightTiltCamera& c :
       {HeightTiltCamera{7.0, 17.0, -2.0, 1190.0, 768, 576}, HeightTiltCamera{5.0, 30.0, 0.0, 500.0, 640, 480}}) {
    Scene s;
    s.camera = c;
    SelfCalibrationOptions o;
    o.horizon_from_lean = true;
    auto e = EstimateCameraFromPeople(Observe(s), {c.width_px, c.height_px}, o);
    ASSERT_TRUE(e.ok()) << e.status().ToString();
    const double vanishing = c.focal_px / std::tan(c.tilt_deg * M_PI / 180);
    EXPECT_NEAR(e->vanishing_distance_px, vanishing, 0.1 * vanishing);
    EXPECT_NEAR(e->focal_px, c.focal_px, 0.08 * c.focal_px);
    EXPECT_NEAR(e->horizon_row_px, HorizonRow(c), 0.03 * c.height_px);
    EXPECT_NEAR(e->height_m, c.height_m, 0.08 * c.height_m);
    EXPECT_GT(e->focal_sigma_px, 0);
  }
}

TEST(SelfCalibrationTest, LeanThatTellsNothingFallsBackToSizes) {
  Scene s;
  s.camera = {7.0, 17.0, 0.0, 1190.0, 768, 576};
  std::vector<PersonObservation> people = Observe(s);
  SelfCalibrationOptions o;
  o.horizon_from_lean = true;
  for (double lean : {std::numeric_limits<double>::quiet_NaN(), 0.0}) {  // Not measured; all upright.
    for (PersonObservation& p : people) p.lean = lean;
    auto e = EstimateCameraFromPeople(people, {768, 576}, o);
    ASSERT_TRUE(e.ok()) << e.status().ToString();
    EXPECT_EQ(e->vanishing_distance_px, 0);
    const StatusOr<CameraEstimate> by_sizes = EstimateCameraFromPeople(people, {768, 576});
    ASSERT_TRUE(by_sizes.ok()) << by_sizes.status().ToString();
    EXPECT_DOUBLE_EQ(e->focal_px, by_sizes->focal_px);
    EXPECT_DOUBLE_EQ(e->horizon_row_px, by_sizes->horizon_row_px);
  }
}

TEST(SilhouetteRowsTest, LeanIsTheSlopeOfTheBodysAxis) {
  cv::Mat labels = cv::Mat::zeros(200, 100, CV_32SC1);
  for (int y = 0; y < 100; ++y) labels(cv::Rect(40 + y / 10, 50 + y, 8, 1)).setTo(5);  // 1 px right every 10 rows.
  Blob blob;
  blob.label = 5;
  blob.box = {40, 50, 18, 100};
  EXPECT_NEAR(MeasureSilhouette(labels, blob, 0).lean, 0.1, 0.01);
}

TEST(SilhouetteRowsTest, NoTrimGivesTheBoxEdges) {
  const BodyWithTail b;
  const Silhouette rows = MeasureSilhouette(b.labels, b.blob, 0);
  EXPECT_DOUBLE_EQ(rows.head, 50);
  EXPECT_DOUBLE_EQ(rows.foot, 158);
}

TEST(SilhouetteRowsTest, TrimLeavesTheTailOutAndCountsOnlyTheBlob) {
  const BodyWithTail b;
  // 1208 pixels: 2% is 24.16, two rows of the body (12 px each) and a little more.
  const Silhouette rows = MeasureSilhouette(b.labels, b.blob, 0.02);
  EXPECT_NEAR(rows.head, 52 + 0.16 / 12, 1e-9);
  // From below: the tail's 8 px, then 16.16 px of the body's last rows.
  EXPECT_NEAR(rows.foot, 150 - 16.16 / 12, 1e-9);
}

TEST(SilhouetteRowsTest, BoxOutsideTheLabelImageIsClipped) {
  BodyWithTail b;
  b.blob.box = {40, 50, 12, 400};
  const Silhouette rows = MeasureSilhouette(b.labels, b.blob, 0.02);
  EXPECT_NEAR(rows.foot, 150 - 16.16 / 12, 1e-9);
}

TEST(SelfCalibrationTest, EstimateRoundTripsThroughTheCameraJson) {
  CameraEstimate e;
  e.width_px = 768;
  e.height_px = 576;
  e.height_m = 9.5;
  e.tilt_deg = 22;
  e.focal_px = 850;
  auto camera = Camera::FromJson(CameraEstimateToJson(e, "test"), "test.json");
  ASSERT_TRUE(camera.ok()) << camera.status().ToString();
  Eigen::Vector2d g1, g2;
  ASSERT_TRUE(camera->ImageToGround({400, 500}, &g1));
  ASSERT_TRUE(e.ToCamera().ImageToGround({400, 500}, &g2));
  EXPECT_NEAR((g1 - g2).norm(), 0, 1e-9);
  EXPECT_FALSE(Camera::FromJson("{\"format\": \"vidx-camera\", \"image_width\": 768}", "x.json").ok());
  auto bad = Camera::FromJson(
      "{\"format\":\"vidx-camera\",\"image_width\":768,\"image_height\":576,\"height_m\":1e308,"
      "\"tilt_deg\":20,\"focal_px\":800}",
      "bad.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("height_m"), std::string::npos);
}

}  // namespace
}  // namespace vidx
