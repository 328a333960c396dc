// Ad-hoc exploration (not in the suite): the paper's robot dropped 10 cm, servos holding zero.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "model/model.hpp"
#include "scenario/robot_system.hpp"
#include "sim/simulate.hpp"

using namespace bipedsim;

int main(int argc, char** argv) {
  const std::string kind = argc > 1 ? argv[1] : "cvode";
  const double dt = argc > 2 ? std::atof(argv[2]) : 1e-4;
  const double rtol = argc > 3 ? std::atof(argv[3]) : 1e-6;
  RobotSetup setup;
  setup.model = std::make_shared<const Model>(paper_biped());
  const Model& m = *setup.model;
  for (size_t j = 0; j < m.actuated_coordinates().size(); ++j) {
    JointServo s;
    s.joint = m.actuated_joint_names()[j];
    s.coordinate = m.actuated_coordinates()[j];
    setup.servos.push_back(s);
  }
  RobotSystem system(setup);
  VecX q = VecX::Zero(9), qd = VecX::Zero(9);
  q[1] = 0.95;
  SimState state = system.initial_state(0.0, q, qd);
  SimOptions o;
  o.integrator = parse_integrator_kind(kind);
  o.dt_s = dt;
  o.duration_s = 3.0;
  o.output_rate_hz = 1000;
  o.cvode.rtol = rtol;
  o.cvode.atol = rtol * 1e-3;
  int td = 0, lo = 0;
  double first_td = -1, max_rise_after = 0, min_z = 0, max_err_after2 = 0;
  std::vector<int> touched(6, 0);
  RobotOutputs out = system.make_outputs();
  auto t0 = std::chrono::steady_clock::now();
  SimResult r = simulate(
      system, state, o,
      [&](const SimState& s) {
        system.evaluate(s.time_s, s, out);
        for (int p = 0; p < 6; ++p) {
          const double z = out.contact.height_m[p];
          if (touched[p]) max_rise_after = std::max(max_rise_after, z);
          min_z = std::min(min_z, z);
        }
        if (s.time_s >= 2.0)
          for (int j = 3; j < 9; ++j) max_err_after2 = std::max(max_err_after2, std::abs(s.q[j]));
      },
      [&](const GuardEvent& e, const SimState&) {
        if (e.direction < 0) { ++td; touched[e.guard] = 1; if (first_td < 0) first_td = e.time_s; }
        else ++lo;
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s dt=%g rtol=%g: %s\n wall %.3f s, steps %lld, touchdowns %d liftoffs %d first %.6f\n"
              " max rise after touchdown %.3e m, max penetration %.3e m, max joint err after 2 s %.3e rad\n"
              " final z_hip %.6f x_hip %.3e pitch %.3e\n",
              kind.c_str(), dt, rtol, r.message.c_str(), wall, r.steps, td, lo, first_td,
              max_rise_after, -min_z, max_err_after2, state.q[1], state.q[0], state.q[2]);
}
