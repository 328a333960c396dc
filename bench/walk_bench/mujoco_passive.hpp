#pragma once
// The walk bench's MuJoCo twin of a passive walker on the compliant ground: the walker from
// export_mjcf (MuJoCo's contacts disabled), the compliant heel strike's contact law
// (compliant_settings: the ground and friction PIDs without integral, the no-pull clamp, the
// Coulomb limit, on the slope) computed from MuJoCo's kinematics in mjcb_control and applied as
// qfrc_applied = Σ Jᵀ f, the swing foot's scuffing ignored as in simulate_stride.
#include <string>
#include <vector>

#include "analysis/passive_walker.hpp"
#include "model/model.hpp"
#include "walk_bench/measure.hpp"

namespace bipedsim::walk_bench {

/// One MuJoCo run of `strides` strides from a section state.
struct MujocoPassiveRun {
  bool stable = false;           ///< every stride reached its section, nothing diverged
  std::string status;            ///< "ok" or what went wrong
  long long mj_steps = 0;
  std::vector<SectionState> sections;  ///< at each section reached (the new stance leg as A)
  std::vector<double> section_times_s;
  std::vector<double> step_lengths_m;
  Timing best;  ///< of `repeats` timed runs when stable; infinite otherwise
};

/// The twin of `model` (a walker) with `options`' compliant ground; runs `strides` strides from
/// `start` with MuJoCo's `integrator` ("euler" or "rk4") at `dt_s`, then, when that was stable,
/// `repeats` timed runs (the MJCF compiled once, outside the clock).
MujocoPassiveRun run_mujoco_passive(const Model& model, const PassiveWalkOptions& options,
                                    const SectionState& start, int strides,
                                    const std::string& integrator, double dt_s, int repeats);

}  // namespace bipedsim::walk_bench
