#pragma once
// The gait planner's refusals (make_gait): a plan the robot cannot follow is an InputError, not a
// walk that falls. Three checks, each naming the keyframe (keyframe_name), the parameter that
// drives it (in the SourceLocation, "step_length_m 0.6", which the CLI says as its flag) and a
// value that would fit:
//   - reach: a foot farther from its hip joint, horizontally, than the leg reaches with the
//     knee at min_knee_rad (no hip height reaches it), or a leg's inverse kinematics without a
//     solution;
//   - joint limits: a planned angle outside the model's limits_rad (checked at the keyframes;
//     the trajectory is linear between them, so no sample between lies outside them);
//   - the ground: a swing foot's lowest contact point more than kGroundTolerance_m below the
//     depth planted soles are commanded to (max(stance_compression_m, 0)), at any keyframe of its
//     swing or kGroundSamples points between two (q interpolated linearly, as the servos track
//     it). The swing starts from that depth; a foot planned deeper is aimed through the ground.
#include <optional>
#include <string>
#include <vector>

#include "analysis/gait.hpp"

namespace bipedsim {

/// How far below the planted soles' depth a swing foot may be planned: 1 mm, the height the
/// project's walk measures call a bounce, and far below the servos' 2 cm lag at the foot. The
/// gaits of the repo keep their swing feet at or above that depth (the paper's walk: 0.3 mm
/// above it at worst, between keyframes), so it is no rounding a plan hits.
inline constexpr double kGroundTolerance_m = 1e-3;
/// Samples between two keyframes the ground check looks at (besides the keyframes).
inline constexpr int kGroundSamples = 4;

/// make_gait without its checks of joint limits and of the ground (refuse_infeasible); the reach
/// is refused here, before the legs are solved.
Gait plan_gait(const Model& model, const GaitParameters& p);

/// A keyframe where a foot's ankle is farther from its hip joint, horizontally, than its leg
/// reaches: no hip height reaches it.
struct ReachShortfall {
  double time_s = 0.0;
  std::string keyframe;      ///< keyframe_name of time_s
  std::string foot, hip;     ///< the foot's name, its leg's hip joint
  double distance_m = 0.0;   ///< the ankle from the hip joint along x (> 0: ahead)
  double reach_m = 0.0;      ///< hip joint to ankle with the knee at min_knee_rad (ramped in)
};

/// The keyframe of the plan of `p` (valid parameters) farthest beyond a leg's reach, or none.
std::optional<ReachShortfall> reach_shortfall(const Model& model, const GaitParameters& p);

/// The refusal of `shortfall` (reach_shortfall of `p`): located at step_length_m, with the
/// largest step length that reaches; at the hip offset that is too large when no step does.
[[noreturn]] void refuse_reach(const Model& model, const GaitParameters& p,
                               const ReachShortfall& shortfall);

/// Throws the refusal of the joint of `gait` farthest outside its limits_rad, then of the
/// foot planned deepest through the ground; returns when there is none.
void refuse_infeasible(const Model& model, const Gait& gait);

/// The keyframe at `time_s` by the paper's phases (docs/walking.md): "A, the drop", "B, the
/// stand", "B, the crouch and lean", per step "C, the liftoff", "C, the swing", "D, the
/// touchdown", "E, the double support" (F, G, H for every second step), "the stop", each with
/// the step, its swing foot and the time: "D, the touchdown of step 1 (foot_l), t = 1.9700 s".
std::string keyframe_name(const std::vector<GaitStep>& steps,
                          const std::vector<std::string>& foot_names, double stand_end_s,
                          double time_s);

}  // namespace bipedsim
