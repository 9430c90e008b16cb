#include "synth/procedural_motion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "synth/procedural_skeleton.h"

namespace vidx {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// Skeleton (cm, synth/procedural_skeleton.h).
constexpr double kThighCm = kProceduralThighCm, kShinCm = kProceduralShinCm;
constexpr double kHipHalfWidthCm = kProceduralHipHalfWidthCm, kHipDropCm = kProceduralHipDropCm;
constexpr double kAnkleHeightCm = kProceduralAnkleHeightCm;
constexpr double kMaxReachCm = kProceduralMaxReachCm;
// Toe joint relative to the ankle of a flat foot (the skeleton's Toes offset).
constexpr double kToeForwardCm = 13;

// Run shape (typical running kinematics, cf. Novacheck 1998, "The
// biomechanics of running", Gait & Posture 7): the foot lands this fraction of its stance travel ahead of the
// hips (the rest is behind them at push-off), the hips dip this much at
// mid-stance, the heel rolls up to this pitch by push-off (more if the leg
// needs the reach), the swinging ankle peaks at this fraction of the swing
// (heel high behind the body) on a delayed travel clock, and the elbows keep
// about a right angle.
constexpr double kRunTouchdownLead = 0.35;
constexpr double kRunStanceDipCm = 4;
constexpr double kRunPushOffDeg = 35;
constexpr double kRunHeelOffStart = 0.5;  // Stance fraction where the heel starts to rise.
constexpr double kRunSwingPeak = 0.35;
constexpr double kRunLandingClearanceCm = 4;  // Extra ankle lift sin(pi s) so the toes clear the ground.
constexpr double kRunElbowDeg = 95, kRunElbowSwingDeg = 20;
constexpr double kRunArmBackDeg = 8;  // The arm swings this much further back than forward.
// Jog-to-run range of SampleGaitParameters: relative change of stride and of
// heel lift / flight height per unit of vigour (-1 at the slowest cadence of
// the range, +1 at the fastest).
constexpr double kRunVigourStride = 0.12, kRunVigourLift = 0.45;
// Bounds of a sampled run's stride per cycle and peak heel lift, cm.
constexpr double kRunStrideMinCm = 200, kRunStrideMaxCm = 330;
constexpr double kRunLiftMinCm = 25, kRunLiftMaxCm = 60;
// Half-range of a sampled run's swing_delay around its default.
constexpr double kRunSwingDelaySpread = 0.2;
// The longest leg a run's stance uses, a little short of kMaxReachCm.
constexpr double kRunReachCm = 0.985 * kMaxReachCm;

struct Interval {
  double start, end;  // Cycle units.
};

// Per-action description (see the header): contact schedule in one cycle,
// travel axis, foot placement and defaults.
struct GaitSpec {
  const char* name;
  double cycle_lo_s, cycle_hi_s;      // Thesis Table 4.1.
  std::vector<Interval> left, right;  // Contacts; empty = the foot never lands (free leg).
  bool sideways;                      // Travel along +X (the person's left).
  bool flight;                        // Hips height from contacts and flights (else a walking bounce).
  double foot_lateral_cm;             // |x| of a planted ankle from the hips' line (0: on one line).
  GaitParameters defaults;
};

const GaitSpec& Spec(GaitKind kind) {
  // {cycle_s, stride_cm, lift_cm, flight_cm, arm_swing_deg, arm_raise_deg, lean_deg, swing_delay}
  static const GaitSpec kSpecs[] = {
      {"walk", 0.93, 1.77, {{0, 0.62}}, {{0.5, 1.12}}, false, false, 9, {0, 140, 14, 0, 20, 6, 3}},
      {"march", 1.13, 1.93, {{0, 0.6}}, {{0.5, 1.1}}, false, false, 9, {0, 80, 38, 0, 45, 6, 0}},
      {"line-walk", 1.47, 2.20, {{0, 0.65}}, {{0.5, 1.15}}, false, false, 0, {0, 55, 10, 0, 6, 50, 4}},
      {"hop", 0.70, 1.67, {}, {{0, 0.45}}, false, true, 6, {0, 55, 6, 10, 15, 12, 8}},
      {"skip",
       1.10,
       1.73,
       {{0, 0.2}, {0.3, 0.42}},
       {{0.5, 0.7}, {0.8, 0.92}},
       false,
       true,
       9,
       {0, 170, 26, 8, 35, 6, 5}},
      {"side-walk", 1.06, 1.80, {{0, 0.65}}, {{0.5, 1.15}}, true, false, 13, {0, 60, 7, 0, 4, 8, 0}},
      {"side-skip", 0.57, 0.93, {{0, 0.3}}, {{0.2, 0.5}}, true, true, 13, {0, 80, 6, 12, 8, 25, 0}},
      // Stance 32% per foot: flights at 0.32-0.5 and 0.82-1.0 of the cycle.
      {"run", 0.64, 0.86, {{0, 0.32}}, {{0.5, 0.82}}, false, true, 5, {0, 245, 45, 5, 38, 6, 9, 1.2}},
      // Walking backwards, built as a forward walk played backwards in time
      // (backward gait is close to time-reversed forward gait: Thorstensson
      // 1986, "How is the normal locomotor program modified to produce
      // backward walking?"), with shorter, slower steps and less arm swing.
      {"walk-back", 1.00, 1.90, {{0, 0.62}}, {{0.5, 1.12}}, false, false, 10, {0, 85, 10, 0, 10, 6, 2}},
  };
  return kSpecs[static_cast<int>(kind)];
}

// Contacts of one foot repeated over cycles -1 .. cycles+1, in time order.
std::vector<Interval> Timeline(const std::vector<Interval>& cycle, int cycles) {
  std::vector<Interval> out;
  for (int k = -2; k <= cycles + 2; ++k) {
    for (const Interval& c : cycle) out.push_back({k + c.start, k + c.end});
  }
  std::sort(out.begin(), out.end(), [](const Interval& a, const Interval& b) { return a.start < b.start; });
  return out;
}

// Union of both feet's contacts, for the hips height of flight gaits.
std::vector<Interval> Union(std::vector<Interval> a, const std::vector<Interval>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end(), [](const Interval& x, const Interval& y) { return x.start < y.start; });
  std::vector<Interval> out;
  for (const Interval& i : a) {
    if (!out.empty() && i.start <= out.back().end) {
      out.back().end = std::max(out.back().end, i.end);
    } else {
      out.push_back(i);
    }
  }
  return out;
}

