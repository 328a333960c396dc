#pragma once
// System: what the integrators integrate. A system maps (t, state) to the time derivatives of
// that state: qdd (the accelerations) and zdot (the rates of the extra states). q' = qd always,
// since every coordinate of a planar model (x, z, pitch, joint angles) is additive.
//
// derivatives() may use scratch the system owns (it is not const), but must not keep any state
// between calls that changes its result: the whole state is the SimState.
#include <limits>
#include <span>
#include <string>

#include "dynamics/dynamics.hpp"
#include "sim/state.hpp"

namespace bipedsim {

/// A continuous-time system: the right-hand side of the ODE a run integrates.
class System {
 public:
  virtual ~System() = default;
  /// Number of generalized coordinates (size of q and qd).
  virtual int nq() const = 0;
  /// Number of extra continuous states (size of z).
  virtual int nz() const { return 0; }
  /// Writes qdd (size nq) and zdot (size nz), both preallocated by the caller; must not allocate.
  virtual void derivatives(double t, const SimState& state, VecX& qdd, VecX& zdot) = 0;
  /// Name of coordinate i, for messages (e.g. "hip_l").
  virtual std::string coordinate_name(int i) const { return "q[" + std::to_string(i) + "]"; }
  /// Name of extra state i, for messages.
  virtual std::string extra_state_name(int i) const { return "z[" + std::to_string(i) + "]"; }

  // --- Hybrid part (all optional): guards located in time, scheduled events, resets. ---
  // Between two events the derivatives are smooth; the integrators stop exactly at every event.

  /// Size of SimState::mode.
  virtual int nmode() const { return 0; }
  /// Number of guard functions.
  virtual int num_guards() const { return 0; }
  /// Writes every guard value g_i(state); an event fires where g_i crosses zero in its direction.
  virtual void guards(const SimState& /*state*/, std::span<double> /*g*/) {}
  /// The crossing of guard i that matters in this state: -1 downward, +1 upward, 0 inactive.
  virtual int guard_direction(int /*guard*/, const SimState& /*state*/) const { return 0; }
  /// Applies the event of guard i at its crossing (changes mode and may reset z).
  virtual void apply_guard(int /*guard*/, SimState& /*state*/) {}
  /// The first scheduled event time strictly after `after_s`; infinity when none.
  virtual double next_event_time(double /*after_s*/) const {
    return std::numeric_limits<double>::infinity();
  }
  /// Applies every event scheduled exactly at `time_s`.
  virtual void apply_events_at(double /*time_s*/, SimState& /*state*/) {}
  /// A physical sanity check run at every output sample (e.g. penetration beyond a limit,
  /// runaway energy): "" when the state is sound, else what is wrong. A message stops the run as
  /// diverged, keeping the log up to that sample.
  virtual std::string check_state(const SimState& /*state*/) { return {}; }
  /// Called after every completed step (fixed step) or stop (CVODE) for projections; returns
  /// true when it changed the state (CVODE then restarts from it).
  virtual bool after_step(SimState& /*state*/) { return false; }
};

/// The unactuated robot: M(q) qdd + h(q, qd) = 0 (no torques, no contact). Holds the Model by
/// reference (it must outlive the system) and its own DynamicsData scratch.
class PassiveSystem final : public System {
 public:
  explicit PassiveSystem(const Model& model);
  int nq() const override { return model_.nq(); }
  void derivatives(double t, const SimState& state, VecX& qdd, VecX& zdot) override;
  std::string coordinate_name(int i) const override;
  const Model& model() const { return model_; }

 private:
  const Model& model_;
  DynamicsData data_;
  VecX tau_;
};

}  // namespace bipedsim
