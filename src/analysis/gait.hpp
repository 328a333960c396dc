#pragma once
// Gait generator: the paper's walk (its figure 5, A-H) as open-loop joint trajectories.
//
// make_gait() plans, offline, where the hip point and the two feet should be over time (the robot
// drops, stands, shifts, then takes `steps` steps, then stops with its feet apart), solves the
// leg's inverse kinematics on the model for every keyframe (numerically, on the model's own
// forward kinematics, so any biped of the same topology works: a planar floating base, and per
// leg a hip, a knee and an ankle down to a foot with contact points), and returns piecewise-
// linear joint keyframes plus the contact-signal events that free the swing foot. At run time
// nothing but the paper's control acts: PID servos tracking the keyframes, the PID ground and
// friction, and the scheduled signals. See docs/walking.md for how the defaults were found.
//
// write_gait_files() writes it as a trajectory CSV and the scenario that runs it; bipedsim run
// measures the walk (scenario/walk.hpp).
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "control/trajectory.hpp"
#include "model/model.hpp"
#include "scenario/contact_signal.hpp"

namespace bipedsim {

/// What shapes a walk. Lengths in metres, times in seconds, angles in radians. x is forward.
/// A foot's x is its ankle's x; heights are of the sole (its contact points) above the ground.
/// The defaults are the walk of examples/scenarios/paper_walk.csv (docs/walking.md says how they
/// were found).
struct GaitParameters {
  // The four a user sets most (`bipedsim gait` flags):
  double step_length_m = 0.22;  ///< distance between successive foot placements (> 0)
  double step_time_s = 0.45;    ///< one step: single support + double support (> 0)
  double clearance_m = 0.04;    ///< swing sole height at mid-swing (> 0)
  int steps = 10;               ///< steps taken, alternating, the first with first_swing_foot

  // Start (the paper's A and B): the robot is dropped and stands on zero angles.
  double stand_time_s = 1.2;     ///< time from the drop to the first motion (> the fall time)
  double drop_height_m = 0.10;   ///< initial sole height above the ground (>= 0)
  double shift_time_s = 0.4;     ///< double support before the first liftoff: crouch, lean, shift
  double first_hip_start_m = 0.0;  ///< hip x over the first stance ankle at the first liftoff

  // The walk:
  double double_support_s = 0.08;    ///< of step_time_s, both feet down (>= 0, < step time)
  double hip_lowering_m = 0.02;      ///< walking hip height below the standing height (>= 0)
  double torso_lean_rad = 0.05;      ///< forward lean of the pelvis and torso (pitch = -lean)
  double stance_compression_m = 0.005;  ///< planted soles commanded this far into the ground
  double landing_height_m = 0.01;    ///< swing sole aimed this high at the planned touchdown
  double hip_start_m = -0.02;  ///< hip x relative to the stance ankle at the start of single support
  double hip_end_m = 0.10;     ///< ... and at its end ("well forward over the stance foot")
  double hip_speed_ratio = 1.0;  ///< hip speed at the phase changes / mean walking speed (> 0)
  double signal_lead_s = 0.03;   ///< swing foot's contact signal back on this long before touchdown
  double signal_off_delay_s = 0.04;  ///< swing foot's signal off this long after single support starts:
                                     ///< the servos lag the plan, the landing foot needs the time
  double toe_roll_rad = 0.0;  ///< ankle push-off: the trailing foot rolls onto its toe by this
                              ///< angle (heel up, about its front contact point) from late in the
                              ///< other foot's single support to its own liftoff, unloaded at the
                              ///< end, and is flat again by mid-swing (>= 0, < 0.8; 0: flat feet)

  // End: after the last touchdown the hip moves between the feet and the robot stands.
  double stop_time_s = 0.6;    ///< (> 0)
  double settle_time_s = 1.0;  ///< held after the trajectory ends (>= 0)

