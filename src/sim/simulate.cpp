#include "sim/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace bipedsim {

StepPlan plan_steps(const SimOptions& options) {
  // CVODE picks its own steps; its grid is the output interval.
  const double dt = options.integrator == IntegratorKind::cvode && options.output_rate_hz > 0
                        ? 1.0 / options.output_rate_hz
                        : options.dt_s;
  if (!std::isfinite(dt) || dt <= 0.0)
    throw InputError(fmt::format("time step dt_s must be a positive number, got {}", dt));
  if (!std::isfinite(options.duration_s) || options.duration_s <= 0.0)
    throw InputError(
        fmt::format("duration_s must be a positive number, got {}", options.duration_s));
  if (!std::isfinite(options.output_rate_hz) || options.output_rate_hz <= 0.0)
    throw InputError(
        fmt::format("output rate_hz must be a positive number, got {}", options.output_rate_hz));
  const double ratio = options.duration_s / dt;
  // With error control dt is the longest step: the last one ends at the duration itself.
  const bool exact_end =
      options.integrator == IntegratorKind::rosenbrock2 && options.error_control.enabled();
  if (ratio < 0.5 && !exact_end)
    throw InputError(fmt::format("duration_s = {} is shorter than one step (dt_s = {})",
                                 options.duration_s, dt));
  if (ratio > 1e15) throw InputError("duration_s / dt_s is too many steps");

  StepPlan plan;
  plan.dt_s = dt;
  plan.steps = exact_end ? std::max<long long>(1, static_cast<long long>(std::ceil(ratio - 1e-9)))
                         : std::llround(ratio);
  plan.duration_s = exact_end ? options.duration_s : static_cast<double>(plan.steps) * dt;
  // Samples on every n-th step when the output interval is n steps (to round-off), else between
  // the steps, interpolated: the rate is the one asked for either way.
  const double per_output = std::min(1.0 / (options.output_rate_hz * dt), 1e15);
  const double whole = std::round(per_output);
  const bool aligned = whole >= 1.0 && std::abs(per_output - whole) <= 1e-9 * per_output;
  plan.steps_per_output = aligned ? static_cast<long long>(whole) : 0;
  plan.output_rate_hz = aligned ? 1.0 / (whole * dt) : options.output_rate_hz;
  const double intervals = plan.duration_s * plan.output_rate_hz;
  const double whole_intervals = std::floor(intervals + 1e-9);
  plan.samples = static_cast<long long>(std::min(whole_intervals, 1e15)) + 1 +
                 (intervals - whole_intervals > 1e-9 ? 1 : 0);

  // Rounding that changes a value by more than a few ulps is worth telling.
  auto changed = [](double a, double b) { return std::abs(a - b) > 1e-9 * std::abs(b); };
  if (changed(plan.duration_s, options.duration_s))
    plan.note += fmt::format("duration rounded to {} steps of {} s = {} s; ", plan.steps, dt,
                             plan.duration_s);
  if (!plan.note.empty()) plan.note.resize(plan.note.size() - 2);
  return plan;
}

std::string describe_integrator(const SimOptions& o) {
  if (o.integrator == IntegratorKind::cvode)
    return fmt::format("cvode rtol {:g} atol {:g}", o.cvode.rtol, o.cvode.atol);
  if (o.integrator == IntegratorKind::rosenbrock2 && o.error_control.enabled())
    return fmt::format("rosenbrock2 rtol {:g} atol {:g} (steps <= {:g} s)", o.error_control.rtol,
                       o.error_control.atol, o.dt_s);
  return fmt::format("{} dt {:g} s", to_string(o.integrator), o.dt_s);
}

