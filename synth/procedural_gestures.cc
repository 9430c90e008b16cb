#include "synth/procedural_gestures.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "core/check.h"
#include "synth/figure_renderer.h"
#include "synth/procedural_skeleton.h"

namespace vidx {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// Standing hips height: legs at this fraction of their reach (knees soft).
constexpr double kStandReach = 0.975;
// Bow: the hips move back this fraction of the chest's forward travel
// (balance over the feet), cm of hips per cm of shoulders.
constexpr double kBowHipsBack = 0.3;
// Share of the bend made at the hips (pelvis tilt); of the rest, the share
// made at the spine joint (the remainder at the chest joint).
constexpr double kBowHipShare = 0.5;
constexpr double kBowSpineShare = 0.55;

struct GestureSpec {
  const char* name;
  double cycle_lo_s, cycle_hi_s;  // Tempo range of one cycle, s.
};

const GestureSpec& Spec(GestureKind kind) {
  // Tempos: waving 1.2-4 swings a second (a swing each way per cycle;
  // Weizmann's performers sweep the whole arm in about 1.2 s a cycle), a
  // raise-and-lower in 2.2-3.6 s, a bow in 1.8-3.2 s, jumping jacks 0.55-1.0 s
  // a jump (Weizmann's performers jack at about 0.7 s).
  static const GestureSpec kSpecs[] = {
      {"wave-one-hand", 0.5, 1.6}, {"wave-both-hands", 0.6, 1.6}, {"raise-up-both-hands", 2.2, 3.6},
      {"bow", 1.8, 3.2},           {"jump", 0.55, 1.0},
  };
  return kSpecs[static_cast<int>(kind)];
}

// Smooth 0 -> 1 -> 0 over a cycle phase in [0, 1): rise over `ramp`, hold
// `hold`, fall over `ramp`, rest for the remainder (raise, bow).
double RaiseHoldLower(double phase, double ramp, double hold) {
  auto ease = [](double s) { return 0.5 - 0.5 * std::cos(kPi * std::clamp(s, 0.0, 1.0)); };
  if (phase < ramp) return ease(phase / ramp);
  if (phase < ramp + hold) return 1;
  if (phase < 2 * ramp + hold) return 1 - ease((phase - ramp - hold) / ramp);
  return 0;
}

// Upper-arm (Z, X) channel angles that point an arm of side sx (+1 left,
// -1 right) at `elevation_deg` from hanging in a vertical plane `plane_deg`
// from sideways towards forwards. With R = Rz(z) Rx(x) and the arm along -Y:
//   d = (sx sin e cos p, -cos e, sin e sin p),  x = -asin(d.z),  z = atan2(d.x, -d.y).
void ArmChannels(double sx, double elevation_deg, double plane_deg, double* z_deg, double* x_deg) {
  const double e = elevation_deg / kDeg, p = plane_deg / kDeg;
  const Eigen::Vector3d d(sx * std::sin(e) * std::cos(p), -std::cos(e), std::sin(e) * std::sin(p));
  *x_deg = -std::asin(std::clamp(d.z(), -1.0, 1.0)) * kDeg;
  *z_deg = std::atan2(d.x(), -d.y()) * kDeg;
}

// Channel rows of one frame being built, with the skeleton's joint indices.
class PoseWriter {
 public:
  explicit PoseWriter(BvhMotion* m) : m_(m) {
    spine_ = m->FindJoint("Spine");
    chest_ = m->FindJoint("Chest");
    neck_ = m->FindJoint("Neck");
    const char* sides[2] = {"_L", "_R"};
    for (int s = 0; s < 2; ++s) {
      upper_arm_[s] = m->FindJoint(std::string("UpperArm") + sides[s]);
      lower_arm_[s] = m->FindJoint(std::string("LowerArm") + sides[s]);
      leg_[s][0] = m->FindJoint(std::string("UpperLeg") + sides[s]);
      leg_[s][1] = m->FindJoint(std::string("LowerLeg") + sides[s]);
      leg_[s][2] = m->FindJoint(std::string("Foot") + sides[s]);
    }
  }
  void Rot(std::vector<double>& row, int joint, double z, double x) const {
    const BvhJoint& j = m_->joints[joint];
    const int c = j.first_channel + (j.parent < 0 ? 3 : 0);
    row[c] = z;
    row[c + 1] = x;
  }
  // Hips at `hips` (cm), pitched forward by `hips_pitch_deg`; each ankle at
  // (sx * ankle_x, ankle_y, ankle_z), the foot flat. The legs are solved in
  // the pitched hips' frame.
  void Legs(std::vector<double>& row, const Eigen::Vector3d& hips, double hips_pitch_deg, double ankle_x,
            double ankle_y, double ankle_z) const {
    row[0] = hips.x();
    row[1] = hips.y();
    row[2] = hips.z();
    Rot(row, 0, 0, hips_pitch_deg);
    const Eigen::Matrix3d pitch = Eigen::AngleAxisd(hips_pitch_deg / kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
    for (int s = 0; s < 2; ++s) {
      const double sx = s == 0 ? 1 : -1;
      const Eigen::Vector3d hip =
          hips + pitch * Eigen::Vector3d(sx * kProceduralHipHalfWidthCm, -kProceduralHipDropCm, 0);
      const Eigen::Vector3d ankle(sx * ankle_x, ankle_y, ankle_z);
      const ProceduralLegAngles a = SolveProceduralLeg(pitch.transpose() * (ankle - hip), -hips_pitch_deg);
      Rot(row, leg_[s][0], a.hip_z, a.hip_x);
      Rot(row, leg_[s][1], 0, a.knee_x);
      Rot(row, leg_[s][2], 0, a.ankle_x);
    }
  }
  // Arm of side s (0 left, 1 right): elevation and plane of the upper arm,
  // elbow bend in the arm's plane (degrees, towards the midline overhead).
  void Arm(std::vector<double>& row, int s, double elevation_deg, double plane_deg, double elbow_deg) const {
    const double sx = s == 0 ? 1 : -1;
    double z = 0, x = 0;
    ArmChannels(sx, elevation_deg, plane_deg, &z, &x);
    Rot(row, upper_arm_[s], z, x);
    Rot(row, lower_arm_[s], sx * elbow_deg, 0);
  }
  // Arm hanging from a torso pitched forward by `pitch_deg`, `follow` of the
  // way with the torso (0 = hanging straight down).
  void HangingArm(std::vector<double>& row, int s, double pitch_deg, double follow, double out_deg) const {
    const double sx = s == 0 ? 1 : -1;
    Rot(row, upper_arm_[s], sx * out_deg, -(1 - follow) * pitch_deg);
    Rot(row, lower_arm_[s], 0, -10);
  }
  int spine() const { return spine_; }
  int chest() const { return chest_; }
  int neck() const { return neck_; }

 private:
  BvhMotion* m_;
  int spine_, chest_, neck_;
  int upper_arm_[2], lower_arm_[2], leg_[2][3];
};

// Hips height of a standing person whose ankles are `lateral_cm` from the
// midline, knees `sink_cm` lower than soft-kneed standing.
double StandingHipsY(double lateral_cm, double sink_cm) {
  const double gap = lateral_cm - kProceduralHipHalfWidthCm;
  const double reach = kStandReach * kProceduralMaxReachCm;
  return kProceduralAnkleHeightCm + kProceduralHipDropCm + std::sqrt(std::max(0.0, reach * reach - gap * gap)) -
         sink_cm;
}

// One frame of a wave: the waving arm(s) swing about their mean elevation,
// the swing split between the shoulder and the elbow.
void WaveFrame(const PoseWriter& w, const GestureParameters& p, bool both, double phase, std::vector<double>& row) {
  const double swing = p.amplitude_deg * std::sin(2 * kPi * phase);
  for (int s = 0; s < 2; ++s) {
    const bool waving = both || (s == 0) == p.left_hand;
    if (!waving) {
      w.HangingArm(row, s, 0, 0, p.rest_arm_deg);
      continue;
    }
    const double shoulder = std::clamp(p.arm_raise_deg + (1 - p.elbow_share) * swing, 20.0, 178.0);
    // The forearm bends towards the head (positive) and back; an arm held
    // lower bends its forearm up more, so that the hand is up near the head.
    const double upright = 0.75 * std::max(0.0, 170 - p.arm_raise_deg);
    w.Arm(row, s, shoulder, p.plane_deg, upright + p.elbow_share * swing);
  }
}

// One frame of a raise: both arms from hanging up to amplitude_deg and back.
void RaiseFrame(const PoseWriter& w, const GestureParameters& p, double phase, std::vector<double>& row) {
  const double ramp = 0.5 * (1 - p.hold_fraction) * 0.75;
  const double up = RaiseHoldLower(phase, ramp, p.hold_fraction);
  const double elevation = p.rest_arm_deg + up * (p.amplitude_deg - p.rest_arm_deg);
  for (int s = 0; s < 2; ++s) w.Arm(row, s, elevation, p.plane_deg, 5 + 10 * up);
}

}  // namespace

const char* GestureKindName(GestureKind kind) { return Spec(kind).name; }

bool ParseGestureKind(const std::string& name, GestureKind* kind) {
  return ParseProceduralKind(name, AllGestureKinds(), GestureKindName, kind);
}

std::vector<GestureKind> AllGestureKinds() {
  return {GestureKind::kWaveOneHand, GestureKind::kWaveBothHands, GestureKind::kRaiseBothArms, GestureKind::kBow,
          GestureKind::kJump};
}

GestureParameters SampleGestureParameters(GestureKind kind, uint64_t seed, int performer) {
  const GestureSpec& spec = Spec(kind);
  // A performer's bias, shared by all gestures: tempo, amplitude, stance.
  std::mt19937_64 person(ProceduralMix(static_cast<uint64_t>(performer) * 104729 + 7));
  std::uniform_real_distribution<double> unit(-1, 1), fraction(0, 1);
  const double pace = unit(person), size = unit(person), stance = unit(person);
  const bool left_handed = fraction(person) < 0.5;
  std::mt19937_64 take(ProceduralMix(seed ^ ProceduralMix(static_cast<uint64_t>(kind) + 977)));
  auto between = [&](double lo, double hi, double bias) {
    return lo + (hi - lo) * std::clamp(0.5 + 0.3 * bias + 0.35 * unit(take), 0.0, 1.0);
  };
  GestureParameters p;
  p.cycle_s = between(spec.cycle_lo_s, spec.cycle_hi_s, pace);
  p.phase = fraction(take);
  p.stance_cm = between(9, 17, stance);
  p.sway_cm = between(0, 2, 0);
  p.rest_arm_deg = between(3, 14, size);
  // One performer in four waves with the other hand than usual.
  p.left_hand = fraction(take) < 0.25 ? !left_handed : left_handed;
  switch (kind) {
    case GestureKind::kWaveOneHand:
    case GestureKind::kWaveBothHands:
      p.arm_raise_deg = between(kind == GestureKind::kWaveOneHand ? 95 : 105, 165, size);
      // From a flick of the forearm to the whole arm sweeping between
      // shoulder height and overhead (Weizmann's wave1 and wave2).
      p.amplitude_deg = between(12, 50, size);
      p.elbow_share = between(0, 0.85, 0);
      p.plane_deg = between(0, 35, 0);
      break;
    case GestureKind::kRaiseBothArms:
      // Arms raised forwards and up (hands up), as mocap-bandai's takes; arms
      // raised sideways are the both-hands wave's and the jumping jack's.
      p.amplitude_deg = between(120, 180, size);
      p.plane_deg = between(55, 90, 0);
      p.hold_fraction = between(0.15, 0.45, 0);
      break;
    case GestureKind::kBow:
      p.bend_deg = between(35, 95, size);
      p.hold_fraction = between(0.05, 0.3, 0);
      p.arm_follow = between(0, 0.8, 0);
      p.knee_bend_cm = between(0, 8, 0);
      break;
    case GestureKind::kJump: {
      // Mostly jumping jacks (legs and arms out and in); some plain jumps
      // with the arms swinging forwards and up.
      const bool jack = fraction(take) < 0.75;
      p.leg_spread_cm = jack ? between(15, 40, size) : 0;
      p.amplitude_deg = jack ? between(130, 180, size) : between(40, 110, size);
      p.plane_deg = jack ? between(0, 20, 0) : between(60, 90, 0);
      p.flight_cm = between(4, 15, size);
      p.knee_bend_cm = between(3, 12, 0);
      break;
    }
  }
  return p;
}

namespace {

// One frame of a bow: the torso pitches forward at the hips, the spine and
// the chest, the hips move back over the feet and sink a little, the arms
// hang. Returns the hips' pitch.
double BowFrame(const PoseWriter& w, const GestureParameters& p, double phase, Eigen::Vector3d* hips,
                std::vector<double>& row) {
  const double ramp = 0.5 * (1 - p.hold_fraction) * 0.8;
  const double down = RaiseHoldLower(phase, ramp, p.hold_fraction);
  const double bend = down * p.bend_deg;
  constexpr double kTorsoCm = 44;  // Hips to shoulders.
  hips->z() -= kBowHipsBack * kTorsoCm * std::sin(bend / kDeg);
  hips->y() -= down * p.knee_bend_cm;
  const double upper = (1 - kBowHipShare) * bend;
  w.Rot(row, w.spine(), 0, kBowSpineShare * upper);
  w.Rot(row, w.chest(), 0, (1 - kBowSpineShare) * upper);
  w.Rot(row, w.neck(), 0, -0.1 * bend);
  for (int s = 0; s < 2; ++s) w.HangingArm(row, s, bend, p.arm_follow, p.rest_arm_deg);
  return kBowHipShare * bend;
}

// One frame of a jump: two jumps a cycle (for a jack: out, then in). Each
// stance (0-0.3, 0.5-0.8 of the cycle) dips the hips by knee_bend_cm; each
// flight lifts them by flight_cm and moves the feet between the closed and
// the open stance; the arms rise with the open stance (a jack) or in flight
// (a plain jump). Returns the ankles' lateral distance and height.
void JumpFrame(const PoseWriter& w, const GestureParameters& p, double phase, Eigen::Vector3d* hips, double* ankle_x,
               double* ankle_y, std::vector<double>& row) {
  constexpr double kStance = 0.3;
  const double half = phase < 0.5 ? phase : phase - 0.5;  // Within one jump, [0, 0.5).
  const bool opening = phase < 0.5;
  double open = 0, air = 0;
  if (half < kStance) {
    open = opening ? 0 : 1;
    hips->y() -= p.knee_bend_cm * std::sin(kPi * half / kStance);
  } else {
    const double s = (half - kStance) / (0.5 - kStance);
    const double ease = 0.5 - 0.5 * std::cos(kPi * s);
    open = opening ? ease : 1 - ease;
    air = std::sin(kPi * s);
  }
  *ankle_x = p.stance_cm + open * p.leg_spread_cm;
  hips->y() = hips->y() - StandingHipsY(p.stance_cm, 0) + StandingHipsY(*ankle_x, 0) + air * p.flight_cm;
  *ankle_y = kProceduralAnkleHeightCm + 0.8 * air * p.flight_cm;
  const double up = p.leg_spread_cm > 0 ? open : air;
  for (int s = 0; s < 2; ++s) w.Arm(row, s, p.rest_arm_deg + up * (p.amplitude_deg - p.rest_arm_deg), p.plane_deg, 8);
}

}  // namespace

BvhMotion MakeGestureMotion(GestureKind kind, const GestureParameters& p, double duration_s, double fps) {
  VIDX_CHECK(duration_s > 0 && fps > 0 && p.cycle_s > 0)
      << "duration_s " << duration_s << ", fps " << fps << ", cycle_s " << p.cycle_s;
  BvhMotion m = MakeProceduralSkeleton(fps);
  m.source = std::string("procedural-") + GestureKindName(kind);
  const PoseWriter w(&m);
  const int frames = static_cast<int>(std::floor(duration_s * fps)) + 1;
  constexpr double kSwayPeriodS = 3.1;
  m.frames.assign(static_cast<size_t>(frames), std::vector<double>(static_cast<size_t>(m.channel_count), 0.0));
  for (int f = 0; f < frames; ++f) {
    std::vector<double>& row = m.frames[f];
    const double t = f / fps;
    const double u = t / p.cycle_s + p.phase;
    const double phase = u - std::floor(u);
    Eigen::Vector3d hips(p.sway_cm * std::sin(2 * kPi * t / kSwayPeriodS), StandingHipsY(p.stance_cm, 0), 0);
    double ankle_x = p.stance_cm, ankle_y = kProceduralAnkleHeightCm, hips_pitch = 0;
    w.Rot(row, w.spine(), 0, 2);
    switch (kind) {
      case GestureKind::kWaveOneHand:
      case GestureKind::kWaveBothHands:
        WaveFrame(w, p, kind == GestureKind::kWaveBothHands, phase, row);
        break;
      case GestureKind::kRaiseBothArms:
        RaiseFrame(w, p, phase, row);
        break;
      case GestureKind::kBow:
        hips_pitch = BowFrame(w, p, phase, &hips, row);
        break;
      case GestureKind::kJump:
        JumpFrame(w, p, phase, &hips, &ankle_x, &ankle_y, row);
        break;
    }
    w.Legs(row, hips, hips_pitch, ankle_x, ankle_y, 0);
  }
  return m;
}

StatusOr<MocapClip> RenderGestureClip(GestureKind kind, int performer, int take, const MocapDatasetOptions& options,
                                      const std::vector<cv::Mat>& plates) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  if (performer < 0 || take < 0) return Status::InvalidArgument("performer and take must be >= 0");
  const std::string name =
      std::string(GestureKindName(kind)) + "/performer-" + std::to_string(performer) + "/take-" + std::to_string(take);
  const uint64_t seed = ProceduralTakeSeed(name, options);
  const double seconds = options.max_seconds > 0 ? options.max_seconds : 4.0;
  const BvhMotion motion = MakeGestureMotion(kind, SampleGestureParameters(kind, seed, performer), seconds);
  FigureRendererOptions render = options.render;
  render.fps = options.fps;
  render.start_s = 0;
  render.duration_s = seconds;
  return RenderProceduralMotion(motion, render, GestureKindName(kind), name, seed, performer, options, plates);
}

}  // namespace vidx
