#include "analysis/passive_walker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <fmt/format.h>

#include "dynamics/dynamics.hpp"
#include "core/input_error.hpp"
#include "sim/simulate.hpp"

namespace bipedsim {

namespace {

[[noreturn]] void not_a_walker(const Model& model, const std::string& what) {
  throw InputError(model.spec().where,
                   fmt::format("model '{}' is not a two-legged passive walker: {} (expected a "
                               "planar base joint whose origin is the first foot, one revolute "
                               "hip carrying the second leg, two points: the feet; see "
                               "docs/passive_walking.md)",
                               model.name(), what));
}

// World angle of a vector in this project's convention: 0 along +z, positive toward +x.
double vector_angle(const Vec2& v) { return std::atan2(v.x(), v.y()); }

}  // namespace

WalkerLegs find_walker_legs(const Model& model) {
  const ModelSpec& spec = model.spec();
  if (spec.joints.empty() || spec.joints.front().type != JointType::planar ||
      spec.joints.front().parent != "world")
    not_a_walker(model, "its first joint is not a planar joint from the world");
  if (spec.joints.front().origin_pitch_rad != 0.0)
    not_a_walker(model, "its base joint is turned (origin_pitch_rad must be 0)");
  if (model.nq() != 4)
    not_a_walker(model, fmt::format("it has {} coordinates, a walker has 4 (base x, z, pitch "
                                    "and the hip)",
                                    model.nq()));
  if (spec.points.size() != 2)
    not_a_walker(model, fmt::format("it has {} points, a walker has two: its feet",
                                    spec.points.size()));
  WalkerLegs legs;
  legs.foot_a_point = 0;
  legs.foot_b_point = 1;
  legs.foot_a = model.link_point(0);
  legs.foot_b = model.link_point(1);
  if (legs.foot_a.link != legs.base_pitch)
    not_a_walker(model, "its first point '" + spec.points[0].name + "' is not on the base body");
  if (legs.foot_a.position_m.norm() > 1e-12)
    not_a_walker(model, "its first point '" + spec.points[0].name +
                            "' is not at the base joint's origin (the stance foot is the base)");
  if (legs.foot_b.link != legs.hip)
    not_a_walker(model, "its second point '" + spec.points[1].name +
                            "' is not on the body the hip carries");

  DynamicsData data(model);
  forward_kinematics(model, VecX::Zero(4), VecX(), data);
  const Vec2 hip = data.to_world[legs.hip].origin;
  const Vec2 a = point_position(data, legs.foot_a.link, legs.foot_a.position_m);
  const Vec2 b = point_position(data, legs.foot_b.link, legs.foot_b.position_m);
  const double length_a = (hip - a).norm(), length_b = (hip - b).norm();
  if (!(length_a > 0.0) || std::abs(length_a - length_b) > 1e-9 * length_a)
    not_a_walker(model, fmt::format("its legs differ in length ({} m and {} m)", length_a,
                                    length_b));
  if (!(model.gravity_mps2() > 0.0)) not_a_walker(model, "it has no gravity");
  legs.leg_length_m = length_a;
  legs.offset_a_rad = vector_angle(hip - a);
  legs.offset_b_rad = vector_angle(hip - b);
  legs.time_unit_s = std::sqrt(length_a / model.gravity_mps2());
  return legs;
}

HeelStrike parse_heel_strike(const std::string& text) {
  if (text == "rigid") return HeelStrike::rigid;
  if (text == "compliant") return HeelStrike::compliant;
  throw InputError("unknown heel strike '" + text + "' (expected rigid or compliant)");
}

const char* to_string(HeelStrike h) { return h == HeelStrike::rigid ? "rigid" : "compliant"; }

void section_to_state(const Model& model, const WalkerLegs& legs, double slope_rad,
                      const SectionState& section, VecX& q, VecX& qd) {
  // θ = γ − ψ_stance, φ = ψ_swing − ψ_stance (ψ: foot-to-hip angles), leg A the stance leg.
  const double psi_a = slope_rad - section[0];
  const double psi_b = psi_a + section[2];
  q = VecX::Zero(4);
  qd = VecX::Zero(4);
  q[legs.base_pitch] = psi_a - legs.offset_a_rad;
  q[legs.hip] = psi_b - q[legs.base_pitch] - legs.offset_b_rad;
  qd[legs.base_pitch] = -section[1];
  qd[legs.hip] = section[3];
  // Foot A at the world origin, on the slope (the planar x, z are world translations).
  DynamicsData data(model);
  forward_kinematics(model, q, VecX(), data);
  const Vec2 foot = point_position(data, legs.foot_a.link, legs.foot_a.position_m);
  q[legs.base_x] -= foot.x();
  q[legs.base_z] -= foot.y();
}

SectionState state_to_section_after_strike(const WalkerLegs& legs, double slope_rad,
                                           const VecX& q, const VecX& qd) {
  const double psi_a = q[legs.base_pitch] + legs.offset_a_rad;
  const double psi_b = q[legs.base_pitch] + q[legs.hip] + legs.offset_b_rad;
  const double rate_a = qd[legs.base_pitch], rate_b = qd[legs.base_pitch] + qd[legs.hip];
  // Leg B is the new stance leg, leg A the new swing leg.
  return SectionState(slope_rad - psi_b, -rate_b, psi_a - psi_b, rate_a - rate_b);
}

SectionState state_to_section_stance_a(const WalkerLegs& legs, double slope_rad, const VecX& q,
                                       const VecX& qd) {
  const double psi_a = q[legs.base_pitch] + legs.offset_a_rad;
  const double psi_b = q[legs.base_pitch] + q[legs.hip] + legs.offset_b_rad;
  const double rate_a = qd[legs.base_pitch], rate_b = rate_a + qd[legs.hip];
  return SectionState(slope_rad - psi_a, -rate_a, psi_b - psi_a, rate_b - rate_a);
}

namespace {

// The state of leg A's stance in section coordinates (for samples: θ, θ̇ of the stance leg).
SectionState stance_coordinates(const WalkerLegs& legs, double slope_rad, const SimState& s) {
  return state_to_section_stance_a(legs, slope_rad, s.q, s.qd);
}

// Both stride systems end their stride the same way: at the section they set `done`, after
// which nothing moves (the run loop has no terminal events; the stride's record is taken by the
// event sink at the section itself, which asks the run to stop at its next output sample).

/// Leg A's foot pinned to the slope (the base's x and z held), leg B swinging; the guards are foot
/// B's height above the slope (the heel strike, once armed) and foot B's distance ahead of foot A
/// (arming: past mid-stance, where the swing foot's scuffing is ignored). The rigid heel strike
/// is applied by apply_guard.
class RigidStanceSystem final : public System {
 public:
  static constexpr int kArmed = 0, kDone = 1;

