#include "studio/workspace_api.hpp"

#include <algorithm>
#include <fstream>
#include <system_error>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/input_file.hpp"
#include "io/csv.hpp"
#include "model/model.hpp"
#include "model/plausibility.hpp"
#include "scenario/scenario.hpp"
#include "studio/request_checks.hpp"
#include "studio/scene_json.hpp"

namespace bipedsim::studio {
namespace fs = std::filesystem;
namespace {

// "model" (top-level bodies:), "scenario" (top-level model:), or "" for other YAML text.
std::string yaml_kind(const std::string& text, const std::string& file_name) {
  const YAML::Node root = load_single_yaml_document(text, file_name, "YAML syntax error: ");
  if (!root.IsMap()) return "";
  if (root["bodies"]) return "model";
  if (root["model"]) return "scenario";
  return "";
}

std::string file_kind(const fs::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".csv") return path.filename() == "log.csv" ? "log" : "trajectory";
  if (ext == ".json") return "json";
  if (ext != ".yaml" && ext != ".yml") return "other";
  try {
    const std::string text = read_input_file(path, "the file", "YAML", kMaxYamlFileBytes);
    const std::string kind = yaml_kind(text, path.string());
    return kind.empty() ? "other" : kind;
  } catch (const InputError&) {
    return "other";  // a listing names files; opening one says what is wrong with it
  }
}

Json vec2_json(const Vec2& v) { return Json::array({v.x(), v.y()}); }

Json shape_json(const Shape& s) {
  Json j;
  switch (s.kind) {
    case Shape::Kind::none: return nullptr;
    case Shape::Kind::segment:
      j["kind"] = "segment";
      j["from_m"] = vec2_json(s.from_m);
      j["to_m"] = vec2_json(s.to_m);
      j["radius_m"] = s.radius_m;
      break;
    case Shape::Kind::box:
      j["kind"] = "box";
      j["center_m"] = vec2_json(s.center_m);
      j["size_m"] = vec2_json(s.size_m);
      break;
    case Shape::Kind::circle:
      j["kind"] = "circle";
      j["center_m"] = vec2_json(s.center_m);
      j["radius_m"] = s.radius_m;
      break;
  }
  return j;
}

const char* joint_type_name(JointType t) {
  switch (t) {
    case JointType::revolute: return "revolute";
    case JointType::weld: return "weld";
    case JointType::planar: return "planar";
  }
  return "revolute";
}

Json joints_json(const ModelSpec& spec) {
  Json joints = Json::array();
  for (const Joint& jt : spec.joints) {
    Json j;
    j["name"] = jt.name;
    j["type"] = joint_type_name(jt.type);
    j["parent"] = jt.parent;
    j["child"] = jt.child;
    j["origin_m"] = vec2_json(jt.origin_m);
    j["origin_pitch_rad"] = jt.origin_pitch_rad;
    j["limits_rad"] = jt.limits ? Json::array({jt.limits->lower_rad, jt.limits->upper_rad})
                                : Json(nullptr);
    j["coordinates"] = jt.coordinates;
    j["actuated"] = jt.actuated;
    j["line"] = jt.where.line;
    joints.push_back(j);
  }
  return joints;
}

}  // namespace

Json list_folder(const fs::path& workspace, const fs::path& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error))
    throw Refusal(404, fmt::format("'{}' is no folder of the workspace",
                                   workspace_relative(workspace, folder)));
  Json entries = Json::array();
  std::vector<fs::directory_entry> found{fs::directory_iterator(folder), fs::directory_iterator()};
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.path().filename() < b.path().filename(); });
  for (const fs::directory_entry& e : found) {
    if (!inside_workspace(workspace, e.path())) continue;
    Json j;
    j["name"] = e.path().filename().string();
    const bool is_folder = e.is_directory(error);
    j["kind"] = is_folder ? (fs::exists(e.path() / "summary.json") ? "run" : "folder")
                          : file_kind(e.path());
    j["size"] = is_folder ? 0 : static_cast<std::uintmax_t>(e.file_size(error));
    entries.push_back(j);
  }
  Json j;
  j["path"] = workspace_relative(workspace, folder);
  j["entries"] = entries;
  return j;
}

