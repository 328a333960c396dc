#include "walk_bench/bipedsim_runs.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "scenario/robot_system.hpp"
#include "scenario/runner.hpp"
#include "scenario/walk.hpp"
#include "sim/integrator.hpp"
#include "sim/simulate.hpp"

namespace bipedsim::walk_bench {


std::vector<IntegratorSetting> expand_spec(const std::string& spec) {
  const std::vector<std::string> parts = split(spec, ':');
  std::vector<IntegratorSetting> settings(1);
  settings[0].kind = parts[0];
  settings[0].label = parts[0];
  if (parts[0] == "default") {  // the scenario as it is: for a walk naming none, the default
    settings[0].kind = std::string(to_string(kDefaultIntegrator.kind));
    settings[0].label = "as shipped (the default)";
    settings[0].dt_s = kDefaultIntegrator.dt_s;
  } else {
    settings[0].overrides.push_back({"integrator.type", parts[0]});
  }
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::size_t eq = parts[i].find('=');
    if (eq == std::string::npos)
      throw InputError("--integrator " + spec + ": '" + parts[i] + "' is not KEY=VALUE");
    const std::string key = parts[i].substr(0, eq);
    std::string scenario_key;
    if (key == "dt") scenario_key = "integrator.dt_s";
    else if (key == "rtol") scenario_key = "integrator.rtol";
    else if (key == "atol") scenario_key = "integrator.atol";
    else if (key == "max_step") scenario_key = "integrator.max_step_s";
    else throw InputError("--integrator " + spec + ": unknown key '" + key +
                          "' (expected dt, rtol, atol or max_step)");
    std::vector<IntegratorSetting> expanded;
    for (const std::string& text : split(parts[i].substr(eq + 1), ',')) {
      const double value = parse_number(text, "--integrator " + spec);
      for (IntegratorSetting s : settings) {
        s.overrides.push_back({scenario_key, text});
        if (key == "dt") s.dt_s = value;
        else s.label += fmt::format(" {}={}", key, text);
        expanded.push_back(s);
      }
    }
    settings = std::move(expanded);
  }
  return settings;
}


namespace {

/// The whole of `bipedsim run FILE --no-report --set ...` but the process: loading the scenario
/// (YAML, the trajectory CSV, the model), the run with its 1 kHz log.csv and summary.json.
Timing time_command(const std::string& path, const std::vector<Override>& overrides) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "bipedsim_walk_bench_command";
  return time_call([&] {
    const Scenario scenario = load_scenario(path, overrides);
    run_scenario(scenario, out, overrides);
  });
}

/// `bipedsim run FILE --no-report --set ...` as typed: the bipedsim program (the build tree's,
/// BIPEDSIM_EXECUTABLE), its start and loading included.
Timing time_typed(const std::string& path, const std::vector<Override>& overrides) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "bipedsim_walk_bench_typed";
  std::vector<std::string> argv = {BIPEDSIM_EXECUTABLE, "run", path, "--no-report", "--force",
                                   "-o", out.string()};
  for (const Override& o : overrides) {
    argv.push_back("--set");
    argv.push_back(o.key + "=" + o.value);
  }
  return time_process(argv);
}