namespace {

/// Index of the first non-finite entry, -1 if all finite.
int first_bad(const VecX& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return static_cast<int>(i);
  return -1;
}

/// What is wrong with a state, "" when it is finite.
std::string describe_non_finite(const System& system, const SimState& state) {
  int bad = first_bad(state.q);
  if (bad >= 0) return fmt::format("coordinate '{}' = {}", system.coordinate_name(bad), state.q[bad]);
  if ((bad = first_bad(state.qd)) >= 0)
    return fmt::format("velocity of '{}' = {}", system.coordinate_name(bad), state.qd[bad]);
  if ((bad = first_bad(state.z)) >= 0)
    return fmt::format("state '{}' = {}", system.extra_state_name(bad), state.z[bad]);
  return {};
}

// A guard counts as already past its crossing only beyond this (m or the guard's unit): a state
// located at a crossing sits within round-off of zero and must not fire the opposite event.
constexpr double kGuardTolerance = 1e-12;
// A located crossing may leave the state this far past the tolerance (m or the guard's unit).
constexpr double kLocateResidual = 1e-10;
// The shortest substep the error control takes; one this short is taken whatever its error.
constexpr double kMinSubstep_s = 1e-9;
// With error control, a substep across a kink of the right-hand side (System::smooth_branch
// differs at its ends: a ground point's force reaching zero on the no_pull ground, a foot
// starting to slip, a servo reaching its limit) is at most this long. The error estimate of a
// second-order pair does not see a jump in f's derivative well; on the no_pull walk the resting
// toes then took other contact branches than CVODE's (docs/walk_bench.md). 1e-5 s: shorter
// steps changed the walk by less than 1e-6 rad.
constexpr double kKinkStep_s = 1e-5;

// Illinois regula falsi over a bracket (a, b] of a function w with w(a) <= 0 < w(b): the secant
// point, and the update that halves the value kept at an end that stays twice running.
struct IllinoisBracket {
  double a, wa, b, wb;
  int side = 0;
  /// The secant's zero, or the middle when it falls outside (a, b).
  double next() const { return inside((a * wb - b * wa) / (wb - wa)); }
  double inside(double t) const { return t > a && t < b ? t : 0.5 * (a + b); }
  void update(double t, double w) {
    if (w > 0.0) {
      b = t;
      wb = w;
      if (side == +1) wa *= 0.5;
      side = +1;
    } else {
      a = t;
      wa = w;
      if (side == -1) wb *= 0.5;
      side = -1;
    }
  }
};

/// The hybrid machinery shared by both integrator families: guard values, applying events,
/// and the guards that are already past their crossing.
class EventKeeper {
 public:
  EventKeeper(System& system, SimResult& result, const EventSink& sink)
      : system_(system), result_(result), sink_(sink), g_(system.num_guards()) {}

  int guards() const { return static_cast<int>(g_.size()); }
  /// The guard values in state s. A step's end is the next one's start, and the locating asks
  /// again at the same state: the last state's values are kept and given again while the state
  /// (all of it: the guards may depend on any part) is the same.
  std::span<double> values(const SimState& s) {
    if (cached_ && same_state(s, cached_state_)) return g_;
    system_.guards(s, g_);
    copy_state(s, cached_state_);
    cached_ = true;
    return g_;
  }

  void apply(int guard, int direction, SimState& state) {
    system_.apply_guard(guard, state);
    ++result_.guard_events;
    if (sink_) sink_(GuardEvent{state.time_s, guard, direction}, state);
  }

  void scheduled(double time_s, SimState& state) {
    system_.apply_events_at(time_s, state);
    ++result_.scheduled_events;
  }

  /// Applies every guard already past its crossing in this state (simultaneous crossings, such
  /// as a flat foot's heel and toe). Returns how many it applied.
  int apply_violated(SimState& state) {
    int applied = 0;
    for (int pass = 0; pass < guards() + 1; ++pass) {
      const auto g = values(state);
      int found = -1, direction = 0;
      for (int i = 0; i < guards(); ++i) {
        const int d = system_.guard_direction(i, state);
        if (d != 0 && d * g[i] > kGuardTolerance) {
          found = i;
          direction = d;
          break;
        }
      }
      if (found < 0) break;
      apply(found, direction, state);
      ++applied;
    }
    return applied;
  }

 private:
  System& system_;
  SimResult& result_;
  const EventSink& sink_;
  std::vector<double> g_;
  SimState cached_state_;
  bool cached_ = false;
};

/// The output samples of a fixed-step run, at t0 + k T. A sample on a grid step's end is the state
/// there (the run loop hands it over); one inside a step is the dense output of the piece of
/// integration it falls in, so the log's rate is independent of the step: rosenbrock2's own
/// continuous extension (FixedStepIntegrator::dense_state), else the Hermite curves through the
/// piece's ends (hermite_state).
class Sampler {
 public:
  using Emit = std::function<void(const SimState&)>;
  Sampler(double t0_s, double interval_s, Emit emit, const SimState& like)
      : t0_s_(t0_s), interval_s_(interval_s), tolerance_s_(1e-9 * interval_s),
        emit_(std::move(emit)), at_(like),
        start_rates_(static_cast<int>(like.q.size()), static_cast<int>(like.z.size())),
        end_rates_(start_rates_) {}

