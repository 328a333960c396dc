#include "scenario/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <string_view>

#include <fmt/format.h>

#include "model/plausibility.hpp"

#include "core/input_file.hpp"
#include "scenario/scenario_reader.hpp"

namespace bipedsim {
namespace {

using namespace scenario_yaml;

// name (default: the file name) and description. The name names the output folder.
void read_name(Scenario& s, const Entries& top, const Reader& r) {
  if (const YAML::Node n = find(top, "name"); n.IsDefined()) {
    s.name = r.text(n, "name");
  } else {
    s.name = std::filesystem::path(r.file()).stem().string();
    if (s.name.empty()) s.name = "scenario";
  }
  const bool good_name = !s.name.empty() && s.name != "." && s.name != ".." &&
                         std::all_of(s.name.begin(), s.name.end(), [](char c) {
                           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
                                  c == '-' || c == '.';
                         });
  if (!good_name)
    r.fail(find(top, "name"), "name",
           "'name' must be letters, digits, '_', '-' or '.' (it names the output folder), got '" +
               s.name + "'");
  if (const YAML::Node n = find(top, "description"); n.IsDefined())
    s.description = r.text(n, "description");
}

// model, resolved against the scenario's folder and loaded, with gravity_mps2 in place of its own.
void read_model(Scenario& s, const Entries& top, const YAML::Node& model_node, const Reader& r) {
  const std::string model_text = r.text(model_node, "model");
  s.model_path = resolve(r.file(), model_text);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(s.model_path, ec))
    r.fail(model_node, "model",
           fmt::format("model file '{}' not found (looked for {})", model_text,
                       s.model_path.string()));
  Model model = load_model(s.model_path.string());
  for (std::string& w : plausibility_warnings(model.spec())) s.warnings.push_back(std::move(w));
  if (const YAML::Node g = find(top, "gravity_mps2"); g.IsDefined()) {
    ModelSpec spec = model.spec();
    spec.gravity_mps2 = r.number(g, "gravity_mps2");
    model = Model::compile(std::move(spec));
  }
  s.model = std::make_shared<const Model>(std::move(model));
  s.setup.model = s.model;
}

// initial: q and qd by coordinate name (others 0), made into the robot's initial state.
void read_initial_state(Scenario& s, const Entries& top, const Reader& r) {
  VecX q = VecX::Zero(s.model->nq()), qd = VecX::Zero(s.model->nq());
  const Entries init = r.section(find(top, "initial"), "initial",
                                 &child_spec(format_spec(), "initial"));
  for (const auto& [key, values] : init) {
    const std::string path = "initial." + key.Scalar();
    VecX& target = key.Scalar() == "q" ? q : qd;
    if (values.IsNull()) continue;
    for (const auto& [name_node, value_node] : r.entries(values, path, nullptr)) {
      const std::string name = name_node.Scalar();
      const std::string value_path = path + "." + name;
      const int index = s.model->coordinate_index(name);
      if (index < 0)
        r.fail(name_node, value_path,
               fmt::format("unknown coordinate '{}' in '{}'; model '{}' has: {}", name, path,
                           s.model->name(), join_names(s.model->coordinate_names())));
      target[index] = r.number(value_node, value_path);
    }
  }
  RobotSystem system(s.setup);
  s.initial = system.initial_state(0.0, q, qd);
}

Scenario read_tree(const YAML::Node& root, const Reader& r) {
  Scenario s;
  s.file = r.file();
  if (!root.IsDefined() || root.IsNull())
    throw InputError(SourceLocation{r.file(), 0, 0},
                     "the scenario is empty; expected at least model and duration_s");
  const Entries top = r.entries(root, "", &format_spec());
  auto require = [&](std::string_view key) {
    YAML::Node v = find(top, key);
    if (!v.IsDefined()) r.fail(root, "", fmt::format("missing key '{}' in the scenario", key));
    return v;
  };
  read_name(s, top, r);
  read_model(s, top, require("model"), r);
  s.options.duration_s = r.positive(require("duration_s"), "duration_s");
  read_integrator(s, top, root, r);
  read_limits(s, top, r);
  read_trajectory(s, top, r);
  read_servos(s, top, r);
  read_ground(s, top, r);
  read_events(s, top, r);
  read_pushes(s, top, r);
  read_controller(s, top, r);
  read_fall(s, top, r);
  read_initial_state(s, top, r);
  return s;
}

Scenario parse(const std::string& text, const std::string& file_name,
               const std::vector<Override>& overrides) {
  const YAML::Node root = tree_with_overrides(text, file_name, overrides);
  const Reader reader(file_name, overrides);
  return read_tree(root, reader);
}

}  // namespace

bool Scenario::passive() const {
  const bool contact = setup.ground && model && !model->spec().points.empty();
  return setup.servos.empty() && !contact && setup.pushes.empty();
}

Scenario load_scenario(const std::filesystem::path& path, const std::vector<Override>& overrides) {
  return parse(read_input_file(path, "the scenario file", "a YAML scenario file",
                               kMaxYamlFileBytes),
               path.string(), overrides);
}

Scenario load_scenario_from_string(const std::string& yaml_text, const std::string& file_name,
                                   const std::vector<Override>& overrides) {
  return parse(yaml_text, file_name, overrides);
}

SimOptions read_integrator_text(const std::string& yaml_text, const std::string& source,
                                const SimOptions& base) {
  YAML::Node section = tree_with_overrides(yaml_text, source, {});
  if (section.IsScalar()) {
    const std::string type = section.Scalar();
    section = YAML::Node(YAML::NodeType::Map);
    section["type"] = type;
  }
  YAML::Node root(YAML::NodeType::Map);
  root["integrator"] = section;
  const std::vector<Override> no_overrides;  // the Reader keeps a reference
  const Reader reader(source, no_overrides);
  Scenario s;
  s.options = base;
  read_integrator(s, reader.entries(root, "", &format_spec()), root, reader);
  return s.options;
}

ScenarioFiles scenario_files(const std::string& yaml_text, const std::string& file_name,
                             const std::vector<Override>& overrides) {
  const YAML::Node root = tree_with_overrides(yaml_text, file_name, overrides);
  ScenarioFiles files;
  if (!root.IsMap()) return files;
  // root is const: operator[] looks up without inserting (a missing key: !IsDefined()).
  if (const YAML::Node model = root["model"]; model.IsDefined() && model.IsScalar())
    files.model = resolve(file_name, model.Scalar());
  if (const YAML::Node trajectory = root["trajectory"]; trajectory.IsDefined() && trajectory.IsMap()) {
    if (const YAML::Node file = trajectory["file"]; file.IsDefined() && file.IsScalar())
      files.trajectory = resolve(file_name, file.Scalar());
  }
  return files;
}

}  // namespace bipedsim