void WriteJoint(const BvhMotion& m, int index, int depth, std::string* out) {
  const BvhJoint& j = m.joints[index];
  const std::string pad(static_cast<size_t>(depth) * 2, ' ');
  char buffer[128];
  if (j.end_site) {
    *out += pad + "End Site\n";
  } else {
    *out += pad + (j.parent < 0 ? "ROOT " : "JOINT ") + j.name + "\n";
  }
  *out += pad + "{\n";
  std::snprintf(buffer, sizeof(buffer), "%s  OFFSET %.6g %.6g %.6g\n", pad.c_str(), j.offset.x(), j.offset.y(),
                j.offset.z());
  *out += buffer;
  if (!j.end_site) {
    *out += pad + "  CHANNELS " + std::to_string(j.channels.size());
    for (BvhChannel c : j.channels) *out += std::string(" ") + BvhChannelName(c);
    *out += "\n";
    for (int child : j.children) WriteJoint(m, child, depth + 1, out);
  }
  *out += pad + "}\n";
}

}  // namespace

// Hip (z = roll, x = pitch), knee (x) and ankle (x) channel angles, degrees,
// for an ankle target relative to the hip joint, knee forward, foot world
// pitch `toe_down_deg`. Equations:
//   roll  g = atan2(v.x, -v.y);  v' = Rz(-g) v  (the leg's sagittal plane)
//   d = |v'| (clamped to reach), phi = atan2(v'.z, -v'.y)
//   beta = acos((L1^2 + d^2 - L2^2) / (2 L1 d)),  kappa = pi - acos((L1^2 + L2^2 - d^2) / (2 L1 L2))
//   thigh pitch forward theta = phi + beta;  hip = Rz(g) Rx(-theta), knee = Rx(kappa),
//   ankle = Rx(p - kappa + theta) so that the foot's world pitch is p.
ProceduralLegAngles SolveProceduralLeg(const Eigen::Vector3d& v, double toe_down_deg) {
  const double roll = std::atan2(v.x(), -v.y());
  const Eigen::Vector3d vp = Eigen::AngleAxisd(-roll, Eigen::Vector3d::UnitZ()) * v;
  const double d = std::clamp(std::hypot(vp.y(), vp.z()), 20.0, kMaxReachCm);
  const double phi = std::atan2(vp.z(), -vp.y());
  const double beta =
      std::acos(std::clamp((kThighCm * kThighCm + d * d - kShinCm * kShinCm) / (2 * kThighCm * d), -1.0, 1.0));
  const double kappa =
      kPi -
      std::acos(std::clamp((kThighCm * kThighCm + kShinCm * kShinCm - d * d) / (2 * kThighCm * kShinCm), -1.0, 1.0));
  const double theta = phi + beta;
  return {roll * kDeg, -theta * kDeg, kappa * kDeg, toe_down_deg - (kappa - theta) * kDeg};
}

