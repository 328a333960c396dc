#pragma once
// Where a run's integration work went: counts an integrator and the run loop keep, for
// summary.json and the benches (which of a gait's steps are waste: rejected trials, located
// events, stops at scheduled times, linearisations while the contact set holds).

namespace bipedsim {

/// Counts over one run. For CVODE they are its own counters summed over its restarts
/// (CVodeGetNum*); for the fixed-step integrators every step the integrator took, whatever it
/// was for.
struct IntegratorWork {
  long long steps = 0;             ///< steps taken (every kind below is among them)
  long long rejected_steps = 0;    ///< trials whose error test failed (taken again shorter)
  long long locate_steps = 0;      ///< re-integrations that locate a guard crossing in time
  long long sample_steps = 0;      ///< steps taken again to read dense-output samples
  long long scheduled_stops = 0;   ///< integration stopped and restarted at a scheduled time
  long long rate_evaluations = 0;  ///< right-hand sides f(t, x) the integrator evaluated
  long long linearisations = 0;    ///< Jacobians made
  long long factorisations = 0;    ///< iteration matrices factorised
};

}  // namespace bipedsim
