#pragma once
// The run loop: integrate a System with a fixed step for a duration, hand the state to a log sink
// at the output rate, and stop with a clear message if the state stops being finite.
#include <functional>
#include <string>

#include "sim/integrator.hpp"

namespace bipedsim {

/// How to run. The duration and the output interval are made whole numbers of steps (rounded);
/// the result says what was actually used.
struct SimOptions {
  double duration_s = 1.0;
  double dt_s = 1e-4;
  IntegratorKind integrator = IntegratorKind::rk4;
  double output_rate_hz = 100.0;
};

/// The step counts implied by SimOptions: steps = round(duration / dt) and an output sample every
/// round(1 / (rate dt)) steps (at least 1). Throws InputError for non-positive or non-finite
/// values, or a duration shorter than one step.
struct StepPlan {
  long long steps = 0;
  long long steps_per_output = 1;
  double duration_s = 0.0;     ///< steps * dt: the duration actually simulated
  double output_rate_hz = 0.0; ///< 1 / (steps_per_output * dt): the rate actually logged
  std::string note;            ///< says what was rounded, empty when nothing was
};
StepPlan plan_steps(const SimOptions& options);

/// What a run did.
struct SimResult {
  bool completed = false;  ///< reached the end time
  bool diverged = false;   ///< stopped because the state was no longer finite
  long long steps = 0;     ///< steps taken (the step that diverged included)
  long long samples = 0;   ///< states handed to the log sink
  double end_time_s = 0.0; ///< time of the last finite state
  double wall_time_s = 0.0;
  StepPlan plan;
  std::string message;     ///< one line for a person: what happened
};

/// Receives the state at every output sample (the initial state first, then every
/// steps_per_output steps, and the final state). On divergence it also receives the last finite
/// state, if that was not a sample already.
using LogSink = std::function<void(const SimState&)>;

/// Integrates `system` from `state` (its time_s is the start time) for options.duration_s, in
/// place. Returns when done or when q, qd or z holds a NaN or infinity: then the message names
/// the first bad coordinate and the time, and `state` is the last finite state.
SimResult simulate(System& system, SimState& state, const SimOptions& options,
                   const LogSink& sink);

}  // namespace bipedsim
