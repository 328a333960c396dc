#pragma once
// RobotSystem: the paper's whole simulation assembled (figure 1a) — the robot's dynamics, a PID
// servo on each actuated joint tracking its controller's targets (figure 2; the default
// controller replays the trajectory file), the PID ground at every contact point (figure 3) and
// the latched-anchor friction PID per foot (figure 4), with contact signals a scenario (or the
// controller) switches.
//
// State layout (all in SimState, nothing hidden here):
//   z    = [servo integrals ∫e dt, one per servo (rad·s)] [contact block, see ContactStateLayout]
//          [controller block, ticked controllers only: see ControllerStateLayout]
//   mode = [contact flags, see ContactStateLayout] [one on/off flag per push]
//          [ticked controllers only: the controller's fault, ControllerFault]
// Pushes, contact signals and controller ticks happen at scheduled times, so the integrators see
// a clean discontinuity at the event and never half a push inside a step.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "contact/ground_contact.hpp"
#include "control/controller.hpp"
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
  /// What drives the servos; null: the trajectory replayed (TrajectoryController of
  /// `trajectory` and the servos' columns).
  std::shared_ptr<const Controller> controller;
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
  std::vector<double> point_x_m;  ///< per contact point: its world x (in contact or not)
  Vec2 com_m = Vec2::Zero();
  Vec2 com_rate_mps = Vec2::Zero();
  double cop_x_m = 0.0;      ///< centre of pressure along x (NaN when nothing pushes)
  double kinetic_J = 0.0, potential_J = 0.0;
};

/// Where a ticked controller's part of SimState::z lies (one entry per servo, each foot, ...).
///   [fault time (s), fault detail] [held command, one per servo] [held target rate, one per
///   servo, targets only] [the controller's own state, Controller::state_size()]
struct ControllerStateLayout {
  int z_offset = 0, servos = 0, state = 0;
  bool targets = true;
  int fault_time() const { return z_offset; }
  int fault_detail() const { return z_offset + 1; }
  int command(int servo) const { return z_offset + 2 + servo; }
  int target_rate(int servo) const { return z_offset + 2 + servos + servo; }
  int state_offset() const { return z_offset + 2 + (targets ? 2 : 1) * servos; }
  int z_size() const { return state_offset() - z_offset + state; }
};

/// Why a ticked controller's run stopped (the mode flag after the pushes' flags).
enum class ControllerFault : std::uint8_t {
  none = 0,
  not_finite = 1,  ///< a command entry (the fault detail) was NaN or infinite
  wrong_size = 2,  ///< the command had another size (the fault detail) than one per servo
  threw = 3,       ///< the tick threw an exception
};

class RobotSystem final : public System {
 public:
  explicit RobotSystem(RobotSetup setup);

  int nq() const override { return setup_.model->nq(); }
  int nz() const override {
    return static_cast<int>(setup_.servos.size()) + contact_.state_layout().z_size() +
           (ticked_ ? controller_state_.z_size() : 0);
  }
  int nmode() const override { return fault_mode() + (ticked_ ? 1 : 0); }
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
  double guard_tolerance(int guard, const SimState& state) const override {
    return contact_.guard_tolerance_m(state, guard);
  }
  bool guard_changes(const SimState& state, const VecX& dq, std::span<double> dg) override;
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
  /// What a ticked controller would read in this state (its tick's readings); the spans point
  /// into this system's scratch, valid until the next call. Why public: a step-wise caller (the
  /// Python module's Env) observes the robot between its own steps as its controller would.
  SensorReadings sensor_readings(const SimState& state);
  /// Switches the feet's contact signals as a controller's command does: per foot -1 leaves it,
  /// 0 off (its ground integrals and friction anchor released), 1 on; `signal` has one entry a
  /// foot, or is ignored without a ground. Why public: a step-wise caller (Env) switches them
  /// between its steps.
  void switch_contact_signals(std::span<const std::int8_t> signal, SimState& state);

  const RobotSetup& setup() const { return setup_; }
  const GroundContact& contact() const { return contact_; }
  const ContactLayout& contact_layout() const { return contact_.layout(); }
  const ContactStateLayout& contact_state() const { return contact_.state_layout(); }
  const Controller& controller() const { return *controller_; }
  /// Where a ticked controller's block of z lies (meaningless for a law of time).
  const ControllerStateLayout& controller_state() const { return controller_state_; }

 private:
  /// What servo s asks for in this state, its target from targets_ (already filled).
  ServoCommand servo_command(size_t s, const SimState& state) const;
  /// Fills targets_ at (t, state): the law of time's reference, or the held targets.
  void controller_targets(double t, const SimState& state);
  bool torque_commands() const { return ticked_ && !controller_state_.targets; }
  /// A torque controller's held command for servo s, clamped to the servo's torque limit (the
  /// motor cannot give more, whatever it is asked for).
  double commanded_torque_Nm(size_t s) const;
  /// The controller's tick at the state's time: readings in, command held in z, signals switched.
  void controller_tick(SimState& state, bool first);
  /// switch_contact_signals with the kinematics of `state` already in data_.
  void apply_contact_signals(std::span<const std::int8_t> signal, SimState& state);
  void read_sensors(const SimState& state);
  void fault(SimState& state, ControllerFault why, double detail) const;
  std::string controller_fault_message(const SimState& state) const;
  bool is_tick(double time_s) const;
  /// Centre of pressure along x of the contact forces (NaN when nothing pushes).
  double cop_x_m(const ContactOutput& contact) const;
  int fault_mode() const { return push_mode_offset() + static_cast<int>(setup_.pushes.size()); }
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
  std::shared_ptr<const Controller> controller_;
  bool ticked_ = false;  // controller_ ticks (else a law of time)
  double period_s_ = 0.0;
  ControllerStateLayout controller_state_;
  std::vector<TrajectorySample> targets_;  // per servo
  int pitch_coordinate_ = -1;              // the floating base's pitch, -1: none
  // Tick scratch: the readings' storage and the command.
  std::vector<double> angle_rad_, rate_radps_;
  std::vector<std::vector<double>> foot_normal_N_;
  std::vector<FootReading> feet_;
  ControllerCommand command_;
  VecX zdot_scratch_;
  VecX evaluate_zdot_;  // evaluate()'s ż, which only the log reads
  // data_'s placements and velocities are those of this q, qd (when valid): see kinematics_at.
  VecX kinematics_q_, kinematics_qd_;
  bool kinematics_valid_ = false;
  bool may_kink_ = false;  // a force law can switch branch (see smooth_branch)
  SimState branch_state_;  // the state branch_ is smooth_branch of (when branch_valid_)
  std::uint64_t branch_ = 0;
  bool branch_valid_ = false;
};

}  // namespace bipedsim