BvhMotion MakeProceduralSkeleton(double fps) {
  BvhMotion m;
  m.source = "procedural";
  m.frame_time_s = 1.0 / fps;
  auto add = [&](const std::string& name, int parent, double x, double y, double z, bool end_site = false) {
    BvhJoint j;
    j.name = end_site ? m.joints[parent].name + "_End" : name;
    j.parent = parent;
    j.offset = Eigen::Vector3d(x, y, z);
    j.end_site = end_site;
    if (!end_site) {
      j.first_channel = m.channel_count;
      if (parent < 0) {
        j.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
      }
      j.channels.insert(j.channels.end(), {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation});
      m.channel_count += static_cast<int>(j.channels.size());
    }
    const int index = static_cast<int>(m.joints.size());
    m.joints.push_back(j);
    if (parent >= 0) m.joints[parent].children.push_back(index);
    return index;
  };
  const int hips = add("Hips", -1, 0, 0, 0);
  const int spine = add("Spine", hips, 0, 12, 0);
  const int chest = add("Chest", spine, 0, 12, 0);
  const int neck = add("Neck", chest, 0, 20, 0);
  const int head = add("Head", neck, 0, 8, 0);
  add("", head, 0, 15, 0, true);
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1 : -1;
    const std::string s = side == 0 ? "_L" : "_R";
    const int shoulder = add("Shoulder" + s, chest, 4 * sx, 16, 0);
    const int upper = add("UpperArm" + s, shoulder, 12 * sx, 0, 0);
    const int lower = add("LowerArm" + s, upper, 0, -28, 0);
    const int hand = add("Hand" + s, lower, 0, -25, 0);
    add("", hand, 0, -8, 0, true);
  }
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1 : -1;
    const std::string s = side == 0 ? "_L" : "_R";
    const int upper = add("UpperLeg" + s, hips, kHipHalfWidthCm * sx, -kHipDropCm, 0);
    const int lower = add("LowerLeg" + s, upper, 0, -kThighCm, 0);
    const int foot = add("Foot" + s, lower, 0, -kShinCm, 0);
    const int toes = add("Toes" + s, foot, 0, -kAnkleHeightCm, 13);
    add("", toes, 0, 0, 5, true);
  }
  return m;
}

const char* GaitKindName(GaitKind kind) { return Spec(kind).name; }

bool ParseGaitKind(const std::string& name, GaitKind* kind) {
  return ParseProceduralKind(name, AllGaitKinds(), GaitKindName, kind);
}

std::vector<GaitKind> AllGaitKinds() {
  return {GaitKind::kWalk,     GaitKind::kMarch,    GaitKind::kLineWalk, GaitKind::kHop,     GaitKind::kSkip,
          GaitKind::kSideWalk, GaitKind::kSideSkip, GaitKind::kRun,      GaitKind::kWalkBack};
}

