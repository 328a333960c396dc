#pragma once
// System: what the integrators integrate. A system maps (t, state) to the time derivatives of
// that state: qdd (the accelerations) and zdot (the rates of the extra states). q' = qd always,
// since every coordinate of a planar model (x, z, pitch, joint angles) is additive.
//
// derivatives() may use scratch the system owns (it is not const), but must not keep any state
// between calls that changes its result: the whole state is the SimState.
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