/// Runs a scenario once through the runner (no files) for its walk figures, then `repeats`
/// times through simulate() alone, timed, keeping q at every output sample, and `repeats` times
/// as the whole command (time_command).
Row run_bipedsim(const std::string& path, const std::vector<Override>& overrides,
                 const std::string& engine, const std::string& label, int repeats,
                 AngleSamples& samples) {
  const Scenario scenario = load_scenario(path, overrides);
  Row row;
  row.engine = engine;
  row.integrator = label;
  row.ran = true;
  const bool cvode = scenario.options.integrator == IntegratorKind::cvode;
  row.dt_s = cvode ? kNaN : scenario.options.dt_s;

  const RunResult observed = run_scenario(scenario, {}, {}, RunFiles{false, false});
  row.completed = observed.sim.completed;
  row.fell = observed.fell;
  row.steps = observed.walk ? observed.walk->steps : 0;
  row.integrator_steps = observed.sim.steps;
  row.contact_events = observed.sim.guard_events;
  if (observed.walk) {
    row.distance_m = observed.walk->distance_m;
    row.first_ankle_peak_Nm = observed.walk->first_ankle_peak_filtered_Nm;
    row.first_hip_min_Nm = observed.walk->first_hip_min_filtered_Nm;
    row.first_hip_max_Nm = observed.walk->first_hip_max_filtered_Nm;
  }
  row.status = observed.sim.completed ? (observed.fell ? fmt::format("fell at {:.3f} s",
                                                                     observed.fall_time_s)
                                                       : "ok")
                                      : observed.sim.message;

  for (int r = 0; r < repeats; ++r) {
    RobotSystem system(scenario.setup);
    SimState state = scenario.initial;
    if (state.z.size() != system.nz() || static_cast<int>(state.mode.size()) != system.nmode())
      state = system.initial_state(scenario.initial.time_s, scenario.initial.q,
                                   scenario.initial.qd);
    auto sink = [&](const SimState& s) { samples.record_at(s.time_s, s.q); };
    SimResult result;
    row.best.keep_best(time_call([&] { result = simulate(system, state, scenario.options, sink); }));
    if (!result.completed) break;  // a failed run is not timed again
  }
  for (int r = 0; r < repeats && row.completed; ++r) {
    row.command.keep_best(time_command(path, overrides));
    row.typed.keep_best(time_typed(path, overrides));
  }
  return row;
}

// The walk's overrides, then `more`.
std::vector<Override> with(const WalkCase& walk, const std::vector<Override>& more) {
  std::vector<Override> all = walk.overrides;
  all.insert(all.end(), more.begin(), more.end());
  return all;
}

}  // namespace

AngleSamples CaseReference::make_samples() const {
  return AngleSamples(scenario.initial.time_s, 1.0 / scenario.options.output_rate_hz,
                      duration_s(), scenario.model->nq());
}

CaseReference run_reference(const WalkCase& walk, double rtol, double atol) {
  const std::vector<Override> overrides =
      with(walk, {{"integrator.type", "cvode"},
                  {"integrator.rtol", fmt::format("{:g}", rtol)},
                  {"integrator.atol", fmt::format("{:g}", atol)}});
  Scenario scenario = load_scenario(walk.scenario, overrides);
  const AngleSamples empty(scenario.initial.time_s, 1.0 / scenario.options.output_rate_hz,
                           scenario.options.duration_s, scenario.model->nq());
  CaseReference ref{walk, std::move(scenario), fmt::format("cvode rtol={:g} atol={:g}", rtol, atol),
                    Row{}, empty, WalkTarget{}};
  for (const JointServo& s : ref.scenario.setup.servos) ref.target.joints.push_back(s.coordinate);
  ref.target.pitch = ref.scenario.fall.base_pitch;
  if (const auto schedule = walk_schedule(ref.scenario.setup))
    ref.target.stand_end_s = schedule->first_liftoff_s;
  ref.row = run_bipedsim(walk.scenario, overrides, "reference", ref.label, 1, ref.samples);
  if (!ref.row.completed)
    throw InputError(fmt::format("the reference run of {} failed: {}", walk.name, ref.row.status));
  ref.target.steps = ref.row.steps;
  ref.row.stable = !ref.row.fell;
  ref.row.errors = compare_angles(ref.samples, ref.samples, ref.target.joints, ref.target.pitch,
                                  ref.target.stand_end_s);
  return ref;
}

Row run_ours(const CaseReference& reference, const IntegratorSetting& setting, int repeats,
             AngleSamples& samples, const std::string& engine) {
  const WalkTarget& target = reference.target;
  Row row = run_bipedsim(reference.walk.scenario, with(reference.walk, setting.overrides), engine,
                         setting.label, repeats, samples);
  row.errors = compare_angles(samples, reference.samples, target.joints, target.pitch,
                              target.stand_end_s);
  row.stable = row.completed && !row.fell && row.steps >= target.steps;
  if (row.status == "ok" && !row.stable)
    row.status = fmt::format("walked {} of {} steps", row.steps, target.steps);
  return row;
}

}  // namespace bipedsim::walk_bench