GaitParameters DefaultGaitParameters(GaitKind kind) {
  const GaitSpec& spec = Spec(kind);
  GaitParameters p = spec.defaults;
  p.cycle_s = 0.5 * (spec.cycle_lo_s + spec.cycle_hi_s);
  return p;
}

GaitParameters SampleGaitParameters(GaitKind kind, uint64_t seed, int performer) {
  const GaitSpec& spec = Spec(kind);
  // A performer's bias is shared by all actions: pace, stride, arm use, lift.
  std::mt19937_64 person(ProceduralMix(static_cast<uint64_t>(performer) * 7919 + 11));
  std::uniform_real_distribution<double> unit(-1, 1);
  const double pace = unit(person), stride_bias = unit(person), arm_bias = unit(person), lift_bias = unit(person);
  std::mt19937_64 take(ProceduralMix(seed ^ ProceduralMix(static_cast<uint64_t>(kind) + 101)));
  GaitParameters p = spec.defaults;
  // Cycle within Table 4.1's range: q = 0.5 + 0.35 * performer pace + 0.2 * take jitter.
  const double q = std::clamp(0.5 + 0.35 * pace + 0.2 * unit(take), 0.0, 1.0);
  p.cycle_s = spec.cycle_lo_s + q * (spec.cycle_hi_s - spec.cycle_lo_s);
  p.stride_cm *= 1 + 0.12 * stride_bias + 0.06 * unit(take);
  p.lift_cm *= 1 + 0.2 * lift_bias + 0.1 * unit(take);
  p.flight_cm *= 1 + 0.2 * lift_bias + 0.1 * unit(take);
  p.arm_swing_deg *= 1 + 0.3 * arm_bias + 0.1 * unit(take);
  p.arm_raise_deg *= 1 + 0.2 * arm_bias + 0.1 * unit(take);
  p.lean_deg += 2 * unit(take);
  if (kind == GaitKind::kRun) {
    // From a jog to a fast run: a slower cadence comes with a shorter
    // stride, a lower heel and a shorter flight (vigour in [-1, 1]).
    const double vigour = 1 - 2 * q;
    p.stride_cm *= 1 + kRunVigourStride * vigour;
    p.lift_cm *= 1 + kRunVigourLift * vigour;
    p.flight_cm *= 1 + kRunVigourLift * vigour;
    p.stride_cm = std::clamp(p.stride_cm, kRunStrideMinCm, kRunStrideMaxCm);
    p.lift_cm = std::clamp(p.lift_cm, kRunLiftMinCm, kRunLiftMaxCm);
    // Swing styles from an early to a late forward swing of the foot.
    p.swing_delay += kRunSwingDelaySpread * (0.6 * lift_bias + 0.4 * unit(take));
  }
  return p;
}

