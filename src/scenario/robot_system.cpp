#include "scenario/robot_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "control/trajectory_controller.hpp"

namespace bipedsim {

RobotSystem::RobotSystem(RobotSetup setup)
    : setup_(std::move(setup)),
      contact_(setup_.ground ? make_contact_layout(*setup_.model) : ContactLayout{}, setup_.contact,
               static_cast<int>(setup_.servos.size()), 0),
      data_(*setup_.model),
      tau_(VecX::Zero(setup_.model->nq())),
      contact_out_(contact_.layout()),
      forces_(contact_.layout().points.size() + setup_.pushes.size()),
      kinematics_q_(VecX::Zero(setup_.model->nq())),
      kinematics_qd_(VecX::Zero(setup_.model->nq())) {
  controller_ = setup_.controller ? setup_.controller
                                  : std::make_shared<const TrajectoryController>(
                                        setup_.trajectory, setup_.servos);
  targets_.resize(setup_.servos.size());
  const int servos = static_cast<int>(setup_.servos.size());
  period_s_ = controller_->control_period_s();
  ticked_ = period_s_ > 0.0;
  if (!(period_s_ >= 0.0) || !std::isfinite(period_s_))
    throw std::invalid_argument(fmt::format("controller '{}': control period {} s is not >= 0",
                                            controller_->type(), period_s_));
  controller_state_.z_offset = servos + contact_.state_layout().z_size();
  controller_state_.servos = servos;
  controller_state_.state = controller_->state_size();
  controller_state_.targets = controller_->command_kind() == CommandKind::target;
  for (const Joint& j : setup_.model->spec().joints)
    if (j.type == JointType::planar && j.coordinates.size() == 3) {
      pitch_coordinate_ = setup_.model->coordinate_index(j.coordinates[2]);
      break;
    }
  angle_rad_.assign(setup_.servos.size(), 0.0);
  rate_radps_.assign(setup_.servos.size(), 0.0);
  for (const auto& foot : contact_.layout().feet) {
    foot_normal_N_.emplace_back(foot.points.size(), 0.0);
    feet_.emplace_back();
  }
  zdot_scratch_ = VecX::Zero(nz());
  std::stable_sort(setup_.signals.begin(), setup_.signals.end(),
                   [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  for (const auto& e : setup_.signals) event_times_.push_back(e.time_s);
  for (const auto& p : setup_.pushes) {
    event_times_.push_back(p.start_s);
    if (std::isfinite(p.end_s)) event_times_.push_back(p.end_s);
  }
  // A piecewise-linear trajectory's desired rate jumps at every knot: the servos' Kd term jumps
  // with it. An integrator stepping across such a jump sees a discontinuous right-hand side
  // (CVODE's error test then fails again and again), so every knot is a scheduled time where the
  // integrator stops and restarts; nothing is applied there. A spline is C2: no restart needed.
  if (!ticked_ && !setup_.servos.empty())
    for (double t : controller_->rate_jump_times_s()) event_times_.push_back(t);
  may_kink_ = setup_.ground && (setup_.contact.mode == GroundMode::no_pull ||
                                setup_.contact.coulomb_mu.has_value());
  for (const JointServo& servo : setup_.servos)
    if (servo.torque_limit_Nm) may_kink_ = true;
  std::sort(event_times_.begin(), event_times_.end());
  event_times_.erase(std::unique(event_times_.begin(), event_times_.end()), event_times_.end());
}

// One step of rosenbrock2 asks for the kinematics of one state three or four times (the guards
// at a step's end, the Jacobian and the rates at the next one's start): they are computed once.
void RobotSystem::kinematics_at(const SimState& state) {
  if (kinematics_valid_ && state.q == kinematics_q_ && state.qd == kinematics_qd_) return;
  forward_kinematics(*setup_.model, state.q, state.qd, data_);
  kinematics_q_ = state.q;
  kinematics_qd_ = state.qd;
  kinematics_valid_ = true;
}

// Contact forces and the pushes whose flag is on.
void RobotSystem::gather_forces(const SimState& state, const ContactOutput& contact) {
  std::copy(contact.forces.begin(), contact.forces.end(), forces_.begin());
  for (size_t i = 0; i < setup_.pushes.size(); ++i) {
    const ExternalForce& p = setup_.pushes[i];
    const bool on = state.mode[push_mode_offset() + i] != 0;
    forces_[contact.forces.size() + i] = {p.link, p.position_m, on ? p.force_N : Vec2::Zero()};
  }
}

std::string RobotSystem::coordinate_name(int i) const {
  return setup_.model->coordinate_names().at(i);
}

std::string RobotSystem::extra_state_name(int i) const {
  const int servos = static_cast<int>(setup_.servos.size());
  if (i < servos) return "servo integral of " + setup_.servos[i].joint;
  if (ticked_ && i >= controller_state_.z_offset) {
    const ControllerStateLayout& k = controller_state_;
    const std::string who = "controller '" + controller_->type() + "'";
    if (i == k.fault_time()) return who + ": time of its fault";
    if (i == k.fault_detail()) return who + ": its fault's detail";
    if (i < k.command(servos))
      return fmt::format("{}: held {} of {}", who, k.targets ? "target" : "torque",
                         setup_.servos[i - k.command(0)].joint);
    if (i < k.state_offset())
      return fmt::format("{}: held target rate of {}", who,
                         setup_.servos[i - k.target_rate(0)].joint);
    return who + ": " + controller_->state_name(i - k.state_offset());
  }
  const int c = i - servos;
  const auto& points = setup_.model->spec().points;
  const ContactLayout& layout = contact_.layout();
  const ContactStateLayout& cs = contact_.state_layout();
  if (c < cs.points) return "ground integral of " + points[layout.points[c].point].name;
  if (c < cs.points + cs.feet) return "friction integral of " + layout.feet[c - cs.points].name;
  return "friction anchor of " + layout.feet[c - cs.points - cs.feet].name;
}

ServoCommand RobotSystem::servo_command(size_t s, const SimState& state) const {
  const JointServo& servo = setup_.servos[s];
  const int c = servo.coordinate;
  return bipedsim::servo_command(servo, targets_[s], state.q[c], state.qd[c], state.z[s]);
}

void RobotSystem::controller_targets(double t, const SimState& state) {
  if (!ticked_) {
    controller_->reference(t, targets_);
    return;
  }
  const ControllerStateLayout& k = controller_state_;
  for (int s = 0; s < k.servos; ++s)
    targets_[s] = {state.z[k.command(s)], k.targets ? state.z[k.target_rate(s)] : 0.0};
}

void RobotSystem::servo_torques(double t, const SimState& state, std::span<double> zdot,
                                RobotOutputs* out) {
  controller_targets(t, state);
  tau_.setZero();
  for (size_t s = 0; s < setup_.servos.size(); ++s) {
    if (torque_commands()) {  // the servo's PID is bypassed; its integral rests
      const double torque = commanded_torque_Nm(s);
      tau_[setup_.servos[s].coordinate] += torque;
      zdot[s] = 0.0;
      if (out) {
        out->desired_rad[s] = std::numeric_limits<double>::quiet_NaN();
        out->desired_rate_radps[s] = std::numeric_limits<double>::quiet_NaN();
        out->torque_Nm[s] = torque;
      }
      continue;
    }
    const ServoCommand command = servo_command(s, state);
    tau_[setup_.servos[s].coordinate] += command.pid.output;
    zdot[s] = command.pid.integral_rate;
    if (out) {
      out->desired_rad[s] = command.desired_rad;
      out->desired_rate_radps[s] = command.desired_rate_radps;
      out->torque_Nm[s] = command.pid.output;
    }
  }
}

void RobotSystem::servo_torques_Nm(double t, const SimState& state, std::span<double> out) {
  controller_targets(t, state);
  for (size_t s = 0; s < setup_.servos.size(); ++s)
    out[s] = torque_commands() ? commanded_torque_Nm(s) : servo_command(s, state).pid.output;
}

double RobotSystem::commanded_torque_Nm(size_t s) const {
  const double torque = targets_[s].angle_rad;
  const std::optional<double>& limit = setup_.servos[s].torque_limit_Nm;
  return limit ? std::clamp(torque, -*limit, *limit) : torque;
}

void RobotSystem::derivatives(double t, const SimState& state, VecX& qdd, VecX& zdot) {
  const Model& model = *setup_.model;
  std::span<double> zd(zdot.data(), static_cast<size_t>(zdot.size()));
  servo_torques(t, state, zd, nullptr);
  kinematics_at(state);
  if (setup_.ground) contact_.forces(data_, state, zdot, contact_out_);
  if (ticked_)
    zdot.segment(controller_state_.z_offset, controller_state_.z_size()).setZero();
  gather_forces(state, contact_out_);
  forward_dynamics_at_kinematics(model, state.qd, tau_, forces_, qdd, data_);
}

bool RobotSystem::stiff_jacobian(double t, const SimState& state, StiffJacobian& jacobian) {
  const Model& model = *setup_.model;
  kinematics_at(state);
  mass_matrix_at_kinematics(model, jacobian.mass, data_);
  jacobian.clear_stiffness();
  controller_targets(t, state);
  for (size_t s = 0; s < setup_.servos.size() && !torque_commands(); ++s) {
    const JointServo& servo = setup_.servos[s];
    const int c = servo.coordinate;
    const ServoDerivatives d = servo_derivatives(servo, servo_command(s, state).pid);
    const int integral = static_cast<int>(s);
    jacobian.zdot_q(integral, c) += d.integral_rate_per_angle;  // ż = e
    jacobian.tau_q(c, c) += d.torque_per_angle;
    jacobian.tau_v(c, c) += d.torque_per_rate;
    jacobian.tau_z(c, integral) += d.torque_per_integral;
  }
  // Joint damping (in h, dynamics.hpp): ∂(τ − h)/∂qd gains -b on its coordinate.
  for (int i = 0; i < model.nq(); ++i) jacobian.tau_v(i, i) -= model.links()[i].damping_Nms;
  if (setup_.ground) contact_.add_jacobian(model, data_, state, jacobian);
  return true;
}

// Bits: each servo at its torque limit, then the contact's (GroundContact::smooth_branch). A
// robot without torque limits, on the paper's ground without a Coulomb limit, has one branch.
// A step asks for the branch of one state up to three times (its start for the substep and for
// the linearisation, its end, the next step's start): computed once a state.
std::uint64_t RobotSystem::smooth_branch(double t, const SimState& state) {
  if (!may_kink_) return 0;
  if (branch_valid_ && t == branch_state_.time_s && same_state(state, branch_state_))
    return branch_;
  kinematics_at(state);
  controller_targets(t, state);
  std::uint64_t bits = 0;
  const int servos = static_cast<int>(setup_.servos.size());
  for (int s = 0; s < servos && s < 64 && !torque_commands(); ++s)
    if (servo_command(static_cast<size_t>(s), state).pid.saturated) bits |= std::uint64_t{1} << s;
  if (setup_.ground) bits |= contact_.smooth_branch(data_, state, servos);
  copy_state(state, branch_state_);
  branch_state_.time_s = t;
  branch_ = bits;
  branch_valid_ = true;
  return bits;
}

void RobotSystem::guards(const SimState& state, std::span<double> g) {
  kinematics_at(state);
  for (int p = 0; p < contact_.state_layout().points; ++p) g[p] = contact_.guard_m(data_, state, p);
}

bool RobotSystem::guard_changes(const SimState& state, const VecX& dq, std::span<double> dg) {
  kinematics_at(state);
  contact_.height_changes(*setup_.model, data_, state, dq, dg);
  return true;
}

int RobotSystem::guard_direction(int guard, const SimState& state) const {
  return contact_.guard_direction(state, guard);
}

void RobotSystem::apply_guard(int guard, SimState& state) {
  kinematics_at(state);
  contact_.apply_crossing(guard, data_, state);
}

// Ticks are at k·period from t = 0: the first k with k·period > after_s, the product rounded
// as is_tick rounds it.
double RobotSystem::next_event_time(double after_s) const {
  const auto next = std::upper_bound(event_times_.begin(), event_times_.end(), after_s);
  double t = next == event_times_.end() ? std::numeric_limits<double>::infinity() : *next;
  if (ticked_ && std::isfinite(after_s)) {
    double k = std::floor(after_s / period_s_) + 1.0;
    while (k > 1.0 && (k - 1.0) * period_s_ > after_s) k -= 1.0;
    while (k * period_s_ <= after_s) k += 1.0;
    t = std::min(t, k * period_s_);
  }
  return t;
}

bool RobotSystem::is_tick(double time_s) const {
  return ticked_ && std::nearbyint(time_s / period_s_) * period_s_ == time_s;
}

void RobotSystem::apply_events_at(double time_s, SimState& state) {
  for (size_t i = 0; i < setup_.pushes.size(); ++i) {
    const ExternalForce& p = setup_.pushes[i];
    if (p.start_s == time_s) state.mode[push_mode_offset() + i] = 1;
    if (p.end_s == time_s) state.mode[push_mode_offset() + i] = 0;
  }
  if (setup_.ground) {
    kinematics_at(state);
    for (const auto& e : setup_.signals)
      if (e.time_s == time_s) contact_.set_signal(e.foot, e.on, data_, state);
  }
  if (is_tick(time_s)) controller_tick(state, false);
}

bool RobotSystem::after_step(SimState& state) {
  if (!setup_.ground || !setup_.contact.coulomb_mu) return false;
  kinematics_at(state);
  return contact_.relatch_slipping_anchors(data_, state);
}

std::string RobotSystem::check_state(const SimState& state) {
  const Model& model = *setup_.model;
  if (ticked_ && state.mode[fault_mode()] != 0) return controller_fault_message(state);
  kinematics_at(state);
  const double kinetic = kinetic_energy(model, data_);
  if (kinetic > setup_.limits.max_kinetic_J)
    return fmt::format("kinetic energy {:.4g} J exceeds the limit {:.4g} J (runaway)", kinetic,
                       setup_.limits.max_kinetic_J);
  const ContactStateLayout& cs = contact_.state_layout();
  for (int p = 0; p < cs.points; ++p) {
    if (!state.mode[cs.in_contact(p)]) continue;
    const double depth = -contact_.point_height_m(data_, p);
    if (depth > setup_.limits.max_penetration_m)
      return fmt::format("contact point '{}' is {:.4g} m below the ground (limit {:.4g} m)",
                         model.spec().points[contact_.layout().points[p].point].name, depth,
                         setup_.limits.max_penetration_m);
  }
  return {};
}

SimState RobotSystem::initial_state(double time_s, const VecX& q, const VecX& qd) {
  SimState state(nq(), nz());
  state.time_s = time_s;
  state.q = q;
  state.qd = qd;
  state.mode.assign(nmode(), 0);
  for (size_t i = 0; i < setup_.pushes.size(); ++i) {
    const ExternalForce& p = setup_.pushes[i];
    state.mode[push_mode_offset() + i] = p.start_s <= time_s && time_s < p.end_s ? 1 : 0;
  }
  if (setup_.ground) {
    contact_.init_state(state);
    // Signals switched at or before the start take effect first.
    for (const auto& e : setup_.signals)
      if (e.time_s <= time_s) state.mode[contact_.state_layout().signal(e.foot)] = e.on ? 1 : 0;
    forward_kinematics(*setup_.model, q, qd, data_);
    kinematics_valid_ = false;  // data_ holds q, qd, not a state's
    contact_.settle_initial_contacts(data_, state);
  }
  if (ticked_) controller_tick(state, true);
  return state;
}

RobotOutputs RobotSystem::make_outputs() const {
  RobotOutputs out;
  const size_t n = setup_.servos.size();
  out.desired_rad.assign(n, 0.0);
  out.desired_rate_radps.assign(n, 0.0);
  out.torque_Nm.assign(n, 0.0);
  out.contact = ContactOutput(contact_.layout());
  out.point_x_m.assign(contact_.layout().points.size(), 0.0);
  return out;
}

void RobotSystem::evaluate(double t, const SimState& state, RobotOutputs& out) {
  const Model& model = *setup_.model;
  evaluate_zdot_.resize(nz());  // logging only: what the servos' and the ground's laws return
  evaluate_zdot_.setZero();
  std::span<double> zd(evaluate_zdot_.data(), evaluate_zdot_.size());
  servo_torques(t, state, zd, &out);
  kinematics_at(state);
  if (setup_.ground) contact_.forces(data_, state, evaluate_zdot_, out.contact);
  const auto& points = contact_.layout().points;
  out.point_x_m.resize(points.size());
  for (size_t p = 0; p < points.size(); ++p)
    out.point_x_m[p] = point_position(data_, points[p].at.link, points[p].at.position_m).x();
  out.com_m = center_of_mass(model, data_);
  out.com_rate_mps = center_of_mass_velocity(model, data_);
  out.kinetic_J = kinetic_energy(model, data_);
  out.potential_J = potential_energy(model, data_);
  out.cop_x_m = cop_x_m(out.contact);
}

double RobotSystem::cop_x_m(const ContactOutput& contact) const {
  double moment = 0.0, total = 0.0;
  for (size_t p = 0; p < contact_.layout().points.size(); ++p) {
    const double fz = contact.normal_N[p];
    if (fz <= 0.0) continue;
    const auto& at = contact_.layout().points[p].at;
    moment += fz * point_position(data_, at.link, at.position_m).x();
    total += fz;
  }
  return total > 0.0 ? moment / total : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace bipedsim