  RigidStanceSystem(const Model& model, const WalkerLegs& legs, const GroundPlane& plane)
      : model_(model), legs_(legs), plane_(plane), data_(model),
        bias_(VecX::Zero(model.nq())) {}

  int nq() const override { return model_.nq(); }
  int nmode() const override { return 2; }
  std::string coordinate_name(int i) const override { return model_.coordinate_names().at(i); }

  void derivatives(double, const SimState& state, VecX& qdd, VecX&) override {
    qdd.setZero();
    if (state.mode[kDone]) return;
    // The pinned foot holds the base's translation: M_rr qdd_r = −h_r over pitch and hip.
    mass_matrix(model_, state.q, mass_, data_);
    bias_forces(model_, state.q, state.qd, bias_, data_);
    const int p = legs_.base_pitch, h = legs_.hip;
    Eigen::Matrix2d m;
    m << mass_(p, p), mass_(p, h), mass_(h, p), mass_(h, h);
    const Eigen::Vector2d a = m.lu().solve(Eigen::Vector2d(-bias_[p], -bias_[h]));
    qdd[p] = a[0];
    qdd[h] = a[1];
  }

  int num_guards() const override { return 2; }
  void guards(const SimState& state, std::span<double> g) override {
    forward_kinematics(model_, state.q, VecX(), data_);
    const Vec2 a = point_position(data_, legs_.foot_a.link, legs_.foot_a.position_m);
    const Vec2 b = point_position(data_, legs_.foot_b.link, legs_.foot_b.position_m);
    g[0] = plane_.height_m(b - a);
    g[1] = plane_.along_m(b - a);
  }
  int guard_direction(int guard, const SimState& state) const override {
    if (state.mode[kDone]) return 0;
    if (guard == 0) return state.mode[kArmed] ? -1 : 0;
    return state.mode[kArmed] ? 0 : +1;
  }
  void apply_guard(int guard, SimState& state) override {
    if (guard == 1) {
      state.mode[kArmed] = 1;
      return;
    }
    forward_kinematics(model_, state.q, state.qd, data_);
    energy_before_J = kinetic_energy(model_, data_) + potential_energy(model_, data_);
    const VecX qd_minus = state.qd;
    const Model::LinkPoint foot[] = {legs_.foot_b};
    state.qd = plastic_impact(model_, state.q, qd_minus, foot, data_);
    const VecX jump = state.qd - qd_minus;
    mass_matrix(model_, state.q, mass_, data_);
    impact_jump_energy_J = 0.5 * jump.dot(mass_ * jump);
    state.mode[kDone] = 1;
  }
  bool after_step(SimState& state) override {
    if (!state.mode[kDone] || state.qd.isZero(0.0)) return false;
    state.qd.setZero();
    return true;
  }

