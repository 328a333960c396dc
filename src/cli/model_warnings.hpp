#pragma once
// Loading a model for a command: its plausibility warnings (model/plausibility.hpp) on stderr.
#include <string>

#include "model/model.hpp"

namespace bipedsim {

/// load_model(path), then "warning: file:line: ..." on stderr for what looks wrong in it.
Model load_model_saying_warnings(const std::string& path);

}  // namespace bipedsim
