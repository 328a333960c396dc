#include "analysis/gait.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <fstream>
#include <sstream>

#include <Eigen/LU>
#include <fmt/format.h>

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

  /// Solves the leg's three angles so its ankle is at `ankle` and its foot at the flat angle,
  /// for the base at (x, z, pitch). `angles` holds the guess and receives the solution. A target
  /// farther than max_reach_m is pulled toward the hip to it. Throws InputError if it fails.
  void solve(const LegKinematics& leg, double x, double z, double pitch, Vec2 ankle,
             double max_reach_m, Eigen::Vector3d& angles) {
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
      double angle = link_angle(data_, leg.ankle_q) - leg.foot_angle_rad;
      angle = std::remainder(angle, 2.0 * M_PI);
      return Eigen::Vector3d(at.x() - ankle.x(), at.y() - ankle.y(), angle);
    };
    Eigen::Vector3d a = angles;
    for (int iter = 0; iter < 60; ++iter) {
      const Eigen::Vector3d r = residual(a);
      if (r.norm() < 1e-12) {
        angles = a;
        return;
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
      return;
    }
    throw InputError(fmt::format("gait: inverse kinematics of the leg '{}' failed at ankle "
                                 "({:.4f}, {:.4f}) m, hip ({:.4f}, {:.4f}) m",
                                 leg.hip, ankle.x(), ankle.y(), x, z));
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
};

struct FootTarget {
  double x = 0.0, z = 0.0;  // ankle x, sole height
  bool planted = true;
};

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

}  // namespace

// -----------------------------------------------------------------------------------------------

