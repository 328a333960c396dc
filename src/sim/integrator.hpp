#pragma once
// Fixed-step integrators over a System. Each integrator owns the scratch it needs, sized once
// for the system, so step() never allocates.
#include <string>
#include <string_view>

#include "sim/system.hpp"

namespace bipedsim {

/// The integrators a scenario can name.
enum class IntegratorKind {
  semi_implicit_euler,  ///< symplectic Euler: qd += dt qdd; q += dt qd_new; z += dt zdot
  rk4,                  ///< classic fourth-order Runge-Kutta on (q, qd, z)
  cvode,                ///< SUNDIALS CVODE, variable-step BDF with root finding (stiff contact)
};

/// The name a scenario file uses: "semi_implicit_euler", "rk4" or "cvode".
std::string_view to_string(IntegratorKind kind);
/// Parses a name as written by to_string. Throws InputError (without location) listing the valid
/// names when the name is unknown.
IntegratorKind parse_integrator_kind(std::string_view name);

/// A fixed-step integrator for one system's sizes.
class FixedStepIntegrator {
 public:
  FixedStepIntegrator(IntegratorKind kind, int nq, int nz);
  IntegratorKind kind() const { return kind_; }
  /// Advances `state` by dt (state.time_s included). Allocation-free.
  void step(System& system, SimState& state, double dt);

 private:
  void step_euler(System& system, SimState& state, double dt);
  void step_rk4(System& system, SimState& state, double dt);

  IntegratorKind kind_;
  // Scratch: accelerations and extra-state rates of each stage, and a stage state.
  VecX a1_, a2_, a3_, a4_;
  VecX v2_, v3_, v4_;  // qd at the stages 2..4 (q' of those stages)
  VecX zd1_, zd2_, zd3_, zd4_;
  SimState stage_;
};

}  // namespace bipedsim
