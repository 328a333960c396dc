// bipedsim: the command line. Thin: parse arguments, call the library, print.
//
// Exit codes: 0 ok, 2 bad input (a file, an argument, a results folder that --force would
// overwrite; the message goes to stderr), 3 the simulation diverged or was interrupted (SIGINT,
// SIGTERM; the log up to there is kept), 4 a program the report needs (gnuplot, ffmpeg) is
// missing, 5 the robot fell and `run --fail-on-fall` was given (a fall is otherwise a result:
// exit 0, summary.json fell: true), 1 anything else.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/command_line_help.hpp"
#include "cli/forwarded_command.hpp"
#include "cli/gait_commands.hpp"
#include "cli/interrupt.hpp"
#include "cli/mjcf_commands.hpp"
#include "cli/model_warnings.hpp"
#include "cli/optimize_commands.hpp"
#include "cli/passive_commands.hpp"
#include "cli/report_commands.hpp"
#include "cli/studio_command.hpp"
#include "cli/sweep_commands.hpp"
#include "cli/tune_commands.hpp"
#include "cli/urdf_commands.hpp"
#include "dynamics/dynamics.hpp"
#include "core/input_error.hpp"
#include "model/mjcf.hpp"
#include "model/model.hpp"
#include "io/csv.hpp"
#include "io/external_tool.hpp"
#include "io/json.hpp"
#include "report/report.hpp"
#include "report/results_folder.hpp"
#include "report/run_progress.hpp"
#include "scenario/runner.hpp"
#include "scenario/scenario.hpp"

#ifndef BIPEDSIM_VERSION
#define BIPEDSIM_VERSION "0.1.0"
#endif
// 1 in bipedsim-full, which runs every command itself; 0 in bipedsim, which hands the studio
// and the MJCF import to it (cli/forwarded_command.hpp).
#ifndef BIPEDSIM_FULL_CLI
#define BIPEDSIM_FULL_CLI 0
#endif

