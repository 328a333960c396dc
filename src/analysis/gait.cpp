#include "analysis/gait.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

#include "analysis/gait_checks.hpp"
#include "contact/ground_contact.hpp"
#include "dynamics/dynamics.hpp"
#include "scenario/walk.hpp"

namespace bipedsim {

namespace {

// ---------------------------------------------------------------------------------------------
// The model's legs, found from its topology.

struct LegKinematics {
  int foot = -1;        // foot index (make_contact_layout)
  int foot_body = -1;
  int hip_q = -1, knee_q = -1, ankle_q = -1;  // coordinate (= link) indices
  std::string hip, knee, ankle;               // joint names
  Vec2 hip_offset = Vec2::Zero();   // hip joint in the base frame
  std::vector<Vec2> sole_offsets;   // contact points from the ankle, world axes, foot flat
  double sole_depth_m = 0.0;        // ankle height above its lowest contact point, foot flat
  double foot_angle_rad = 0.0;      // world angle of the foot link standing flat
  double reach_m = 0.0;             // hip joint to ankle with the knee at min_knee_rad
  double ankle0_x_m = 0.0;          // ankle x at the zero pose, base at the origin
  Vec2 toe_offset = Vec2::Zero();   // the foremost contact point from the ankle, foot flat: the
                                    // point a toe roll pivots about
};

// The legs as the gait needs them: the topology (scenario/walk.hpp find_biped), then what the
// solver measures on the model.
std::vector<LegKinematics> legs_of(const BipedLayout& biped, const ContactLayout& layout) {
  std::vector<LegKinematics> legs;
  for (const BipedLeg& b : biped.legs) {
    LegKinematics leg;
    leg.foot = b.foot;
    leg.foot_body = layout.feet[b.foot].body;
    leg.hip = b.hip;
    leg.knee = b.knee;
    leg.ankle = b.ankle;
    leg.hip_q = b.hip_q;
    leg.knee_q = b.knee_q;
    leg.ankle_q = b.ankle_q;
    legs.push_back(leg);
  }
  return legs;
}

// ---------------------------------------------------------------------------------------------
// Kinematics helpers on the model.

class LegSolver {
 public:
  LegSolver(const Model& model, const BipedLayout& base, std::vector<LegKinematics>& legs,
            double min_knee_rad)
      : model_(model), base_(base), legs_(legs), data_(model), q_(VecX::Zero(model.nq())) {
    // Everything measured at the zero pose with the base at the origin.
    forward_kinematics(model_, q_, VecX(), data_);
    const ContactLayout layout = make_contact_layout(model_);
    for (auto& leg : legs_) {
      const Vec2 ankle = point_position(data_, leg.ankle_q, Vec2::Zero());
      leg.ankle0_x_m = ankle.x();
      leg.foot_angle_rad = link_angle(data_, leg.ankle_q);
      leg.hip_offset = point_position(data_, leg.hip_q, Vec2::Zero());  // base at the origin
      double lowest = 0.0;
      for (int p : layout.feet[leg.foot].points) {
        const auto& at = layout.points[p].at;
        const Vec2 offset = point_position(data_, at.link, at.position_m) - ankle;
        leg.sole_offsets.push_back(offset);
        lowest = std::min(lowest, offset.y());
        if (leg.sole_offsets.size() == 1 || offset.x() > leg.toe_offset.x()) leg.toe_offset = offset;
      }
      leg.sole_depth_m = -lowest;
      standing_height_m_ = std::max(standing_height_m_, -(ankle.y() + lowest));
    }
    for (auto& leg : legs_) leg.reach_m = reach(leg, min_knee_rad);
  }

  /// Distance from the hip joint to the ankle with the knee at `knee_rad`.
  double reach(const LegKinematics& leg, double knee_rad) {
    q_.setZero();
    q_[leg.knee_q] = knee_rad;
    forward_kinematics(model_, q_, VecX(), data_);
    const double r = (point_position(data_, leg.ankle_q, Vec2::Zero()) -
                      point_position(data_, leg.hip_q, Vec2::Zero())).norm();
    q_.setZero();
    return r;
  }

  /// Hip point z at which both feet stand flat on the ground at the zero pose.
  double standing_height_m() const { return standing_height_m_; }

  /// World position of a leg's hip joint for a base pose.
  Vec2 hip_joint(const LegKinematics& leg, double x, double z, double pitch) const {
    return Vec2(x, z) + rotation_y(pitch) * leg.hip_offset;
  }