  double energy_before_J = 0.0, impact_jump_energy_J = 0.0;  ///< records of the heel strike

 private:
  const Model& model_;
  const WalkerLegs& legs_;
  GroundPlane plane_;
  DynamicsData data_;
  MatX mass_;
  VecX bias_;
};

/// Both feet on the project's compliant ground (GroundContact on the slope, no-pull clamp), the
/// whole walker free. Foot B's contact signal is off until it is armed: past foot A (scuffing
/// ignored) and above the ground, whose surface sits below foot A's sunk pivot; the section is
/// reached once foot A has lifted off after foot B touched down and foot B has stopped sinking
/// (its rate into the ground below a small fraction of sqrt(g l): the impact is over). Guards:
/// each point's height, foot B's distance ahead of foot A, foot B's height again (arming once
/// ahead), and foot B's rate into the ground (settling).
class CompliantWalkerSystem final : public System {
 public:
  CompliantWalkerSystem(const Model& model, const WalkerLegs& legs, const ContactSettings& contact)
      : model_(model), legs_(legs), contact_(make_contact_layout(model), contact, 0, 0),
        data_(model), tau_(VecX::Zero(model.nq())), out_(contact_.layout()) {
    const ContactLayout& layout = contact_.layout();
    for (size_t p = 0; p < layout.points.size(); ++p) {
      if (layout.points[p].point == legs.foot_a_point) point_a_ = static_cast<int>(p);
      if (layout.points[p].point == legs.foot_b_point) point_b_ = static_cast<int>(p);
    }
    foot_a_ = layout.points[point_a_].foot;
    foot_b_ = layout.points[point_b_].foot;
    settled_rate_ = kSettledRateFraction * legs.leg_length_m / legs.time_unit_s;
  }

  const ContactStateLayout& offsets() const { return contact_.state_layout(); }
  int armed_flag() const { return offsets().mode_size(); }
  int struck_flag() const { return offsets().mode_size() + 1; }
  int done_flag() const { return offsets().mode_size() + 2; }

  int nq() const override { return model_.nq(); }
  int nz() const override { return offsets().z_size(); }
  int nmode() const override { return offsets().mode_size() + 3; }
  std::string coordinate_name(int i) const override { return model_.coordinate_names().at(i); }