  double next_time() const { return t0_s_ + static_cast<double>(next_) * interval_s_; }
  /// The next sample falls at time t (to round-off: t0 + k T and a grid time i dt differ by ulps).
  bool due_at(double t) const { return std::abs(next_time() - t) <= tolerance_s_; }
  /// The next sample has been handed over.
  void taken() { ++next_; }
  long long taken_count() const { return next_; }
  /// The steps taken again to read samples (the step was not the integrator's last).
  long long steps_again() const { return steps_again_; }

  /// A piece of integration from a to b, one step of length h, with b before the events at its
  /// time are applied: hands over the samples in [a, b) (one at b is the next piece's start, or
  /// the grid's). rosenbrock2's step is taken again when its last one was another trial (as in
  /// event location); the Hermite curves take the integrator's start rates at a and f(b) at b
  /// (its left limit just before b when a scheduled event, such as a trajectory knot, ends the
  /// piece).
  void piece(System& system, FixedStepIntegrator& integrator, const SimState& a,
             const SimState& b, double h, bool ends_at_schedule) {
    if (next_time() >= b.time_s - tolerance_s_) return;
    if (!describe_non_finite(system, b).empty()) return;  // the run stops here as diverged
    const bool own_extension = integrator.kind() == IntegratorKind::rosenbrock2;
    if (own_extension && !integrator.last_step_was(a.time_s, h)) {
      copy_state(a, at_);
      integrator.step(system, at_, h);
      ++steps_again_;
    } else if (!own_extension) {
      integrator.last_start_rates(start_rates_);
      system.derivatives(ends_at_schedule ? std::nextafter(b.time_s, a.time_s) : b.time_s, b,
                         end_rates_.qdd, end_rates_.zdot);
    }
    for (double t = next_time(); t < b.time_s - tolerance_s_; t = next_time()) {
      if (std::abs(t - a.time_s) <= tolerance_s_) {
        emit_(a);
      } else {
        if (own_extension)
          integrator.dense_state(a, t, at_);
        else
          hermite_state(a, start_rates_, b, end_rates_, t, at_);
        emit_(at_);
      }
      taken();
    }
  }

 private:
  double t0_s_, interval_s_, tolerance_s_;
  long long next_ = 1;  // the start's sample is handed over before the run
  long long steps_again_ = 0;
  Emit emit_;
  SimState at_;  // an interpolated sample
  StateRates start_rates_, end_rates_;  // the Hermite curves' rates at a and b
};

/// Fixed-step integration with located events. Scratch is sized once.
class FixedStepper {
 public:
  FixedStepper(System& system, const SimOptions& options, EventKeeper& keeper,
               const SimState& like, Sampler& sampler, const LogSink& steps)
      : system_(system), options_(options), keeper_(keeper), sampler_(sampler), steps_(steps),
        integrator_(options.integrator, system.nq(), system.nz()),
        start_(like), trial_(like), curve_(like), shifted_(like), g0_(keeper.guards()),
        guard_changes_(keeper.guards()), tolerance_(keeper.guards()),
        located_(keeper.guards(), 0) {}

  /// The integrator's counts with what the steps were for (rejected, locating, stopped at a
  /// scheduled time; the sampler's re-steps are the caller's to add).
  IntegratorWork work() const {
    IntegratorWork w = integrator_.work();
    w.rejected_steps = rejected_;
    w.locate_steps = locate_steps_;
    w.scheduled_stops = scheduled_stops_;
    return w;
  }

