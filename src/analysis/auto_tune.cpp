#include "analysis/auto_tune.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "analysis/sweep.hpp"
#include "core/input_error.hpp"
#include "scenario/runner.hpp"

namespace bipedsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The integration settings of the verification run: half the step, or CVODE's tolerances / 10.
RigIntegration finer(RigIntegration s) {
  if (s.integrator == IntegratorKind::cvode) {
    s.cvode.rtol /= 10.0;
    s.cvode.atol /= 10.0;
  } else {
    s.dt_s /= 2.0;
  }
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Requirements

namespace {

RequirementCheck make_check(const std::string& name, double limit, double value, double tighten,
                            double floor, bool completed) {
  RequirementCheck c;
  c.name = name;
  c.limit = limit * tighten;
  c.value = value;
  c.pass = completed && std::isfinite(value) && value <= c.limit;
  if (!c.pass)
    c.violation = completed && std::isfinite(value)
                      ? std::max(0.0, value - c.limit) / std::max(std::abs(limit), floor)
                      : 10.0;
  return c;
}

}  // namespace

bool ServoRequirements::any() const {
  return max_overshoot_pct || max_settling_s || max_rise_s || max_steady_state_error_rad ||
         max_torque_Nm;
}
bool GroundRequirements::any() const { return max_sink_m || no_bounce || max_settling_s; }
bool FrictionRequirements::any() const {
  return max_slide_m || max_final_slide_m || max_settling_s;
}

std::vector<RequirementCheck> check(const ServoRigResult& r, const ServoRequirements& q,
                                    double tighten) {
  const bool ok = r.sim.completed;
  std::vector<RequirementCheck> c;
  if (q.max_overshoot_pct)
    c.push_back(make_check("max_overshoot_pct", *q.max_overshoot_pct, r.info.overshoot_pct, tighten, 1.0, ok));
  if (q.max_settling_s) {
    RequirementCheck s =
        make_check("max_settling_s", *q.max_settling_s, r.info.settling_time_s, tighten, 0.01, ok);
    // Not settled within the run: as if it settled at the end, plus how far outside the band it
    // ends (a slope for the search toward gains that do settle).
    if (ok && !std::isfinite(r.info.settling_time_s) && r.info.settling_band > 0.0) {
      const double end = r.response.values.empty() || r.response.values[0].empty()
                             ? 0.0
                             : r.response.values[0].back();
      s.violation = std::max(0.0, end - s.limit) / std::max(*q.max_settling_s, 0.01) + 1.0 +
                    std::abs(r.info.end_value - r.info.final_value) / r.info.settling_band;
    }
    c.push_back(s);
  }
  if (q.max_rise_s)
    c.push_back(make_check("max_rise_s", *q.max_rise_s, r.info.rise_time_s, tighten, 0.01, ok));
  if (q.max_steady_state_error_rad)
    c.push_back(make_check("max_steady_state_error_rad", *q.max_steady_state_error_rad,
                           std::abs(r.info.steady_state_error), tighten, 1e-4, ok));
  if (q.max_torque_Nm)
    c.push_back(make_check("max_torque_Nm", *q.max_torque_Nm, r.peak_torque_Nm, tighten, 1.0, ok));
  return c;
}

std::vector<RequirementCheck> check(const GroundRigResult& r, const GroundRequirements& q,
                                    double tighten) {
  const bool ok = r.sim.completed;
  std::vector<RequirementCheck> c;
  if (q.max_sink_m) c.push_back(make_check("max_sink_m", *q.max_sink_m, r.max_sink_m, tighten, 1e-4, ok));
  if (q.no_bounce) {
    // Value: the bounces (liftoffs that rose more than kBounceHeight_m); the violation is how
    // high it rose, in bounce heights (a slope for the search).
    RequirementCheck b;
    b.name = "no_bounce";
    b.limit = 0.0;
    b.value = static_cast<double>(r.bounces);
    // The search (tighten < 1) asks for more than the definition: no liftoff at all after the
    // touchdown, so the answer does not sit on the 1 mm edge of the bounce definition.
    b.pass = ok && r.bounces == 0 && (tighten >= 1.0 || r.liftoffs == 0);
    if (!b.pass) b.violation = ok ? 1.0 + r.max_rise_after_touchdown_m / kBounceHeight_m : 10.0;
    c.push_back(b);
  }
  if (q.max_settling_s)
    c.push_back(make_check("max_settling_s", *q.max_settling_s, r.settling_time_s, tighten, 0.01, ok));
  return c;
}

std::vector<RequirementCheck> check(const FrictionRigResult& r, const FrictionRequirements& q,
                                    double tighten) {
  const bool ok = r.sim.completed;
  std::vector<RequirementCheck> c;
  if (q.max_slide_m) c.push_back(make_check("max_slide_m", *q.max_slide_m, r.max_slide_m, tighten, 1e-4, ok));
  if (q.max_final_slide_m)
    c.push_back(make_check("max_final_slide_m", *q.max_final_slide_m, std::abs(r.final_slide_m),
                           tighten, 1e-4, ok));
  if (q.max_settling_s)
    c.push_back(make_check("max_settling_s", *q.max_settling_s, r.settling_time_s, tighten, 0.01, ok));
  return c;
}

bool all_pass(const std::vector<RequirementCheck>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const auto& c) { return c.pass; });
}

