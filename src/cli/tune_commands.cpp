// The tune and stepinfo commands: parse the options, run the library (analysis/tuning_rigs,
// auto_tune, frequency_response, step_response), print a table or JSON, write the plots.
#include "cli/tune_commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "analysis/auto_tune.hpp"
#include "analysis/frequency_response.hpp"
#include "analysis/step_response.hpp"
#include "analysis/tuning_json.hpp"
#include "cli/flag_names.hpp"
#include "cli/plot_notes.hpp"
#include "core/input_error.hpp"
#include "io/json.hpp"
#include "scenario/runner.hpp"

namespace bipedsim {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitNotMet = 3;  // the rig diverged, or --auto found no gains

// ---------------------------------------------------------------------------------------------
// Shared options

struct GainOptions {
  PidGains gains;
  CLI::Option *kp = nullptr, *kd = nullptr, *ki = nullptr;
};

void add_gain_options(CLI::App* sub, GainOptions& g, const char* units) {
  g.kp = sub->add_option("--kp", g.gains.kp, fmt::format("Proportional gain ({})", units))
             ->capture_default_str();
  g.kd = sub->add_option("--kd", g.gains.kd, "Derivative gain")->capture_default_str();
  g.ki = sub->add_option("--ki", g.gains.ki, "Integral gain")->capture_default_str();
}

struct IntegrationOptions {
  std::string integrator;
  RigIntegration sim;
};

void add_integration_options(CLI::App* sub, IntegrationOptions& o, const RigIntegration& defaults) {
  o.sim = defaults;
  o.integrator = std::string(to_string(defaults.integrator));
  sub->add_option("--integrator", o.integrator, "rk4, semi_implicit_euler or cvode")
      ->capture_default_str();
  sub->add_option("--dt", o.sim.dt_s, "Time step, s (cvode: the output grid)")->capture_default_str();
  sub->add_option("--duration", o.sim.duration_s, "Simulated time, s")->capture_default_str();
  sub->add_option("--rate", o.sim.output_rate_hz,
                  "Samples of the response a second (metrics and plot; at most 1/dt)")
      ->capture_default_str();
  sub->add_option("--rtol", o.sim.cvode.rtol, "CVODE relative tolerance")->capture_default_str();
  sub->add_option("--atol", o.sim.cvode.atol, "CVODE absolute tolerance")->capture_default_str();
}

RigIntegration resolve(const IntegrationOptions& o) {
  RigIntegration s = o.sim;
  s.integrator = parse_integrator_kind(o.integrator);
  return s;
}

struct AutoOptions {
  bool enabled = false;
  AutoTuneOptions tune;
  std::optional<AutoTuneOptions> requested() const {
    return enabled ? std::optional(tune) : std::nullopt;
  }
};

void add_auto_options(CLI::App* sub, AutoOptions& a, const std::string& cost) {
  sub->add_flag("--auto", a.enabled,
                "Find gains meeting the requirements (NLopt, derivative-free: a start design,\n"
                "then Subplex on log10 gains within start x 10^+-decades; gains that start at 0\n"
                "stay 0), then search on for gains that still meet them with every gain off by\n"
                "--margin (each corner of gains x (1 +- margin)), then verify them by\n"
                "re-simulating with half the step (cvode: tolerances / 10). Minimizes " + cost + "\n"
                "(with a margin: its worst over the corners). The gains reported are the ones\n"
                "simulated, to the 4 significant digits printed.\n"
                "Exit 3 and 'no gains found' when nothing in the search box meets them.");
  sub->add_option("--max-evals", a.tune.max_evaluations,
                  "Simulations the search may use (verification not counted)")
      ->capture_default_str();
  sub->add_option("--effort-weight", a.tune.effort_weight,
                  "Weight w of the effort in the cost, s per unit of normalized peak effort")
      ->capture_default_str();
  sub->add_option("--decades", a.tune.decades, "Half-width of the search box, decades of each gain")
      ->capture_default_str();
  sub->add_option("--margin", a.tune.gain_margin,
                  "Each gain may be off by this fraction: the requirements must hold at every\n"
                  "corner of gains x (1 +- margin) (0: at the gains only)")
      ->capture_default_str();
}

struct OutputOptions {
  bool json = false;
  std::string plot;
};

void add_output_options(CLI::App* sub, OutputOptions& o) {
  sub->add_flag("--json", o.json, "Print one JSON object instead of the table");
  sub->add_option("--plot", o.plot,
                  "Write the response to FILE.csv and a gnuplot script FILE.gp, and FILE.png when\n"
                  "gnuplot is on PATH (an extension .png/.csv/.gp is stripped)")
      ->type_name("FILE");
}


std::string number(double v, const char* unit = "") {
  if (std::isnan(v)) return "undefined";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.4g}{}{}", v, *unit ? " " : "", unit);
}