  /// Advances `state` to exactly t_target, stopping at scheduled events and guard crossings on
  /// the way. Returns "" or what went wrong.
  /// A step not cut by any event has length exactly `dt` (not t_target - t, which rounds
  /// differently), so a run paused and resumed gives the same bits as one run.
  std::string advance(SimState& state, double t_target, double dt) {
    int events = 0;
    if (proposal_ <= 0.0) proposal_ = dt;
    integrator_.renew_linearisation();
    const double t_begin = state.time_s;
    while (true) {
      events += keeper_.apply_violated(state);
      const double t_event = system_.next_event_time(state.time_s);
      const double t_stop = std::min(t_target, t_event);
      const bool whole_step = t_stop == t_target && state.time_s == t_begin;
      const double h = whole_step ? dt : t_stop - state.time_s;
      if (h > 1e-15 * std::max(1.0, std::abs(t_stop))) {
        copy_state(state, start_);
        const double taken = take_step(state, h, t_stop);
        int guard = -1, direction = 0;
        double tau = h;
        if (keeper_.guards() > 0 && locate(state, taken, guard, direction, tau)) {
          // state now holds the step from start_ to tau, just past the crossing.
          sampler_.piece(system_, integrator_, start_, state, tau, false);
          if (steps_) steps_(state);
          keeper_.apply(guard, direction, state);
          if (++events > options_.max_events_per_step)
            return fmt::format("more than {} contact events within one step at t = {:.9g} s "
                               "(events pile up: a Zeno run)",
                               options_.max_events_per_step, state.time_s);
          // A crossing located at the scheduled time the step ended at (to round-off): that
          // event is due too; next_event_time, asked strictly after it, would skip it.
          if (t_stop == t_event && state.time_s >= t_event) {
            state.time_s = t_event;
            keeper_.scheduled(t_event, state);
            ++scheduled_stops_;
          }
          continue;
        }
        sampler_.piece(system_, integrator_, start_, state, taken,
                       taken == h && t_stop == t_event);
        if (steps_) steps_(state);
        if (taken < h) continue;  // a substep: go on toward t_stop
      } else {
        state.time_s = t_stop;
      }
      if (t_stop == t_event) {
        keeper_.scheduled(t_event, state);
        ++scheduled_stops_;
        continue;
      }
      system_.after_step(state);
      return {};
    }
  }

 private:
  // One step from start_ (== state) toward t_stop, h away: the whole of it, or with error control
  // the longest substep whose error passes (tried from the proposal, shrunk on failure) and that
  // does not cross a kink of the right-hand side unless it is at most kKinkStep_s long. Leaves
  // `state` at the end of what was taken and returns its length.
  double take_step(SimState& state, double h, double t_stop) {
    const ErrorControl& control = options_.error_control;
    if (!control.enabled() || options_.integrator != IntegratorKind::rosenbrock2) {
      integrator_.step(system_, state, h);
      state.time_s = t_stop;
      return h;
    }
    double trial = std::min(h, proposal_);
    const std::uint64_t branch = system_.smooth_branch(start_.time_s, start_);
    while (true) {
      double error = integrator_.step_estimated(system_, state, trial, control);
      if (error <= 1.0) error = std::max(error, guard_error(state));
      if (trial > kKinkStep_s && system_.smooth_branch(state.time_s, state) != branch) {
        ++rejected_;  // across a kink: halved until the kink lies within a short step
        trial = std::max(0.5 * trial, kKinkStep_s);
        copy_state(start_, state);
        continue;
      }
      // The classic controller for an embedded pair of orders 2(1): h ∝ error^(-1/2).
      const double factor = std::clamp(0.9 / std::sqrt(std::max(error, 1e-12)), 0.1, 5.0);
      if (error <= 1.0 || trial <= kMinSubstep_s) {
        // A step cut short by t_stop (an event, the grid) says nothing against the longer
        // proposal: keep it.
        proposal_ = trial >= h ? std::max(proposal_, trial * factor) : trial * factor;
        if (trial >= h) {
          state.time_s = t_stop;
          return h;
        }
        state.time_s = start_.time_s + trial;
        return trial;
      }
      ++rejected_;
      trial = std::max(trial * factor, kMinSubstep_s);
      if (trial > h) trial = h;
      copy_state(start_, state);
    }
  }