// ---------------------------------------------------------------------------------------------
// Costs

double servo_cost(const ServoRig& rig, const ServoRigResult& r, double w) {
  const double settle = std::isfinite(r.info.settling_time_s) ? r.info.settling_time_s : rig.sim.duration_s;
  return settle + w * r.peak_torque_Nm / (rig.mass_kg * 9.81 * rig.length_m);
}
double ground_cost(const GroundRig& rig, const GroundRigResult& r, double w) {
  const double settle = std::isfinite(r.settling_time_s) ? r.settling_time_s : rig.sim.duration_s;
  return settle + w * r.peak_force_N / (rig.mass_kg * 9.81);
}
double friction_cost(const FrictionRig& rig, const FrictionRigResult& r, double w) {
  const double settle = std::isfinite(r.settling_time_s) ? r.settling_time_s : rig.sim.duration_s;
  return settle + w * r.peak_friction_N / std::abs(rig.force_N);
}


// ---------------------------------------------------------------------------------------------
// Printed gains

std::string gain_text(double gain) { return fmt::format("{:.{}g}", gain, kGainDigits); }

PidGains printed_gains(const PidGains& gains) {
  const auto printed = [](double v) {
    if (!std::isfinite(v)) return v;
    const std::string text = gain_text(v);
    double parsed = v;
    std::from_chars(text.data(), text.data() + text.size(), parsed);
    return parsed;
  };
  return {printed(gains.kp), printed(gains.kd), printed(gains.ki)};
}

// ---------------------------------------------------------------------------------------------
// Automatic tuning

