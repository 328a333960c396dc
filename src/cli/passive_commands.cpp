// The passive command: parse the options, run analysis/passive_walker, print a table or JSON,
// write the plots (the same CSV + gnuplot script + PNG as the tune commands' --plot).
#include "cli/passive_commands.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "analysis/passive_walker.hpp"
#include "cli/model_warnings.hpp"
#include "cli/plot_notes.hpp"
#include "core/input_error.hpp"
#include "io/csv.hpp"
#include "io/gnuplot.hpp"
#include "io/json.hpp"
#include "scenario/scenario.hpp"

namespace bipedsim {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitNoCycle = 3;

struct PassiveArgs {
  std::string model;
  double slope_rad = 0.009;
  std::string heel_strike = "rigid";
  std::string integrator;  ///< the stance integrator as a scenario's integrator section; "": default
  PassiveWalkOptions options;
  std::string guess;
  std::string continuation;
  std::string plot;
  bool json = false;
};


std::vector<double> parse_numbers(const std::string& text, char separator, const char* option) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, separator)) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw InputError(fmt::format("{}: '{}' is not a number (in '{}')", option, item, text));
    values.push_back(v);
  }
  return values;
}

void check_slope(double slope_rad, const char* option) {
  if (!(slope_rad > 0.0) || slope_rad > kMaxSlope_rad)
    throw InputError(fmt::format("{}: slope {} rad is out of range (a passive walker needs a "
                                 "downhill slope in (0, {:.6g}] rad)",
                                 option, slope_rad, kMaxSlope_rad));
}

Json section_json(const SectionState& x) {
  Json j = Json::object();
  for (int i = 0; i < 4; ++i) j[kSectionNames[i]] = x[i];
  return j;
}

Json cycle_json(const LimitCycle& c, double slope_rad) {
  Json j;
  j["slope_rad"] = slope_rad;
  j["converged"] = c.converged;
  j["message"] = c.message;
  j["fixed_point"] = section_json(c.fixed_point);
  Json eig = Json::array();
  for (const auto& l : c.eigenvalues) eig.push_back({l.real(), l.imag()});
  j["eigenvalues"] = eig;
  j["max_abs_eigenvalue"] = c.max_abs_eigenvalue;
  j["stable"] = c.stable;
  j["step_period"] = c.step_period_s;
  j["step_length"] = c.step_length_m;
  j["speed"] = c.speed_mps;
  j["energy_lost_per_step_J"] = c.energy_lost_per_step_J;
  j["newton_iterations"] = c.iterations;
  j["residual"] = c.residual;
  return j;
}

void print_cycle(const LimitCycle& c) {
  fmt::print("{}\n", c.message);
  if (!c.converged) return;
  fmt::print("fixed point (just after heel strike):\n");
  for (int i = 0; i < 4; ++i) fmt::print("  {:<18} {:>16.10f}\n", kSectionNames[i], c.fixed_point[i]);
  fmt::print("eigenvalues of the stride-map Jacobian:\n");
  for (const auto& l : c.eigenvalues)
    fmt::print("  {:>12.6f} {:+.6f}i   |lambda| = {:.6f}\n", l.real(), l.imag(), std::abs(l));
  fmt::print("stable: {} (max |lambda| = {:.6f})\n", c.stable ? "yes" : "no", c.max_abs_eigenvalue);
  fmt::print("step period {:.6f} s, step length {:.6f} m, speed {:.6f} m/s, energy lost per step "
             "{:.6g} J\n",
             c.step_period_s, c.step_length_m, c.speed_mps, c.energy_lost_per_step_J);
}

// The limit cycle in the phase plane: one leg's (angle, rate) over a whole stride cycle — the
// stance phase, then (by the gait's symmetry) the swing phase of the same step.
CsvTable phase_plane_table(const Stride& stride) {
  CsvTable t({"leg_angle_rad", "leg_rate_radps"});
  for (const auto& s : stride.samples) {
    t.values[0].push_back(s.state[0]);
    t.values[1].push_back(s.state[1]);
  }
  for (const auto& s : stride.samples) {
    t.values[0].push_back(s.state[0] - s.state[2]);
    t.values[1].push_back(s.state[1] - s.state[3]);
  }
  if (!stride.samples.empty()) {  // close the loop: the heel strike's jump back to the start
    t.values[0].push_back(stride.samples.front().state[0]);
    t.values[1].push_back(stride.samples.front().state[1]);
  }
  return t;
}

