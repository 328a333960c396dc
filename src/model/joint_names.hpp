#pragma once
// Names a model file gives a joint's type and, by default, its coordinates (docs/model_format.md),
// for the model compiler and the writers (YAML, MJCF, URDF) alike.
#include <string>
#include <vector>

#include "model/model.hpp"

namespace bipedsim {

/// "revolute", "weld" or "planar": the joint type as a model file writes it.
inline const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::revolute: return "revolute";
    case JointType::weld: return "weld";
    case JointType::planar: return "planar";
  }
  return "?";
}

/// The coordinate names a joint gets when it names none: revolute {name}, planar {name_x,
/// name_z, name_pitch}, weld none.
inline std::vector<std::string> default_coordinate_names(const Joint& joint) {
  switch (joint.type) {
    case JointType::revolute: return {joint.name};
    case JointType::planar: return {joint.name + "_x", joint.name + "_z", joint.name + "_pitch"};
    case JointType::weld: break;
  }
  return {};
}

}  // namespace bipedsim