namespace {

struct Outcome {
  bool completed = false;
  double cost = kNaN;
  std::vector<RequirementCheck> checks;  ///< limits * tighten
  std::vector<RequirementCheck> given;   ///< the same run, limits as given
};
// Simulates the rig with these gains: `fine` for the verification settings; limits * tighten.
using Evaluate = std::function<Outcome(const PidGains&, bool fine, double tighten)>;

double penalized(const Outcome& o) {
  double p = std::isfinite(o.cost) ? o.cost : 1e3;
  for (const auto& c : o.checks) p += 10.0 * c.violation;
  if (!o.completed) p += 1e3;
  return p;
}

bool passes(const Outcome& o) { return o.completed && all_pass(o.checks); }
bool passes_as_given(const Outcome& o) { return o.completed && all_pass(o.given); }

std::string describe(const PidGains& g) {
  return fmt::format("kp {}, kd {}, ki {}", gain_text(g.kp), gain_text(g.kd), gain_text(g.ki));
}

std::string value_text(const RequirementCheck& c) {
  if (std::isfinite(c.value)) return fmt::format("{:.4g}", c.value);
  return c.name.find("settling") != std::string::npos ? "not settled" : "undefined";
}

std::string describe(const std::vector<RequirementCheck>& checks) {
  std::string text;
  for (const auto& c : checks)
    text += fmt::format("{}{} {} (limit {:.4g}) {}", text.empty() ? "" : "; ", c.name,
                        value_text(c), c.limit, c.pass ? "met" : "MISSED");
  return text.empty() ? "no requirement" : text;
}

// The search box: log10 of the gains that start above 0 (those that start at 0 stay 0), each
// within start * 10^(+-decades).
struct GainBox {
  PidGains start;
  std::vector<int> free;  // which gains are tuned: 0 kp, 1 kd, 2 ki
  std::vector<double> x0, lower, upper;

  int size() const { return static_cast<int>(free.size()); }
  /// The gains at x, as printed (kGainDigits digits): only printable gains are simulated.
  PidGains gains_at(const std::vector<double>& x) const {
    double v[3] = {start.kp, start.kd, start.ki};
    for (int k = 0; k < size(); ++k) v[free[k]] = std::pow(10.0, std::clamp(x[k], lower[k], upper[k]));
    return printed_gains(PidGains{v[0], v[1], v[2]});
  }
};

// Checks the options (InputError located at their field) and makes the box around `start`.
GainBox gain_box(const PidGains& start, const AutoTuneOptions& options) {
  if (options.max_evaluations < 1)
    throw InputError(SourceLocation{"max_evaluations", 0, 0}, "expected at least 1 evaluation");
  if (!(options.decades > 0.0 && options.decades <= 6.0))
    throw InputError(SourceLocation{"decades", 0, 0}, "expected a number in (0, 6]");
  if (!(options.effort_weight >= 0.0 && std::isfinite(options.effort_weight)))
    throw InputError(SourceLocation{"effort_weight", 0, 0}, "expected a finite number >= 0");
  if (!(options.gain_margin >= 0.0 && options.gain_margin <= 0.5))
    throw InputError(SourceLocation{"gain_margin", 0, 0},
                     "expected a fraction of each gain in [0, 0.5], e.g. 0.05 for +-5 %");
  if (!(options.limit_tightening >= 0.0 && options.limit_tightening < 1.0))
    throw InputError(SourceLocation{"limit_tightening", 0, 0}, "expected a fraction in [0, 1)");
  GainBox box;
  box.start = start;
  const double start_values[3] = {start.kp, start.kd, start.ki};
  for (int i = 0; i < 3; ++i)
    if (start_values[i] > 0.0) box.free.push_back(i);
  if (box.free.empty())
    throw InputError(SourceLocation{"gains", 0, 0},
                     "every starting gain is 0; give a positive kp, kd or ki to start from "
                     "(a gain that starts at 0 stays 0)");
  for (int i : box.free) {
    box.x0.push_back(std::log10(start_values[i]));
    box.lower.push_back(box.x0.back() - options.decades);
    box.upper.push_back(box.x0.back() + options.decades);
  }
  return box;
}

// The margin set of gains g: the 2^n corners of the box g_i (1 +- margin) of the tuned gains.
// Corners rather than one gain at a time: a requirement monotone in each gain is worst at a
// corner, often one where gains move in opposite directions (overshoot grows with kp and falls
// with kd), which one-at-a-time perturbations never try; for 3 gains that is 8 runs, not 6.
struct Corner {
  PidGains gains;
  std::string where;  // "kp +5 %, kd -5 %, ki +5 %"
};

std::vector<Corner> margin_corners(const GainBox& box, const PidGains& g, double margin) {
  static constexpr const char* kNames[3] = {"kp", "kd", "ki"};
  const int n = box.size();
  std::vector<Corner> corners;
  for (int mask = 0; mask < (1 << n); ++mask) {
    double v[3] = {g.kp, g.kd, g.ki};
    std::string where;
    for (int k = 0; k < n; ++k) {
      const bool up = (mask >> k & 1) != 0;
      v[box.free[k]] *= up ? 1.0 + margin : 1.0 - margin;
      where += fmt::format("{}{} {}{:g} %", where.empty() ? "" : ", ", kNames[box.free[k]],
                           up ? "+" : "-", 100.0 * margin);
    }
    corners.push_back({PidGains{v[0], v[1], v[2]}, where});
  }
  return corners;
}

// One point of a search: its run, and with a margin the runs of its corners.
struct Trial {
  std::vector<double> x;
  PidGains gains;
  Outcome outcome;
  std::vector<Outcome> corners;  // margin_corners order; empty when not simulated
  double score = 0.0;            // penalized; the worst over the corners when they ran
  bool feasible = false;         // tightened limits met (and at every corner, with a margin)
};

// The trials of a search, run with the requirements tightened. With a margin, each point's
// score is the worst penalized cost over its margin set; the corners of a point whose own run
// already scores worse than the best point with its corners are not simulated (its worst
// cannot be better), and such a point is not feasible.
struct Trials {
  Trials(const GainBox& b, const Evaluate& e, double tighten_limits, double gain_margin,
         const std::atomic<bool>* cancel_flag)
      : box(b), evaluate(e), tighten(tighten_limits), margin(gain_margin), cancel(cancel_flag) {}
  const GainBox& box;
  const Evaluate& evaluate;
  double tighten = 1.0;
  double margin = 0.0;
  const std::atomic<bool>* cancel = nullptr;
  std::vector<Trial> list;
  int simulations = 0;
  double best_with_corners = std::numeric_limits<double>::infinity();