  // The guards' part of a step's error (System::guard_tolerance): the largest change of a guard
  // over the error estimate's coordinates (the step's end less its embedded solution), relative
  // to the guard's tolerance. A guard depends on q alone (a contact point's height).
  double guard_error(const SimState& state) {
    bool any = false;
    for (int i = 0; i < keeper_.guards(); ++i) {
      tolerance_[i] = system_.guard_direction(i, state) == 0
                          ? std::numeric_limits<double>::infinity()
                          : system_.guard_tolerance(i, state);
      any = any || std::isfinite(tolerance_[i]);
    }
    if (!any) return 0.0;
    if (!system_.guard_changes(state, integrator_.error_q(), guard_changes_)) {
      const auto g = keeper_.values(state);
      copy_state(state, shifted_);
      shifted_.q -= integrator_.error_q();
      system_.guards(shifted_, guard_changes_);
      for (int i = 0; i < keeper_.guards(); ++i) guard_changes_[i] = g[i] - guard_changes_[i];
    }
    double error = 0.0;
    for (int i = 0; i < keeper_.guards(); ++i)
      if (std::isfinite(tolerance_[i]))
        error = std::max(error, std::abs(guard_changes_[i]) / tolerance_[i]);
    return error;
  }

  // After a step of length h from start_ to `state`: if a guard crossed, finds the earliest
  // crossing, leaves `state` integrated from start_ to just past it and returns true.
  bool locate(SimState& state, double h, int& guard, int& direction, double& tau) {
    {
      const auto g0 = keeper_.values(start_);
      std::copy(g0.begin(), g0.end(), g0_.begin());
    }
    double upper = h;  // the crossing we look for lies in (0, upper]
    bool found_any = false;
    std::fill(located_.begin(), located_.end(), 0);
    for (int round = 0; round < keeper_.guards() + 1; ++round) {
      // The violated guard with the earliest linear estimate of its crossing in (0, upper]. A
      // guard located already is violated at upper by construction: only another one, which
      // crossed earlier, moves the event (simultaneous ones are applied right after it).
      const auto g1 = keeper_.values(state);
      int best = -1;
      double best_theta = 2.0;
      for (int i = 0; i < keeper_.guards(); ++i) {
        const int d = system_.guard_direction(i, start_);
        if (d == 0 || located_[i] || d * g1[i] <= kGuardTolerance) continue;
        const double v0 = d * g0_[i], v1 = d * g1[i];
        const double theta = v0 < v1 ? std::clamp(-v0 / (v1 - v0), 0.0, 1.0) : 0.0;
        if (theta < best_theta) {
          best_theta = theta;
          best = i;
        }
      }
      if (best < 0) return found_any;
      found_any = true;
      guard = best;
      direction = system_.guard_direction(best, start_);
      upper = refine(best, direction, upper, state);
      located_[best] = 1;
      tau = upper;
      // `state` is at tau; another guard still violated there crossed earlier: look again.
    }
    return found_any;
  }

  // Illinois regula falsi on u(t) = d g(t) - kGuardTolerance over (0, b]: u(0) <= 0 < u(b), the
  // sign telling whether the state at t is past the crossing. Stops when the bracket is 1e-12 of
  // the step, or when the state at b is past the crossing by no more than kLocateResidual: the
  // guard's own round-off is near that, and asking for more only spins on a grazing crossing.
  // The first trial is where the guard crosses on the Hermite curve of the step
  // (interpolated_crossing), which leaves two or three re-integrations to do. `state` comes in
  // at b (the step's end, or the crossing located before in this step); leaves it at the
  // returned b.
  double refine(int guard, int d, double b, SimState& state) {
    // The regula falsi aims at the middle of the accepted band (0, kLocateResidual] of u, so that
    // a trial landing near the root from either side can end it.
    constexpr double kAim = 0.5 * kLocateResidual;
    auto excess_at = [&](double t, SimState& s) {
      ++locate_steps_;
      copy_state(start_, s);
      integrator_.step(system_, s, t);
      s.time_s = start_.time_s + t;
      return d * keeper_.values(s)[guard] - kGuardTolerance;
    };
    const double wa = d * g0_[guard] - kGuardTolerance - kAim;  // w = u - kAim: < 0 at a, > 0 at b
    double u = d * keeper_.values(state)[guard] - kGuardTolerance;
    if (u <= kLocateResidual) return b;
    IllinoisBracket bracket{0.0, wa, b, u - kAim};
    const double first_guess = interpolated_crossing(guard, d, b, state, wa + kAim, u);
    for (int iter = 0; iter < 100 && bracket.b - bracket.a > 1e-12 * std::max(bracket.b, 1e-9);
         ++iter) {
      const double t = iter == 0 ? bracket.inside(first_guess) : bracket.next();
      u = excess_at(t, trial_);
      if (u > 0.0) {  // past the crossing: the new b, and done when within the band
        copy_state(trial_, state);
        if (u <= kLocateResidual) {
          bracket.b = t;
          break;
        }
      }
      bracket.update(t, u - kAim);
    }
    return bracket.b;
  }

