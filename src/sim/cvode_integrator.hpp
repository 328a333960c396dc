#pragma once
// CvodeIntegrator: SUNDIALS CVODE (BDF, Newton with a dense linear solver) over a System, with
// CVODE's root finding on the system's guards — the open counterpart of Simulink's ode15s with
// zero-crossing detection. Between two discrete changes (contact, a scheduled event) the system
// is smooth; at each change the run loop calls reset(), which restarts CVODE from that state.
// The Newton matrix's Jacobian is the system's analytic one (System::stiff_jacobian):
//   J = [[0, I, 0], [M⁻¹ ∂τ/∂q, M⁻¹ ∂τ/∂qd, M⁻¹ ∂τ/∂z], [∂ż/∂q, ∂ż/∂qd, 0]].
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/system.hpp"
#include "sim/work.hpp"

namespace bipedsim {

/// Tolerances and limits of a CVODE run.
struct CvodeOptions {
  double rtol = 1e-6;          ///< relative tolerance on every state
  double atol = 1e-8;          ///< absolute tolerance on every state (m, rad, m·s, ...)
  double max_step_s = 0.0;     ///< 0: no limit
  long max_steps = 100000000;  ///< per advance() call
  /// Newton's matrix from System::stiff_jacobian (the contact and servo derivatives, exact where
  /// it matters and 2 nq + nz right-hand sides cheaper) when the system gives one; false: CVODE's
  /// own difference quotients.
  bool analytic_jacobian = true;
};

class CvodeIntegrator {
 public:
  CvodeIntegrator(System& system, const SimState& initial, const CvodeOptions& options);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// How an advance() ended.
  struct Advance {
    bool ok = true;
    bool guard_crossed = false;  ///< stopped at a guard crossing; `guards` lists which
    std::string error;           ///< CVODE's failure, when !ok
  };
  /// Integrates from the current time toward t_stop (never past it); `state` receives the state
  /// where it stopped: at t_stop, or at the first guard crossing before it. With `on_step`,
  /// CVODE steps one internal step at a time and hands each step's end state to it (the same
  /// steps as without: t_stop is CVODE's stop time either way).
  Advance advance(SimState& state, double t_stop,
                  const std::function<void(const SimState&)>& on_step = {});
  /// The guards that crossed at the last advance() that stopped on one.
  const std::vector<int>& crossed_guards() const { return crossed_; }
  /// Restarts from `state` after a discrete change (its mode and z may differ).
  void reset(const SimState& state);
  /// CVODE's internal steps so far (all restarts included).
  long long steps() const { return work().steps; }
  /// CVODE's counters so far, all restarts included: steps, error-test failures (rejected),
  /// right-hand sides, Jacobians, Newton matrix set-ups (factorisations), restarts at
  /// discrete changes (scheduled_stops: contact events and scheduled times alike).
  IntegratorWork work() const;

 private:
  struct Impl;
  IntegratorWork since_reset() const;
  std::unique_ptr<Impl> impl_;
  std::vector<int> crossed_;
  IntegratorWork before_reset_;
};

}  // namespace bipedsim
