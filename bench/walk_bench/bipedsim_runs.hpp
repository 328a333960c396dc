#pragma once
// The walk bench's runs of bipedsim: a walk (a scenario and its overrides), its reference (CVODE
// at a tight tolerance) and each of our integrator settings on it, compared with the reference.
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "walk_bench/measure.hpp"

namespace bipedsim::walk_bench {

/// One of our integrator settings: a kind and the scenario overrides that select it.
struct IntegratorSetting {
  std::string label;  ///< e.g. "rk4" or "cvode rtol=1e-06"
  std::string kind;
  double dt_s = kNaN;  ///< fixed step; NaN for CVODE
  std::vector<Override> overrides;
};

/// Expands one --integrator spec (KIND[:KEY=V[,V...]]..., or "default": the scenario as it is)
/// into its settings (the product of its value lists).
std::vector<IntegratorSetting> expand_spec(const std::string& spec);

/// A walk to bench: a scenario file and the overrides that make it this walk (a ground mode).
struct WalkCase {
  std::string name;
  std::string scenario;
  std::vector<Override> overrides;
};

/// A walk's reference run: CVODE at the reference tolerances, its samples, and what every other
/// run of the walk is compared with.
struct CaseReference {
  WalkCase walk;
  Scenario scenario;  ///< the walk with the reference integrator (MuJoCo's twin is made of it)
  std::string label;  ///< "cvode rtol=1e-10 atol=1e-12"
  Row row;
  AngleSamples samples;
  WalkTarget target;

  double duration_s() const { return scenario.options.duration_s; }
  AngleSamples make_samples() const;  ///< empty samples on the reference's grid
};

/// Runs the walk's reference. Throws InputError when it does not complete.
CaseReference run_reference(const WalkCase& walk, double rtol, double atol);

/// One of ours on the walk (the walk's overrides, then the setting's): its figures from an
/// untimed run of the runner, `repeats` timed simulate() runs and whole commands, and its
/// errors against the reference; stable when it completed, did not fall and walked the
/// reference's steps.
Row run_ours(const CaseReference& reference, const IntegratorSetting& setting, int repeats,
             AngleSamples& samples, const std::string& engine = "bipedsim");

}  // namespace bipedsim::walk_bench