  /// Solves the leg's three angles so its ankle is at `ankle` and its foot `roll_rad` from the
  /// flat angle (heel up), for the base at (x, z, pitch). `angles` holds the guess and receives
  /// the solution. A target farther than max_reach_m (by rounding: the plan keeps it within) is
  /// pulled toward the hip to it. False when Newton finds no solution.
  bool solve(const LegKinematics& leg, double x, double z, double pitch, Vec2 ankle,
             double roll_rad, double max_reach_m, Eigen::Vector3d& angles) {
    const Vec2 hip = hip_joint(leg, x, z, pitch);
    const Vec2 d = ankle - hip;
    if (d.norm() > max_reach_m) ankle = hip + d * (max_reach_m / d.norm());
    q_.setZero();
    q_[base_.base_x] = x;
    q_[base_.base_z] = z;
    q_[base_.base_pitch] = pitch;
    auto residual = [&](const Eigen::Vector3d& a) {
      q_[leg.hip_q] = a[0];
      q_[leg.knee_q] = a[1];
      q_[leg.ankle_q] = a[2];
      forward_kinematics(model_, q_, VecX(), data_);
      const Vec2 at = point_position(data_, leg.ankle_q, Vec2::Zero());
      double angle = link_angle(data_, leg.ankle_q) - leg.foot_angle_rad - roll_rad;
      angle = std::remainder(angle, 2.0 * M_PI);
      return Eigen::Vector3d(at.x() - ankle.x(), at.y() - ankle.y(), angle);
    };
    Eigen::Vector3d a = angles;
    for (int iter = 0; iter < 60; ++iter) {
      const Eigen::Vector3d r = residual(a);
      if (r.norm() < 1e-12) {
        angles = a;
        return true;
      }
      Eigen::Matrix3d jac;
      const double h = 1e-7;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d ap = a, am = a;
        ap[k] += h;
        am[k] -= h;
        jac.col(k) = (residual(ap) - residual(am)) / (2 * h);
      }
      Eigen::Vector3d step = jac.fullPivLu().solve(-r);
      if (!step.allFinite()) break;
      const double n = step.norm();
      if (n > 0.3) step *= 0.3 / n;
      a += step;
    }
    if (residual(a).norm() < 1e-9) {
      angles = a;
      return true;
    }
    return false;
  }

 private:
  const Model& model_;
  BipedLayout base_;
  std::vector<LegKinematics>& legs_;
  DynamicsData data_;
  VecX q_;
  double standing_height_m_ = 0.0;
};

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

/// A cubic Hermite path through knots (t, x, v).
struct HermitePath {
  struct Knot {
    double t, x, v;
  };
  std::vector<Knot> knots;

  double operator()(double t) const {
    if (t <= knots.front().t) return knots.front().x;
    if (t >= knots.back().t) return knots.back().x;
    size_t i = 0;
    while (i + 1 < knots.size() && knots[i + 1].t <= t) ++i;
    const Knot& a = knots[i];
    const Knot& b = knots[i + 1];
    const double h = b.t - a.t, s = (t - a.t) / h;
    const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
    const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
    return h00 * a.x + h10 * h * a.v + h01 * b.x + h11 * h * b.v;
  }

