#pragma once
// Scenario: one run described in a YAML file — which model, from which state, for how long,
// with which integrator, servos, ground, contact signals and pushes, logged how often. Parsing
// checks everything a run needs before it starts; every problem is an InputError naming the
// file, the line and what was expected. The whole format, key by key, is docs/scenario_format.md.
//
//   name: paper_stand              # default: the file name without .yaml
//   description: free text
//   model: ../models/paper_biped.yaml      # relative to the scenario file's folder
//   gravity_mps2: 9.81             # overrides the model's gravity
//   duration_s: 3
//   integrator: {type: cvode, rtol: 1e-6, atol: 1e-8, max_step_s: 0.01}   # or {type: rk4, dt_s: 2e-5}
//   output: {rate_hz: 500}
//   initial: {q: {z_hip: 0.95}, qd: {}}     # by coordinate name; others start at 0
//   trajectory: {file: walk.csv, interpolation: linear}
//   servos: {enabled: true, gains: {kp: 241, kd: 110, ki: 55}, torque_limit_Nm: null,
//            joints: {ankle_r: {gains: {kp: 300}, torque_limit_Nm: 120, hold_rad: 0.05}}}
//   ground: {enabled: true, mode: paper, gains: {kp: 1.8e6, kd: 3e4, ki: 11e6},
//            friction: {gains: {kp: 8e4, kd: 5e3, ki: 1e5}, coulomb_mu: null}}
//   events: [{time_s: 1.0, foot: foot_l, contact: off}]
//   pushes: [{body: torso, point_m: [0, 0.25], force_N: [50, 0], start_s: 1.0, end_s: 1.2}]
//   fall: {min_hip_height_m: 0.5, max_pitch_rad: 1.0, stop: true}
//
// Overrides (`bipedsim run --set key=value`) are applied to the YAML tree before it is read:
// the key is a dotted path (integrator.dt_s, initial.q.hip_l, servos.joints.ankle_r.gains.kp,
// events.0.time_s), the value is YAML (5e-5, rk4, [1, 2], {type: cvode}). A path that is not a
// key of the format is an error naming it; a bad value is an error naming the override.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "scenario/robot_system.hpp"
#include "sim/simulate.hpp"

namespace bipedsim {

/// One `--set key=value`.
struct Override {
  std::string key;    ///< dotted path, e.g. integrator.dt_s
  std::string value;  ///< YAML text, e.g. 5e-5
};

/// Splits "key=value" at the first '='. Throws InputError if there is none or the key is empty.
Override parse_override(const std::string& text);

/// The scenario's text with the overrides written into its YAML tree (the file's comments do not
/// survive): a file that reads as the text does with those overrides. Why: `bipedsim optimize`
/// writes its best candidate as a scenario that runs without --set. Throws InputError for text
/// that is no YAML map or an override that load_scenario refuses by its key.
std::string scenario_text_with_overrides(const std::string& yaml_text,
                                        const std::string& file_name,
                                        const std::vector<Override>& overrides);

/// Checks that an override's key is a path of the scenario format (names of joints and
/// coordinates are checked against the model only when the scenario is read). Throws InputError
/// naming the override. Why: a sweep refuses an unknown --vary key before it runs anything.
void check_override_key(const Override& override_to_check);

/// When a run counts as fallen (checked at every logged sample) and what then happens.
struct FallCriteria {
  std::optional<double> min_hip_height_m = 0.5;  ///< floating base z below this: fallen
  std::optional<double> max_pitch_rad = 1.0;     ///< |floating base pitch| above this: fallen
  /// The run ends at the sample that met a criterion (the log, summary and report end there);
  /// false: it goes on to its end, for whoever wants to watch the fall.
  bool stop = true;
  /// Coordinates of the floating base (the model's first planar joint); -1 when the model has
  /// none, and then nothing counts as a fall.
  int base_z = -1;
  int base_pitch = -1;
};

/// A parsed, validated scenario.
/// Caps on the size of a run (the scenario's `limits`), checked when the scenario is read: a
/// duration that needs more steps or log rows is refused with a message naming the limit, which
/// --set limits.<key>=N raises. Why: a mistyped duration (1e9 s) must not run for days and fill
/// the disk with a log; the defaults are ~100x the paper's longest runs.
struct RunLimits {
  double max_steps = 1e8;     ///< integrator grid steps, duration / dt (CVODE: output intervals)
  double max_log_rows = 1e6;  ///< output samples, duration * output rate (~1 GB of the biped's log)
};

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;        ///< the scenario file ("" when parsed from a string)
  std::filesystem::path model_path;  ///< the model file, resolved against the scenario's folder
  std::shared_ptr<const Model> model;  ///< loaded, with the gravity override applied
  std::filesystem::path trajectory_path;  ///< empty when there is no trajectory
  SimOptions options;
  RunLimits limits;
  RobotSetup setup;   ///< servos, ground, signals, pushes, resolved against `model`
  FallCriteria fall;
  /// State at time 0: RobotSystem(setup).initial_state(0, q, qd), sized for the whole system.
  SimState initial;
  /// Things the reader ignored or adjusted that a person should know (printed by the CLI).
  std::vector<std::string> notes;
  /// What looks wrong though it is valid, "file:line: ..." (model/plausibility.hpp, the
  /// trajectory's ranges): printed by the CLI, and in summary.json's notes as "warning: ...".
  std::vector<std::string> warnings;

  /// No servos, no ground contact, no pushes: only then is total energy conserved.
  bool passive() const;
};

/// Reads a scenario file, its model and its trajectory. Throws InputError.
Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<Override>& overrides = {});
/// The same from text; `file_name` is used in messages and its folder resolves `model:` and
/// `trajectory.file`.
Scenario load_scenario_from_string(const std::string& yaml_text, const std::string& file_name,
                                   const std::vector<Override>& overrides = {});

/// An integrator written as a scenario's `integrator` section ("{type: rk4, dt_s: 2e-3}"; a bare
/// name is its type), read by the scenario's own rules (the kind, dt_s, the cvode and rosenbrock2
/// tolerances) into `base`'s integrator fields; base.duration_s checks the step plan. Why: a
/// command that runs no scenario (passive) takes its integrator in the same words. Throws
/// InputError located at `source` (the flag that gave the text).
SimOptions read_integrator_text(const std::string& yaml_text, const std::string& source,
                                const SimOptions& base);

/// The files a scenario's text names, resolved as load_scenario resolves them: `model:` and
/// `trajectory.file` after the overrides, against the folder of `file_name`; empty where the key
/// is absent or not a text. Opens no file. Why: a caller that confines what may be read (the
/// studio's workspace) checks these before load_scenario opens them. Throws InputError for text
/// that is no YAML or an override whose key is no key of the format.
struct ScenarioFiles {
  std::filesystem::path model;
  std::filesystem::path trajectory;
};
ScenarioFiles scenario_files(const std::string& yaml_text, const std::string& file_name,
                             const std::vector<Override>& overrides = {});

}  // namespace bipedsim