CsvTable eigenvalue_table(const Continuation& c) {
  CsvTable t({"slope_rad", "abs_lambda_1", "abs_lambda_2", "abs_lambda_3", "abs_lambda_4"});
  for (const auto& p : c.points) {
    if (!p.cycle.converged) continue;
    t.values[0].push_back(p.slope_rad);
    for (int i = 0; i < 4; ++i) t.values[1 + i].push_back(std::abs(p.cycle.eigenvalues[i]));
  }
  return t;
}

// The options of the flags: the slope, the heel strike, the stance integrator (--integrator,
// read as a scenario's integrator section over the heel strike's default).
PassiveWalkOptions walk_options(const PassiveArgs& a, const WalkerLegs& legs) {
  PassiveWalkOptions o = a.options;
  o.slope_rad = a.slope_rad;
  o.heel_strike = parse_heel_strike(a.heel_strike);
  check_slope(o.slope_rad, "--slope");
  if (a.integrator.empty()) return o;
  SimOptions base = stance_integrator(o, legs);
  base.duration_s = o.max_stride_time_units * legs.time_unit_s;
  o.integrator = read_integrator_text(a.integrator, "--integrator", base);
  return o;
}

int run_passive(const PassiveArgs& a) {
  const Model model = load_model_saying_warnings(a.model);
  const WalkerLegs legs = find_walker_legs(model);
  const PassiveWalkOptions o = walk_options(a, legs);
  const std::string integrator = describe_integrator(stance_integrator(o, legs));

  SectionState guess;
  if (!a.guess.empty()) {
    const auto v = parse_numbers(a.guess, ',', "--guess");
    if (v.size() != 4)
      throw InputError(fmt::format("--guess: expected 4 numbers {},{},{},{}, got {}",
                                   kSectionNames[0], kSectionNames[1], kSectionNames[2],
                                   kSectionNames[3], v.size()));
    guess = SectionState(v[0], v[1], v[2], v[3]);
  } else {
    guess = initial_guess(model, legs, o);
  }

  if (!a.continuation.empty()) {
    const auto v = parse_numbers(a.continuation, ':', "--continue");
    if (v.size() != 3 || v[2] < 2 || v[2] != std::floor(v[2]))
      throw InputError("--continue: expected γ0:γ1:n with n >= 2 points, got '" + a.continuation +
                       "'");
    check_slope(v[0], "--continue");
    check_slope(v[1], "--continue");
    // Start at γ0 from the guess (at --slope); Newton's first solve brings it there.
    PassiveWalkOptions start = o;
    start.slope_rad = v[0];
    if (a.guess.empty()) guess = initial_guess(model, legs, start);
    const Continuation c =
        continue_limit_cycle(model, legs, v[0], v[1], static_cast<int>(v[2]), guess, o);
    if (a.json) {
      Json j;
      j["model"] = model.name();
      j["heel_strike"] = to_string(o.heel_strike);
      j["integrator"] = integrator;
      Json points = Json::array();
      for (const auto& p : c.points) points.push_back(cycle_json(p.cycle, p.slope_rad));
      j["points"] = points;
      j["stability_lost_at_rad"] = c.stability_lost_at_rad ? Json(*c.stability_lost_at_rad) : Json();
      j["how"] = c.how;
      fmt::print("{}\n", j.dump(2));
    } else {
      fmt::print("{} on slopes {} .. {} rad, {} heel strike, stance by {}\n", model.name(), v[0],
                 v[1], to_string(o.heel_strike), integrator);
      fmt::print("{:>10} {:>10} {:>12} {:>12} {:>12} {:>7}\n", "slope_rad", "theta_rad",
                 "max|lambda|", "period", "length", "stable");
      for (const auto& p : c.points) {
        if (!p.cycle.converged) {
          fmt::print("{:>10.6f}  no cycle: {}\n", p.slope_rad, p.cycle.message);
          continue;
        }
        fmt::print("{:>10.6f} {:>10.6f} {:>12.6f} {:>12.6f} {:>12.6f} {:>7}\n", p.slope_rad,
                   p.cycle.fixed_point[0], p.cycle.max_abs_eigenvalue, p.cycle.step_period_s,
                   p.cycle.step_length_m, p.cycle.stable ? "yes" : "no");
      }
      if (c.stability_lost_at_rad)
        fmt::print("stability lost at slope {:.6f} rad: {}\n", *c.stability_lost_at_rad, c.how);
      else
        fmt::print("stability is not lost in this range\n");
    }
    if (!a.plot.empty())
      print_plot_files(a.json, write_plot(a.plot, eigenvalue_table(c),
                                     model.name() + ": |eigenvalues| of the stride map against slope",
                                     {{"abs_lambda_1", "abs_lambda_2", "abs_lambda_3", "abs_lambda_4"}}));
    bool any = false;
    for (const auto& p : c.points) any = any || p.cycle.converged;
    return any ? kExitOk : kExitNoCycle;
  }

  const LimitCycle cycle = find_limit_cycle(model, legs, guess, o);
  if (a.json) {
    Json j;
    j["model"] = model.name();
    j["heel_strike"] = to_string(o.heel_strike);
    j["integrator"] = integrator;
    const Json fields = cycle_json(cycle, o.slope_rad);
    for (auto it = fields.begin(); it != fields.end(); ++it) j[it.key()] = it.value();
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{} on slope {} rad, {} heel strike, stance by {}\n", model.name(), o.slope_rad,
               to_string(o.heel_strike), integrator);
    print_cycle(cycle);
  }
  if (cycle.converged && !a.plot.empty()) {
    const Stride stride =
        simulate_stride(model, legs, cycle.fixed_point, o, cycle.step_period_s / 400);
    print_plot_files(a.json, write_plot(a.plot, phase_plane_table(stride),
                                   model.name() + ": the limit cycle in the phase plane (one leg)",
                                   {{"leg_rate_radps"}}));
  }
  return cycle.converged ? kExitOk : kExitNoCycle;
}

}  // namespace