  /// Limits interior knot velocities so the path does not overshoot (Fritsch-Carlson).
  void limit_velocities() {
    for (size_t i = 1; i + 1 < knots.size(); ++i) {
      const double dl = (knots[i].x - knots[i - 1].x) / (knots[i].t - knots[i - 1].t);
      const double dr = (knots[i + 1].x - knots[i].x) / (knots[i + 1].t - knots[i].t);
      double& v = knots[i].v;
      if (dl * dr <= 0.0) {
        v = 0.0;
        continue;
      }
      const double bound = 3.0 * std::min(std::abs(dl), std::abs(dr));
      v = std::copysign(std::min(std::abs(v), bound), dl);
    }
  }
};

/// Where one foot should be: a list of phases.
struct FootPhase {
  enum class Kind { planted, swing } kind = Kind::planted;
  double t0 = 0.0, t1 = 0.0;
  double x0 = 0.0, x1 = 0.0;  // ankle x (planted: x0)
  double z0 = 0.0, z1 = 0.0;  // sole heights: swing from z0 to z1; planted: landing height z0
  double settle_s = 0.0;      // planted: time to go from z0 to the stance depth
  double roll_from_s = 0.0;   // planted before a toe-rolled liftoff: the roll starts (else 0)
  double roll_rad = 0.0;      // planted: the roll reached at t1; swing: the roll at liftoff
};

struct FootTarget {
  double x = 0.0, z = 0.0;  // ankle x and sole height of the foot flat; rolled, where its toe
                            // would be flat is where it is
  double roll_rad = 0.0;    // heel up about the toe (toe_roll_rad)
  bool planted = true;
};

// Where the ankle is for a foot target: above the sole flat, or, rolled, turned about the toe.
// A world angle δ more turns the foot's offsets by rotation_y(δ) (positive: heel up).
Vec2 ankle_target(const LegKinematics& leg, const FootTarget& target) {
  if (target.roll_rad == 0.0) return Vec2(target.x, target.z + leg.sole_depth_m);
  const Vec2 toe(target.x + leg.toe_offset.x(), target.z + leg.sole_depth_m + leg.toe_offset.y());
  return toe - rotation_y(target.roll_rad) * leg.toe_offset;
}

void check_positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0.0)
    throw InputError(fmt::format("gait: {} must be a positive number, got {}", name, v));
}
void check_non_negative(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0)
    throw InputError(fmt::format("gait: {} must be zero or positive, got {}", name, v));
}
void check_finite(double v, const char* name) {
  if (!std::isfinite(v)) throw InputError(fmt::format("gait: {} must be finite, got {}", name, v));
}

void validate(const GaitParameters& p, double gravity) {
  check_positive(p.step_length_m, "step_length_m");
  check_positive(p.step_time_s, "step_time_s");
  check_positive(p.clearance_m, "clearance_m");
  if (p.steps < 1) throw InputError(fmt::format("gait: steps must be at least 1, got {}", p.steps));
  if (p.steps > 100000) throw InputError(fmt::format("gait: steps = {} is too many", p.steps));
  check_non_negative(p.drop_height_m, "drop_height_m");
  check_positive(p.stand_time_s, "stand_time_s");
  const double fall = gravity > 0 ? std::sqrt(2.0 * p.drop_height_m / gravity) : 0.0;
  if (p.stand_time_s <= fall)
    throw InputError(fmt::format("gait: stand_time_s = {} s is not longer than the {:.3f} s the "
                                 "robot takes to fall drop_height_m = {} m",
                                 p.stand_time_s, fall, p.drop_height_m));
  check_positive(p.shift_time_s, "shift_time_s");
  check_finite(p.first_hip_start_m, "first_hip_start_m");
  check_non_negative(p.double_support_s, "double_support_s");
  if (p.double_support_s >= p.step_time_s)
    throw InputError(fmt::format("gait: double_support_s = {} s must be shorter than "
                                 "step_time_s = {} s (single support needs time)",
                                 p.double_support_s, p.step_time_s));
  check_non_negative(p.hip_lowering_m, "hip_lowering_m");
  check_finite(p.torso_lean_rad, "torso_lean_rad");
  if (std::abs(p.torso_lean_rad) >= 1.0)
    throw InputError(fmt::format("gait: |torso_lean_rad| = {} is not a lean", p.torso_lean_rad));
  check_finite(p.stance_compression_m, "stance_compression_m");
  check_finite(p.landing_height_m, "landing_height_m");
  if (p.landing_height_m >= p.clearance_m)
    throw InputError(fmt::format("gait: landing_height_m = {} m must be below clearance_m = {} m",
                                 p.landing_height_m, p.clearance_m));
  check_finite(p.hip_start_m, "hip_start_m");
  check_finite(p.hip_end_m, "hip_end_m");
  check_positive(p.hip_speed_ratio, "hip_speed_ratio");
  check_non_negative(p.signal_lead_s, "signal_lead_s");
  check_non_negative(p.signal_off_delay_s, "signal_off_delay_s");
  check_non_negative(p.toe_roll_rad, "toe_roll_rad");
  if (p.toe_roll_rad >= 0.8)
    throw InputError(fmt::format("gait: toe_roll_rad = {} rad is beyond a toe roll (< 0.8)",
                                 p.toe_roll_rad));
  const double single = p.step_time_s - p.double_support_s;
  if (p.signal_off_delay_s + p.signal_lead_s >= single)
    throw InputError(fmt::format("gait: signal_off_delay_s + signal_lead_s = {} s must be shorter "
                                 "than single support ({} s): the swing foot's signal would "
                                 "never be off",
                                 p.signal_off_delay_s + p.signal_lead_s, single));
  check_positive(p.stop_time_s, "stop_time_s");
  check_non_negative(p.settle_time_s, "settle_time_s");
  check_positive(p.keyframe_interval_s, "keyframe_interval_s");
  check_positive(p.min_knee_rad, "min_knee_rad");
  if (p.min_knee_rad >= 1.5)
    throw InputError(fmt::format("gait: min_knee_rad = {} is too bent", p.min_knee_rad));
  if (p.first_swing_foot != 0 && p.first_swing_foot != 1)
    throw InputError(fmt::format("gait: first_swing_foot must be 0 or 1, got {}",
                                 p.first_swing_foot));
}