void print_row(const std::string& name, const std::string& value) {
  fmt::print("  {:<36} {}\n", name, value);
}

void print_checks(const std::vector<RequirementCheck>& checks, bool completed,
                  const std::string& none) {
  if (checks.empty()) {
    fmt::print("requirements: {}\n", none);
  } else {
    fmt::print("requirements:\n");
    for (const auto& c : checks) {
      std::string value = number(c.value);
      if (!std::isfinite(c.value) && c.name.find("settling") != std::string::npos) value = "not settled";
      fmt::print("  {:<28} {:>12} <= {:<12} {}\n", c.name, value, number(c.limit),
                 c.pass ? "pass" : "FAIL");
    }
  }
  fmt::print("result: {}\n", completed && all_pass(checks) ? "PASS" : "FAIL");
}

std::string integration_text(const RigIntegration& s, const SimResult& sim) {
  const std::string how = s.integrator == IntegratorKind::cvode
                              ? fmt::format("cvode rtol {:g} atol {:g}", s.cvode.rtol, s.cvode.atol)
                              : fmt::format("{} dt {:g} s", to_string(s.integrator), s.dt_s);
  return fmt::format("{}, {:g} s simulated ({:.3g} s wall)", how, s.duration_s, sim.wall_time_s);
}

// "kp 1220, kd 78.86, ki 978.1": tuned gains as --auto printed and simulated them (gain_text),
// else as given, to 6 digits.
std::string gains_text(const PidGains& g, bool tuned) {
  const auto text = [tuned](double v) { return tuned ? gain_text(v) : fmt::format("{:.6g}", v); };
  return fmt::format("kp {}, kd {}, ki {}", text(g.kp), text(g.kd), text(g.ki));
}

void print_margin(const MarginReport& m) {
  fmt::print("  margin: +-{:g} % of each gain, {} ({} runs):\n", 100.0 * m.fraction, m.set, m.runs);
  for (const auto& c : m.checks)
    fmt::print("    {:<28} worst {:>12} <= {:<12} slack {:<12} at {} {}\n", c.name,
               number(c.worst_value), number(c.limit), number(c.slack), c.where,
               c.pass ? "pass" : "FAIL");
  fmt::print("    {:<28} {} at the gains, at most {} (at {})\n", "cost", number(m.cost),
             number(m.worst_cost), m.worst_cost_where);
}

void print_auto(const AutoTuneReport& r) {
  fmt::print("auto: {}\n", r.message);
  fmt::print("  search: {}; {} simulations + {} verification runs\n", r.algorithm, r.evaluations,
             r.verification_runs);
  fmt::print("  verification: {}\n", r.verification);
  if (r.margin) print_margin(*r.margin);
}

// ---------------------------------------------------------------------------------------------
// tune servo

struct ServoArgs {
  GainOptions gains{paper_servo_gains};
  IntegrationOptions integration;
  AutoOptions automatic;
  OutputOptions output;
  ServoRig rig;
  double torque_limit = 0.0;
  std::string rise_limits = "0.1,0.9";
  std::string bode;
  double max_overshoot = 0, max_settling = 0, max_rise = 0, max_sse = 0, max_torque = 0;
  CLI::Option *o_torque_limit = nullptr, *o_overshoot = nullptr, *o_settling = nullptr,
              *o_rise = nullptr, *o_sse = nullptr, *o_torque = nullptr;
};

const char* kServoCost =
    "cost = settling time (s) + w * peak |torque| / (m g l)";

