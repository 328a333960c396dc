#include "sim/system.hpp"

namespace bipedsim {

PassiveSystem::PassiveSystem(const Model& model)
    : model_(model), data_(model), tau_(VecX::Zero(model.nq())) {}

void PassiveSystem::derivatives(double /*t*/, const SimState& state, VecX& qdd, VecX& /*zdot*/) {
  forward_dynamics(model_, state.q, state.qd, tau_, {}, qdd, data_);
}

bool PassiveSystem::stiff_jacobian(double /*t*/, const SimState& state, StiffJacobian& jacobian) {
  mass_matrix(model_, state.q, jacobian.mass, data_);
  jacobian.clear_stiffness();
  return true;
}

std::string PassiveSystem::coordinate_name(int i) const {
  const auto& names = model_.coordinate_names();
  if (i >= 0 && i < static_cast<int>(names.size())) return names[static_cast<std::size_t>(i)];
  return System::coordinate_name(i);
}

}  // namespace bipedsim