namespace {

// The gait parameters with `given`'s positive values and the kind's defaults elsewhere.
GaitParameters ResolveParameters(GaitKind kind, const GaitParameters& given) {
  const GaitParameters defaults = DefaultGaitParameters(kind);
  auto pick = [](double v, double d) { return v > 0 ? v : d; };
  GaitParameters p;
  p.cycle_s = pick(given.cycle_s, defaults.cycle_s);
  p.stride_cm = pick(given.stride_cm, defaults.stride_cm);
  p.lift_cm = pick(given.lift_cm, defaults.lift_cm);
  p.flight_cm = pick(given.flight_cm, defaults.flight_cm);
  p.arm_swing_deg = pick(given.arm_swing_deg, defaults.arm_swing_deg);
  p.arm_raise_deg = pick(given.arm_raise_deg, defaults.arm_raise_deg);
  p.lean_deg = given.lean_deg != 0 ? given.lean_deg : defaults.lean_deg;
  p.swing_delay = pick(given.swing_delay, defaults.swing_delay);
  return p;
}

// The body's trajectory for one gait: the hips, and each ankle from the
// feet's contact timelines. Time u is in cycles.
class Gait {
 public:
  Gait(GaitKind kind, const GaitParameters& p, double duration_s)
      : kind_(kind), spec_(Spec(kind)), p_(p), run_(kind == GaitKind::kRun) {
    const int cycles = static_cast<int>(std::ceil(duration_s / p_.cycle_s)) + 1;
    contacts_[0] = Timeline(spec_.left, cycles);
    contacts_[1] = Timeline(spec_.right, cycles);
    any_contact_ = Union(contacts_[0], contacts_[1]);
    travel_dir_ = spec_.sideways ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    speed_ = p_.stride_cm / p_.cycle_s;  // cm/s
    // Walking hips height: legs nearly straight at double support (ankles a
    // quarter stride from the hips), bounce of 2 cm, highest at mid-stance.
    const double quarter = 0.25 * p_.stride_cm * (spec_.sideways ? 0.5 : 1.0);
    walk_base_ =
        kAnkleHeightCm + kHipDropCm + std::sqrt(std::max(0.0, 0.98 * kMaxReachCm * kMaxReachCm - quarter * quarter));
    // Run: each foot's stance covers stance_travel cm of hips travel; it lands
    // touchdown_lead cm ahead of the hips. The hips height at touchdown and
    // take-off is the one at which that landing leg reaches kRunReachCm:
    //   y_edge = ankle + hip drop + sqrt(R^2 - lead^2 - (hip half width - foot lateral)^2).
    const double stance_travel =
        speed_ * (spec_.left.empty() ? 0 : spec_.left[0].end - spec_.left[0].start) * p_.cycle_s;
    touchdown_lead_ = kRunTouchdownLead * stance_travel;
    const double lateral_gap = kHipHalfWidthCm - spec_.foot_lateral_cm;
    flight_base_ = run_ ? kAnkleHeightCm + kHipDropCm +
                              std::sqrt(std::max(0.0, kRunReachCm * kRunReachCm - touchdown_lead_ * touchdown_lead_ -
                                                          lateral_gap * lateral_gap))
                        : kAnkleHeightCm + kHipDropCm + 0.95 * kMaxReachCm - 3;
    dip_cm_ = run_ ? kRunStanceDipCm : 4.0;
  }

  const GaitSpec& spec() const { return spec_; }
  double flight_base() const { return flight_base_; }

  Eigen::Vector3d HipsGround(double cycle_time) const {
    return Eigen::Vector3d(travel_dir_ * speed_ * cycle_time * p_.cycle_s);
  }

  // Hips height at time u: a walking bounce, or for flight gaits a dip
  // during each contact and an arc of flight_cm in each flight.
  double HipsHeight(double u) const {
    const double phase = u - std::floor(u);
    if (!spec_.flight) return walk_base_ + kBounceCm * std::cos(4 * kPi * (phase - 0.3));
    for (size_t i = 0; i < any_contact_.size(); ++i) {
      const Interval& c = any_contact_[i];
      if (u >= c.start && u < c.end) return flight_base_ - dip_cm_ * std::sin(kPi * (u - c.start) / (c.end - c.start));
      if (i + 1 < any_contact_.size() && u >= c.end && u < any_contact_[i + 1].start) {
        return flight_base_ + p_.flight_cm * std::sin(kPi * (u - c.end) / (any_contact_[i + 1].start - c.end));
      }
    }
    return flight_base_;
  }

  // The ankle of leg `side` (0 left, 1 right; sx = +1 / -1) at time u, with
  // the foot's pitch `toe_down` (degrees); `rise` lifts a walking swing with
  // the hips of a flight gait.
  Eigen::Vector3d Ankle(int side, double u, const Eigen::Vector3d& hip_joint, double rise, double* toe_down) const {
    const double sx = side == 0 ? 1 : -1;
    const std::vector<Interval>& cs = contacts_[side];
    if (cs.empty()) {
      // The free leg of a hop: held bent, foot behind and up, swinging a little.
      *toe_down = 30;
      return hip_joint + Eigen::Vector3d(0, -52, -22 + 6 * std::sin(2 * kPi * (u - std::floor(u))));
    }
    return run_ ? RunAnkle(cs, u, sx, toe_down) : WalkAnkle(cs, u, sx, rise, toe_down);
  }