void print_frequency(const FrequencyResponse& f) {
  fmt::print("frequency response (linearized at rest from the engine: I = {:.5g} kg m^2, "
             "D = {:.3g} N m s/rad, K = {:.5g} N m/rad;\n  L = (Kp + Kd s + Ki/s) / (I s^2 + D s + K)):\n",
             f.plant.inertia_kgm2, f.plant.damping_Nms, f.plant.stiffness_Nm_per_rad);
  const Margins& m = f.margins;
  print_row("gain margin",
            std::isfinite(m.gain_margin)
                ? fmt::format("{:.4g} ({:.4g} dB) at {:.4g} rad/s", m.gain_margin, m.gain_margin_db,
                              m.phase_crossover_rad_s)
                : "inf (the phase never crosses -180 deg)");
  print_row("phase margin",
            std::isfinite(m.phase_margin_deg)
                ? fmt::format("{:.4g} deg at {:.4g} rad/s", m.phase_margin_deg, m.gain_crossover_rad_s)
                : "inf (|L| never crosses 1)");
  print_row("bandwidth of T = L/(1+L)", number(f.bandwidth_rad_s, "rad/s"));
  print_row("bandwidth of the step path", number(f.reference_bandwidth_rad_s, "rad/s"));
  print_row("closed loop", f.closed_loop_stable ? "stable" : "UNSTABLE");
}

int run_servo(ServoArgs& a) {
  ServoRig rig = a.rig;
  rig.gains = a.gains.gains;
  rig.sim = resolve(a.integration);
  if (a.o_torque_limit->count() > 0) rig.torque_limit_Nm = a.torque_limit;
  const auto [low, high] = parse_rise_limits(a.rise_limits, "--rise-limits");
  rig.stepinfo.rise_low = low;
  rig.stepinfo.rise_high = high;
  ServoRequirements req;
  if (a.o_overshoot->count() > 0) req.max_overshoot_pct = a.max_overshoot;
  if (a.o_settling->count() > 0) req.max_settling_s = a.max_settling;
  if (a.o_rise->count() > 0) req.max_rise_s = a.max_rise;
  if (a.o_sse->count() > 0) req.max_steady_state_error_rad = a.max_sse;
  if (a.o_torque->count() > 0) req.max_torque_Nm = a.max_torque;

  const auto run = run_or_tune(rig, req, a.automatic.requested());
  rig = run.rig;
  const ServoRigResult& result = run.result;
  const std::optional<AutoTuneReport>& report = run.report;
  const FrequencyResponse freq = servo_frequency_response(rig);
  const auto checks = check(result, req);
  const bool json = a.output.json;
  if (json) {
    std::cout << tune_json(run, req, freq).dump(2) << "\n";
  } else {
    if (report) print_auto(*report);
    fmt::print("servo rig: pendulum {:g} kg at {:g} m, hanging at rest, step {:g} rad at t = 0+\n",
               rig.mass_kg, rig.length_m, rig.step_rad);
    fmt::print("gains: {}{}; {}\n", gains_text(rig.gains, report.has_value()),
               rig.torque_limit_Nm ? fmt::format(", torque limit {:g} N m", *rig.torque_limit_Nm) : "",
               integration_text(rig.sim, result.sim));
    if (!result.sim.completed) fmt::print("the run did not complete: {}\n", result.sim.message);
    const StepInfo& i = result.info;
    print_row(fmt::format("rise time ({:g}-{:g} %)", 100 * rig.stepinfo.rise_low,
                          100 * rig.stepinfo.rise_high),
              number(i.rise_time_s, "s"));
    print_row(fmt::format("settling time ({:g} % of the step)", 100 * rig.stepinfo.settling_threshold),
              i.settled ? number(i.settling_time_s, "s") : "not settled within the run");
    print_row("overshoot", number(i.overshoot_pct, "%"));
    print_row("undershoot", number(i.undershoot_pct, "%"));
    print_row("peak", fmt::format("{} at {}", number(i.peak, "rad"), number(i.peak_time_s, "s")));
    print_row("steady-state error (at the end)", number(i.steady_state_error, "rad"));
    print_row("peak |torque|", number(result.peak_torque_Nm, "N m"));
    print_checks(checks, result.sim.completed, "none given (--max-overshoot, --max-settling, ...)");
    print_frequency(freq);
  }
  if (!a.output.plot.empty())
    print_plot_files(json, write_plot(a.output.plot, result.response,
                                 fmt::format("servo rig: kp {:.4g} kd {:.4g} ki {:.4g}",
                                             rig.gains.kp, rig.gains.kd, rig.gains.ki),
                                 {{"angle_rad", "desired_rad"}, {"torque_Nm"}}));
  if (!a.bode.empty())
    print_plot_files(json, write_plot(a.bode, bode_table(freq),
                                 fmt::format("servo rig open loop L, closed loop T: kp {:.4g} kd "
                                             "{:.4g} ki {:.4g}",
                                             rig.gains.kp, rig.gains.kd, rig.gains.ki),
                                 {{"L_mag_db", "T_mag_db", "R_mag_db"}, {"L_phase_deg"}}, true));
  if (report && !report->found) return kExitNotMet;
  return result.sim.completed ? kExitOk : kExitNotMet;
}

