// Body geometry of the rendered figure not worth a per-sample option, used by
// the body that FigureRenderer and the composite scenes both draw
// (synth/figure_body.h): segment tapers
// (distal radius over proximal radius), the hand and toe-tip extents, where
// the head's centre sits, and which percentile of head-top height counts as
// standing height (robust to bows and crouches in part of a take).
// Internal to synth/.
#pragma once

namespace vidx::figure_geometry {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr int kDrawShift = 4;  // Sub-pixel bits for cv::fillConvexPoly.
inline constexpr double kUpperArmTaper = 0.85, kForearmTaper = 0.8, kThighTaper = 0.75, kShinTaper = 0.75;
inline constexpr double kHandLengthCm = 8.0;                        // Beyond the wrist, along the forearm.
inline constexpr double kHandRootScale = 0.9, kHandTipScale = 0.7;  // Of hand_radius_cm.
inline constexpr double kToeRadiusScale = 0.8;                      // Ball of the foot, of foot_radius_cm.
inline constexpr double kToeTipLengthCm = 6.0;                      // Beyond the ball, along ankle -> ball.
inline constexpr double kToeTipScale = 0.6;                         // Of foot_radius_cm.
inline constexpr double kHeadCentreAboveJoint = 0.8;  // Head half-heights above the Head joint (skull base).
inline constexpr double kPelvisCentreScale = 0.9;     // Of waist_radius_cm, the sphere at Hips.
inline constexpr double kNeckBaseScale = 1.2;         // Of neck_radius_cm, the chest hull's top sphere.
inline constexpr double kStaturePercentile = 0.95;

}  // namespace vidx::figure_geometry
