#pragma once
// The walk bench's MuJoCo twin: the scenario's robot in MuJoCo (export_mjcf, its own contacts
// disabled) with the paper's servos, PID ground and latched-anchor friction computed from
// MuJoCo's kinematics in mjcb_control (docs/walk_bench.md says how).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "walk_bench/bipedsim_runs.hpp"
#include "walk_bench/measure.hpp"

namespace bipedsim::walk_bench {

/// MuJoCo's rows of a walk: each integrator ("euler", "rk4") at each dt of `dts_s` (largest
/// first). A row is stable when it finished, did not fall and walked the reference's steps; only
/// a stable row is timed (`repeats` runs, the best kept). With `stop_at_first_stable` an
/// integrator's list ends at its largest stable dt. `save` sees every row and its samples.
struct MujocoRows {
  std::vector<Row> rows;
  double initial_point_mismatch_m = 0.0;  ///< MuJoCo's sites against our contact points
};
MujocoRows run_mujoco_rows(const CaseReference& reference,
                           const std::vector<std::string>& integrators,
                           const std::vector<double>& dts_s, int repeats,
                           bool stop_at_first_stable,
                           const std::function<void(const Row&, const AngleSamples&)>& save);

/// The row of `integrator` at its largest dt that is stable (or, `accurate`, also within
/// 1e-3 rad of the reference), or none.
const Row* largest_mujoco_dt(const std::vector<Row>& rows, const std::string& integrator,
                             bool accurate);

}  // namespace bipedsim::walk_bench