// Times on the keyframes' 0.1 ms grid, so the CSV (4 decimals) holds them exactly.
double on_grid(double time_s) { return std::round(time_s * 1e4) * 1e-4; }

// The model's biped as the gait needs it: its feet, base coordinates, legs and the leg solver.
struct BipedKinematics {
  BipedKinematics(const Model& m, double min_knee_rad)
      : model(m),
        layout(make_contact_layout(m)),
        base(biped_of(m, layout)),
        legs(legs_of(base, layout)),
        solver(m, base, legs, min_knee_rad) {}
  BipedKinematics(const BipedKinematics&) = delete;  // the solver refers to `legs`
  BipedKinematics& operator=(const BipedKinematics&) = delete;

  // find_biped, its errors said as the gait's.
  static BipedLayout biped_of(const Model& m, const ContactLayout& layout) {
    try {
      return find_biped(m, layout);
    } catch (const InputError& e) {
      throw InputError(std::string("gait: ") + e.what());
    }
  }

  const Model& model;
  ContactLayout layout;
  BipedLayout base;
  std::vector<LegKinematics> legs;  // by foot index
  LegSolver solver;
};

// The walk planned in time: the phases, the steps, each foot's phases and the hip's path.
struct WalkPlan {
  double x_start_m = 0.0;  // the base starts above x = 0
  double z_stand_m = 0.0;  // hip height standing on zero angles
  double z_walk_m = 0.0;   // hip height walking, before the reach cap
  double t_stand_s = 0.0;  // the end of the stand (the paper's B), the shift starts
  double t_walk_s = 0.0;   // the end of the shift, the first liftoff
  double t_end_s = 0.0;    // the end of the stop, the end of the trajectory
  std::vector<GaitStep> steps;
  std::vector<std::vector<FootPhase>> feet;  // by foot index, in time order
  HermitePath hip;                           // hip x over time
};

// The steps, alternating from first_swing_foot, each foot's phases (planted, swing, planted at
// its new place) and the hip's knots over the stance ankle, from the first liftoff to the stop.
void plan_steps(const BipedKinematics& biped, const GaitParameters& p, WalkPlan& plan) {
  const double single = p.step_time_s - p.double_support_s;
  const double S = p.step_length_m;
  const int first = p.first_swing_foot, second = 1 - first;
  plan.feet.assign(2, {});
  std::vector<double> foot_x = {biped.legs[0].ankle0_x_m + plan.x_start_m,
                                biped.legs[1].ankle0_x_m + plan.x_start_m};
  for (int f = 0; f < 2; ++f) {
    FootPhase planted;
    planted.t0 = -1e300;
    planted.x0 = foot_x[f];
    planted.z0 = 0.0;
    plan.feet[f].push_back(planted);
  }
  const double v_walk = p.hip_speed_ratio * S / p.step_time_s;
  plan.hip.knots.push_back({plan.t_stand_s, plan.x_start_m, 0.0});
  double t = plan.t_walk_s;
  for (int i = 0; i < p.steps; ++i) {
    GaitStep step;
    step.swing_foot = i % 2 == 0 ? first : second;
    step.stance_foot = 1 - step.swing_foot;
    step.liftoff_s = on_grid(t);
    step.touchdown_s = on_grid(t + single);
    step.stance_x_m = foot_x[step.stance_foot];
    step.from_x_m = foot_x[step.swing_foot];
    step.to_x_m = step.stance_x_m + S;
    const bool last = i + 1 == p.steps;
    step.end_s = on_grid(last ? step.touchdown_s + p.stop_time_s : t + p.step_time_s);
    // Hip over the stance ankle: from hip_start (first step: first_hip_start) to hip_end.
    const double a = i == 0 ? p.first_hip_start_m : p.hip_start_m;
    plan.hip.knots.push_back({step.liftoff_s, step.stance_x_m + a, v_walk});
    plan.hip.knots.push_back({step.touchdown_s, step.stance_x_m + p.hip_end_m, v_walk});
    FootPhase swing;
    swing.kind = FootPhase::Kind::swing;
    swing.t0 = step.liftoff_s;
    swing.t1 = step.touchdown_s;
    swing.x0 = step.from_x_m;
    swing.x1 = step.to_x_m;
    swing.z0 = -p.stance_compression_m;
    FootPhase& trailing = plan.feet[step.swing_foot].back();
    if (p.toe_roll_rad > 0.0 && trailing.t0 > -1e299) {
      // The push-off: from a quarter of single support before the other foot lands to this
      // liftoff the trailing foot rolls onto its toe, at the end unloaded to the ground's level.
      trailing.t1 = step.liftoff_s;
      trailing.roll_from_s = step.liftoff_s - p.double_support_s - 0.25 * single;
      trailing.roll_rad = p.toe_roll_rad;
      swing.roll_rad = p.toe_roll_rad;
      swing.z0 = 0.0;
    }
    swing.z1 = p.landing_height_m;
    plan.feet[step.swing_foot].push_back(swing);
    FootPhase land;
    land.t0 = step.touchdown_s;
    land.x0 = step.to_x_m;
    land.z0 = p.landing_height_m;
    land.settle_s = std::max(last ? p.stop_time_s * 0.5 : p.double_support_s,
                             p.keyframe_interval_s);
    plan.feet[step.swing_foot].push_back(land);
    foot_x[step.swing_foot] = step.to_x_m;
    plan.steps.push_back(step);
    t += p.step_time_s;
  }
  plan.t_end_s = plan.steps.back().end_s;
  // The stop: the hip comes to rest between the feet.
  plan.hip.knots.push_back({plan.t_end_s, 0.5 * (foot_x[0] + foot_x[1]), 0.0});
  plan.hip.limit_velocities();
}