  // Upper-arm (z, x) and elbow angles of arm `side` at `phase`: swing
  // opposite to the legs (hop, side gaits: both together), abduction
  // outwards, elbows a little bent (more on the forward swing); a run keeps
  // the elbows near a right angle and swings further back.
  void ArmAngles(int side, double phase, double* raise_z, double* swing_x, double* elbow_x) const {
    const double sx = side == 0 ? 1 : -1;
    double swing = 0, raise = p_.arm_raise_deg;
    if (kind_ == GaitKind::kHop) {
      swing = p_.arm_swing_deg * std::sin(2 * kPi * phase);
    } else if (spec_.sideways) {
      raise += p_.arm_swing_deg * (0.5 - 0.5 * std::cos(2 * kPi * phase));
    } else {
      // Left leg forward at phase 0 brings the right arm forward.
      swing = (side == 0 ? -1 : 1) * p_.arm_swing_deg * std::cos(2 * kPi * phase);
    }
    const double forward = std::clamp(swing / std::max(1.0, p_.arm_swing_deg), 0.0, 1.0);
    const double elbow = run_ ? kRunElbowDeg + kRunElbowSwingDeg * forward : 8 + 17 * forward;
    if (run_) swing -= kRunArmBackDeg;
    // Forward swing is Rx(-swing); outward raise is Rz(+raise) on the left, Rz(-raise) on the right.
    *raise_z = sx * raise;
    *swing_x = -swing;
    *elbow_x = -elbow;
  }

 private:
  static constexpr double kBounceCm = 2.0;

  Eigen::Vector3d HipJointAt(double u, double sx) const {
    Eigen::Vector3d h = HipsGround(u) + Eigen::Vector3d(kHipHalfWidthCm * sx, -kHipDropCm, 0);
    h.y() += HipsHeight(u);
    return h;
  }

  // Walking plant: the ankle 4 cm behind the hips' position at mid-contact
  // (forward gaits), beside the foot's line.
  Eigen::Vector3d WalkPlant(const Interval& c, double sx) const {
    const Eigen::Vector3d lateral(spec_.foot_lateral_cm * sx, 0, 0);
    const Eigen::Vector3d plant_offset =
        lateral + (spec_.sideways ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 0, -4));
    Eigen::Vector3d a = HipsGround(0.5 * (c.start + c.end)) + plant_offset;
    a.y() = kAnkleHeightCm;
    return a;
  }

  Eigen::Vector3d WalkAnkle(const std::vector<Interval>& cs, double u, double sx, double rise, double* toe_down) const {
    for (size_t i = 0; i + 1 < cs.size(); ++i) {
      if (u >= cs[i].start && u < cs[i].end) return WalkPlant(cs[i], sx);
      if (u >= cs[i].end && u < cs[i + 1].start) {
        // Swing: s in [0, 1), eased travel to the next plant on a lifted arc.
        const double gap = cs[i + 1].start - cs[i].end;
        const double s = (u - cs[i].end) / gap;
        const double ease = 0.5 - 0.5 * std::cos(kPi * s);
        const double lift = p_.lift_cm * std::clamp(gap / 0.4, 0.2, 1.0);
        Eigen::Vector3d ankle = WalkPlant(cs[i], sx) + ease * (WalkPlant(cs[i + 1], sx) - WalkPlant(cs[i], sx));
        ankle.y() += lift * std::sin(kPi * s) + rise;
        // High-knee gaits (march, skip) carry the foot forward under a raised
        // knee: the ankle leads by up to 0.9 lift at mid-swing.
        if (p_.lift_cm > 20)
          ankle +=
              (spec_.sideways ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ()) * (0.9 * lift * std::sin(kPi * s));
        // Toes down at push-off, up before landing (high-knee gaits keep them down).
        *toe_down = p_.lift_cm > 20 ? 25 * std::sin(kPi * s) : 25 * (1 - s) - 15 * s;
        return ankle;
      }
    }
    return WalkPlant(cs.front(), sx);
  }

  // Run: the flat foot's ankle where it lands.
  Eigen::Vector3d RunPlant(const Interval& c, double sx) const {
    Eigen::Vector3d a = HipsGround(c.start) + Eigen::Vector3d(spec_.foot_lateral_cm * sx, 0, touchdown_lead_);
    a.y() = kAnkleHeightCm;
    return a;
  }

