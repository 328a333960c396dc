#pragma once
// The model file writer: a ModelSpec as the YAML of docs/model_format.md, which load_model reads
// back to the same spec (numbers in the shortest text that reads back as the same double).
// Used by `bipedsim import urdf`; any tool that builds or edits a spec can save it with it.
#include <string>

#include "model/model.hpp"

namespace bipedsim {

/// The spec as a model file. `header` (may be empty) is written first as '#' comment lines.
/// Optional keys at their defaults (a zero origin, default coordinate names, actuated: true)
/// are left out.
std::string model_to_yaml(const ModelSpec& spec, const std::string& header = {});

}  // namespace bipedsim