// The whole plan in time: the stand, the shift, the steps (plan_steps) and the stop.
WalkPlan plan_walk(const BipedKinematics& biped, const GaitParameters& p) {
  WalkPlan plan;
  plan.z_stand_m = biped.solver.standing_height_m();
  plan.z_walk_m = plan.z_stand_m - p.hip_lowering_m;
  plan.t_stand_s = on_grid(p.stand_time_s);
  plan.t_walk_s = on_grid(plan.t_stand_s + p.shift_time_s);
  plan_steps(biped, p, plan);
  return plan;
}

// How far the walking posture has come in over the shift, 0 to 1: smoothstep squared. A leg's
// length then changes like s^4 from the straight stand, so its knee angle (~ the square root of
// the shortening) starts with zero rate and the servo's Kd term sees no jump in the desired rate.
double ramp_in(const WalkPlan& plan, const GaitParameters& p, double time_s) {
  const double s = smoothstep((time_s - plan.t_stand_s) / p.shift_time_s);
  return s * s;
}

// Where foot `f` should be at `time_s`: planted (sinking from its landing height to the stance
// depth over the phase's settle time) or swinging (a cosine in x; in height a smoothstep from
// lift to landing plus a bump that peaks at clearance_m at mid-swing).
FootTarget foot_target(const WalkPlan& plan, const GaitParameters& p, int f, double time_s) {
  const FootPhase* ph = &plan.feet[f].front();
  for (const auto& candidate : plan.feet[f])
    if (candidate.t0 <= time_s) ph = &candidate;
  FootTarget target;
  const double stance_depth = -p.stance_compression_m * ramp_in(plan, p, time_s);
  if (ph->kind == FootPhase::Kind::planted) {
    target.x = ph->x0;
    if (ph->t0 < -1e299) {
      target.z = stance_depth;
    } else {
      const double s = std::clamp((time_s - ph->t0) / ph->settle_s, 0.0, 1.0);
      target.z = ph->z0 + (stance_depth - ph->z0) * s;
    }
    if (ph->roll_rad > 0.0 && time_s > ph->roll_from_s) {
      const double u = smoothstep((time_s - ph->roll_from_s) / (ph->t1 - ph->roll_from_s));
      // Unloaded over the roll's last 30 %: earlier, the hip is still behind the front foot's
      // heel and the robot tips back over it.
      target.z *= 1.0 - std::clamp((u - 0.7) / 0.3, 0.0, 1.0);
      target.roll_rad = ph->roll_rad * u;
    }
    target.planted = true;
  } else {
    const double s = std::clamp((time_s - ph->t0) / (ph->t1 - ph->t0), 0.0, 1.0);
    target.x = ph->x0 + (ph->x1 - ph->x0) * 0.5 * (1.0 - std::cos(M_PI * s));
    // Leaves and arrives with zero vertical rate (no Kd kick at liftoff), peak at mid-swing.
    target.z = ph->z0 + (ph->z1 - ph->z0) * smoothstep(s) +
               (p.clearance_m - 0.5 * (ph->z0 + ph->z1)) * 16.0 * s * s * (1.0 - s) * (1.0 - s);
    if (ph->roll_rad > 0.0) target.roll_rad = ph->roll_rad * (1.0 - smoothstep(2.0 * s));
    target.planted = false;
  }
  return target;
}

