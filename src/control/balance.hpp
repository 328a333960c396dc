#pragma once
// `controller: {type: balance}`: standing balance of a biped of the paper's topology by its
// servos' targets. The capture point ξ = c + ċ/ω (ω = √(g/z), Pratt et al. 2006), from the CoM
// the joints and the pelvis sensors give, drives an ankle strategy (the posture's CoM moved back
// over the support), a hip strategy (the torso bent toward the push once the ankle's share is
// spent) and, when ξ (or ξ extrapolated a little ahead at its rate) leaves the support polygon
// by more than a margin, a capture step: the less loaded foot swings to land under the capture
// point predicted at touchdown, the CoM comes to rest over it, the other foot closes beside it,
// and the robot stands again. Every target blends continuously (a quintic ramp) from the one
// held into each new posture, and carries an integral of its servo's sensed error, which
// takes out the soft servos' sag under load without knowing their gains.
// docs/controllers.md has the equations and the parameters.
#include "control/controller_registry.hpp"

namespace bipedsim {

inline constexpr const char* kBalanceType = "balance";

/// The type as the registry holds it.
ControllerType balance_type();

}  // namespace bipedsim