  bool cancelled() const { return cancel != nullptr && cancel->load(); }
  void stop_if_cancelled() const {
    if (cancelled())
      throw AutoTuneCancelled(fmt::format("auto-tune cancelled after {} simulations", simulations));
  }
  double run(const std::vector<double>& x) {
    stop_if_cancelled();
    Trial t;
    t.x = x;
    t.gains = box.gains_at(x);
    t.outcome = evaluate(t.gains, false, tighten);
    ++simulations;
    t.score = penalized(t.outcome);
    t.feasible = passes(t.outcome);
    if (margin > 0.0) {
      if (t.score < best_with_corners) {
        run_corners(t);
        best_with_corners = std::min(best_with_corners, t.score);
      } else {
        t.feasible = false;
      }
    }
    list.push_back(std::move(t));
    return list.back().score;
  }
  void run_corners(Trial& t) {
    const std::vector<Corner> corners = margin_corners(box, t.gains, margin);
    t.corners.resize(corners.size());
    for_each_in_parallel(corners.size(), 0, [&](std::size_t i) {
      t.corners[i] = evaluate(corners[i].gains, false, tighten);
    });
    simulations += static_cast<int>(corners.size());
    for (const Outcome& c : t.corners) {
      t.score = std::max(t.score, penalized(c));
      t.feasible = t.feasible && passes(c);
    }
  }
  int count() const { return simulations; }
  /// The most simulations one more point can take.
  int per_point() const { return margin > 0.0 ? 1 + (1 << box.size()) : 1; }
  bool any_feasible() const {
    return std::any_of(list.begin(), list.end(), [](const Trial& t) { return t.feasible; });
  }
  /// The lowest score; with a margin, of the points that meet the requirements themselves and
  /// whose corners ran, if any (what is missed is then where in the margin set).
  const Trial* best() const {
    const Trial* b = nullptr;
    for (const auto& t : list)
      if (b == nullptr || t.score < b->score) b = &t;
    const Trial* centred = nullptr;
    for (const auto& t : list)
      if (!t.corners.empty() && passes(t.outcome) && (centred == nullptr || t.score < centred->score))
        centred = &t;
    return centred != nullptr ? centred : b;
  }
};

// Start design: the start, the 2n points half the box away along each axis, and the 2^n corners
// of the half box: a coarse look at the whole box before the local search. Returns its size.
std::size_t run_start_design(Trials& trials, double decades, int budget) {
  const GainBox& box = trials.box;
  const int n = box.size();
  std::vector<std::vector<double>> design{box.x0};
  const double h = decades / 2.0;
  for (int k = 0; k < n; ++k)
    for (double sign : {-1.0, 1.0}) {
      auto x = box.x0;
      x[k] += sign * h;
      design.push_back(x);
    }
  for (int mask = 0; mask < (1 << n); ++mask) {
    auto x = box.x0;
    for (int k = 0; k < n; ++k) x[k] += (mask >> k & 1 ? h : -h);
    design.push_back(x);
  }
  for (const auto& x : design) {
    if (trials.count() >= budget) break;
    trials.run(x);
  }
  return trials.list.size();
}

// One run of NLopt's Subplex (derivative-free: settling time is not smooth in the gains) on the
// trials' score from x, steps of `initial_step` decades at first, until one more point could
// take trials.count() past `budget` simulations, or it converges.
void subplex(Trials& trials, std::vector<double> x, double initial_step, int budget) {
  const GainBox& box = trials.box;
  nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(box.size()));
  opt.set_lower_bounds(box.lower);
  opt.set_upper_bounds(box.upper);
  opt.set_maxeval(std::max(1, budget - trials.count()));
  opt.set_xtol_abs(1e-3);  // decades of gain
  opt.set_ftol_rel(1e-6);
  opt.set_initial_step(initial_step);
  struct Data {
    Trials* trials;
    int budget;
  } data{&trials, budget};
  auto objective = [](const std::vector<double>& point, std::vector<double>&, void* d) {
    auto* data = static_cast<Data*>(d);
    if (data->trials->cancelled() ||
        data->trials->count() + data->trials->per_point() > data->budget)
      throw nlopt::forced_stop();
    return data->trials->run(point);
  };
  opt.set_min_objective(objective, &data);
  double f = 0.0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    // The best point so far stands (we keep every trial ourselves).
  } catch (const nlopt::forced_stop&) {
  } catch (const std::invalid_argument&) {
  }
  trials.stop_if_cancelled();  // (NLopt turns an exception of the objective into its own)
}