void add_servo(CLI::App* tune, const std::function<void(std::function<int()>)>& set_action) {
  auto a = std::make_shared<ServoArgs>();
  auto* sub = tune->add_subcommand(
      "servo", "Step response of a joint servo on a pendulum (the paper's servo rig)");
  sub->footer(
      "The rig: a point mass hanging at rest from a revolute joint, its servo's desired angle\n"
      "stepped at t = 0+ (the desired rate stays 0, so the D term acts on the motion only).\n"
      "Metrics (MATLAB stepinfo, y_final = the commanded angle): rise time, settling time,\n"
      "overshoot %, peak and peak time, steady-state error. Also the frequency response of\n"
      "the loop linearized at rest: gain and phase margins, bandwidth. Requirements are\n"
      "optional; pass = every requirement given is met.\n"
      "--auto: " + std::string(kServoCost) + ", w = --effort-weight.\n"
      "See docs/tuning.md.");
  add_gain_options(sub, a->gains, "N m/rad; kd N m s/rad, ki N m/(rad s)");
  sub->add_option("--mass", a->rig.mass_kg, "Point mass, kg")->capture_default_str();
  sub->add_option("--length", a->rig.length_m, "Joint to mass, m")->capture_default_str();
  sub->add_option("--step", a->rig.step_rad, "Step of the desired angle, rad")->capture_default_str();
  a->o_torque_limit = sub->add_option("--torque-limit", a->torque_limit,
                                      "Saturate the servo torque, N m (with anti-windup)");
  sub->add_option("--rise-limits", a->rise_limits, "Rise-time limits LOW,HIGH as fractions")
      ->capture_default_str();
  sub->add_option("--settling-threshold", a->rig.stepinfo.settling_threshold,
                  "Settling band as a fraction of the step")
      ->capture_default_str();
  add_integration_options(sub, a->integration, a->rig.sim);
  a->o_overshoot = sub->add_option("--max-overshoot", a->max_overshoot, "Requirement: overshoot <= PCT %");
  a->o_settling = sub->add_option("--max-settling", a->max_settling, "Requirement: settling time <= S s");
  a->o_rise = sub->add_option("--max-rise", a->max_rise, "Requirement: rise time <= S s");
  a->o_sse = sub->add_option("--max-sse", a->max_sse,
                             "Requirement: |steady-state error| at the end <= RAD");
  a->o_torque = sub->add_option("--max-torque", a->max_torque, "Requirement: peak |torque| <= N m");
  add_auto_options(sub, a->automatic, kServoCost);
  add_output_options(sub, a->output);
  sub->add_option("--bode", a->bode,
                  "Write the frequency response (omega, |L|, phase L, |T|, ...) to FILE.csv,\n"
                  "FILE.gp and, with gnuplot, FILE.png")
      ->type_name("FILE");
  sub->callback([a, set_action] { set_action([a] { return run_servo(*a); }); });
}

// ---------------------------------------------------------------------------------------------
// tune ground

struct GroundArgs {
  GainOptions gains{paper_ground_gains};
  IntegrationOptions integration;
  AutoOptions automatic;
  OutputOptions output;
  GroundRig rig;
  std::string mode = "paper";
  double max_sink = 0, max_settling = 0;
  bool no_bounce = false;
  CLI::Option *o_sink = nullptr, *o_bounce = nullptr, *o_settling = nullptr;
};

const char* kGroundCost = "cost = settling time (s) + w * peak normal force / (m g)";