  // Run stance: the toe joint stays on the ground while the heel rolls up by
  // pitch q (toes down), the ankle turning about the toe:
  //   ankle(q) = toe + (0, a cos q + f sin q, a sin q - f cos q),
  // a = ankle height, f = kToeForwardCm. q grows from 0 at kRunHeelOffStart of
  // the stance to kRunPushOffDeg at take-off, and further where the hip is
  // more than kRunReachCm from the ankle (the leg reaches by rolling the foot).
  Eigen::Vector3d RunStance(const Interval& c, double u, double sx, double* pitch_deg) const {
    const Eigen::Vector3d flat = RunPlant(c, sx);
    const Eigen::Vector3d toe = flat + Eigen::Vector3d(0, -kAnkleHeightCm, kToeForwardCm);
    const Eigen::Vector3d hip = HipJointAt(u, sx);
    const double s = std::clamp((u - c.start) / (c.end - c.start), 0.0, 1.0);
    auto ankle_at = [&](double q_deg) {
      const double q = q_deg / kDeg;
      return Eigen::Vector3d(toe + Eigen::Vector3d(0, kAnkleHeightCm * std::cos(q) + kToeForwardCm * std::sin(q),
                                                   kAnkleHeightCm * std::sin(q) - kToeForwardCm * std::cos(q)));
    };
    constexpr double kMaxPitchDeg = 80, kPitchStepDeg = 0.25;
    double q = kRunPushOffDeg * std::clamp((s - kRunHeelOffStart) / (1 - kRunHeelOffStart), 0.0, 1.0);
    while (q < kMaxPitchDeg && (ankle_at(q) - hip).norm() > kRunReachCm) q += kPitchStepDeg;
    *pitch_deg = q;
    return ankle_at(q);
  }

  Eigen::Vector3d RunAnkle(const std::vector<Interval>& cs, double u, double sx, double* toe_down) const {
    for (size_t i = 0; i + 1 < cs.size(); ++i) {
      if (u >= cs[i].start && u < cs[i].end) return RunStance(cs[i], u, sx, toe_down);
      if (u >= cs[i].end && u < cs[i + 1].start) {
        // Swing from take-off (toes down) to the next flat landing. The
        // travel is eased on a delayed clock w = s^d, so the foot stays
        // behind the body early on and overtakes the hips late (then draws
        // back a little before landing). The lift rises to lift_cm at
        // s = peak (the heel high behind the body) and falls off faster:
        //   lift(s) = sin(pi/2 s/peak) for s < peak, else cos^2(pi/2 (s-peak)/(1-peak)).
        double takeoff_pitch = 0;
        const Eigen::Vector3d from = RunStance(cs[i], cs[i].end, sx, &takeoff_pitch);
        const Eigen::Vector3d to = RunPlant(cs[i + 1], sx);
        const double s = (u - cs[i].end) / (cs[i + 1].start - cs[i].end);
        const double ease = 0.5 - 0.5 * std::cos(kPi * std::pow(s, p_.swing_delay));
        Eigen::Vector3d ankle = from + ease * (to - from);
        const double fall = std::cos(0.5 * kPi * (s - kRunSwingPeak) / (1 - kRunSwingPeak));
        ankle.y() += p_.lift_cm * (s < kRunSwingPeak ? std::sin(0.5 * kPi * s / kRunSwingPeak) : fall * fall) +
                     kRunLandingClearanceCm * std::sin(kPi * s);
        // Toes down after push-off, the foot level at landing.
        *toe_down = (1 - s) * (1 - s) * (takeoff_pitch + 2 * kRunPushOffDeg * s);
        return ankle;
      }
    }
    return RunPlant(cs.front(), sx);
  }

  GaitKind kind_;
  const GaitSpec& spec_;
  GaitParameters p_;
  bool run_;
  std::vector<Interval> contacts_[2];
  std::vector<Interval> any_contact_;
  Eigen::Vector3d travel_dir_;
  double speed_ = 0;
  double walk_base_ = 0;
  double touchdown_lead_ = 0;
  double flight_base_ = 0;
  double dip_cm_ = 0;
};

}  // namespace