  // Where the guard crosses along the cubic Hermite curve of q through start_ (t = 0) and
  // `end` (t = b), found on that curve alone (kinematics, no integration): a first guess that
  // saves the costly re-integrations of the regula falsi most of their work. Before the crossing
  // the motion is smooth, so the curve is within O(b⁴) of the integrator's path.
  double interpolated_crossing(int guard, int d, double b, const SimState& end, double ua,
                               double ub) {
    IllinoisBracket bracket{0.0, ua, b, ub};
    auto excess_on_curve = [&](double t) {
      const double span = bracket.b;
      const double s = t / span, s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
                   h11 = s3 - s2;
      curve_.q = h00 * start_.q + (h10 * span) * start_.qd + h01 * end.q + (h11 * span) * end.qd;
      return d * keeper_.values(curve_)[guard] - kGuardTolerance;
    };
    for (int iter = 0; iter < 60 && bracket.b - bracket.a > 1e-14 * bracket.b; ++iter) {
      const double t = bracket.next();
      const double u = excess_on_curve(t);
      bracket.update(t, u);
      if (std::abs(u) < 1e-16) break;
    }
    return bracket.b;
  }

  System& system_;
  const SimOptions& options_;
  EventKeeper& keeper_;
  Sampler& sampler_;
  const LogSink& steps_;
  FixedStepIntegrator integrator_;
  SimState start_, trial_, curve_;  // curve_: a point of the Hermite curve (its q only)
  SimState shifted_;  // guard_error's: a step's end shifted by its error estimate
  std::vector<double> g0_;
  std::vector<double> guard_changes_, tolerance_;  // guard_error's scratch
  std::vector<char> located_;  // the guards locate() has refined in this step
  // The error controller's next substep, carried from grid step to grid step (0: none yet). Like
  // CVODE's history it lives in the run, not in SimState: a run resumed from a copy of its state
  // starts the controller afresh, so with error control it agrees with the uninterrupted run to
  // the tolerance, not to the bit (without error control it is bit for bit).
  double proposal_ = 0.0;
  long long rejected_ = 0, locate_steps_ = 0, scheduled_stops_ = 0;
};

// Sizes and finiteness of a run's initial state against its system; InputError else.
void check_initial_state(const System& system, const SimState& state) {
  const int nq = system.nq(), nz = system.nz(), nmode = system.nmode();
  if (state.q.size() != nq || state.qd.size() != nq || state.z.size() != nz ||
      static_cast<int>(state.mode.size()) != nmode)
    throw InputError(fmt::format("initial state has sizes q {}, qd {}, z {}, mode {}; the "
                                 "system needs q {}, qd {}, z {}, mode {}",
                                 state.q.size(), state.qd.size(), state.z.size(),
                                 state.mode.size(), nq, nq, nz, nmode));
  if (!describe_non_finite(system, state).empty())
    throw InputError("initial state is not finite: " + describe_non_finite(system, state));
}

// One run of simulate(): the output samples, the last finite state a divergence falls back to,
// and the two step loops (CVODE's, between output samples; a fixed-step integrator's, step by
// step). Each loop returns false when the run stopped early (diverged, interrupted or stopped).
class Run {
 public:
  Run(System& system, SimState& state, const SimOptions& options, const LogSink& sink,
      const EventSink& events, StopRequest stop, const LogSink& steps, SimResult& result)
      : system_(system), state_(state), options_(options), plan_(result.plan), sink_(sink),
        steps_(steps), stop_(stop), result_(result), keeper_(system, result, events),
        t0_(state.time_s), last_good_(state), last_sample_(state) {
    last_sample_.time_s = -std::numeric_limits<double>::infinity();
  }