int run_ground(GroundArgs& a) {
  GroundRig rig = a.rig;
  rig.gains = a.gains.gains;
  rig.sim = resolve(a.integration);
  rig.mode = parse_ground_mode(a.mode);
  GroundRequirements req;
  if (a.o_sink->count() > 0 || a.o_bounce->count() > 0 || a.o_settling->count() > 0) {
    if (a.o_sink->count() > 0) req.max_sink_m = a.max_sink;
    req.no_bounce = a.no_bounce;
    if (a.o_settling->count() > 0) req.max_settling_s = a.max_settling;
  } else {
    req = GroundRequirements::paper();
  }

  const auto run = run_or_tune(rig, req, a.automatic.requested());
  rig = run.rig;
  const GroundRigResult& result = run.result;
  const std::optional<AutoTuneReport>& report = run.report;
  const auto checks = check(result, req);
  const bool json = a.output.json;
  if (json) {
    std::cout << tune_json(run, req).dump(2) << "\n";
  } else {
    if (report) print_auto(*report);
    fmt::print("ground rig: one body {:g} kg, one contact point, dropped from {:g} m at rest ({} ground)\n",
               rig.mass_kg, rig.drop_m, to_string(rig.mode));
    fmt::print("gains: {}; {}\n", gains_text(rig.gains, report.has_value()),
               integration_text(rig.sim, result.sim));
    if (!result.sim.completed) fmt::print("the run did not complete: {}\n", result.sim.message);
    print_row("max sink", number(result.max_sink_m, "m"));
    print_row(fmt::format("bounces (rose > {:g} mm after liftoff)", 1e3 * kBounceHeight_m),
              fmt::format("{}", result.bounces));
    print_row("chatter (liftoffs that did not)", fmt::format("{}", result.chatter));
    print_row("touchdowns / liftoffs", fmt::format("{} / {}", result.touchdowns, result.liftoffs));
    print_row("first touchdown", number(result.touchdown_time_s, "s"));
    print_row(fmt::format("settling time ({:g} % of the drop)", 100 * rig.settling_threshold),
              number(result.settling_time_s, "s"));
    print_row("final height", number(result.final_height_m, "m"));
    print_row("peak normal force", number(result.peak_force_N, "N"));
    print_checks(checks, result.sim.completed, "none");
  }
  if (!a.output.plot.empty())
    print_plot_files(json, write_plot(a.output.plot, result.response,
                                 fmt::format("ground rig: kp {:.4g} kd {:.4g} ki {:.4g}",
                                             rig.gains.kp, rig.gains.kd, rig.gains.ki),
                                 {{"height_m"}, {"normal_force_N"}}));
  if (report && !report->found) return kExitNotMet;
  return result.sim.completed ? kExitOk : kExitNotMet;
}

void add_ground(CLI::App* tune, const std::function<void(std::function<int()>)>& set_action) {
  auto a = std::make_shared<GroundArgs>();
  auto* sub = tune->add_subcommand(
      "ground", "Drop a body with one contact point onto the PID ground (the paper's ground rig)");
  sub->footer(
      "Metrics: max sink (depth below the ground), bounces (liftoffs after which the point rose\n"
      "more than 1 mm) and chatter (liftoffs that did not), settling time of the height (2 % of\n"
      "the drop, from release). Requirements: the paper's (no bounce, sink <= 0.01 m) unless any\n"
      "of --max-sink, --no-bounce, --max-settling is given; then exactly those.\n"
      "--auto: " + std::string(kGroundCost) + ", w = --effort-weight; during the search\n"
      "--no-bounce asks for no liftoff at all.\nSee docs/tuning.md.");
  add_gain_options(sub, a->gains, "N/m; kd N s/m, ki N/(m s)");
  sub->add_option("--mass", a->rig.mass_kg, "Body mass, kg")->capture_default_str();
  sub->add_option("--drop", a->rig.drop_m, "Drop height of the contact point, m")->capture_default_str();
  sub->add_option("--ground-mode", a->mode, "paper (the PID as written) or no_pull (force >= 0)")
      ->capture_default_str();
  sub->add_option("--settling-threshold", a->rig.settling_threshold,
                  "Settling band as a fraction of the drop")
      ->capture_default_str();
  add_integration_options(sub, a->integration, a->rig.sim);
  a->o_sink = sub->add_option("--max-sink", a->max_sink, "Requirement: max sink <= M m");
  a->o_bounce = sub->add_flag("--no-bounce", a->no_bounce, "Requirement: no bounce");
  a->o_settling = sub->add_option("--max-settling", a->max_settling, "Requirement: settling time <= S s");
  add_auto_options(sub, a->automatic, kGroundCost);
  add_output_options(sub, a->output);
  sub->callback([a, set_action] { set_action([a] { return run_ground(*a); }); });
}

