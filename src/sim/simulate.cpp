#include "sim/simulate.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "model/input_error.hpp"

namespace bipedsim {

StepPlan plan_steps(const SimOptions& options) {
  const double dt = options.dt_s;
  if (!std::isfinite(dt) || dt <= 0.0)
    throw InputError(fmt::format("time step dt_s must be a positive number, got {}", dt));
  if (!std::isfinite(options.duration_s) || options.duration_s <= 0.0)
    throw InputError(
        fmt::format("duration_s must be a positive number, got {}", options.duration_s));
  if (!std::isfinite(options.output_rate_hz) || options.output_rate_hz <= 0.0)
    throw InputError(
        fmt::format("output rate_hz must be a positive number, got {}", options.output_rate_hz));
  const double ratio = options.duration_s / dt;
  if (ratio < 0.5)
    throw InputError(fmt::format("duration_s = {} is shorter than one step (dt_s = {})",
                                 options.duration_s, dt));
  if (ratio > 1e15) throw InputError("duration_s / dt_s is too many steps");

  StepPlan plan;
  plan.steps = std::llround(ratio);
  plan.duration_s = static_cast<double>(plan.steps) * dt;
  const double per_output = 1.0 / (options.output_rate_hz * dt);
  plan.steps_per_output = std::max<long long>(1, std::llround(std::min(per_output, 1e15)));
  plan.output_rate_hz = 1.0 / (static_cast<double>(plan.steps_per_output) * dt);

  // Rounding that changes a value by more than a few ulps is worth telling.
  auto changed = [](double a, double b) { return std::abs(a - b) > 1e-9 * std::abs(b); };
  if (changed(plan.duration_s, options.duration_s))
    plan.note += fmt::format("duration rounded to {} steps of {} s = {} s; ", plan.steps, dt,
                             plan.duration_s);
  if (changed(plan.output_rate_hz, options.output_rate_hz))
    plan.note += fmt::format("output rate rounded to one sample every {} steps = {} Hz; ",
                             plan.steps_per_output, plan.output_rate_hz);
  if (!plan.note.empty()) plan.note.resize(plan.note.size() - 2);
  return plan;
}

namespace {

/// Index of the first non-finite entry, -1 if all finite.
int first_bad(const VecX& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return static_cast<int>(i);
  return -1;
}

}  // namespace

SimResult simulate(System& system, SimState& state, const SimOptions& options,
                   const LogSink& sink) {
  const auto wall_start = std::chrono::steady_clock::now();
  SimResult result;
  result.plan = plan_steps(options);
  const StepPlan& plan = result.plan;
  const int nq = system.nq(), nz = system.nz();
  if (state.q.size() != nq || state.qd.size() != nq || state.z.size() != nz)
    throw InputError(fmt::format("initial state has sizes q {}, qd {}, z {}; the system needs "
                                 "q {}, qd {}, z {}",
                                 state.q.size(), state.qd.size(), state.z.size(), nq, nq, nz));

  FixedStepIntegrator integrator(options.integrator, nq, nz);
  const double t0 = state.time_s;
  const double dt = options.dt_s;
  SimState last_good = state;  // sized once; copies below do not allocate
  auto emit = [&](const SimState& s) {
    if (sink) sink(s);
    ++result.samples;
  };

  auto finish_wall = [&] {
    result.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };

  // A bad initial state is an input problem, not a divergence.
  for (const auto* part : {&state.q, &state.qd, &state.z})
    if (first_bad(*part) >= 0) throw InputError("initial state is not finite");

  emit(state);
  bool last_emitted = true;
  for (long long i = 1; i <= plan.steps; ++i) {
    last_good.time_s = state.time_s;
    last_good.q = state.q;
    last_good.qd = state.qd;
    last_good.z = state.z;
    integrator.step(system, state, dt);
    // Time from the step count, not accumulated: no drift, and the end time is exact.
    state.time_s = t0 + static_cast<double>(i) * dt;
    result.steps = i;

    int bad = first_bad(state.q);
    std::string what;
    if (bad >= 0) {
      what = fmt::format("coordinate '{}' = {}", system.coordinate_name(bad), state.q[bad]);
    } else if ((bad = first_bad(state.qd)) >= 0) {
      what = fmt::format("velocity of '{}' = {}", system.coordinate_name(bad), state.qd[bad]);
    } else if ((bad = first_bad(state.z)) >= 0) {
      what = fmt::format("state '{}' = {}", system.extra_state_name(bad), state.z[bad]);
    }
    if (!what.empty()) {
      if (!last_emitted) emit(last_good);
      state.time_s = last_good.time_s;
      state.q = last_good.q;
      state.qd = last_good.qd;
      state.z = last_good.z;
      result.diverged = true;
      result.end_time_s = last_good.time_s;
      result.message = fmt::format(
          "diverged at t = {:.6g} s (step {}): {}; the log stops at the last finite state, "
          "t = {:.6g} s",
          t0 + static_cast<double>(i) * dt, i, what, last_good.time_s);
      finish_wall();
      return result;
    }

    last_emitted = (i % plan.steps_per_output == 0) || i == plan.steps;
    if (last_emitted) emit(state);
  }
  result.completed = true;
  result.end_time_s = state.time_s;
  result.message = fmt::format("completed {} steps to t = {:.6g} s", plan.steps, state.time_s);
  if (!plan.note.empty()) result.message += " (" + plan.note + ")";
  finish_wall();
  return result;
}

}  // namespace bipedsim
