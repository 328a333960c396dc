#pragma once
// Scenario: one run described in a YAML file — which model, from which state, for how long,
// with which integrator, logged how often. Parsing checks everything a run needs before it
// starts; every problem is an InputError naming the file, the line and what was expected.
//
// The file (every key but `model` and `duration_s` optional; units in the key names):
//
//   name: triple_pendulum          # default: the file name without .yaml
//   description: free text
//   model: ../models/triple_pendulum.yaml   # relative to the scenario file's folder
//   gravity_mps2: 9.81             # overrides the model's gravity
//   duration_s: 5                  # rounded to a whole number of steps (the summary says so)
//   integrator: {type: rk4, dt_s: 1e-4}     # rk4 (default) or semi_implicit_euler
//   output: {rate_hz: 200}         # log sampling rate (default 100), rounded to whole steps
//   initial:
//     q:  {hinge_1: 0.5}           # by coordinate name; coordinates not named start at 0
//     qd: {hinge_2: -1.0}
//
// Overrides (`bipedsim run --set key=value`) are applied to the YAML tree before it is read:
// the key is a dotted path (integrator.dt_s, initial.q.hip_l), the value is YAML (5e-5, rk4,
// [1, 2]). A path that is not a key of the format is an error naming it; a bad value is an error
// naming the override.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "sim/simulate.hpp"

namespace bipedsim {

/// One `--set key=value`.
struct Override {
  std::string key;    ///< dotted path, e.g. integrator.dt_s
  std::string value;  ///< YAML text, e.g. 5e-5
};

/// Splits "key=value" at the first '='. Throws InputError if there is none or the key is empty.
Override parse_override(const std::string& text);

/// A parsed, validated scenario.
struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;        ///< the scenario file ("" when parsed from a string)
  std::filesystem::path model_path;  ///< the model file, resolved against the scenario's folder
  std::shared_ptr<const Model> model;  ///< loaded, with the gravity override applied
  SimOptions options;
  SimState initial;  ///< sized for the model, time 0
};

/// Reads a scenario file and its model. Throws InputError.
Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<Override>& overrides = {});
/// The same from text; `file_name` is used in messages and its folder resolves `model:`.
Scenario load_scenario_from_string(const std::string& yaml_text, const std::string& file_name,
                                   const std::vector<Override>& overrides = {});

}  // namespace bipedsim
