// libFuzzer target: the scenario file parser (docs/scenario_format.md). The text is read as if
// it were a file in examples/scenarios/, so `model: ../models/paper_biped.yaml` and the
// examples' trajectories resolve as they do for the examples. A scenario that loads must give a
// system the integrators can start: its derivatives, guards and checks run at the initial state.
#include <vector>

#include "fuzz_input.hpp"
#include "scenario/robot_system.hpp"
#include "scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bipedsim::fuzz::refuse_only_with_input_error([&] {
    const bipedsim::Scenario scenario = bipedsim::load_scenario_from_string(
        bipedsim::fuzz::as_text(data, size), BIPEDSIM_FUZZ_EXAMPLES "/scenarios/fuzz.yaml");
    bipedsim::RobotSystem system(scenario.setup);
    bipedsim::SimState state = scenario.initial;
    bipedsim::VecX qdd = bipedsim::VecX::Zero(system.nq());
    bipedsim::VecX zdot = bipedsim::VecX::Zero(system.nz());
    system.derivatives(state.time_s, state, qdd, zdot);
    std::vector<double> guards(static_cast<std::size_t>(system.num_guards()));
    system.guards(state, guards);
    (void)system.check_state(state);
    (void)system.next_event_time(state.time_s);
  });
  return 0;
}