// Local searches from the best design points, until the budget is spent or a feasible point
// was refined. Returns how many ran.
int run_local_searches(Trials& trials, std::size_t design_size, double decades, int budget) {
  const int n = trials.box.size();
  std::vector<std::size_t> order(design_size);
  for (std::size_t i = 0; i < design_size; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return trials.list[a].score < trials.list[b].score;
  });
  int local_runs = 0;
  for (std::size_t i = 0; i < order.size() && local_runs < 3; ++i) {
    if (budget - trials.count() < 2 * n + 2) break;
    subplex(trials, trials.list[order[i]].x, decades / 4.0, budget);
    ++local_runs;
    if (trials.any_feasible()) break;
  }
  return local_runs;
}

// The feasible trials, cheapest first (by score: the worst cost over the margin set, if any).
std::vector<const Trial*> candidates(const Trials& trials) {
  std::vector<const Trial*> feasible;
  for (const auto& t : trials.list)
    if (t.feasible) feasible.push_back(&t);
  std::stable_sort(feasible.begin(), feasible.end(),
                   [](const Trial* a, const Trial* b) { return a->score < b->score; });
  return feasible;
}

// Whether requirement check a is worse than b: missed before met, then by how far it misses,
// then by the smaller slack (limit - value).
bool worse(const RequirementCheck& a, const RequirementCheck& b) {
  if (a.pass != b.pass) return !a.pass;
  if (!a.pass) return a.violation > b.violation;
  return a.limit - a.value < b.limit - b.value;
}

