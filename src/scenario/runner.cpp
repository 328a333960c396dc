#include "scenario/runner.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "dynamics/dynamics.hpp"
#include "report/csv.hpp"
#include "report/json.hpp"
#include "sim/system.hpp"

namespace bipedsim {

std::vector<std::string> log_columns(const Model& model) {
  std::vector<std::string> names{"time_s"};
  for (const auto& n : model.coordinate_names()) names.push_back(n);
  for (const auto& n : model.coordinate_names()) names.push_back(n + "_rate");
  for (const char* n : {"kinetic_J", "potential_J", "energy_J"}) names.emplace_back(n);
  std::set<std::string> seen;
  for (const auto& n : names)
    if (!seen.insert(n).second)
      throw InputError(model.spec().where,
                       "coordinate names give the log two columns named '" + n + "'");
  return names;
}

RunResult run_scenario(const Scenario& scenario, const std::filesystem::path& output_dir,
                       const std::vector<Override>& overrides) {
  const Model& model = *scenario.model;
  const int nq = model.nq();
  std::error_code ec;
  std::filesystem::create_directories(output_dir, ec);
  if (ec)
    throw InputError(SourceLocation{output_dir.string(), 0, 0},
                     "cannot make the output folder: " + ec.message());

  RunResult run;
  run.log_path = output_dir / "log.csv";
  run.summary_path = output_dir / "summary.json";
  // Results of an earlier run in this folder must not pass for this run's.
  std::filesystem::remove(run.log_path, ec);
  std::filesystem::remove(run.summary_path, ec);

  CsvWriter csv(run.log_path);
  csv.header(log_columns(model));

  DynamicsData energy_data(model);
  std::vector<double> row(static_cast<std::size_t>(1 + 2 * nq + 3));
  double max_kinetic = 0.0;
  bool first = true;
  auto sink = [&](const SimState& s) {
    forward_kinematics(model, s.q, s.qd, energy_data);
    const double kinetic = kinetic_energy(model, energy_data);
    const double potential = potential_energy(model, energy_data);
    const double energy = kinetic + potential;
    std::size_t k = 0;
    row[k++] = s.time_s;
    for (int i = 0; i < nq; ++i) row[k++] = s.q[i];
    for (int i = 0; i < nq; ++i) row[k++] = s.qd[i];
    row[k++] = kinetic;
    row[k++] = potential;
    row[k++] = energy;
    csv.row(row);
    if (first) {
      run.energy_initial_J = energy;
      first = false;
    }
    run.energy_final_J = energy;
    run.energy_max_drift_J = std::max(run.energy_max_drift_J, std::abs(energy - run.energy_initial_J));
    max_kinetic = std::max(max_kinetic, kinetic);
  };

  PassiveSystem system(model);
  SimState state = scenario.initial;
  run.sim = simulate(system, state, scenario.options, sink);
  run.rows = static_cast<long long>(csv.rows());
  csv.commit();

  run.energy_scale_J = std::max(std::abs(run.energy_initial_J), max_kinetic);
  run.energy_drift_rel = run.energy_scale_J > 0.0
                             ? run.energy_max_drift_J / run.energy_scale_J
                             : std::numeric_limits<double>::quiet_NaN();

  const SimResult& sim = run.sim;
  Json summary;
  summary["scenario"] = scenario.name;
  summary["scenario_file"] = scenario.file.string();
  summary["model"] = model.name();
  summary["model_file"] = scenario.model_path.string();
  Json sets = Json::array();
  for (const Override& o : overrides) sets.push_back(o.key + "=" + o.value);
  summary["overrides"] = sets;
  summary["completed"] = sim.completed;
  summary["diverged"] = sim.diverged;
  summary["message"] = sim.message;
  summary["integrator"] = std::string(to_string(scenario.options.integrator));
  summary["dt_s"] = scenario.options.dt_s;
  summary["duration_s"] = sim.plan.duration_s;
  summary["duration_requested_s"] = scenario.options.duration_s;
  summary["end_time_s"] = sim.end_time_s;
  summary["steps"] = sim.steps;
  summary["steps_planned"] = sim.plan.steps;
  summary["output_rate_hz"] = sim.plan.output_rate_hz;
  summary["rows"] = run.rows;
  summary["wall_time_s"] = sim.wall_time_s;
  summary["realtime_factor"] =
      sim.wall_time_s > 0.0 ? (sim.end_time_s - scenario.initial.time_s) / sim.wall_time_s
                            : std::numeric_limits<double>::quiet_NaN();
  summary["energy_initial_J"] = run.energy_initial_J;
  summary["energy_final_J"] = run.energy_final_J;
  summary["energy_max_drift_J"] = run.energy_max_drift_J;
  summary["energy_scale_J"] = run.energy_scale_J;
  summary["energy_drift_rel"] = run.energy_drift_rel;  // null when the scale is 0
  summary["energy_note"] =
      "sampled at the output rate; drift = max |E - E0|, relative to max(|E0|, max kinetic)";
  summary["log"] = "log.csv";
  write_json_file(run.summary_path, summary);
  return run;
}

}  // namespace bipedsim