Json model_json(const fs::path& workspace, const fs::path& file) {
  const std::string text = read_input_file(file, "the model file", "a YAML model file", kMaxYamlFileBytes);
  return model_text_json(workspace_relative(workspace, file), text);
}

Json model_text_json(const std::string& name, const std::string& text) {
  const ModelSpec spec = parse_model_spec(text, name);
  const Model model = load_model_from_string(text, name);  // the checks a run makes
  Json bodies = Json::array();
  for (const Body& b : spec.bodies) {
    Json j;
    j["name"] = b.name;
    j["mass_kg"] = b.mass_kg;
    j["com_m"] = vec2_json(b.com_m);
    j["inertia_kgm2"] = b.inertia_kgm2;
    j["shape"] = shape_json(b.shape);
    j["line"] = b.where.line;
    bodies.push_back(j);
  }
  Json points = Json::array();
  for (const Point& p : spec.points) {
    Json j;
    j["name"] = p.name;
    j["body"] = p.body;
    j["position_m"] = vec2_json(p.position_m);
    j["friction"] = p.friction;
    points.push_back(j);
  }
  Json j;
  j["path"] = name;
  j["name"] = spec.name;
  j["gravity_mps2"] = spec.gravity_mps2;
  j["total_mass_kg"] = model.total_mass_kg();
  j["bodies"] = bodies;
  j["joints"] = joints_json(spec);
  j["points"] = points;
  j["warnings"] = plausibility_warnings(spec);
  j["standing"] = standing_scene_json(model);
  return j;
}

void refuse_to_replace(const fs::path& workspace, const fs::path& file, bool overwrite) {
  std::error_code error;
  if (!overwrite && fs::exists(file, error))
    throw Refusal(409, fmt::format("{}: the file exists; save with \"overwrite\": true to replace it",
                                   workspace_relative(workspace, file)));
}

void check_yaml_save(const fs::path& workspace, const fs::path& to, bool overwrite, const char* what) {
  const std::string ext = to.extension().string();
  if (ext != ".yaml" && ext != ".yml")
    throw Refusal(400, fmt::format("{}: {} is saved as .yaml or .yml", workspace_relative(workspace, to), what));
  refuse_to_replace(workspace, to, overwrite);
}

Scenario load_confined_scenario(const fs::path& workspace, const std::string& text,
                                const fs::path& file, const std::vector<Override>& overrides) {
  const ScenarioFiles files = scenario_files(text, file.string(), overrides);
  const std::pair<const char*, const fs::path&> named[] = {{"model", files.model},
                                                           {"trajectory.file", files.trajectory}};
  for (const auto& [key, used] : named)
    if (!used.empty() && !inside_workspace(workspace, used))
      throw Refusal(403, fmt::format("{}: '{}' is outside the workspace", key, used.string()));
  return load_scenario_from_string(text, file.string(), overrides);
}

Scenario load_confined_scenario(const fs::path& workspace, const fs::path& file,
                                const std::vector<Override>& overrides) {
  const std::string text =
      read_input_file(file, "the scenario file", "a YAML scenario file", kMaxYamlFileBytes);
  return load_confined_scenario(workspace, text, file, overrides);
}

Json save_file(const fs::path& workspace, const fs::path& file, const std::string& text) {
  const std::string ext = file.extension().string();
  const std::string name = workspace_relative(workspace, file);
  std::string kind;
  if (ext == ".yaml" || ext == ".yml") {
    kind = yaml_kind(text, name);
    if (kind == "model") (void)load_model_from_string(text, name);
    else if (kind == "scenario") (void)load_confined_scenario(workspace, text, file);
    else throw Refusal(400, fmt::format("{}: expected a model (with bodies:) or a scenario (with model:)", name));
  } else if (ext == ".csv") {
    kind = "trajectory";
  } else {
    throw Refusal(400, fmt::format("{}: the studio saves .yaml, .yml and .csv files", name));
  }
  std::error_code error;
  if (!fs::is_directory(file.parent_path(), error))
    throw Refusal(404, fmt::format("{}: its folder does not exist", name));
  write_file_atomically(file, text);
  Json j;
  j["path"] = name;
  j["bytes"] = text.size();
  j["kind"] = kind;
  return j;
}

}  // namespace bipedsim::studio
