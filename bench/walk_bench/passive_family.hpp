#pragma once
// The passive walkers as rows of the walk bench's family (docs/walk_bench.md): for each walker
// and heel strike, the `bipedsim passive` command's work and `strides` strides from the fixed
// point with the default stance integrator, against CVODE at rtol 1e-10; on the compliant
// ground, MuJoCo (walk_bench/mujoco_passive) at its largest stable step.
#include <string>
#include <vector>

#include "io/json.hpp"
#include "walk_bench/family.hpp"

namespace bipedsim::walk_bench {

struct PassiveFamilyOptions {
  /// repeats, the reference's tolerances, MuJoCo's integrators, the cases to run (`only`: by
  /// name, or "passive" for all of them; empty: all); its dt list and dir are not used.
  FamilyOptions family;
  int strides = 10;  ///< strides from the fixed point: the simulation timed and compared
  /// MuJoCo's steps in the walker's time unit sqrt(l/g), largest first.
  std::vector<double> mujoco_dt_units = {1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5};
};

/// The names of the passive cases ("passive simplest_walker rigid", ...).
std::vector<std::string> passive_case_names();

/// Runs the passive cases, prints their table and returns them as JSON.
Json run_passive_family(const PassiveFamilyOptions& options);

}  // namespace bipedsim::walk_bench
