// libFuzzer target: the model file parser (docs/model_format.md). A model that loads must also
// be one the dynamics can take: its mass matrix, forward and inverse dynamics run at q = qd = 0
// without a sanitizer report (values may be anything a strange but valid model gives).
#include <vector>

#include "dynamics/dynamics.hpp"
#include "fuzz_input.hpp"
#include "model/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bipedsim::fuzz::refuse_only_with_input_error([&] {
    const bipedsim::Model model =
        bipedsim::load_model_from_string(bipedsim::fuzz::as_text(data, size), "fuzz_model.yaml");
    bipedsim::DynamicsData scratch(model);
    const bipedsim::VecX zero = bipedsim::VecX::Zero(model.nq());
    bipedsim::MatX mass;
    bipedsim::VecX qdd, tau;
    bipedsim::mass_matrix(model, zero, mass, scratch);
    bipedsim::forward_dynamics(model, zero, zero, zero, {}, qdd, scratch);
    bipedsim::inverse_dynamics(model, zero, zero, qdd, {}, tau, scratch);
  });
  return 0;
}
