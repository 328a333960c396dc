#pragma once
// The walk bench's family of gaits: for each gait, bipedsim's default integrator (the scenario
// naming none) against CVODE at the reference tolerances, and MuJoCo at its largest stable step.
#include <filesystem>
#include <string>
#include <vector>

#include "io/json.hpp"
#include "walk_bench/bipedsim_runs.hpp"

namespace bipedsim::walk_bench {

struct FamilyOptions {
  int repeats = 3;
  double reference_rtol = 1e-10, reference_atol = 1e-12;
  std::vector<std::string> mujoco_integrators = {"euler", "rk4"};
  std::vector<double> mujoco_dt_s;  ///< largest first; each integrator stops at its first stable
  std::vector<std::string> only;    ///< gait names to run; empty: all
  std::filesystem::path dir;        ///< where the planned gaits' files are written
};

/// The gaits of the family, planned with make_gait into `dir` (but the paper's walk, which is
/// examples/scenarios/paper_walk.yaml): the default walk, the slow gait with 10 ms keyframes
/// without and with the toe roll, 20 steps of 0.18 m, the default walk on the no_pull ground.
std::vector<WalkCase> family_cases(const std::filesystem::path& dir);

/// Runs the family, prints its table and returns it as JSON.
Json run_family(const FamilyOptions& options);

}  // namespace bipedsim::walk_bench
