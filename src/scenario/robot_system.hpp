#pragma once
// RobotSystem: the paper's whole simulation assembled (figure 1a) — the robot's dynamics, a PID
// servo on each actuated joint tracking the trajectory file (figure 2), the PID ground at every
// contact point (figure 3) and the latched-anchor friction PID per foot (figure 4), with contact
// signals a scenario switches at given times.
//
// State layout (all in SimState, nothing hidden here):
//   z    = [servo integrals ∫e dt, one per servo (rad·s)] [contact block, see ContactStateLayout]
//   mode = [contact flags, see ContactStateLayout] [one on/off flag per push]
// Pushes and contact signals switch by flags set at their scheduled times, so the integrators see
// a clean discontinuity at the event and never half a push inside a step.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "contact/ground_contact.hpp"
#include "control/joint_servo.hpp"
#include "control/pid.hpp"
#include "control/trajectory.hpp"
#include "scenario/contact_signal.hpp"
#include "sim/system.hpp"

namespace bipedsim {

/// A constant force on a body over a time window (a push, the friction rig's 400 N).
struct ExternalForce {
  int link = -1;                   ///< where it acts: link and position in the link frame
  Vec2 position_m = Vec2::Zero();
  Vec2 force_N = Vec2::Zero();     ///< world axes
  double start_s = 0.0;
  double end_s = std::numeric_limits<double>::infinity();
};

/// When a run is no longer physical and stops as diverged (checked at every output sample).
struct DivergenceLimits {
  double max_penetration_m = 0.10;  ///< a contact point deeper than this (the paper asks < 1 cm)
  double max_kinetic_J = 1e6;       ///< runaway energy
};

/// Everything that makes a robot run, resolved against its model.
struct RobotSetup {
  std::shared_ptr<const Model> model;
  std::optional<Trajectory> trajectory;
  std::vector<JointServo> servos;
  bool ground = true;  ///< the ground (z = 0) with its contact model; false: no ground at all
  ContactSettings contact;
  std::vector<ContactSignalEvent> signals;  ///< sorted by time
  std::vector<ExternalForce> pushes;  ///< their start and end times are scheduled events
  DivergenceLimits limits;
};

/// What the robot does at one instant, for logs and summaries.
struct RobotOutputs {
  std::vector<double> desired_rad, desired_rate_radps, torque_Nm;  ///< per servo
  ContactOutput contact;
  Vec2 com_m = Vec2::Zero();
  double cop_x_m = 0.0;      ///< centre of pressure along x (NaN when nothing pushes)
  double kinetic_J = 0.0, potential_J = 0.0;
};

class RobotSystem final : public System {
 public:
  explicit RobotSystem(RobotSetup setup);

  int nq() const override { return setup_.model->nq(); }
  int nz() const override {
    return static_cast<int>(setup_.servos.size()) + contact_.state_layout().z_size();
  }
  int nmode() const override { return push_mode_offset() + static_cast<int>(setup_.pushes.size()); }
  void derivatives(double t, const SimState& state, VecX& qdd, VecX& zdot) override;
  /// The servo and contact forces' derivatives, analytic (see StiffJacobian): the servos give
  /// ∂τ/∂θ = -Kp, ∂τ/∂θ̇ = -Kd, ∂τ/∂∫ = Ki on their joint, the contacts GroundContact::add_jacobian.
  bool stiff_jacobian(double t, const SimState& state, StiffJacobian& jacobian) override;
  std::uint64_t smooth_branch(double t, const SimState& state) override;
  std::string coordinate_name(int i) const override;
  std::string extra_state_name(int i) const override;

  int num_guards() const override { return setup_.ground ? contact_.state_layout().points : 0; }
  void guards(const SimState& state, std::span<double> g) override;
  int guard_direction(int guard, const SimState& state) const override;
  void apply_guard(int guard, SimState& state) override;
  double next_event_time(double after_s) const override;
  void apply_events_at(double time_s, SimState& state) override;
  bool after_step(SimState& state) override;
  std::string check_state(const SimState& state) override;

  /// A state of the right sizes from q, qd: integrals zero, signals on, and the points that start
  /// at or below the ground already in contact.
  SimState initial_state(double time_s, const VecX& q, const VecX& qd);

  /// Everything at one instant (forces, torques, desired angles, centre of mass and pressure).
  void evaluate(double t, const SimState& state, RobotOutputs& out);
  /// Each servo's torque in this state (out has one entry a servo); allocation-free, for
  /// every step of a run.
  void servo_torques_Nm(double t, const SimState& state, std::span<double> out);
  RobotOutputs make_outputs() const;

  const RobotSetup& setup() const { return setup_; }
  const GroundContact& contact() const { return contact_; }
  const ContactLayout& contact_layout() const { return contact_.layout(); }
  const ContactStateLayout& contact_state() const { return contact_.state_layout(); }

 private:
  /// What servo s asks for in this state, its desired angle from samples_ (already sampled).
  ServoCommand servo_command(size_t s, const SimState& state) const;
  void servo_torques(double t, const SimState& state, std::span<double> zdot, RobotOutputs* out);
  void gather_forces(const SimState& state, const ContactOutput& contact);
  /// forward_kinematics of the state's q, qd into data_, unless data_ holds them already.
  void kinematics_at(const SimState& state);
  int push_mode_offset() const { return setup_.ground ? contact_.state_layout().mode_size() : 0; }

  RobotSetup setup_;
  GroundContact contact_;  ///< no contact points when setup_.ground is false
  // Scratch, sized once (derivatives() allocates nothing):
  DynamicsData data_;
  VecX tau_;
  ContactOutput contact_out_;
  std::vector<PointForce> forces_;  ///< contact forces, then the pushes
  std::vector<double> event_times_;  ///< signal switches, push starts/ends, linear trajectory knots; sorted, unique
  std::vector<TrajectorySample> samples_;
  // data_'s placements and velocities are those of this q, qd (when valid): see kinematics_at.
  VecX kinematics_q_, kinematics_qd_;
  bool kinematics_valid_ = false;
  bool may_kink_ = false;  // a force law can switch branch (see smooth_branch)
  SimState branch_state_;  // the state branch_ is smooth_branch of (when branch_valid_)
  std::uint64_t branch_ = 0;
  bool branch_valid_ = false;
};

}  // namespace bipedsim
