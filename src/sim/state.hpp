#pragma once
// SimState: the whole continuous state of a run as a plain value, so a run can be paused, copied
// and replayed. Nothing a simulation needs to go on lives anywhere else.
#include <cstdint>
#include <vector>

#include "dynamics/planar.hpp"

namespace bipedsim {

/// The continuous state of a simulation at one time.
struct SimState {
  double time_s = 0.0;
  VecX q;   ///< generalized coordinates (the Model's coordinate order)
  VecX qd;  ///< generalized velocities, same order as q
  VecX z;   ///< extra continuous states (e.g. PID integrals); empty for a passive robot
  /// Discrete state (e.g. which points touch the ground), changed only at events.
  std::vector<std::uint8_t> mode;

  SimState() = default;
  /// A state of the given sizes, all zero, at time zero.
  SimState(int nq, int nz, int nmode = 0)
      : q(VecX::Zero(nq)), qd(VecX::Zero(nq)), z(VecX::Zero(nz)), mode(nmode, 0) {}
};

}  // namespace bipedsim