// The requirements (limits as given) and the cost over a trial's margin set (its corners ran).
MarginReport margin_report(const GainBox& box, const Trial& t, double margin) {
  const std::vector<Corner> corners = margin_corners(box, t.gains, margin);
  MarginReport m;
  m.fraction = margin;
  m.set = fmt::format("the gains and the {} corners of each tuned gain x (1 +- {:g})",
                      corners.size(), margin);
  m.runs = static_cast<int>(t.corners.size());
  m.cost = t.outcome.cost;
  m.worst_cost = t.outcome.cost;
  m.worst_cost_where = "the gains";
  m.pass = passes_as_given(t.outcome);
  for (std::size_t r = 0; r < t.outcome.given.size(); ++r) {
    const RequirementCheck* worst = &t.outcome.given[r];
    std::string where = "the gains";
    for (std::size_t i = 0; i < t.corners.size(); ++i)
      if (worse(t.corners[i].given[r], *worst)) {
        worst = &t.corners[i].given[r];
        where = corners[i].where;
      }
    const double slack = std::isfinite(worst->value) ? worst->limit - worst->value : kNaN;
    m.checks.push_back({worst->name, worst->limit, worst->value, slack, where, worst->pass});
  }
  for (std::size_t i = 0; i < t.corners.size(); ++i) {
    const Outcome& c = t.corners[i];
    m.pass = m.pass && passes_as_given(c);
    if (!(c.cost <= m.worst_cost)) {  // (a NaN cost, of a failed run, is the worst)
      m.worst_cost = c.cost;
      m.worst_cost_where = corners[i].where;
    }
  }
  return m;
}

// What the worst requirement over a margin set is: "max_overshoot_pct 2.13 (limit 2) at kp +5 %".
std::string margin_failure(const MarginReport& m) {
  std::string missed;
  for (const MarginCheck& c : m.checks)
    if (!c.pass)
      missed += fmt::format("{}{} {} (limit {:.4g}) at {}", missed.empty() ? "" : ", ", c.name,
                            std::isfinite(c.worst_value) ? fmt::format("{:.4g}", c.worst_value)
                                                         : std::string("undefined"),
                            c.limit, c.where);
  return missed.empty() ? "a run of its margin set did not complete" : missed;
}

// Verifies the best feasible candidates with the finer settings (limits as given); the first
// that passes there, and as given at the gains and every corner, is the answer (report.found).
// Returns what failed, in words.
std::string verify_candidates(const Trials& trials, int count, const Evaluate& evaluate,
                              AutoTuneReport& report) {
  const std::vector<const Trial*> list = candidates(trials);
  std::string rejected;
  for (std::size_t i = 0; i < list.size() && static_cast<int>(i) < count; ++i) {
    trials.stop_if_cancelled();
    const Trial& t = *list[i];
    const Outcome fine = evaluate(t.gains, true, 1.0);
    report.verification_runs += 1;
    std::optional<MarginReport> margin;
    if (trials.margin > 0.0) margin = margin_report(trials.box, t, trials.margin);
    const bool given_ok = passes_as_given(t.outcome) && (!margin || margin->pass);
    if (given_ok && passes_as_given(fine)) {
      report.found = true;
      report.gains = t.gains;
      report.cost = t.outcome.cost;
      report.checks = t.outcome.given;
      report.margin = margin;
      report.verification = fmt::format(
          "simulated with the given settings: {}; again with finer integration: {}",
          describe(t.outcome.given), describe(fine.given));
      report.message = fmt::format("gains found: {} (cost {:.4g})", describe(t.gains), t.outcome.cost);
      return rejected;
    }
    rejected += fmt::format("{}{} failed on re-simulation ({})", rejected.empty() ? "" : "; ",
                            describe(t.gains),
                            !given_ok ? (margin ? margin_failure(*margin) : describe(t.outcome.given))
                                      : "finer integration: " + describe(fine.given));
  }
  return rejected;
}