  /// Foot A on the ground (in contact, its anchor latched), foot B's signal off.
  SimState initial_state(const VecX& q, const VecX& qd) {
    SimState s(nq(), nz(), nmode());
    s.q = q;
    s.qd = qd;
    contact_.init_state(s);
    forward_kinematics(model_, q, qd, data_);
    contact_.set_signal(foot_b_, false, data_, s);
    contact_.settle_initial_contacts(data_, s);
    return s;
  }

  void derivatives(double, const SimState& state, VecX& qdd, VecX& zdot) override {
    qdd.setZero();
    zdot.setZero();
    if (state.mode[done_flag()]) return;
    forward_kinematics(model_, state.q, state.qd, data_);
    contact_.forces(data_, state, zdot, out_);
    forward_dynamics(model_, state.q, state.qd, tau_, out_.forces, qdd, data_);
  }

  int ahead_guard() const { return offsets().points; }
  int rise_guard() const { return offsets().points + 1; }
  int settle_guard() const { return offsets().points + 2; }
  int num_guards() const override { return offsets().points + 3; }
  void guards(const SimState& state, std::span<double> g) override {
    forward_kinematics(model_, state.q, state.qd, data_);
    for (int p = 0; p < offsets().points; ++p)
      g[p] = contact_.guard_m(data_, state, p);
    const Vec2 a = point_position(data_, legs_.foot_a.link, legs_.foot_a.position_m);
    const Vec2 b = point_position(data_, legs_.foot_b.link, legs_.foot_b.position_m);
    g[ahead_guard()] = contact_.plane().along_m(b - a);
    g[rise_guard()] = contact_.point_height_m(data_, point_b_);
    g[settle_guard()] = settling(data_);
  }
  int guard_direction(int guard, const SimState& state) const override {
    if (state.mode[done_flag()]) return 0;
    const bool armed = state.mode[armed_flag()] != 0;
    if (guard == ahead_guard()) return armed ? 0 : +1;
    if (guard == rise_guard()) return armed && !state.mode[offsets().signal(foot_b_)] ? +1 : 0;
    if (guard == settle_guard()) return impact_left(state) ? +1 : 0;
    return contact_.guard_direction(state, guard);
  }
  void apply_guard(int guard, SimState& state) override {
    forward_kinematics(model_, state.q, state.qd, data_);
    const bool above = contact_.point_height_m(data_, point_b_) > 0.0;
    if (guard == ahead_guard()) state.mode[armed_flag()] = 1;
    if (guard == settle_guard()) {
      state.mode[done_flag()] = 1;
      return;
    }
    if (guard == ahead_guard() || guard == rise_guard()) {
      if (above)  // else the rise guard switches it on once the foot is above the ground
        contact_.set_signal(foot_b_, true, data_, state);
      return;
    }
    contact_.apply_crossing(guard, data_, state);
    if (guard == point_b_ && state.mode[offsets().in_contact(point_b_)])
      state.mode[struck_flag()] = 1;
    if (impact_left(state) && settling(data_) > 0.0) state.mode[done_flag()] = 1;
  }
  bool after_step(SimState& state) override {
    if (!state.mode[done_flag()]) {
      forward_kinematics(model_, state.q, state.qd, data_);
      return contact_.relatch_slipping_anchors(data_, state);
    }
    if (state.qd.isZero(0.0)) return false;
    state.qd.setZero();
    return true;
  }

 private:
  const Model& model_;
  const WalkerLegs& legs_;
  GroundContact contact_;
  DynamicsData data_;
  VecX tau_;
  ContactOutput out_;
  int point_a_ = 0, point_b_ = 1, foot_a_ = 0, foot_b_ = 1;
  double settled_rate_ = 0.0;