namespace bipedsim {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;  // or interrupted: the run stopped before its end
constexpr int kExitFell = 5;      // `run --fail-on-fall` and the robot fell

// ---------------------------------------------------------------------------------------------
// run

struct RunArgs {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  bool force = false;
  bool fail_on_fall = false;
  RunReportOptions report;  // figures, animation, report.html (src/cli/report_commands)
};

// The per-joint and per-foot figures of a run, as a table.
void print_tables(const RunResult& run) {
  if (!run.joints.empty()) {
    std::size_t width = 5;
    for (const auto& j : run.joints) width = std::max(width, j.joint.size());
    fmt::print("\n{:<{}} {:>16} {:>18} {:>18}\n", "joint", width, "peak |torque| N*m",
               "tracking rms rad", "tracking max rad");
    for (const auto& j : run.joints)
      fmt::print("{:<{}} {:>16.4g} {:>18.3e} {:>18.3e}\n", j.joint, width, j.torque_peak_abs_Nm,
                 j.tracking_rms_rad, j.tracking_max_rad);
  }
  if (!run.feet.empty()) {
    std::size_t width = 4;
    for (const auto& f : run.feet) width = std::max(width, f.foot.size());
    fmt::print("\n{:<{}} {:>18} {:>20} {:>14}\n", "foot", width, "peak normal force N",
               "max penetration m", "max slide m");
    for (const auto& f : run.feet)
      fmt::print("{:<{}} {:>18.5g} {:>20.3e} {:>14.3e}\n", f.foot, width, f.peak_normal_force_N,
                 f.max_penetration_m, f.max_slide_m);
    long long touchdowns = 0, liftoffs = 0, bounces = 0, chatter = 0;
    for (const auto& c : run.contacts) {
      touchdowns += c.touchdowns;
      liftoffs += c.liftoffs;
      bounces += c.bounces;
      chatter += c.chatter;
    }
    fmt::print("contacts: {} touchdowns, {} liftoffs: {} bounces (rose > {} m), {} chatter\n",
               touchdowns, liftoffs, bounces, kBounceHeight_m, chatter);
  }
  if (!run.joints.empty() || !run.feet.empty())
    fmt::print("(over the logged samples; per contact point in summary.json)\n");
  if (run.walk) {
    const WalkFigures& w = *run.walk;
    fmt::print("\nwalk: {} steps, {:.3f} m, {:.3f} m/s mean, {}; planted feet slid at most "
               "{:.2f} mm; {:.3g} s with neither foot down\n",
               w.steps, w.distance_m, w.mean_speed_mps, run.fell ? "FELL" : "did not fall",
               w.max_planted_slide_m * 1e3, w.airborne_s);
    fmt::print("first step (B-E), torques averaged over 5 ms (raw samples in brackets):\n"
               "  {} peak {:.1f} N*m [{:.1f}]   (paper: 80 N*m)\n"
               "  {} {:+.1f} to {:+.1f} N*m [{:+.1f} to {:+.1f}]   (paper: -35 to +30 N*m)\n",
               w.first_ankle, w.first_ankle_peak_filtered_Nm, w.first_ankle_peak_Nm, w.first_hip,
               w.first_hip_min_filtered_Nm, w.first_hip_max_filtered_Nm, w.first_hip_min_Nm,
               w.first_hip_max_Nm);
    fmt::print("cost of transport {} (joint work {:.0f} J, {:.1f} kg over {:.3f} m); least "
               "margins to the support's ends: CoP {:.3g} m ({:.3g} s at an end), capture point "
               "{:.3g} m\n",
               std::isfinite(w.cost_of_transport) ? fmt::format("{:.3g}", w.cost_of_transport)
                                                  : std::string("none (no step)"),
               w.work_J, w.mass_kg, w.distance_m, w.cop_margin_min_m, w.cop_at_edge_s,
               w.capture_point_margin_min_m);
    // A coarser log holds one or two samples a window: the average then reads the spikes.
    const double sample_interval_s = 1.0 / run.sim.plan.output_rate_hz;
    if (sample_interval_s > 1.0e-3 * (1.0 + 1e-9))
      fmt::print("  (the log has a sample every {:.3g} ms, too few for a 5 ms average of a "
                 "touchdown's spike: dt_s 1e-3 or less for these figures)\n",
                 sample_interval_s * 1e3);
  }
}

// The run's one-line outcome after its name: time, steps, integrator, speed, events, and the
// fall or the energy drift.
void print_run_line(const Scenario& scenario, const RunResult& run) {
  const SimResult& sim = run.sim;
  const double simulated = sim.end_time_s - scenario.initial.time_s;
  std::string outcome;
  if (run.passive)
    outcome = "energy drift " + (std::isfinite(run.energy_drift_rel)
                                     ? fmt::format("{:.2e} relative", run.energy_drift_rel)
                                     : fmt::format("{:.3g} J", run.energy_max_drift_J));
  else
    outcome = run.fell ? fmt::format("FELL at t = {:.4g} s", run.fall_time_s) : "did not fall";
  fmt::print("{}: {:.6g} s simulated in {} steps ({}) in {:.3g} s wall ({:.3g}x real time); "
             "{} contact events; {}; {} rows in {}\n",
             scenario.name, simulated, sim.steps, describe_integrator(scenario.options),
             sim.wall_time_s, sim.wall_time_s > 0 ? simulated / sim.wall_time_s : 0.0,
             sim.guard_events, outcome, run.rows, run.log_path.string());
  if (!sim.plan.note.empty()) fmt::print("note: {}\n", sim.plan.note);
}

// A run that diverged or was interrupted: what happened on stderr, the report when it helps.
int report_unfinished_run(const RunArgs& args, const Scenario& scenario, const RunResult& run,
                          const std::filesystem::path& out, const std::string& signal) {
  const SimResult& sim = run.sim;
  if (run.fell) fmt::print("{}\n", fall_message(run));  // said first, as for a finished run
  std::fflush(stdout);
  fmt::print(stderr, "{}: {}{}\n{} rows kept in {}; {} says completed: false\n", scenario.name,
             sim.message, signal.empty() ? "" : " (" + signal + ")", run.rows,
             run.log_path.string(), run.summary_path.string());
  if (sim.interrupted) {  // asked to stop: no report (it takes seconds); it can be made later
    save_model_copy(scenario.model_path, out);  // what `bipedsim report DIR` draws the robot from
    fmt::print(stderr, "no report; make it with: bipedsim report {}\n", out.string());
    return kExitDiverged;
  }
  try {  // the pictures up to the failure help find it; a failed report must not hide exit 3
    report_after_run(scenario.model_path, out, args.report);
  } catch (const std::exception& e) {
    fmt::print(stderr, "no report: {}\n", e.what());
  }
  return kExitDiverged;
}

int cmd_run(const RunArgs& args) {
  std::vector<Override> overrides;
  for (const auto& text : args.sets) overrides.push_back(parse_override(text));
  const Scenario scenario = load_scenario(args.scenario, overrides);
  for (const std::string& note : scenario.notes) fmt::print(stderr, "note: {}\n", note);
  for (const std::string& warning : scenario.warnings) fmt::print(stderr, "warning: {}\n", warning);
  const std::filesystem::path out =
      args.out.empty() ? std::filesystem::path("results") / scenario.name
                       : std::filesystem::path(args.out);
  check_results_folder(out, {"log.csv", "summary.json"}, args.force);
  RunProgress progress(out / "log.csv.partial", scenario.initial.time_s,
                       scenario.initial.time_s + scenario.options.duration_s,
                       progress_wanted(args.report.quiet));
  RunResult run;
  std::string signal;
  {
    const InterruptFlag interrupt;  // Ctrl-C stops the run at the next sample, the log whole
    run = run_scenario(scenario, out, overrides, {}, interrupt.flag());
    signal = interrupt.signal_name();
  }
  progress.finish(run.sim.completed);
  if (!run.sim.completed && !run.stopped_at_fall)
    return report_unfinished_run(args, scenario, run, out, signal);
  if (run.fell) fmt::print("{}\n", fall_message(run));  // the result, said first
  print_run_line(scenario, run);
  print_tables(run);
  std::fflush(stdout);
  const int report = report_after_run(scenario.model_path, out, args.report);
  if (report != kExitOk) return report;
  return run.fell && args.fail_on_fall ? kExitFell : kExitOk;
}

// ---------------------------------------------------------------------------------------------
// dynamics

struct DynamicsArgs {
  std::string model;
  std::string q, qd, tau;
  bool json = false;
};

std::string join_names(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

// "1, 2.5,-3" -> numbers; empty text -> zeros of the expected size.
VecX parse_vector(const std::string& option, const std::string& text, std::size_t size,
                  const std::vector<std::string>& names) {
  const SourceLocation where{option, 0, 0};
  if (text.empty()) return VecX::Zero(static_cast<Eigen::Index>(size));
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos
                                                                     : comma - start);
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || errno == ERANGE)
      throw InputError(where, fmt::format("item {} is '{}', expected a number", values.size() + 1,
                                          item));
    if (!std::isfinite(value))
      throw InputError(where, fmt::format("item {} is '{}', expected a finite number",
                                          values.size() + 1, item));
    values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != size)
    throw InputError(where, fmt::format("expected {} comma-separated numbers ({}), got {}", size,
                                        join_names(names), values.size()));
  return Eigen::Map<const VecX>(values.data(), static_cast<Eigen::Index>(values.size()));
}