void register_passive_command(CLI::App& app, std::function<void(std::function<int()>)> set_action) {
  auto args = std::make_shared<PassiveArgs>();
  auto* sub = app.add_subcommand(
      "passive", "Find a passive walker's period-one limit cycle on a slope (Poincare section "
                 "just after heel strike, Newton on the stride map, its eigenvalues)");
  sub->add_option("model", args->model, "Walker model file (YAML), e.g. "
                                        "examples/models/simplest_walker.yaml")
      ->required()
      ->type_name("FILE");
  sub->add_option("--slope", args->slope_rad, "Slope gamma, rad (downhill along +x)")
      ->capture_default_str();
  sub->add_option("--heel-strike", args->heel_strike,
                  "rigid (plastic impact, angular momentum about the new stance foot kept) or\n"
                  "compliant (the project's ground on the slope)")
      ->capture_default_str();
  sub->add_option("--integrator", args->integrator,
                  "The stance phase's integrator, as a scenario's integrator section (YAML; a\n"
                  "bare name is its type): '{type: rk4, dt_s: 2e-3}', '{type: cvode, rtol: 1e-10,\n"
                  "atol: 1e-12}', '{type: rosenbrock2, dt_s: 0.01, rtol: 1e-6, atol: 1e-9}';\n"
                  "dt_s in the model's seconds. Default: rigid, rk4 at 1e-2 sqrt(l/g); compliant,\n"
                  "cvode rtol 1e-10, atol 1e-12")
      ->type_name("YAML");
  sub->add_option("--stiffness", args->options.compliant.stiffness_mg_per_l,
                  "Compliant ground stiffness, in units of m g / l")
      ->capture_default_str();
  sub->add_option("--damping-time", args->options.compliant.damping_time_units,
                  "Compliant ground damping / stiffness, in units of sqrt(l / g)")
      ->capture_default_str();
  sub->add_option("--guess", args->guess,
                  "Newton's start theta_rad,theta_rate_radps,phi_rad,phi_rate_radps\n"
                  "(default: Garcia et al.'s scaling, then a few strides)")
      ->type_name("LIST");
  sub->add_option("--continue", args->continuation,
                  "Follow the cycle over slopes g0:g1:n and report where it loses stability")
      ->type_name("G0:G1:N");
  sub->add_option("--plot", args->plot,
                  "Write FILE.csv, a gnuplot script FILE.gp and, with gnuplot, FILE.png: the\n"
                  "limit cycle in the phase plane, or with --continue |lambda| against slope")
      ->type_name("FILE");
  sub->add_option("--tolerance", args->options.newton_tolerance, "Newton's tolerance on the "
                                                                 "section state")
      ->capture_default_str();
  sub->add_flag("--json", args->json,
                "Print one JSON object: fixed_point (named), eigenvalues ([re, im] pairs), "
                "stable, step_period, step_length, ...");
  sub->callback([args, set_action] { set_action([args] { return run_passive(*args); }); });
}

}  // namespace bipedsim