BvhMotion MakeGaitMotion(GaitKind kind, const GaitParameters& given, double duration_s, double fps) {
  VIDX_CHECK(duration_s > 0 && fps > 0) << "duration_s " << duration_s << ", fps " << fps;
  const GaitParameters p = ResolveParameters(kind, given);
  const Gait gait(kind, p, duration_s);
  BvhMotion m = MakeProceduralSkeleton(fps);
  const int frames = static_cast<int>(std::floor(duration_s * fps)) + 1;
  const int spine = m.FindJoint("Spine");
  const int leg[2][3] = {{m.FindJoint("UpperLeg_L"), m.FindJoint("LowerLeg_L"), m.FindJoint("Foot_L")},
                         {m.FindJoint("UpperLeg_R"), m.FindJoint("LowerLeg_R"), m.FindJoint("Foot_R")}};
  const int arm[2][2] = {{m.FindJoint("UpperArm_L"), m.FindJoint("LowerArm_L")},
                         {m.FindJoint("UpperArm_R"), m.FindJoint("LowerArm_R")}};
  // Channel columns: rotations are Z, X, Y after the root's 3 positions.
  auto rot = [&](std::vector<double>& row, int joint, double z, double x) {
    const int c = m.joints[joint].first_channel + (m.joints[joint].parent < 0 ? 3 : 0);
    row[c] = z;
    row[c + 1] = x;
  };
  m.frames.assign(static_cast<size_t>(frames), std::vector<double>(static_cast<size_t>(m.channel_count), 0.0));
  for (int f = 0; f < frames; ++f) {
    std::vector<double>& row = m.frames[f];
    const double u = f / fps / p.cycle_s;  // Time in cycles.
    const double phase = u - std::floor(u);
    const double hips_y = gait.HipsHeight(u);
    const double rise = std::max(0.0, hips_y - gait.flight_base()) * (gait.spec().flight ? 1.0 : 0.0);
    Eigen::Vector3d hips_pos = gait.HipsGround(u);
    hips_pos.y() = hips_y;
    row[0] = hips_pos.x();
    row[1] = hips_pos.y();
    row[2] = hips_pos.z();
    rot(row, spine, 0, p.lean_deg);
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1 : -1;
      const Eigen::Vector3d hip_joint = hips_pos + Eigen::Vector3d(kHipHalfWidthCm * sx, -kHipDropCm, 0);
      double toe_down = 0;
      const Eigen::Vector3d ankle = gait.Ankle(side, u, hip_joint, rise, &toe_down);
      const ProceduralLegAngles a = SolveProceduralLeg(ankle - hip_joint, toe_down);
      rot(row, leg[side][0], a.hip_z, a.hip_x);
      rot(row, leg[side][1], 0, a.knee_x);
      rot(row, leg[side][2], 0, a.ankle_x);
    }
    for (int side = 0; side < 2; ++side) {
      double raise_z = 0, swing_x = 0, elbow_x = 0;
      gait.ArmAngles(side, phase, &raise_z, &swing_x, &elbow_x);
      rot(row, arm[side][0], raise_z, swing_x);
      rot(row, arm[side][1], 0, elbow_x);
    }
  }
  // Walking backwards: the forward walk's frames in reverse order (the hips
  // travel along -Z while the person faces +Z).
  if (kind == GaitKind::kWalkBack) std::reverse(m.frames.begin(), m.frames.end());
  return m;
}

std::string WriteBvh(const BvhMotion& motion) {
  std::string out = "HIERARCHY\n";
  if (!motion.joints.empty()) WriteJoint(motion, 0, 0, &out);
  out += "MOTION\nFrames: " + std::to_string(motion.frame_count()) + "\n";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "Frame Time: %.9g\n", motion.frame_time_s);
  out += buffer;
  for (const std::vector<double>& row : motion.frames) {
    for (size_t c = 0; c < row.size(); ++c) {
      std::snprintf(buffer, sizeof(buffer), c == 0 ? "%.6f" : " %.6f", row[c]);
      out += buffer;
    }
    out += "\n";
  }
  return out;
}

}  // namespace vidx