int cmd_dynamics(const DynamicsArgs& args) {
  const Model model = load_model_saying_warnings(args.model);
  const int nq = model.nq();
  const auto& names = model.coordinate_names();
  const auto& actuated = model.actuated_coordinates();
  const VecX q = parse_vector("--q", args.q, static_cast<std::size_t>(nq), names);
  const VecX qd = parse_vector("--qd", args.qd, static_cast<std::size_t>(nq), names);
  const VecX tau_actuated =
      parse_vector("--tau", args.tau, actuated.size(), model.actuated_joint_names());
  VecX tau = VecX::Zero(nq);
  for (std::size_t j = 0; j < actuated.size(); ++j)
    tau[actuated[j]] = tau_actuated[static_cast<Eigen::Index>(j)];

  DynamicsData data(model);
  MatX mass;
  VecX bias, qdd;
  mass_matrix(model, q, mass, data);
  bias_forces(model, q, qd, bias, data);
  forward_dynamics(model, q, qd, tau, {}, qdd, data);

  if (args.json) {
    Json out;
    out["q"] = to_json(q);
    out["qd"] = to_json(qd);
    out["tau"] = to_json(tau_actuated);
    out["mass_matrix"] = to_json(mass);
    out["bias"] = to_json(bias);
    out["qdd"] = to_json(qdd);
    std::cout << out.dump() << "\n";
    return kExitOk;
  }

  std::size_t width = 10;
  for (const auto& n : names) width = std::max(width, n.size());
  fmt::print("model {} ({} coordinates, {} actuated joints, mass {} kg, gravity {} m/s^2)\n",
             model.name(), nq, actuated.size(), model.total_mass_kg(), model.gravity_mps2());
  fmt::print("M(q) qdd + h(q, qd) = tau  (SI units: m, rad, s, kg, N, N*m)\n\n");
  fmt::print("{:<{}} {:>14} {:>14} {:>14} {:>14} {:>14}\n", "coordinate", width, "q", "qd",
             "tau", "bias h", "qdd");
  for (int i = 0; i < nq; ++i)
    fmt::print("{:<{}} {:>14.7g} {:>14.7g} {:>14.7g} {:>14.7g} {:>14.7g}\n",
               names[static_cast<std::size_t>(i)], width, q[i], qd[i], tau[i], bias[i], qdd[i]);
  fmt::print("\nmass matrix M(q), rows and columns in the order above:\n");
  for (int r = 0; r < nq; ++r) {
    fmt::print("{:<{}}", names[static_cast<std::size_t>(r)], width);
    for (int c = 0; c < nq; ++c) fmt::print(" {:>11.5g}", mass(r, c));
    fmt::print("\n");
  }
  fmt::print("\n(--json prints every number at full precision)\n");
  return kExitOk;
}