// ---------------------------------------------------------------------------------------------
// tune friction

struct FrictionArgs {
  GainOptions gains{paper_friction_gains};
  GainOptions ground{paper_ground_gains};
  IntegrationOptions integration;
  AutoOptions automatic;
  OutputOptions output;
  FrictionRig rig;
  double mu = 0.0;
  double max_slide = 0, max_final_slide = 0, max_settling = 0;
  CLI::Option *o_mu = nullptr, *o_slide = nullptr, *o_final = nullptr, *o_settling = nullptr;
};

const char* kFrictionCost = "cost = settling time (s) + w * peak |friction force| / push force";

int run_friction(FrictionArgs& a) {
  FrictionRig rig = a.rig;
  rig.gains = a.gains.gains;
  rig.ground = a.ground.gains;
  rig.sim = resolve(a.integration);
  if (a.o_mu->count() > 0) rig.coulomb_mu = a.mu;
  FrictionRequirements req;
  if (a.o_slide->count() > 0 || a.o_final->count() > 0 || a.o_settling->count() > 0) {
    if (a.o_slide->count() > 0) req.max_slide_m = a.max_slide;
    if (a.o_final->count() > 0) req.max_final_slide_m = a.max_final_slide;
    if (a.o_settling->count() > 0) req.max_settling_s = a.max_settling;
  } else {
    req = FrictionRequirements::paper();
  }

  const auto run = run_or_tune(rig, req, a.automatic.requested());
  rig = run.rig;
  const FrictionRigResult& result = run.result;
  const std::optional<AutoTuneReport>& report = run.report;
  const auto checks = check(result, req);
  const bool json = a.output.json;
  if (json) {
    std::cout << tune_json(run, req).dump(2) << "\n";
  } else {
    if (report) print_auto(*report);
    fmt::print("friction rig: one body {:g} kg standing on the ground, pushed by {:g} N along x "
               "from t = {:g} s{}\n",
               rig.mass_kg, rig.force_N, rig.push_start_s,
               rig.coulomb_mu ? fmt::format(", Coulomb limit mu = {:g}", *rig.coulomb_mu) : "");
    fmt::print("gains: {} (ground kp {:.4g}, kd {:.4g}, ki {:.4g}); {}\n",
               gains_text(rig.gains, report.has_value()), rig.ground.kp, rig.ground.kd, rig.ground.ki,
               integration_text(rig.sim, result.sim));
    if (!result.sim.completed) fmt::print("the run did not complete: {}\n", result.sim.message);
    print_row("max slide", number(result.max_slide_m, "m"));
    print_row("final slide", number(result.final_slide_m, "m"));
    print_row(fmt::format("settling time ({:g} % of max slide)", 100 * rig.settling_threshold),
              number(result.settling_time_s, "s"));
    print_row("peak |friction force|", number(result.peak_friction_N, "N"));
    print_checks(checks, result.sim.completed, "none");
  }
  if (!a.output.plot.empty())
    print_plot_files(json, write_plot(a.output.plot, result.response,
                                 fmt::format("friction rig: kp {:.4g} kd {:.4g} ki {:.4g}",
                                             rig.gains.kp, rig.gains.kd, rig.gains.ki),
                                 {{"slide_m"}, {"friction_force_N", "push_N"}}));
  if (report && !report->found) return kExitNotMet;
  return result.sim.completed ? kExitOk : kExitNotMet;
}