  bool run_cvode();
  bool run_fixed_step();
  void emit(const SimState& s) {
    if (sink_) sink_(s);
    ++result_.samples;
    copy_state(s, last_sample_);
  }

 private:
  // The CVODE steps and events from the state's time to the output sample at t_sample; what made
  // the run diverge, empty when it did not. `events_done_s`: the last scheduled time applied.
  std::string cvode_interval(CvodeIntegrator& cvode, double t_sample, double& events_done_s);
  // The state and the log end at the last finite state: the start of the step that failed, or
  // a sample interpolated inside it before its failing piece.
  void stop_diverged(const std::string& what, double when) {
    if (last_sample_.time_s > last_good_.time_s) copy_state(last_sample_, last_good_);
    if (!last_emitted_ && last_good_.time_s > last_sample_.time_s) emit(last_good_);
    copy_state(last_good_, state_);
    result_.diverged = true;
    result_.end_time_s = last_good_.time_s;
    result_.message = fmt::format(
        "diverged at t = {:.6g} s: {}; the log stops at the last finite state, t = {:.6g} s",
        when, what, last_good_.time_s);
  }
  // At an output sample just emitted: stop there if asked to.
  bool stop_requested(const SimState& s) {
    const bool interrupt =
        stop_.interrupt != nullptr && stop_.interrupt->load(std::memory_order_relaxed);
    const bool stop = stop_.stop != nullptr && *stop_.stop;
    if (!interrupt && !stop) return false;
    result_.interrupted = interrupt;
    result_.stopped = !interrupt;
    result_.end_time_s = s.time_s;
    result_.message = fmt::format("{} at t = {:.6g} s; the log stops there",
                                  interrupt ? "interrupted" : "stopped as asked", s.time_s);
    return true;
  }