// ---------------------------------------------------------------------------------------------
// export mjcf

struct ExportArgs {
  std::string model;
  std::string output;
};

int cmd_export_mjcf(const ExportArgs& args) {
  const Model model = load_model_saying_warnings(args.model);
  const std::string xml = export_mjcf(model);
  if (args.output.empty() || args.output == "-") {
    std::cout << xml;
    if (!xml.empty() && xml.back() != '\n') std::cout << '\n';
  } else {
    write_file_atomically(args.output, xml);
  }
  return kExitOk;
}

// The command's action, stored when the command line names it (as register_gait_command does).
using SetAction = std::function<void(std::function<int()>)>;

// Adds `run` to `app`.
void register_run_command(CLI::App& app, const SetAction& set_action) {
  auto args = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "Simulate a scenario file; write DIR/log.csv and "
                                        "DIR/summary.json");
  run->add_option("scenario", args->scenario, "Scenario file (YAML)")
      ->required()
      ->type_name("FILE");
  run->add_option("--out,-o", args->out,
                  "Output folder (default: results/<scenario name>, under the working folder)")
      ->type_name("DIR");
  run->add_option("--set", args->sets,
                  "Override a scenario key before it is read, as a dotted path and a YAML\n"
                  "value; repeatable. E.g. --set duration_s=0.5 --set initial.q.hip_l=0.3\n"
                  "--set ground.mode=no_pull --set servos.joints.ankle_r.gains.kp=300")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one KEY=VALUE per --set, so the scenario is never swallowed
  run->add_flag("--force", args->force,
                "Overwrite the results (log.csv, summary.json) of an earlier run in the output "
                "folder");
  run->add_flag("--fail-on-fall", args->fail_on_fall,
                "Exit with 5 when the robot falls (for scripts; a fall is otherwise a result:\n"
                "exit 0, summary.json fell: true)");
  add_run_report_options(*run, args->report, true);
  run->footer(
      "log.csv columns: time_s, every q by coordinate name, every qd as <name>_rate; per servo\n"
      "<joint>_desired_rad, <joint>_torque_Nm; per contact point <point>_fz_N, <point>_z_m,\n"
      "<point>_contact; per foot <foot>_fx_N, <foot>_slide_m, <foot>_contact, <foot>_signal;\n"
      "com_x_m, com_z_m, cop_x_m (nan when nothing pushes), kinetic_J, potential_J, energy_J.\n"
      "Numbers round-trip exactly.\n"
      "A fall ends the run at the sample that met the scenario's fall criteria (the first\n"
      "line says FELL at t = ...; fall: {stop: false} runs on to the end).\n"
      "summary.json: completed, fell, fall_time_s, fall_reason, stopped_at_fall, duration_s,\n"
      "end_time_s, joints (torque, tracking),\n"
      "feet (peak force, penetration, slide), contacts (touchdowns, liftoffs, bounces,\n"
      "chatter), events, integrator, wall_time_s, energy drift (passive robots only).\n"
      "The format: docs/scenario_format.md. Unless --no-report: model.yaml (the model's copy),\n"
      "figures/, animation.mp4, animation.gif, snapshots.png, report.html (docs/report.md).");
  run->callback([args, set_action] { set_action([args] { return cmd_run(*args); }); });
}