// The base's pitch: the lean comes in over the shift and goes out over the stop.
double torso_pitch(const WalkPlan& plan, const GaitParameters& p, double time_s) {
  const double in = smoothstep((time_s - plan.t_stand_s) / p.shift_time_s);
  const double out = smoothstep((time_s - plan.steps.back().touchdown_s) / p.stop_time_s);
  return -p.torso_lean_rad * in * (1.0 - out);
}

// The keyframe times: every phase boundary, the spans between filled at keyframe_interval_s
// (the first span, the drop and stand, by its end alone), all on the 0.1 ms grid.
std::vector<double> keyframe_times(const WalkPlan& plan, const GaitParameters& p) {
  std::vector<double> bounds = {0.0, plan.t_stand_s, plan.t_walk_s};
  for (const auto& s : plan.steps) {
    bounds.push_back(s.touchdown_s);
    bounds.push_back(s.end_s);
  }
  for (double& b : bounds) b = on_grid(b);
  std::sort(bounds.begin(), bounds.end());
  bounds.erase(std::unique(bounds.begin(), bounds.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               bounds.end());
  std::vector<double> times = {0.0};
  for (size_t i = 1; i < bounds.size(); ++i) {
    const double a = bounds[i - 1], b = bounds[i];
    const int n =
        i == 1 ? 1
               : std::max(1, static_cast<int>(std::ceil((b - a) / p.keyframe_interval_s - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      const double tk = k == n ? b : on_grid(a + (b - a) * k / n);
      if (tk > times.back() + 0.5e-4) times.push_back(tk);
    }
  }
  return times;
}

// A leg's reach at `time_s`: hip joint to ankle with the knee at min_knee_rad, itself reached
// over the shift so the knees bend smoothly from the straight stand.
double leg_reach(BipedKinematics& biped, const WalkPlan& plan, const GaitParameters& p,
                 const LegKinematics& leg, double time_s) {
  if (time_s - plan.t_stand_s >= p.shift_time_s) return leg.reach_m;
  return biped.solver.reach(leg, p.min_knee_rad * ramp_in(plan, p, time_s));
}

// How far a foot target's ankle is ahead of its leg's hip joint along x, for the base at x, pitch.
double ankle_ahead_of_hip(const LegKinematics& leg, const FootTarget& target, double x,
                          double pitch) {
  return ankle_target(leg, target).x() - (x + (rotation_y(pitch) * leg.hip_offset).x());
}

std::vector<std::string> foot_names(const BipedKinematics& biped) {
  std::vector<std::string> names;
  for (const auto& foot : biped.layout.feet) names.push_back(foot.name);
  return names;
}

// The keyframe after the stand at which a foot's ankle is farthest beyond its leg's reach ahead
// of or behind its hip joint (no hip height reaches it; the earliest within 1 µm), or none.
std::optional<ReachShortfall> worst_shortfall(BipedKinematics& biped, const WalkPlan& plan,
                                              const GaitParameters& p,
                                              const std::vector<double>& times) {
  std::optional<ReachShortfall> worst;
  for (double time_s : times) {
    if (time_s <= plan.t_stand_s + 1e-12) continue;  // standing straight on zero angles
    const double x = plan.hip(time_s);
    const double pitch = torso_pitch(plan, p, time_s);
    for (int f = 0; f < 2; ++f) {
      const LegKinematics& leg = biped.legs[f];
      const double reach = leg_reach(biped, plan, p, leg, time_s);
      const double ahead = ankle_ahead_of_hip(leg, foot_target(plan, p, f, time_s), x, pitch);
      if (std::abs(ahead) >= reach &&
          (!worst || std::abs(ahead) - reach > std::abs(worst->distance_m) - worst->reach_m + 1e-6))
        worst = ReachShortfall{time_s, "", biped.layout.feet[f].name, leg.hip, ahead, reach};
    }
  }
  if (worst)
    worst->keyframe = keyframe_name(plan.steps, foot_names(biped), plan.t_stand_s, worst->time_s);
  return worst;
}

// The hip height at `time_s` for the base at x and pitch: the walking height ramped in, lowered
// where a leg would be straighter than min_knee_rad (the reach cap, ramped in over the shift,
// leg_reach). The swing foot counts too, so the height stays continuous when a foot lifts off or
// lands; it binds only near the ground. reach_of receives the reach each leg's solve may use.
// A foot beyond its reach along x is left out: worst_shortfall has refused the plan.
double capped_hip_height(BipedKinematics& biped, const WalkPlan& plan, const GaitParameters& p,
                         double time_s, double x, double pitch,
                         const std::array<FootTarget, 2>& target, std::array<double, 2>& reach_of) {
  double z = plan.z_stand_m + (plan.z_walk_m - plan.z_stand_m) * ramp_in(plan, p, time_s);
  for (int f = 0; f < 2; ++f) {
    const LegKinematics& leg = biped.legs[f];
    const double reach = reach_of[f] = leg_reach(biped, plan, p, leg, time_s);
    const double dx = ankle_ahead_of_hip(leg, target[f], x, pitch);
    if (std::abs(dx) >= reach) continue;
    const double off_z = (rotation_y(pitch) * leg.hip_offset).y();
    z = std::min(z, ankle_target(leg, target[f]).y() - off_z + std::sqrt(reach * reach - dx * dx));
  }
  return z;
}

// The full pose q at one keyframe: standing straight until the shift, then the base on the
// hip path at the capped height and each leg solved for its foot's target. `angles` holds each
// leg's last solution, the guess for the next.
VecX keyframe_pose(BipedKinematics& biped, const WalkPlan& plan, const GaitParameters& p,
                   double time_s, std::array<Eigen::Vector3d, 2>& angles) {
  const BipedLayout& base = biped.base;
  VecX q = VecX::Zero(biped.model.nq());
  if (time_s <= plan.t_stand_s + 1e-12) {
    q[base.base_z] = plan.z_stand_m;
    return q;
  }
  const double x = plan.hip(time_s);
  const double pitch = torso_pitch(plan, p, time_s);
  const std::array<FootTarget, 2> target = {foot_target(plan, p, 0, time_s),
                                            foot_target(plan, p, 1, time_s)};
  std::array<double, 2> reach_of{};
  const double z = capped_hip_height(biped, plan, p, time_s, x, pitch, target, reach_of);
  q[base.base_x] = x;
  q[base.base_z] = z;
  q[base.base_pitch] = pitch;
  for (int f = 0; f < 2; ++f) {
    const LegKinematics& leg = biped.legs[f];
    const Vec2 ankle = ankle_target(leg, target[f]);
    if (!biped.solver.solve(leg, x, z, pitch, ankle, target[f].roll_rad, reach_of[f], angles[f]))
      throw InputError(
          SourceLocation{fmt::format("step_length_m {}", p.step_length_m)},
          fmt::format("at {} the leg of {} ({}) finds no angles that put its ankle at ({:.4f}, "
                      "{:.4f}) m, {:.4f} m from its hip joint (its reach: {:.4f} m)",
                      keyframe_name(plan.steps, foot_names(biped), plan.t_stand_s, time_s),
                      biped.layout.feet[f].name, leg.hip, ankle.x(), ankle.y(),
                      (ankle - biped.solver.hip_joint(leg, x, z, pitch)).norm(), reach_of[f]));
    q[leg.hip_q] = angles[f][0];
    q[leg.knee_q] = angles[f][1];
    q[leg.ankle_q] = angles[f][2];
  }
  return q;
}

// The pose at every keyframe, the legs' solutions carried from one to the next.
std::vector<VecX> solve_keyframes(BipedKinematics& biped, const WalkPlan& plan,
                                  const GaitParameters& p, const std::vector<double>& times) {
  std::array<Eigen::Vector3d, 2> angles;
  for (int f = 0; f < 2; ++f) {
    const double k = std::max(p.min_knee_rad, 0.3);
    angles[f] = Eigen::Vector3d(-0.5 * k, k, -0.5 * k);
  }
  std::vector<VecX> planned;
  for (double time_s : times) planned.push_back(keyframe_pose(biped, plan, p, time_s, angles));
  return planned;
}

// The contact-signal events of the steps: the swing foot's off signal_off_delay_s after its
// liftoff, on again signal_lead_s before its touchdown; sorted by time.
std::vector<ContactSignalEvent> step_signal_events(const std::vector<GaitStep>& steps,
                                                   const GaitParameters& p) {
  std::vector<ContactSignalEvent> events;
  for (const auto& s : steps) {
    events.push_back({on_grid(s.liftoff_s + p.signal_off_delay_s), s.swing_foot, false});
    events.push_back({on_grid(s.touchdown_s - p.signal_lead_s), s.swing_foot, true});
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  return events;
}

// Each leg's coordinates in q and its columns among the trajectory's joints.
std::vector<Gait::Leg> gait_legs(const std::vector<LegKinematics>& legs,
                                 const std::vector<std::string>& joints) {
  auto column_of = [&](const std::string& name) {
    return static_cast<int>(std::find(joints.begin(), joints.end(), name) - joints.begin());
  };
  std::vector<Gait::Leg> out;
  for (const auto& leg : legs) {
    Gait::Leg l;
    l.foot = leg.foot;
    l.hip = leg.hip_q;
    l.knee = leg.knee_q;
    l.ankle = leg.ankle_q;
    l.hip_column = column_of(leg.hip);
    l.knee_column = column_of(leg.knee);
    l.ankle_column = column_of(leg.ankle);
    out.push_back(l);
  }
  return out;
}

// The Gait of a plan and its solved keyframes: the actuated joints' rows as the trajectory, the
// drop pose, the steps and their signal events.
Gait assemble_gait(const BipedKinematics& biped, const WalkPlan& plan, const GaitParameters& p,
                   const std::vector<double>& times, std::vector<VecX> planned) {
  const Model& model = biped.model;
  const std::vector<std::string>& joints = model.actuated_joint_names();
  const std::vector<int>& coords = model.actuated_coordinates();
  std::vector<std::vector<double>> rows;
  for (const VecX& q : planned) {
    std::vector<double> row(joints.size());
    for (size_t j = 0; j < joints.size(); ++j) row[j] = q[coords[j]];
    rows.push_back(row);
  }
  std::vector<std::vector<double>> columns(joints.size(), std::vector<double>(times.size()));
  for (size_t k = 0; k < times.size(); ++k)
    for (size_t j = 0; j < joints.size(); ++j) columns[j][k] = rows[k][j];

  Gait gait(Trajectory::from_columns(joints, times, columns, Interpolation::linear));
  gait.parameters = p;
  gait.joints = joints;
  gait.time_s = times;
  gait.rows = std::move(rows);
  gait.planned_q = std::move(planned);
  gait.initial_q = VecX::Zero(model.nq());
  gait.initial_q[biped.base.base_x] = plan.x_start_m;
  gait.initial_q[biped.base.base_z] = plan.z_stand_m + p.drop_height_m;
  gait.steps = plan.steps;
  gait.stand_end_s = plan.t_stand_s;
  gait.walk_start_s = plan.steps.front().liftoff_s;
  gait.walk_end_s = plan.t_end_s;
  gait.duration_s = plan.t_end_s + p.settle_time_s;
  gait.base_x = biped.base.base_x;
  gait.base_z = biped.base.base_z;
  gait.base_pitch = biped.base.base_pitch;
  gait.foot_names = foot_names(biped);
  gait.events = step_signal_events(plan.steps, p);
  gait.legs = gait_legs(biped.legs, joints);
  return gait;
}

}  // namespace

// -----------------------------------------------------------------------------------------------

Gait plan_gait(const Model& model, const GaitParameters& p) {
  validate(p, model.gravity_mps2());
  BipedKinematics biped(model, p.min_knee_rad);
  const WalkPlan plan = plan_walk(biped, p);
  const std::vector<double> times = keyframe_times(plan, p);
  if (const auto shortfall = worst_shortfall(biped, plan, p, times))
    refuse_reach(model, p, *shortfall);
  std::vector<VecX> planned = solve_keyframes(biped, plan, p, times);
  return assemble_gait(biped, plan, p, times, std::move(planned));
}

std::optional<ReachShortfall> reach_shortfall(const Model& model, const GaitParameters& p) {
  BipedKinematics biped(model, p.min_knee_rad);
  const WalkPlan plan = plan_walk(biped, p);
  return worst_shortfall(biped, plan, p, keyframe_times(plan, p));
}

Gait make_gait(const Model& model, const GaitParameters& p) {
  Gait gait = plan_gait(model, p);
  refuse_infeasible(model, gait);
  return gait;
}

}  // namespace bipedsim