// Nothing verified: reports the best attempt as it is, with the limits as given, and with a
// margin which requirement it missed at which gains.
void report_best_attempt(const Trials& trials, const std::string& rejected, double decades,
                         AutoTuneReport& report) {
  const Trial& best = *trials.best();
  report.gains = best.gains;
  report.cost = best.outcome.cost;
  report.checks = best.outcome.given;
  report.verification =
      !rejected.empty() ? rejected
      : trials.margin > 0.0
          ? "no candidate met the requirements at every corner of its margin set during the search"
          : "no candidate met the requirements during the search";
  std::string missed;
  for (const auto& c : best.outcome.given)
    if (!c.pass)
      missed += fmt::format("{}{} {} (limit {:.4g})", missed.empty() ? "" : ", ", c.name,
                            value_text(c), c.limit);
  if (!best.outcome.completed)
    missed = "the run did not complete" + (missed.empty() ? "" : ": " + missed);
  if (missed.empty() && !best.corners.empty()) {
    report.margin = margin_report(trials.box, best, trials.margin);
    if (!report.margin->pass)
      missed = fmt::format("them within +-{:g} % of each gain: {}", 100.0 * trials.margin,
                           margin_failure(*report.margin));
  }
  report.message = fmt::format(
      "no gains found meeting the requirements{} in {} simulations (search box: each starting "
      "gain x 10^+-{}); best attempt {} misses {}",
      trials.margin > 0.0 ? fmt::format(" within +-{:g} % of each gain", 100.0 * trials.margin)
                          : "",
      report.evaluations, decades, describe(best.gains),
      missed.empty() ? "them only within the search's tightened limits" : missed);
}

AutoTuneReport search(const PidGains& start, const AutoTuneOptions& options,
                      const Evaluate& evaluate, const std::atomic<bool>* cancel) {
  const GainBox box = gain_box(start, options);
  const double tighten = 1.0 - options.limit_tightening;
  Trials trials(box, evaluate, tighten, 0.0, cancel);
  const int budget = options.max_evaluations;
  const std::size_t design_size = run_start_design(trials, options.decades, budget);
  const int local_runs = run_local_searches(trials, design_size, options.decades, budget);

  AutoTuneReport report;
  report.start = start;
  const int n = box.size();
  report.algorithm = fmt::format(
      "{}-point start design, then NLopt LN_SBPLX (Subplex) on log10 of {} in [start/10^{}, "
      "start*10^{}]; {} local run{}; requirements tightened by {:.3g} % during the search",
      design_size, n == 3 ? "kp, kd, ki" : std::to_string(n) + " gains", options.decades,
      options.decades, local_runs, local_runs == 1 ? "" : "s", 100.0 * options.limit_tightening);
  // With a margin: Subplex on again from the cheapest feasible point, on the worst penalized
  // cost over each point's margin set. (Nothing feasible without it: nothing with it either.)
  Trials margined(box, evaluate, tighten, options.gain_margin, cancel);
  const bool with_margin = options.gain_margin > 0.0 && trials.any_feasible();
  if (with_margin) {
    const double step = 4.0 * std::log10(1.0 + options.gain_margin);  // two margin boxes
    subplex(margined, candidates(trials).front()->x, step, budget);
    report.margin_evaluations = margined.count();
    report.algorithm += fmt::format(
        "; then Subplex from the cheapest on the worst cost over the {} corners of the gains x "
        "(1 +- {:g}), {} simulations",
        1 << n, options.gain_margin, margined.count());
  }
  report.evaluations = trials.count() + margined.count();
  const Trials& final_trials = with_margin ? margined : trials;
  const std::string rejected =
      verify_candidates(final_trials, options.verify_candidates, evaluate, report);
  if (!report.found) report_best_attempt(final_trials, rejected, options.decades, report);
  return report;
}

}  // namespace