// Adds `dynamics` to `app`.
void register_dynamics_command(CLI::App& app, const SetAction& set_action) {
  auto args = std::make_shared<DynamicsArgs>();
  auto* dyn = app.add_subcommand(
      "dynamics", "Print the mass matrix, bias forces and forward-dynamics accelerations of a "
                  "model at one state");
  dyn->add_option("model", args->model, "Model file (YAML)")->required()->type_name("FILE");
  dyn->add_option("--q", args->q,
                  "Coordinates, comma-separated, in the model's coordinate order (default 0).\n"
                  "Paper biped: x_hip,z_hip,pitch,hip_l,knee_l,ankle_l,hip_r,knee_r,ankle_r.\n"
                  "A list starting with '-.' needs the form --q=-.5,...")
      ->type_name("LIST");
  dyn->add_option("--qd", args->qd, "Velocities, comma-separated, same order (default 0)")
      ->type_name("LIST");
  dyn->add_option("--tau", args->tau,
                  "Torques of the actuated joints, comma-separated, in joint order\n"
                  "(paper biped: hip_l,knee_l,ankle_l,hip_r,knee_r,ankle_r; default 0)")
      ->type_name("LIST");
  dyn->add_flag("--json", args->json,
                "Print {\"q\", \"qd\", \"tau\" (as given), \"mass_matrix\" (rows), \"bias\", "
                "\"qdd\"} at full precision");
  dyn->callback([args, set_action] { set_action([args] { return cmd_dynamics(*args); }); });
}

// Adds `mjcf` to `export`.
void register_export_mjcf_command(CLI::App& exp, const SetAction& set_action) {
  auto args = std::make_shared<ExportArgs>();
  auto* mjcf = exp.add_subcommand("mjcf", "Write the model as MuJoCo MJCF (XML)");
  mjcf->add_option("model", args->model, "Model file (YAML)")->required()->type_name("FILE");
  mjcf->add_option("-o,--output", args->output, "Output file (default: standard output)")
      ->type_name("FILE");
  mjcf->callback([args, set_action] { set_action([args] { return cmd_export_mjcf(*args); }); });
}

int main_impl(int argc, char** argv) {
  CLI::App app{
      "bipedsim: planar (sagittal-plane) biped simulation.\n"
      "Units are SI and radians throughout; see the README and examples/."};
  app.name("bipedsim");
  app.set_version_flag("--version", std::string("bipedsim ") + BIPEDSIM_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok, 2 bad input (message on stderr), 3 the simulation diverged or was\n"
      "interrupted (Ctrl-C; the log up to there is kept), 4 a program the report needs\n"
      "(gnuplot, ffmpeg) is missing, 5 the robot fell under run --fail-on-fall (a fall is\n"
      "otherwise exit 0 with fell: true in summary.json).\n"
      "Run 'bipedsim <command> --help' for the options of a command.");

  // Each command stores its action when it is parsed; exactly one is (require_subcommand).
  std::function<int()> action;
  const SetAction set_action = [&](std::function<int()> a) { action = std::move(a); };
  register_run_command(app, set_action);
  register_dynamics_command(app, set_action);
  auto* exp = app.add_subcommand("export", "Write a model in another format");
  exp->require_subcommand(1);
  register_export_mjcf_command(*exp, set_action);
  register_urdf_commands(app, *exp, set_action);     // import urdf, export urdf
  register_tune_commands(app, set_action);           // tune servo|ground|friction, stepinfo
  register_report_commands(app, set_action);         // report DIR, plot LOG COLUMN...
  register_gait_command(app, set_action);            // gait
  register_passive_command(app, set_action);         // passive
  register_sweep_command(app, set_action);           // sweep
  register_optimize_command(app, set_action);        // optimize
#if BIPEDSIM_FULL_CLI
  register_import_mjcf_command(*app.get_subcommand("import"), set_action);  // import mjcf
  register_studio_command(app, set_action);                                 // studio
#else
  register_forwarded_command(*app.get_subcommand("import"), "mjcf", kImportMjcfDescription, argv,
                             set_action);
  register_forwarded_command(app, "studio", kStudioCommandDescription, argv, set_action);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0) {
      const std::string plain = explain_command_line(app, argc, argv);
      if (!plain.empty()) {
        std::fprintf(stderr, "error: %s\n", plain.c_str());
        return kExitBadInput;
      }
    }
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  return action ? action() : kExitInternal;
}

}  // namespace
}  // namespace bipedsim

int main(int argc, char** argv) {
  try {
    return bipedsim::main_impl(argc, argv);
  } catch (const bipedsim::InputError& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "error: %s\n", e.what());
    return bipedsim::kExitBadInput;
  } catch (const bipedsim::MissingToolError& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "error: %s\n", e.what());
    return bipedsim::kExitMissingTool;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return bipedsim::kExitInternal;
  }
}