void add_friction(CLI::App* tune, const std::function<void(std::function<int()>)>& set_action) {
  auto a = std::make_shared<FrictionArgs>();
  auto* sub = tune->add_subcommand(
      "friction", "Push a standing body with a horizontal step force (the paper's friction rig)");
  sub->footer(
      "Metrics: max and final slide (friction point x minus the anchor latched at touchdown),\n"
      "settling time of the slide (from the push, within 2 % of the max slide). Requirements: the\n"
      "paper's (slide <= 0.01 m) unless any of --max-slide, --max-final-slide, --max-settling\n"
      "is given; then exactly those.\n"
      "--auto: " + std::string(kFrictionCost) + ", w = --effort-weight.\nSee docs/tuning.md.");
  add_gain_options(sub, a->gains, "N/m; kd N s/m, ki N/(m s)");
  sub->add_option("--ground-kp", a->ground.gains.kp, "Ground gain Kp under the body")->capture_default_str();
  sub->add_option("--ground-kd", a->ground.gains.kd, "Ground gain Kd")->capture_default_str();
  sub->add_option("--ground-ki", a->ground.gains.ki, "Ground gain Ki")->capture_default_str();
  sub->add_option("--mass", a->rig.mass_kg, "Body mass, kg")->capture_default_str();
  sub->add_option("--force", a->rig.force_N, "Horizontal push, N (a step)")->capture_default_str();
  sub->add_option("--push-at", a->rig.push_start_s, "When the push starts, s")->capture_default_str();
  a->o_mu = sub->add_option("--mu", a->mu, "Beyond the paper: Coulomb limit |Fx| <= mu Fz");
  sub->add_option("--settling-threshold", a->rig.settling_threshold,
                  "Settling band as a fraction of the max slide")
      ->capture_default_str();
  add_integration_options(sub, a->integration, a->rig.sim);
  a->o_slide = sub->add_option("--max-slide", a->max_slide, "Requirement: max slide <= M m");
  a->o_final = sub->add_option("--max-final-slide", a->max_final_slide,
                               "Requirement: |final slide| <= M m");
  a->o_settling = sub->add_option("--max-settling", a->max_settling, "Requirement: settling time <= S s");
  add_auto_options(sub, a->automatic, kFrictionCost);
  add_output_options(sub, a->output);
  sub->callback([a, set_action] { set_action([a] { return run_friction(*a); }); });
}

// ---------------------------------------------------------------------------------------------
// stepinfo

struct StepInfoArgs {
  std::string file, time_column, value_column, rise_limits = "0.1,0.9";
  double threshold = 0.02, reference = 0, step_time = 0, initial = 0, final_value = 0;
  bool json = false;
  CLI::Option *o_time = nullptr, *o_column = nullptr, *o_reference = nullptr, *o_step = nullptr,
              *o_initial = nullptr, *o_final = nullptr;
};