  // Discretization and inverse kinematics:
  double keyframe_interval_s = 0.02;  ///< spacing of the piecewise-linear keyframes (> 0)
  double min_knee_rad = 0.08;  ///< the leg is never commanded straighter than this (> 0): the hip
                               ///< is lowered where it would be (a reach cap)
  int first_swing_foot = 0;    ///< foot index of make_contact_layout (0: foot_l, the paper's)
};

/// A number of GaitParameters by its name (the field's, as the trajectory CSV's `# parameters:`
/// block writes it). Why: `bipedsim sweep` and `optimize` vary gait.<name>, and a gait-made
/// trajectory reads back into its parameters. first_swing_foot is not here: the scenario's
/// first contact-signal switch names it (walk_schedule).
struct GaitParameterField {
  const char* name;
  double GaitParameters::*real = nullptr;  ///< a real number, or
  int GaitParameters::*whole = nullptr;    ///< a whole number (set by rounding to the nearest)
  bool starts_line = false;                ///< a new line of the CSV's parameter block
  /// Written only when it is not 0 and read as 0 when absent: a parameter added after the CSVs
  /// of today were written (so that their bytes, paper_walk.csv's too, stay as they are).
  bool optional = false;
};

/// Every field of the CSV's parameter block, in its order.
std::span<const GaitParameterField> gait_parameter_fields();
/// The field named `name`, or nullptr.
const GaitParameterField* find_gait_parameter(std::string_view name);
/// The names, comma separated (for messages that say what was expected).
std::string gait_parameter_names();
double gait_parameter(const GaitParameters& p, const GaitParameterField& field);
void set_gait_parameter(GaitParameters& p, const GaitParameterField& field, double value);

/// The parameters in a trajectory CSV's `# parameters:` block (write_trajectory_csv), or none
/// when the file has no such block (it was not made by the gait generator). first_swing_foot
/// keeps its default. Throws InputError when the block is there but incomplete or unreadable.
std::optional<GaitParameters> read_gait_parameters(const std::filesystem::path& trajectory_csv);

/// One planned step.
struct GaitStep {
  int swing_foot = -1, stance_foot = -1;  ///< foot indices of make_contact_layout
  double liftoff_s = 0.0;    ///< single support starts (the swing foot's signal goes off)
  double touchdown_s = 0.0;  ///< planned touchdown (the swing foot at landing_height_m)
  double end_s = 0.0;        ///< end of the following double support (or of the stop)
  double from_x_m = 0.0, to_x_m = 0.0;  ///< swing ankle x before and after
  double stance_x_m = 0.0;              ///< stance ankle x
};

/// A planned walk: the trajectory the servos track, the signal events, and the plan behind them.
struct Gait {
  explicit Gait(Trajectory t) : trajectory(std::move(t)) {}
  Trajectory trajectory;                    ///< piecewise linear, one column per actuated joint
  std::vector<ContactSignalEvent> events;   ///< by foot index of make_contact_layout, sorted
  double duration_s = 0.0;                  ///< run length (the trajectory end + settle time)
  GaitParameters parameters;
  std::vector<std::string> joints;          ///< trajectory columns (the actuated joints)
  std::vector<double> time_s;               ///< keyframe times
  std::vector<std::vector<double>> rows;    ///< rows[k][c]: joint c at time_s[k], rad
  std::vector<VecX> planned_q;              ///< full planned q at each keyframe (base included)
  VecX initial_q;                           ///< the drop pose: hip drop_height_m above standing
  std::vector<GaitStep> steps;
  double stand_end_s = 0.0;   ///< the end of the stand (the paper's B): the crouch and lean start
  double walk_start_s = 0.0;  ///< the first liftoff
  double walk_end_s = 0.0;    ///< the end of the trajectory
  std::vector<std::string> foot_names;  ///< by foot index
  int base_x = 0, base_z = 1, base_pitch = 2;  ///< coordinate indices of the floating base
  struct Leg {
    int foot = -1;               ///< foot index
    int hip = -1, knee = -1, ankle = -1;  ///< coordinate indices in q
    int hip_column = -1, knee_column = -1, ankle_column = -1;  ///< trajectory columns
  };
  std::vector<Leg> legs;  ///< by foot index
};

/// Plans the walk on the model's kinematics. Throws InputError for bad parameters, a model of
/// another topology, and for a plan the robot cannot follow (src/analysis/gait_checks.hpp): a
/// foot its leg cannot reach, a joint past the model's limits_rad, a foot through the ground.
/// Such a refusal is located at the parameter that drives it (SourceLocation "step_length_m
/// 0.6"), and names the keyframe (the paper's phases, docs/walking.md) and what would fit.
Gait make_gait(const Model& model, const GaitParameters& p = {});

/// Writes the trajectory as a CSV file (docs/trajectory_format.md): a comment block with the
/// parameters, the contact-signal events and the duration, `# units: rad`,
/// `# interpolation: linear`, then `time,<joint>,...` and one row a keyframe.
void write_trajectory_csv(const Gait& gait, const std::string& path);
/// The same as text.
std::string trajectory_csv(const Gait& gait);

/// The scenario that runs a gait, as YAML text (docs/scenario_format.md): the drop pose, the
/// trajectory file, the paper's servo, ground and friction gains, the contact-signal events, CVODE.
/// `model_file` and `trajectory_file` are written as given (relative to the scenario's folder).
std::string gait_scenario_yaml(const Model& model, const Gait& gait, const std::string& name,
                               const std::string& model_file, const std::string& trajectory_file);

/// The two files of a gait.
struct GaitFiles {
  std::filesystem::path scenario;    ///< DIR/NAME.yaml
  std::filesystem::path trajectory;  ///< DIR/NAME.csv
};

/// Writes DIR/NAME.csv and DIR/NAME.yaml (making DIR); the scenario refers to `model_file`
/// relative to DIR. Throws InputError when they cannot be written.
GaitFiles write_gait_files(const Model& model, const Gait& gait,
                           const std::filesystem::path& model_file,
                           const std::filesystem::path& dir, const std::string& name);

}  // namespace bipedsim
