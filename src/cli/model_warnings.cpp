#include "cli/model_warnings.hpp"

#include <fmt/format.h>

#include "model/plausibility.hpp"

namespace bipedsim {

Model load_model_saying_warnings(const std::string& path) {
  Model model = load_model(path);
  for (const std::string& warning : plausibility_warnings(model.spec()))
    fmt::print(stderr, "warning: {}\n", warning);
  return model;
}

}  // namespace bipedsim