int run_stepinfo(StepInfoArgs& a) {
  StepInfoOptions o;
  const auto [low, high] = parse_rise_limits(a.rise_limits, "--rise-limits");
  o.rise_low = low;
  o.rise_high = high;
  o.settling_threshold = a.threshold;
  if (a.o_reference->count() > 0) o.reference = a.reference;
  if (a.o_step->count() > 0) o.step_time_s = a.step_time;
  if (a.o_initial->count() > 0) o.initial = a.initial;
  if (a.o_final->count() > 0) o.final_value = a.final_value;
  validate(o);
  const ResponseColumns data = read_response_csv(
      a.file, a.o_time->count() > 0 ? std::optional<std::string>(a.time_column) : std::nullopt,
      a.o_column->count() > 0 ? std::optional<std::string>(a.value_column) : std::nullopt);
  if (o.step_time_s) {
    const auto& t = data.time_s;
    const auto after = std::count_if(t.begin(), t.end(), [&](double v) { return v >= *o.step_time_s; });
    if (after < 2)
      throw InputError(SourceLocation{"--step-time", 0, 0},
                       fmt::format("{} s leaves {} samples of {} at or after it; expected at least 2",
                                   *o.step_time_s, after, a.file));
  }
  const StepInfo info = step_info(data.time_s, data.value, o);
  if (a.json) {
    Json j;
    j["file"] = a.file;
    j["time_column"] = data.time_column;
    j["column"] = data.value_column;
    j["samples"] = data.time_s.size();
    Json m = to_json(info);
    for (auto it = m.begin(); it != m.end(); ++it) j[it.key()] = it.value();
    j["rise_limits"] = Json::array({o.rise_low, o.rise_high});
    j["settling_threshold"] = o.settling_threshold;
    j["reference"] = o.reference ? Json(*o.reference) : Json(nullptr);
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  fmt::print("stepinfo of '{}' over '{}' in {} ({} samples, {:g} to {:g})\n", data.value_column,
             data.time_column, a.file, data.time_s.size(), data.time_s.front(), data.time_s.back());
  print_row("step at", number(info.step_time_s));
  print_row("initial -> final value", fmt::format("{} -> {}", number(info.initial), number(info.final_value)));
  print_row(fmt::format("rise time ({:g}-{:g} %)", 100 * o.rise_low, 100 * o.rise_high),
            number(info.rise_time_s));
  print_row(fmt::format("settling time ({:g} %)", 100 * o.settling_threshold),
            info.settled ? number(info.settling_time_s) : "not settled");
  print_row("overshoot", number(info.overshoot_pct, "%"));
  print_row("undershoot", number(info.undershoot_pct, "%"));
  print_row("peak", fmt::format("{} at {}", number(info.peak), number(info.peak_time_s)));
  print_row("steady-state error", o.reference ? number(info.steady_state_error)
                                              : "no --reference given");
  if (!info.note.empty()) fmt::print("note: {}\n", info.note);
  fmt::print("(times from the step, in the time column's unit)\n");
  return kExitOk;
}

void add_stepinfo(CLI::App& app, const std::function<void(std::function<int()>)>& set_action) {
  auto a = std::make_shared<StepInfoArgs>();
  auto* sub = app.add_subcommand(
      "stepinfo", "Step-response metrics (MATLAB stepinfo) of a response recorded in a CSV file");
  sub->footer(
      "rise time: from the first crossing of y0 + LOW (yf - y0) to the first of y0 + HIGH (yf - y0);\n"
      "settling time: from the step to the first time after which |y - yf| stays within\n"
      "THRESHOLD |yf - y0|; overshoot % = 100 (peak - yf) / (yf - y0); peak: the sample farthest\n"
      "from y0 in the step's direction; steady-state error: reference - y(last sample).\n"
      "y0 = y at the step (default the first sample), yf = the last sample unless --final.\n"
      "Crossings are interpolated linearly between samples. See docs/tuning.md.");
  sub->add_option("file", a->file, "CSV file: a header of column names, then rows of numbers")
      ->required()
      ->type_name("FILE.csv");
  a->o_time = sub->add_option("--time", a->time_column,
                              "Time column (default time_s, time or t, else the first)")
                  ->type_name("COL");
  a->o_column = sub->add_option("--column", a->value_column,
                                "Response column (default the first that is not the time)")
                    ->type_name("COL");
  sub->add_flag("--json", a->json, "Print one JSON object");
  sub->add_option("--rise-limits", a->rise_limits, "Rise-time limits LOW,HIGH as fractions")
      ->capture_default_str();
  sub->add_option("--settling-threshold", a->threshold, "Settling band as a fraction of |yf - y0|")
      ->capture_default_str();
  a->o_reference = sub->add_option("--reference", a->reference,
                                   "The commanded final value, for the steady-state error")
                       ->type_name("R");
  a->o_step = sub->add_option("--step-time", a->step_time, "When the step happens (default: the first sample)");
  a->o_initial = sub->add_option("--initial", a->initial, "y0 (default: y at the step)");
  a->o_final = sub->add_option("--final", a->final_value, "yf (default: the last sample)");
  sub->callback([a, set_action] { set_action([a] { return run_stepinfo(*a); }); });
}

}  // namespace

void register_tune_commands(CLI::App& app, std::function<void(std::function<int()>)> set_action) {
  auto* tune = app.add_subcommand(
      "tune", "Tune the paper's PIDs on their rigs: step responses, requirements, --auto, margins");
  tune->require_subcommand(1);
  tune->footer("Exit codes: 0 ok (a missed requirement shows as FAIL / \"pass\": false), 2 bad "
               "input,\n3 the rig's run diverged or --auto found no gains meeting the requirements.");
  const auto speaking = [set_action](std::function<int()> action) {
    set_action(speaking_flags(std::move(action)));
  };
  add_servo(tune, speaking);
  add_ground(tune, speaking);
  add_friction(tune, speaking);
  add_stepinfo(app, speaking);
}

}  // namespace bipedsim