  System& system_;
  SimState& state_;
  const SimOptions& options_;
  const StepPlan& plan_;
  const LogSink& sink_;
  const LogSink& steps_;
  StopRequest stop_;
  SimResult& result_;
  EventKeeper keeper_;
  const double t0_;  // the start: sample and step times are t0_ + k dt
  SimState last_good_;  // sized once; copies below do not allocate
  bool last_emitted_ = true;  // last_good_ has been handed to the sink
  SimState last_sample_;      // the last state handed to the sink
};

std::string Run::cvode_interval(CvodeIntegrator& cvode, double t_sample, double& events_done_s) {
  SimState& state = state_;
  int events_here = 0;
  while (state.time_s < t_sample) {
    // An event within kEventSnap_s of where the integration stands happens there: CVODE
    // cannot take the 1e-16 s step that would separate an event time from an output sample
    // computed another way (t0 + k dt against a time read from a file).
    const double t_event = system_.next_event_time(std::max(state.time_s, events_done_s));
    if (t_event - state.time_s <= kEventSnap_s) {
      keeper_.scheduled(t_event, state);
      events_done_s = t_event;
      events_here += keeper_.apply_violated(state);
      system_.after_step(state);
      cvode.reset(state);
      continue;
    }
    // An event a round-off before the sample happens at the sample (same reason).
    const double t_stop =
        std::abs(t_event - t_sample) <= kEventSnap_s ? t_sample : std::min(t_sample, t_event);
    const auto advance = cvode.advance(state, t_stop, steps_);
    if (!advance.ok) return advance.error;
    if (std::string what = describe_non_finite(system_, state); !what.empty()) return what;
    bool changed = false;
    if (advance.guard_crossed) {
      for (int g : cvode.crossed_guards())
        keeper_.apply(g, system_.guard_direction(g, state), state);
      events_here += static_cast<int>(cvode.crossed_guards().size());
      changed = true;
    } else if (state.time_s >= t_event - kEventSnap_s) {
      keeper_.scheduled(t_event, state);
      events_done_s = t_event;
      changed = true;
    }
    if (system_.after_step(state)) changed = true;
    if (changed) {
      events_here += keeper_.apply_violated(state);
      cvode.reset(state);
    }
    if (events_here > options_.max_events_per_step)
      return fmt::format("more than {} contact events within one output interval "
                         "(events pile up: a Zeno run)", options_.max_events_per_step);
  }
  return {};
}

bool Run::run_cvode() {
  CvodeIntegrator cvode(system_, state_, options_.cvode);
  // Contacts present at the start are the caller's to set; crossings from here on are ours.
  if (keeper_.apply_violated(state_) > 0) cvode.reset(state_);
  double events_done_s = -std::numeric_limits<double>::infinity();  // scheduled, applied
  for (long long k = 1; k <= plan_.steps; ++k) {
    const double t_sample = t0_ + static_cast<double>(k) * plan_.dt_s;
    copy_state(state_, last_good_);
    std::string what = cvode_interval(cvode, t_sample, events_done_s);
    result_.steps = cvode.steps();
    result_.work = cvode.work();
    if (what.empty()) what = system_.check_state(state_);
    if (!what.empty()) {
      stop_diverged(what, state_.time_s);
      return false;
    }
    state_.time_s = t_sample;
    emit(state_);
    last_emitted_ = true;
    if (k < plan_.steps && stop_requested(state_)) return false;
  }
  return true;
}

// Every grid step's end that is a sample time, and the end of the run, are handed over as they
// are; samples between them come from the Sampler. The physical check and the stop request are
// looked at after each step that handed over a sample.
bool Run::run_fixed_step() {
  Sampler sampler(t0_, 1.0 / plan_.output_rate_hz, [this](const SimState& s) { emit(s); }, state_);
  FixedStepper stepper(system_, options_, keeper_, state_, sampler, steps_);
  // Counted however the loop ends.
  struct CountWork {
    const FixedStepper& stepper;
    const Sampler& sampler;
    IntegratorWork& out;
    ~CountWork() {
      out = stepper.work();
      out.sample_steps = sampler.steps_again();
    }
  } count_work{stepper, sampler, result_.work};
  keeper_.apply_violated(state_);
  for (long long i = 1; i <= plan_.steps; ++i) {
    copy_state(state_, last_good_);
    const long long taken_before = sampler.taken_count();
    // Time from the step count, not accumulated: no drift, and the end time is exact.
    const bool last = i == plan_.steps;
    const double t_next = last ? t0_ + plan_.duration_s : t0_ + static_cast<double>(i) * plan_.dt_s;
    // Every step is dt long (not t_next - t, which rounds differently: a run paused and resumed
    // gives the same bits), but a last step shortened to end at the duration (error control).
    const bool shortened = last && plan_.duration_s != static_cast<double>(i) * plan_.dt_s;
    const double dt = shortened ? t_next - state_.time_s : plan_.dt_s;
    std::string what = stepper.advance(state_, t_next, dt);
    result_.steps = i;
    if (what.empty()) what = describe_non_finite(system_, state_);
    const bool on_grid = sampler.due_at(t_next);
    const bool sampled = on_grid || last || sampler.taken_count() > taken_before;
    if (what.empty() && sampled) what = system_.check_state(state_);
    if (!what.empty()) {
      stop_diverged(fmt::format("(step {}) {}", i, what), t_next);
      return false;
    }
    last_emitted_ = on_grid || last;
    if (last_emitted_) emit(state_);
    if (on_grid) sampler.taken();
    if (sampled && !last && stop_requested(state_)) {
      if (!last_emitted_) emit(state_);  // the log ends where the state does
      return false;
    }
  }
  return true;
}

}  // namespace

SimResult simulate(System& system, SimState& state, const SimOptions& options,
                   const LogSink& sink, const EventSink& events,
                   StopRequest stop, const LogSink& steps) {
  const auto wall_start = std::chrono::steady_clock::now();
  SimResult result;
  result.plan = plan_steps(options);
  check_initial_state(system, state);
  Run run(system, state, options, sink, events, stop, steps, result);
  run.emit(state);
  const bool whole = options.integrator == IntegratorKind::cvode ? run.run_cvode()
                                                                 : run.run_fixed_step();
  if (whole) {
    result.completed = true;
    result.end_time_s = state.time_s;
    result.message = fmt::format("completed to t = {:.6g} s ({} {} steps, {} contact events)",
                                 state.time_s, result.steps, to_string(options.integrator),
                                 result.guard_events);
    if (!result.plan.note.empty()) result.message += " (" + result.plan.note + ")";
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace bipedsim