Gait make_gait(const Model& model, const GaitParameters& p) {
  validate(p, model.gravity_mps2());
  const ContactLayout layout = make_contact_layout(model);
  BipedLayout base;
  try {
    base = find_biped(model, layout);
  } catch (const InputError& e) {
    throw InputError(std::string("gait: ") + e.what());
  }
  std::vector<LegKinematics> legs = legs_of(base, layout);
  LegSolver solver(model, base, legs, p.min_knee_rad);
  const double z_stand = solver.standing_height_m();
  const double z_walk = z_stand - p.hip_lowering_m;
  const double single = p.step_time_s - p.double_support_s;
  const double S = p.step_length_m;

  // Phase times.
  const double t_stand = std::round(p.stand_time_s * 1e4) * 1e-4;
  const double t_walk = std::round((t_stand + p.shift_time_s) * 1e4) * 1e-4;
  const int first = p.first_swing_foot, second = 1 - first;
  const double x_start = 0.0;  // the base starts above x = 0

  // Feet: phases and steps.
  std::vector<std::vector<FootPhase>> feet(2);
  std::vector<double> foot_x = {legs[0].ankle0_x_m + x_start, legs[1].ankle0_x_m + x_start};
  for (int f = 0; f < 2; ++f) {
    FootPhase planted;
    planted.t0 = -1e300;
    planted.x0 = foot_x[f];
    planted.z0 = 0.0;
    feet[f].push_back(planted);
  }
  std::vector<GaitStep> steps;
  HermitePath hip;
  const double v_walk = p.hip_speed_ratio * S / p.step_time_s;
  hip.knots.push_back({t_stand, x_start, 0.0});
  double t = t_walk;
  for (int i = 0; i < p.steps; ++i) {
    GaitStep step;
    step.swing_foot = i % 2 == 0 ? first : second;
    step.stance_foot = 1 - step.swing_foot;
    // Times on a 0.1 ms grid, like the keyframes (the CSV holds them exactly).
    auto grid = [](double time) { return std::round(time * 1e4) * 1e-4; };
    step.liftoff_s = grid(t);
    step.touchdown_s = grid(t + single);
    step.stance_x_m = foot_x[step.stance_foot];
    step.from_x_m = foot_x[step.swing_foot];
    step.to_x_m = step.stance_x_m + S;
    const bool last = i + 1 == p.steps;
    step.end_s = grid(last ? step.touchdown_s + p.stop_time_s : t + p.step_time_s);
    // Hip over the stance ankle: from hip_start (first step: first_hip_start) to hip_end.
    const double a = i == 0 ? p.first_hip_start_m : p.hip_start_m;
    hip.knots.push_back({step.liftoff_s, step.stance_x_m + a, v_walk});
    hip.knots.push_back({step.touchdown_s, step.stance_x_m + p.hip_end_m, v_walk});
    // Swing, then planted at the new place.
    FootPhase swing;
    swing.kind = FootPhase::Kind::swing;
    swing.t0 = step.liftoff_s;
    swing.t1 = step.touchdown_s;
    swing.x0 = step.from_x_m;
    swing.x1 = step.to_x_m;
    swing.z0 = -p.stance_compression_m;
    swing.z1 = p.landing_height_m;
    feet[step.swing_foot].push_back(swing);
    FootPhase land;
    land.t0 = step.touchdown_s;
    land.x0 = step.to_x_m;
    land.z0 = p.landing_height_m;
    land.settle_s = std::max(last ? p.stop_time_s * 0.5 : p.double_support_s,
                             p.keyframe_interval_s);
    feet[step.swing_foot].push_back(land);
    foot_x[step.swing_foot] = step.to_x_m;
    steps.push_back(step);
    t += p.step_time_s;
  }
  const double t_end = steps.back().end_s;
  hip.knots.push_back({t_end, 0.5 * (foot_x[0] + foot_x[1]), 0.0});
  hip.limit_velocities();

  // Heights ramp in as smoothstep squared: a leg's length changes like s^4 from the straight
  // stand, so its knee angle (~ the square root of the shortening) starts with zero rate and
  // the servo's Kd term sees no jump in the desired rate.
  auto ramp_in = [&](double time) {
    const double s = smoothstep((time - t_stand) / p.shift_time_s);
    return s * s;
  };
  auto foot_target = [&](int f, double time) {
    const FootPhase* ph = &feet[f].front();
    for (const auto& candidate : feet[f])
      if (candidate.t0 <= time) ph = &candidate;
    FootTarget target;
    const double stance_depth = -p.stance_compression_m * ramp_in(time);
    if (ph->kind == FootPhase::Kind::planted) {
      target.x = ph->x0;
      if (ph->t0 < -1e299) {
        target.z = stance_depth;
      } else {
        const double s = std::clamp((time - ph->t0) / ph->settle_s, 0.0, 1.0);
        target.z = ph->z0 + (stance_depth - ph->z0) * s;
      }
      target.planted = true;
    } else {
      const double s = std::clamp((time - ph->t0) / (ph->t1 - ph->t0), 0.0, 1.0);
      target.x = ph->x0 + (ph->x1 - ph->x0) * 0.5 * (1.0 - std::cos(M_PI * s));
      // Leaves and arrives with zero vertical rate (no Kd kick at liftoff), peak at mid-swing.
      target.z = ph->z0 + (ph->z1 - ph->z0) * smoothstep(s) +
                 (p.clearance_m - 0.5 * (ph->z0 + ph->z1)) * 16.0 * s * s * (1.0 - s) * (1.0 - s);
      target.planted = false;
    }
    return target;
  };

  auto pitch_at = [&](double time) {
    const double in = smoothstep((time - t_stand) / p.shift_time_s);
    const double out = smoothstep((time - steps.back().touchdown_s) / p.stop_time_s);
    return -p.torso_lean_rad * in * (1.0 - out);
  };

  // Keyframe times: phase boundaries, filled at keyframe_interval_s.
  std::vector<double> bounds = {0.0, t_stand, t_walk};
  for (const auto& s : steps) {
    bounds.push_back(s.touchdown_s);
    bounds.push_back(s.end_s);
  }
  for (double& b : bounds) b = std::round(b * 1e4) * 1e-4;
  std::sort(bounds.begin(), bounds.end());
  bounds.erase(std::unique(bounds.begin(), bounds.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               bounds.end());
  std::vector<double> times = {0.0};
  for (size_t i = 1; i < bounds.size(); ++i) {
    const double a = bounds[i - 1], b = bounds[i];
    const int n = i == 1 ? 1 : std::max(1, static_cast<int>(std::ceil((b - a) /
                                                                      p.keyframe_interval_s - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      // Knot times on a 0.1 ms grid, so the CSV (4 decimals) holds them exactly.
      const double tk = k == n ? b : std::round((a + (b - a) * k / n) * 1e4) * 1e-4;
      if (tk > times.back() + 0.5e-4) times.push_back(tk);
    }
  }

  // Solve every keyframe.
  const std::vector<std::string>& joints = model.actuated_joint_names();
  const std::vector<int>& coords = model.actuated_coordinates();
  std::vector<std::vector<double>> rows;
  std::vector<VecX> planned;
  std::vector<Eigen::Vector3d> angles(2);
  for (int f = 0; f < 2; ++f) {
    const double k = std::max(p.min_knee_rad, 0.3);
    angles[f] = Eigen::Vector3d(-0.5 * k, k, -0.5 * k);
  }
  for (double time : times) {
    VecX q = VecX::Zero(model.nq());
    if (time <= t_stand + 1e-12) {
      q[base.base_z] = z_stand;
    } else {
      const double x = hip(time);
      const double pitch = pitch_at(time);
      double z = z_stand + (z_walk - z_stand) * ramp_in(time);
      FootTarget target[2] = {foot_target(0, time), foot_target(1, time)};
      double reach_of[2] = {legs[0].reach_m, legs[1].reach_m};
      // The reach cap: no leg straighter than min_knee_rad (reached over the shift, so the
      // knees bend smoothly from the straight stand). The swing foot counts too, so the hip
      // height stays continuous when a foot lifts off or lands; it binds only near the ground.
      const double reach_scale = std::min(1.0, (time - t_stand) / p.shift_time_s);
      for (int f = 0; f < 2; ++f) {
        const LegKinematics& leg = legs[f];
        const double reach =
            reach_scale < 1.0 ? solver.reach(leg, p.min_knee_rad * ramp_in(time))
                              : leg.reach_m;
        const Vec2 off = rotation_y(pitch) * leg.hip_offset;
        const double dx = x + off.x() - target[f].x;
        if (!target[f].planted && std::abs(dx) >= reach) continue;  // the IK pulls it in
        if (std::abs(dx) >= reach)
          throw InputError(fmt::format(
              "gait: at t = {:.3f} s the {} foot is {:.3f} m from the hip, beyond the leg's "
              "reach {:.3f} m (step_length_m or hip offsets too large)",
              time, layout.feet[f].name, std::abs(dx), reach));
        reach_of[f] = reach;
        const double za = target[f].z + leg.sole_depth_m;
        z = std::min(z, za - off.y() + std::sqrt(reach * reach - dx * dx));
      }
      q[base.base_x] = x;
      q[base.base_z] = z;
      q[base.base_pitch] = pitch;
      for (int f = 0; f < 2; ++f) {
        const LegKinematics& leg = legs[f];
        const Vec2 ankle(target[f].x, target[f].z + leg.sole_depth_m);
        solver.solve(leg, x, z, pitch, ankle, reach_of[f], angles[f]);
        q[leg.hip_q] = angles[f][0];
        q[leg.knee_q] = angles[f][1];
        q[leg.ankle_q] = angles[f][2];
      }
    }
    std::vector<double> row(joints.size());
    for (size_t j = 0; j < joints.size(); ++j) row[j] = q[coords[j]];
    rows.push_back(row);
    planned.push_back(q);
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
  gait.initial_q[base.base_x] = x_start;
  gait.initial_q[base.base_z] = z_stand + p.drop_height_m;
  gait.steps = steps;
  gait.walk_start_s = steps.front().liftoff_s;
  gait.walk_end_s = t_end;
  gait.duration_s = t_end + p.settle_time_s;
  gait.base_x = base.base_x;
  gait.base_z = base.base_z;
  gait.base_pitch = base.base_pitch;
  for (const auto& foot : layout.feet) gait.foot_names.push_back(foot.name);
  for (const auto& s : steps) {
    auto grid = [](double time) { return std::round(time * 1e4) * 1e-4; };
    gait.events.push_back({grid(s.liftoff_s + p.signal_off_delay_s), s.swing_foot, false});
    gait.events.push_back({grid(s.touchdown_s - p.signal_lead_s), s.swing_foot, true});
  }
  std::stable_sort(gait.events.begin(), gait.events.end(),
                   [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  auto column_of = [&](const std::string& name) {
    return static_cast<int>(std::find(joints.begin(), joints.end(), name) - joints.begin());
  };
  for (const auto& leg : legs) {
    Gait::Leg l;
    l.foot = leg.foot;
    l.hip = leg.hip_q;
    l.knee = leg.knee_q;
    l.ankle = leg.ankle_q;
    l.hip_column = column_of(leg.hip);
    l.knee_column = column_of(leg.knee);
    l.ankle_column = column_of(leg.ankle);
    gait.legs.push_back(l);
  }
  return gait;
}

// -----------------------------------------------------------------------------------------------

namespace {
using P = GaitParameters;
// The order and the line breaks of the CSV's parameter block (paper_walk.csv has these bytes).
constexpr std::array kGaitParameterFields{
    GaitParameterField{"step_length_m", &P::step_length_m},
    GaitParameterField{"step_time_s", &P::step_time_s},
    GaitParameterField{"clearance_m", &P::clearance_m},
    GaitParameterField{"steps", nullptr, &P::steps},
    GaitParameterField{"stand_time_s", &P::stand_time_s},
    GaitParameterField{"drop_height_m", &P::drop_height_m, nullptr, true},
    GaitParameterField{"shift_time_s", &P::shift_time_s},
    GaitParameterField{"first_hip_start_m", &P::first_hip_start_m},
    GaitParameterField{"double_support_s", &P::double_support_s},
    GaitParameterField{"hip_lowering_m", &P::hip_lowering_m, nullptr, true},
    GaitParameterField{"torso_lean_rad", &P::torso_lean_rad},
    GaitParameterField{"stance_compression_m", &P::stance_compression_m},
    GaitParameterField{"landing_height_m", &P::landing_height_m},
    GaitParameterField{"hip_start_m", &P::hip_start_m, nullptr, true},
    GaitParameterField{"hip_end_m", &P::hip_end_m},
    GaitParameterField{"hip_speed_ratio", &P::hip_speed_ratio},
    GaitParameterField{"signal_lead_s", &P::signal_lead_s},
    GaitParameterField{"signal_off_delay_s", &P::signal_off_delay_s},
    GaitParameterField{"stop_time_s", &P::stop_time_s, nullptr, true},
    GaitParameterField{"settle_time_s", &P::settle_time_s},
    GaitParameterField{"keyframe_interval_s", &P::keyframe_interval_s},
    GaitParameterField{"min_knee_rad", &P::min_knee_rad},
};
}  // namespace

std::span<const GaitParameterField> gait_parameter_fields() { return kGaitParameterFields; }

const GaitParameterField* find_gait_parameter(std::string_view name) {
  for (const GaitParameterField& field : kGaitParameterFields)
    if (name == field.name) return &field;
  return nullptr;
}

std::string gait_parameter_names() {
  std::string names;
  for (const GaitParameterField& field : kGaitParameterFields)
    names += (names.empty() ? "" : ", ") + std::string(field.name);
  return names;
}

double gait_parameter(const GaitParameters& p, const GaitParameterField& field) {
  return field.whole ? static_cast<double>(p.*field.whole) : p.*field.real;
}

void set_gait_parameter(GaitParameters& p, const GaitParameterField& field, double value) {
  if (!field.whole) {
    p.*field.real = value;
    return;
  }
  // make_gait checks the range; out of int's range is already too many (or too few) steps.
  const double rounded = std::round(value);
  p.*field.whole = std::isfinite(rounded) && std::abs(rounded) < 1e9 ? static_cast<int>(rounded)
                                                                     : -1;
}

std::optional<GaitParameters> read_gait_parameters(const std::filesystem::path& trajectory_csv) {
  std::ifstream in(trajectory_csv);
  if (!in)
    throw InputError(fmt::format("cannot read the trajectory file '{}'", trajectory_csv.string()));
  const std::string where = trajectory_csv.string();
  // The block: "# parameters: name value ..." and the comment lines after it that go on with
  // "#   name value ...", up to the first line that does not.
  std::string line, words;
  bool in_block = false;
  while (std::getline(in, line)) {
    const std::string head = "# parameters:";
    if (!in_block && line.rfind(head, 0) == 0) {
      in_block = true;
      words = line.substr(head.size());
    } else if (in_block && line.rfind("#   ", 0) == 0 && line.size() > 4 && line[4] != ' ') {
      words.append(" ").append(line, 1);  // (not " " + ...: GCC 12 warns -Wrestrict)
    } else if (in_block || line.empty() || line[0] != '#') {
      break;  // the block ended, or the comments did without one
    }
  }
  if (!in_block) return std::nullopt;
  GaitParameters p;
  std::vector<bool> seen(kGaitParameterFields.size(), false);
  std::istringstream tokens(words);
  std::string name, value;
  while (tokens >> name) {
    const GaitParameterField* field = find_gait_parameter(name);
    if (!field)
      throw InputError(fmt::format("{}: '# parameters:' names '{}', expected one of {}", where,
                                   name, gait_parameter_names()));
    if (!(tokens >> value))
      throw InputError(fmt::format("{}: '# parameters:' gives no value for {}", where, name));
    std::size_t used = 0;
    double number = 0.0;
    try {
      number = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || !std::isfinite(number))
      throw InputError(fmt::format("{}: '# parameters:' gives {} = '{}', expected a number",
                                   where, name, value));
    set_gait_parameter(p, *field, number);
    seen[static_cast<std::size_t>(field - kGaitParameterFields.data())] = true;
  }
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      throw InputError(fmt::format("{}: '# parameters:' has no {} (bipedsim gait writes them all)",
                                   where, kGaitParameterFields[i].name));
  return p;
}

std::string trajectory_csv(const Gait& gait) {
  const GaitParameters& p = gait.parameters;
  std::ostringstream os;
  os << "# The paper's walk (its figure 5, A-H), made by bipedsim's gait generator (make_gait,\n"
        "# src/analysis/gait.hpp). Piecewise-linear joint keyframes, tracked open loop by the\n"
        "# paper's PID servos; see docs/walking.md.\n";
  os << "# parameters:";
  for (const GaitParameterField& field : gait_parameter_fields())
    os << (field.starts_line ? "\n#  " : "") << " " << field.name << " "
       << (field.whole ? fmt::format("{}", p.*field.whole) : fmt::format("{}", p.*field.real));
  os << "\n";
  os << "# The scenario that runs it:\n";
  os << fmt::format("#   initial q: z_hip = {} m (drop {} m), everything else 0\n",
                    gait.initial_q[gait.base_z], p.drop_height_m);
  os << fmt::format("#   duration_s: {}\n", gait.duration_s);
  os << "#   contact-signal events (time_s, foot, on):\n";
  for (const auto& e : gait.events)
    os << fmt::format("#     {:.4f}, {}, {}\n", e.time_s, gait.foot_names.at(e.foot),
                      e.on ? "on" : "off");
  os << "# units: rad\n# interpolation: linear\ntime";
  for (const auto& j : gait.joints) os << "," << j;
  os << "\n";
  for (size_t k = 0; k < gait.time_s.size(); ++k) {
    os << fmt::format("{:.4f}", gait.time_s[k]);
    for (double v : gait.rows[k]) os << fmt::format(",{:.6f}", v);
    os << "\n";
  }
  return os.str();
}

void write_trajectory_csv(const Gait& gait, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(fmt::format("cannot write the trajectory file '{}'", path));
  out << trajectory_csv(gait);
  if (!out) throw InputError(fmt::format("writing the trajectory file '{}' failed", path));
}

std::string gait_scenario_yaml(const Model& model, const Gait& gait, const std::string& name,
                               const std::string& model_file,
                               const std::string& trajectory_file) {
  const GaitParameters& p = gait.parameters;
  const auto& coords = model.coordinate_names();
  std::ostringstream os;
  os << fmt::format(
      "# The paper's walk (its figure 5, A-H), made by `bipedsim gait` (src/analysis/gait.hpp):\n"
      "# A the robot drops {} m, B stands, C the {} foot's contact signal goes off and its leg\n"
      "# swings while the stance ankle tips the robot forward, D it lands (the signal back on\n"
      "# {} s before), E it is the pivot, F-H the same mirrored; {} steps of {} m in {} s each.\n"
      "# Only the paper's control acts: PID servos tracking {} (piecewise linear,\n"
      "# planned offline on the model's kinematics), the PID ground and friction, the signals.\n"
      "#   bipedsim run {}.yaml     (summary.json has the walk: steps, distance, first-step torques)\n",
      p.drop_height_m, gait.foot_names.at(gait.steps.front().swing_foot), p.signal_lead_s,
      p.steps, p.step_length_m, p.step_time_s, trajectory_file, name);
  os << "name: " << name << "\n";
  os << fmt::format("description: The paper's walk, {} steps of {} m every {} s (bipedsim gait).\n",
                    p.steps, p.step_length_m, p.step_time_s);
  os << "model: " << model_file << "\n";
  os << fmt::format("duration_s: {}\n", gait.duration_s);
  os << "# CVODE (BDF) with root finding locates every touchdown and liftoff; it restarts at every\n"
        "# knot of the trajectory, where the desired rates jump.\n"
        "integrator: {type: cvode, rtol: 1.0e-6, atol: 1.0e-9}\n"
        "output: {rate_hz: 1000}\n";
  os << "initial:\n  q:\n";
  for (int i = 0; i < gait.initial_q.size(); ++i)
    if (gait.initial_q[i] != 0.0)
      os << fmt::format("    {}: {:.9g}\n", coords[static_cast<std::size_t>(i)], gait.initial_q[i]);
  os << "trajectory: {file: " << trajectory_file << ", interpolation: linear}\n";
  os << "servos:\n  gains: {kp: 241, kd: 110, ki: 55}   # the paper's (the default, written out)\n";
  os << "ground:\n  mode: paper\n";
  os << "# The contact signals: off at each liftoff (C, F), on again shortly before the planned\n"
        "# touchdown (D, G) so the ground catches the foot where it lands.\n";
  os << "events:\n";
  for (const auto& e : gait.events)
    os << fmt::format("  - {{time_s: {:.4f}, foot: {}, contact: {}}}\n", e.time_s,
                      gait.foot_names.at(e.foot), e.on ? "on" : "off");
  os << "fall: {min_hip_height_m: 0.6, max_pitch_rad: 0.5}\n";
  return os.str();
}

GaitFiles write_gait_files(const Model& model, const Gait& gait,
                           const std::filesystem::path& model_file,
                           const std::filesystem::path& dir, const std::string& name) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(fmt::format("cannot make the folder '{}': {}", dir.string(), ec.message()));
  GaitFiles files;
  files.scenario = dir / (name + ".yaml");
  files.trajectory = dir / (name + ".csv");
  // The scenario names its model relative to its own folder when both sit in one tree (so the
  // tree can move: examples/scenarios -> ../models), else by its absolute path.
  const std::filesystem::path model_abs = std::filesystem::weakly_canonical(model_file);
  const std::filesystem::path dir_abs = std::filesystem::weakly_canonical(dir);
  std::filesystem::path model_ref = model_abs;
  const auto top = [](const std::filesystem::path& p) {
    auto it = p.begin();
    return std::distance(p.begin(), p.end()) > 1 ? *++it : std::filesystem::path();
  };
  if (top(model_abs) == top(dir_abs)) {
    const std::filesystem::path rel = std::filesystem::relative(model_abs, dir_abs, ec);
    if (!ec && !rel.empty()) model_ref = rel;
  }
  write_trajectory_csv(gait, files.trajectory.string());
  const std::string yaml = gait_scenario_yaml(model, gait, name, model_ref.generic_string(),
                                              files.trajectory.filename().string());
  std::ofstream out(files.scenario);
  out << yaml;
  out.close();
  if (!out)
    throw InputError(fmt::format("writing the scenario file '{}' failed", files.scenario.string()));
  return files;
}

}  // namespace bipedsim
