// A program outside bipedsim that uses the library as an installed copy is used
// (docs/library.md): the paper's biped from its model file, its mass matrix and free-fall
// accelerations, and the first second of the paper's stand (drop, land, stand) from its scenario.
// tests/install_test.cmake builds it against the installed prefix with find_package and with
// pkg-config and compares what it prints with the same file built in the tree (consumer_in_tree)
// and with the physics.
//
//   consumer MODEL.yaml STAND_SCENARIO.yaml
#include <bipedsim/dynamics/dynamics.hpp>
#include <bipedsim/model/model.hpp>
#include <bipedsim/scenario/robot_system.hpp>
#include <bipedsim/scenario/scenario.hpp>
#include <bipedsim/sim/simulate.hpp>

#include <cstdio>
#include <exception>
#include <numeric>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace {

int run(const char* model_file, const char* scenario_file) {
  using namespace bipedsim;
  const Model model = load_model(model_file);
  fmt::print("model {}: {} coordinates, {} actuated joints, {} kg, gravity {} m/s^2\n",
             model.name(), model.nq(), model.actuated_coordinates().size(),
             model.total_mass_kg(), model.gravity_mps2());

  // Standing pose, every joint at 0. The floating base's x and z rows of M carry the whole mass;
  // with no torque and no contact every point falls at g: qdd = (0, -g, 0, ...).
  VecX q = VecX::Zero(model.nq());
  q[model.coordinate_index("z_hip")] = 0.85;
  const VecX qd = VecX::Zero(model.nq());
  DynamicsData data(model);
  MatX mass;
  mass_matrix(model, q, mass, data);
  const int x = model.coordinate_index("x_hip"), z = model.coordinate_index("z_hip");
  fmt::print("mass matrix: M[x_hip][x_hip] = {:.9f} kg, M[z_hip][z_hip] = {:.9f} kg\n",
             mass(x, x), mass(z, z));
  VecX qdd;
  forward_dynamics(model, q, qd, VecX::Zero(model.nq()), {}, qdd, data);
  fmt::print("free fall: qdd = [{:.9f}]\n", fmt::join(qdd, ", "));

  // The paper's stand for 1 s: dropped 10 cm, it lands by 0.15 s and then stands on its soles.
  const Scenario stand = load_scenario(scenario_file, {{"duration_s", "1"}});
  RobotSystem system(stand.setup);
  SimState state = stand.initial;
  const SimResult result = simulate(system, state, stand.options, [](const SimState&) {});
  RobotOutputs outputs = system.make_outputs();
  system.evaluate(state.time_s, state, outputs);
  const std::vector<double>& feet_N = outputs.contact.normal_total_N;
  fmt::print("stand: completed {}, t = {} s, z_hip = {} m, ground force {} N ({} N per foot)\n",
             result.completed, state.time_s, state.q[z],
             std::accumulate(feet_N.begin(), feet_N.end(), 0.0), fmt::join(feet_N, " N, "));
  return result.completed ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MODEL.yaml STAND_SCENARIO.yaml\n", argv[0]);
    return 2;
  }
  try {
    return run(argv[1], argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
