#pragma once
// The scenario runner: simulates a Scenario and writes its results to a folder.
//
//   DIR/log.csv       one row per output sample. Columns:
//                       time_s                     time, s
//                       <coordinate>               every q by coordinate name (m or rad)
//                       <coordinate>_rate          every qd (m/s or rad/s)
//                       kinetic_J, potential_J, energy_J   (potential zero at z = 0)
//                     numbers in shortest round-trip form: parsing gives back the exact doubles,
//                     so a logged state can be used to restart a run bit for bit.
//   DIR/summary.json  completed, diverged, message, duration and step figures, wall time and the
//                     energy drift (see RunResult).
// Both are written under a temporary name (<file>.partial) and renamed when the run ends; a run
// that diverged keeps its log up to the last finite state and says completed: false.
#include <filesystem>
#include <vector>

#include "scenario/scenario.hpp"

namespace bipedsim {

/// What a scenario run did, with the energy figures of the log.
struct RunResult {
  SimResult sim;
  std::filesystem::path log_path;
  std::filesystem::path summary_path;
  long long rows = 0;              ///< data rows in log.csv
  double energy_initial_J = 0.0;
  double energy_final_J = 0.0;     ///< at the last logged sample
  double energy_max_drift_J = 0.0; ///< max over samples of |E - E0|
  /// The energy the drift is measured against: max(|E0|, largest kinetic energy logged). |E0|
  /// alone can be near zero (potential energy is zero at z = 0, an arbitrary level), while the
  /// kinetic energy is what the motion exchanges; 0 only for a robot at rest with E0 = 0.
  double energy_scale_J = 0.0;
  double energy_drift_rel = 0.0;   ///< energy_max_drift_J / energy_scale_J (NaN when scale is 0)
};

/// Column names of log.csv for a model (see above).
std::vector<std::string> log_columns(const Model& model);

/// Runs the scenario and writes DIR/log.csv and DIR/summary.json (making DIR if needed).
/// `overrides` are only recorded in the summary. Throws InputError when DIR cannot be written.
RunResult run_scenario(const Scenario& scenario, const std::filesystem::path& output_dir,
                       const std::vector<Override>& overrides = {});

}  // namespace bipedsim