namespace {

// auto_tune_* for any rig: `run` simulates it, `cost` scores a run.
template <class AutoResult, class Rig, class Req, class Run, class Cost>
AutoResult auto_tune_rig(const Rig& rig, const Req& req, const AutoTuneOptions& options,
                         const AutoTuneControl& control, Run run, Cost cost) {
  (void)run(rig);  // validates every parameter before the search
  const int most = options.max_evaluations * (options.gain_margin > 0.0 ? 2 : 1) +
                   std::max(0, options.verify_candidates);
  std::atomic<int> done{0};
  auto evaluate = [&](const PidGains& g, bool fine, double tighten) {
    Rig r = rig;
    r.gains = g;
    if (fine) r.sim = finer(r.sim);
    const auto res = run(r);
    Outcome o{res.sim.completed, cost(r, res, options.effort_weight), check(res, req, tighten),
              check(res, req, 1.0)};
    if (control.progress) control.progress(++done, most);
    return o;
  };
  AutoResult out;
  out.report = search(rig.gains, options, evaluate, control.cancel);
  out.rig = rig;
  out.rig.gains = out.report.gains;
  out.result = run(out.rig);
  return out;
}

}  // namespace

ServoAutoResult auto_tune_servo(const ServoRig& rig, const ServoRequirements& req,
                                const AutoTuneOptions& options, const AutoTuneControl& control) {
  return auto_tune_rig<ServoAutoResult>(rig, req, options, control, run_servo_rig, servo_cost);
}

GroundAutoResult auto_tune_ground(const GroundRig& rig, const GroundRequirements& req,
                                  const AutoTuneOptions& options,
                                  const AutoTuneControl& control) {
  return auto_tune_rig<GroundAutoResult>(rig, req, options, control, run_ground_rig, ground_cost);
}

FrictionAutoResult auto_tune_friction(const FrictionRig& rig, const FrictionRequirements& req,
                                      const AutoTuneOptions& options,
                                      const AutoTuneControl& control) {
  return auto_tune_rig<FrictionAutoResult>(rig, req, options, control, run_friction_rig,
                                           friction_cost);
}

namespace {

template <class Rig, class Result, class Req, class AutoTune, class Run>
RigRun<Rig, Result> run_or_tune_with(const Rig& rig, const Req& req,
                                     const std::optional<AutoTuneOptions>& tune,
                                     const AutoTuneControl& control, AutoTune auto_tune, Run run) {
  if (!tune) return {rig, run(rig), std::nullopt};
  auto tuned = auto_tune(rig, req, *tune, control);
  return {std::move(tuned.rig), std::move(tuned.result), std::move(tuned.report)};
}

}  // namespace

RigRun<ServoRig, ServoRigResult> run_or_tune(const ServoRig& rig, const ServoRequirements& req,
                                             const std::optional<AutoTuneOptions>& tune,
                                             const AutoTuneControl& control) {
  return run_or_tune_with<ServoRig, ServoRigResult>(rig, req, tune, control, auto_tune_servo,
                                                    run_servo_rig);
}

RigRun<GroundRig, GroundRigResult> run_or_tune(const GroundRig& rig,
                                               const GroundRequirements& req,
                                               const std::optional<AutoTuneOptions>& tune,
                                               const AutoTuneControl& control) {
  return run_or_tune_with<GroundRig, GroundRigResult>(rig, req, tune, control, auto_tune_ground,
                                                      run_ground_rig);
}

RigRun<FrictionRig, FrictionRigResult> run_or_tune(const FrictionRig& rig,
                                                   const FrictionRequirements& req,
                                                   const std::optional<AutoTuneOptions>& tune,
                                                   const AutoTuneControl& control) {
  return run_or_tune_with<FrictionRig, FrictionRigResult>(rig, req, tune, control,
                                                          auto_tune_friction, run_friction_rig);
}

}  // namespace bipedsim
