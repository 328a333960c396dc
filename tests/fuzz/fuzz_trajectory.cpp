// libFuzzer target: the trajectory CSV parser (docs/trajectory_format.md), checked against the
// paper's biped's joint names and without a model, in both interpolations. A trajectory that
// parses is sampled before, at and between its knots and after its end.
#include <optional>
#include <vector>

#include "control/trajectory.hpp"
#include "fuzz_input.hpp"
#include "model/model.hpp"

namespace {

void sample_everywhere(const bipedsim::Trajectory& trajectory) {
  std::vector<bipedsim::TrajectorySample> all(static_cast<std::size_t>(trajectory.columns()));
  const auto& knots = trajectory.time_s();
  // At most a few hundred knots, so a million-row input costs linear time, not quadratic.
  const std::size_t stride = knots.size() / 256 + 1;
  for (std::size_t i = 0; i < knots.size(); i += stride) {
    const double t = knots[i];
    const double next = i + 1 < knots.size() ? knots[i + 1] : t + 1.0;
    for (double s : {t - 1.0, t, 0.5 * (t + next)}) {
      trajectory.sample_all(s, all);
      for (int c = 0; c < trajectory.columns(); ++c) (void)trajectory.acceleration(c, s);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bipedsim::Model paper = bipedsim::paper_biped();
  const std::string text = bipedsim::fuzz::as_text(data, size);
  for (const bipedsim::Model* model : {static_cast<const bipedsim::Model*>(nullptr), &paper}) {
    for (auto interpolation : {std::optional<bipedsim::Interpolation>{},
                               std::optional{bipedsim::Interpolation::cubic_spline}}) {
      bipedsim::fuzz::refuse_only_with_input_error([&] {
        sample_everywhere(
            bipedsim::parse_trajectory(text, "fuzz_trajectory.csv", interpolation, model));
      });
    }
  }
  return 0;
}