  // Foot B has struck, foot A has left: the section is reached once foot B stops sinking.
  bool impact_left(const SimState& state) const {
    return state.mode[struck_flag()] && !state.mode[offsets().in_contact(point_a_)] &&
           !state.mode[done_flag()];
  }
  // Foot B's rate out of the ground plus the settled threshold: crosses zero upward at the end.
  double settling(const DynamicsData& data) const {
    return contact_.plane().height_m(
               point_velocity(data, legs_.foot_b.link, legs_.foot_b.position_m)) +
           settled_rate_;
  }
};


double total_energy(const Model& model, DynamicsData& data, const SimState& s) {
  forward_kinematics(model, s.q, s.qd, data);
  return kinetic_energy(model, data) + potential_energy(model, data);
}

}  // namespace

ContactSettings compliant_settings(const Model& model, const WalkerLegs& legs,
                                   const CompliantGround& g, const GroundPlane& plane) {
  const double k = g.stiffness_mg_per_l * model.total_mass_kg() * model.gravity_mps2() /
                   legs.leg_length_m;
  const PidGains gains{k, k * g.damping_time_units * legs.time_unit_s, 0.0};
  ContactSettings s;
  s.ground = gains;
  s.friction = gains;
  s.mode = GroundMode::no_pull;
  s.coulomb_mu = g.friction_mu;
  s.plane = plane;
  return s;
}

SimOptions stance_integrator(const PassiveWalkOptions& options, const WalkerLegs& legs) {
  if (options.integrator) return *options.integrator;
  SimOptions sim;
  sim.dt_s = options.step_time_units * legs.time_unit_s;
  if (options.heel_strike == HeelStrike::rigid) {
    sim.integrator = IntegratorKind::rk4;
  } else {
    sim.integrator = IntegratorKind::cvode;
    sim.cvode.rtol = options.compliant.rtol;
    sim.cvode.atol = options.compliant.atol;
  }
  return sim;
}

Stride simulate_stride(const Model& model, const WalkerLegs& legs, const SectionState& start,
                       const PassiveWalkOptions& options, double sample_interval_s) {
  const GroundPlane plane = GroundPlane::inclined(options.slope_rad);
  Stride stride;
  VecX q, qd;
  section_to_state(model, legs, options.slope_rad, start, q, qd);
  DynamicsData data(model);

  SimOptions sim = stance_integrator(options, legs);
  sim.duration_s = options.max_stride_time_units * legs.time_unit_s;
  // Without samples asked for: one every 10 steps (the rigid energy drift is taken there, and
  // the run stops at the first after the section).
  sim.output_rate_hz = sample_interval_s > 0 ? 1.0 / sample_interval_s : 1.0 / (10 * sim.dt_s);
  bool struck = false;
  SimState section;
  // The run stops at the first output sample after the section: nothing moves after it.
  bool stop = false;
  const StopRequest stop_request(nullptr, &stop);
  auto on_event = [&](int done_flag) {
    return [&, done_flag](const GuardEvent& e, const SimState& s) {
      if (!struck && s.mode[done_flag]) {
        struck = stop = true;
        section = s;
        stride.step_period_s = e.time_s;
      }
    };
  };
  double energy0 = 0.0;
  auto on_sample = [&](bool rigid) {
    return [&, rigid](const SimState& s) {
      if (struck) return;
      if (rigid) {
        stride.energy_drift_J =
            std::max(stride.energy_drift_J, std::abs(total_energy(model, data, s) - energy0));
      }
      if (sample_interval_s > 0)
        stride.samples.push_back({s.time_s, stance_coordinates(legs, options.slope_rad, s)});
    };
  };

  SimResult result;
  double energy_before = 0.0, jump_energy = 0.0;
  if (options.heel_strike == HeelStrike::rigid) {
    RigidStanceSystem system(model, legs, plane);
    SimState s(model.nq(), 0, system.nmode());
    s.q = q;
    s.qd = qd;
    energy0 = total_energy(model, data, s);
    result = simulate(system, s, sim, on_sample(true), on_event(RigidStanceSystem::kDone),
                      stop_request);
    energy_before = system.energy_before_J;
    jump_energy = system.impact_jump_energy_J;
  } else {
    CompliantWalkerSystem system(model, legs,
                                 compliant_settings(model, legs, options.compliant, plane));
    SimState s = system.initial_state(q, qd);
    result = simulate(system, s, sim, on_sample(false), on_event(system.done_flag()),
                      stop_request);
  }
  stride.integrator = describe_integrator(sim);
  stride.integrator_steps = result.steps;
  if (!struck) {
    stride.failure = result.diverged ? "the stride diverged: " + result.message
                                     : fmt::format("no heel strike within {:.4g} s (the walker "
                                                   "fell or stopped)",
                                                   sim.duration_s);
    return stride;
  }
  stride.end = state_to_section_after_strike(legs, options.slope_rad, section.q, section.qd);
  forward_kinematics(model, section.q, section.qd, data);
  const Vec2 a = point_position(data, legs.foot_a.link, legs.foot_a.position_m);
  const Vec2 b = point_position(data, legs.foot_b.link, legs.foot_b.position_m);
  stride.step_length_m = plane.along_m(b - a);
  stride.trailing_foot_normal_rate =
      plane.height_m(point_velocity(data, legs.foot_a.link, legs.foot_a.position_m));
  if (options.heel_strike == HeelStrike::rigid) {
    stride.energy_lost_at_impact_J =
        energy_before - kinetic_energy(model, data) - potential_energy(model, data);
    stride.impact_jump_energy_J = jump_energy;
  }
  // A strike with the feet together is the swing foot meeting the slope where the legs pass,
  // i.e. the stance leg never got past vertical: the walker fell back.
  if (!(stride.end[0] > 0.0) || !(stride.step_length_m > 1e-3 * legs.leg_length_m)) {
    stride.failure = fmt::format("not a step: the swing foot struck {:.4g} m along the slope with "
                                 "the stance leg at {:.4g} rad (the walker fell)",
                                 stride.step_length_m, -stride.end[0]);
    return stride;
  }
  if (stride.trailing_foot_normal_rate < -1e-9 * legs.leg_length_m / legs.time_unit_s) {
    stride.failure = fmt::format("after the heel strike the trailing foot moves into the ground "
                                 "({:.4g} m/s): it would not leave it",
                                 stride.trailing_foot_normal_rate);
    return stride;
  }
  stride.ok = true;
  return stride;
}

namespace {

double max_abs(const SectionState& v) { return v.cwiseAbs().maxCoeff(); }

// dF/dx by finite differences: central (one stride per side and coordinate) for the reported
// Jacobian, forward from F(x) = `at_x` (half the strides) for Newton's steps.
bool stride_jacobian(const Model& model, const WalkerLegs& legs, const SectionState& x,
                     const PassiveWalkOptions& options, const Stride* at_x,
                     Eigen::Matrix4d& jacobian, std::string& failure) {
  const double h = options.jacobian_step;
  for (int j = 0; j < 4; ++j) {
    SectionState plus = x, minus = x;
    plus[j] += h;
    minus[j] -= h;
    const Stride sp = simulate_stride(model, legs, plus, options);
    const Stride sm = at_x ? *at_x : simulate_stride(model, legs, minus, options);
    if (!sp.ok || !sm.ok) {
      failure = "a perturbed stride failed: " + (sp.ok ? sm.failure : sp.failure);
      return false;
    }
    jacobian.col(j) = (sp.end - sm.end) / (at_x ? h : 2 * h);
  }
  return true;
}

}  // namespace

LimitCycle find_limit_cycle(const Model& model, const WalkerLegs& legs, const SectionState& guess,
                            const PassiveWalkOptions& options) {
  LimitCycle cycle;
  SectionState x = guess;
  Stride stride = simulate_stride(model, legs, x, options);
  if (!stride.ok) {
    cycle.message = "the first stride failed: " + stride.failure;
    cycle.fixed_point = x;
    return cycle;
  }
  double residual = max_abs(stride.end - x);
  const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();
  for (cycle.iterations = 0; cycle.iterations < options.newton_max_iterations &&
                             residual >= options.newton_tolerance;
       ++cycle.iterations) {
    Eigen::Matrix4d jacobian;
    std::string failure;
    if (!stride_jacobian(model, legs, x, options, &stride, jacobian, failure)) {
      cycle.message = failure;
      break;
    }
    const SectionState step = (jacobian - identity).fullPivLu().solve(-(stride.end - x));
    // Damped Newton: halve the step until the residual drops (a full step far from the cycle
    // can make the walker fall).
    bool accepted = false;
    for (double t = 1.0; t >= 1.0 / 64; t *= 0.5) {
      const SectionState trial = x + t * step;
      const Stride s = simulate_stride(model, legs, trial, options);
      if (s.ok && max_abs(s.end - trial) < residual) {
        x = trial;
        stride = s;
        residual = max_abs(s.end - trial);
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      cycle.message = fmt::format("Newton stalled at residual {:.3g}", residual);
      break;
    }
  }
  cycle.fixed_point = x;
  cycle.residual = residual;
  cycle.converged = residual < options.newton_tolerance;
  if (!cycle.converged) {
    if (cycle.message.empty())
      cycle.message = fmt::format("no convergence in {} iterations (residual {:.3g})",
                                  cycle.iterations, residual);
    return cycle;
  }
  cycle.message = fmt::format("converged in {} Newton iterations (residual {:.3g})",
                              cycle.iterations, residual);
  cycle.step_period_s = stride.step_period_s;
  cycle.step_length_m = stride.step_length_m;
  cycle.speed_mps = stride.step_length_m / stride.step_period_s;
  cycle.energy_lost_per_step_J = stride.energy_lost_at_impact_J;
  std::string failure;
  if (!stride_jacobian(model, legs, x, options, nullptr, cycle.jacobian, failure)) {
    cycle.converged = false;
    cycle.message = "at the fixed point, " + failure;
    return cycle;
  }
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(cycle.jacobian, false);
  for (int i = 0; i < 4; ++i) cycle.eigenvalues.push_back(solver.eigenvalues()[i]);
  std::stable_sort(cycle.eigenvalues.begin(), cycle.eigenvalues.end(),
                   [](const auto& a, const auto& b) {
                     if (std::abs(a) != std::abs(b)) return std::abs(a) > std::abs(b);
                     return a.imag() > b.imag();
                   });
  cycle.max_abs_eigenvalue = std::abs(cycle.eigenvalues.front());
  cycle.stable = cycle.max_abs_eigenvalue < 1.0;
  return cycle;
}

SectionState initial_guess(const Model& model, const WalkerLegs& legs,
                           const PassiveWalkOptions& options) {
  if (options.heel_strike == HeelStrike::compliant) {
    // The rigid impact's cycle is within ~1e-3 of the compliant one's (docs/passive_walking.md)
    // and costs a few rigid strides; the grid below would cost a hundred stiff ones.
    PassiveWalkOptions rigid = options;
    rigid.heel_strike = HeelStrike::rigid;
    rigid.integrator.reset();
    const LimitCycle cycle =
        find_limit_cycle(model, legs, initial_guess(model, legs, rigid), rigid);
    if (cycle.converged) return cycle.fixed_point;
  }
  // Garcia et al.'s stable gait: θ* = 0.2003 at γ = 0.009, θ* ∝ γ^(1/3), θ̇* ≈ −θ* (time in
  // sqrt(l/g)); on the section φ = 2θ. Walkers with massive legs differ (the compass gait's
  // stance angle and rates are larger, its swing leg keeps more of its rate), so a coarse grid
  // around that guess picks the start whose stride comes back closest to it.
  const double theta0 =
      std::clamp(0.2003 * std::cbrt(std::max(options.slope_rad, 1e-6) / 0.009), 0.02, 0.6);
  SectionState best = SectionState::Zero();
  double best_residual = std::numeric_limits<double>::infinity();
  Stride best_stride;
  {  // Garcia et al.'s guess itself: enough for walkers close to theirs.
    const double rate = -0.9976 * theta0 / legs.time_unit_s;
    best = SectionState(theta0, rate, 2 * theta0, (1 - std::cos(2 * theta0)) * rate);
    best_stride = simulate_stride(model, legs, best, options);
    if (best_stride.ok) best_residual = max_abs(best_stride.end - best);
  }
  const bool close_enough = best_residual < 0.01 * theta0;
  for (const double theta_scale : {0.6, 0.75, 0.9, 1.0, 1.1, 1.25}) {
    if (close_enough) break;
    const double theta = std::min(theta0 * theta_scale, 0.7);
    for (const double rate_scale : {0.6, 0.8, 1.0, 1.3, 1.7, 2.2}) {
      const double rate = -rate_scale * theta / legs.time_unit_s;
      for (const double swing_share : {1 - std::cos(2 * theta), 0.35, 0.7}) {
        const SectionState x(theta, rate, 2 * theta, swing_share * rate);
        const Stride s = simulate_stride(model, legs, x, options);
        if (!s.ok) continue;
        const double residual = max_abs(s.end - x);
        if (residual < best_residual) {
          best_residual = residual;
          best = x;
          best_stride = s;
        }
      }
    }
  }
  if (!std::isfinite(best_residual))
    return SectionState(theta0, -theta0 / legs.time_unit_s, 2 * theta0, 0.0);
  // A stable gait attracts: a few strides of the map bring the guess nearer.
  SectionState x = best;
  Stride s = best_stride;
  for (int i = 0; i < 8 && s.ok; ++i) {
    const Stride next = simulate_stride(model, legs, s.end, options);
    if (!next.ok || max_abs(next.end - s.end) > max_abs(s.end - x)) break;
    x = s.end;
    s = next;
  }
  return x;
}

Continuation continue_limit_cycle(const Model& model, const WalkerLegs& legs, double slope0_rad,
                                  double slope1_rad, int count, const SectionState& guess,
                                  const PassiveWalkOptions& options) {
  Continuation c;
  SectionState next_guess = guess;
  for (int i = 0; i < count; ++i) {
    const double slope =
        count == 1 ? slope0_rad : slope0_rad + (slope1_rad - slope0_rad) * i / (count - 1);
    PassiveWalkOptions o = options;
    o.slope_rad = slope;
    ContinuationPoint point{slope, find_limit_cycle(model, legs, next_guess, o)};
    if (!point.cycle.converged)  // too far from the last cycle: start afresh on this slope
      point.cycle = find_limit_cycle(model, legs, initial_guess(model, legs, o), o);
    if (point.cycle.converged) {
      // Extrapolate from the last two converged points.
      next_guess = point.cycle.fixed_point;
      for (auto it = c.points.rbegin(); it != c.points.rend(); ++it) {
        if (!it->cycle.converged) continue;
        const double ds = slope - it->slope_rad;
        if (ds != 0.0) {
          const double ds_next =
              count == 1 ? 0.0 : (slope1_rad - slope0_rad) / (count - 1);
          next_guess += (point.cycle.fixed_point - it->cycle.fixed_point) * (ds_next / ds);
        }
        break;
      }
    }
    c.points.push_back(point);
  }
  // Where max |λ| first crosses 1 between two converged neighbours.
  for (size_t i = 1; i < c.points.size(); ++i) {
    const LimitCycle& a = c.points[i - 1].cycle;
    const LimitCycle& b = c.points[i].cycle;
    if (!a.converged || !b.converged || !a.stable || b.stable) continue;
    const double t = (1.0 - a.max_abs_eigenvalue) / (b.max_abs_eigenvalue - a.max_abs_eigenvalue);
    c.stability_lost_at_rad =
        c.points[i - 1].slope_rad + t * (c.points[i].slope_rad - c.points[i - 1].slope_rad);
    const std::complex<double> lambda = b.eigenvalues.front();
    if (std::abs(lambda.imag()) > 1e-6)
      c.how = "a complex pair of eigenvalues left the unit circle";
    else if (lambda.real() < 0)
      c.how = "period doubling (a real eigenvalue crossed -1)";
    else
      c.how = "a real eigenvalue crossed +1";
    break;
  }
  return c;
}

}  // namespace bipedsim
