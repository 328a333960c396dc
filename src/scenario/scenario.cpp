#include "scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

namespace bipedsim {
namespace {

// ---------------------------------------------------------------------------------------------
// The format's keys, as a tree: what --set paths may name and what each map may hold.
struct KeySpec {
  std::string_view name;
  enum class Kind { value, map, any_names } kind;  // any_names: keys are coordinate names
  std::vector<KeySpec> children;
};

const KeySpec& child_spec(const KeySpec& spec, std::string_view name) {
  for (const KeySpec& c : spec.children)
    if (c.name == name) return c;
  throw std::logic_error("scenario format has no key " + std::string(name));
}

// clang-format off
const KeySpec kFormat{"", KeySpec::Kind::map, {
    {"name", KeySpec::Kind::value, {}},
    {"description", KeySpec::Kind::value, {}},
    {"model", KeySpec::Kind::value, {}},
    {"gravity_mps2", KeySpec::Kind::value, {}},
    {"duration_s", KeySpec::Kind::value, {}},
    {"integrator", KeySpec::Kind::map, {
        {"type", KeySpec::Kind::value, {}},
        {"dt_s", KeySpec::Kind::value, {}}}},
    {"output", KeySpec::Kind::map, {
        {"rate_hz", KeySpec::Kind::value, {}}}},
    {"initial", KeySpec::Kind::map, {
        {"q", KeySpec::Kind::any_names, {}},
        {"qd", KeySpec::Kind::any_names, {}}}},
}};
// clang-format on

std::string key_list(const KeySpec& spec) {
  std::string text;
  for (const KeySpec& child : spec.children) {
    if (!text.empty()) text += ", ";
    text += child.name;
  }
  return text;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "'" + node.Scalar() + "'";
}

// ---------------------------------------------------------------------------------------------
// Reads one scenario tree, knowing which parts came from the file and which from --set.
class Reader {
 public:
  Reader(std::string file, const std::vector<Override>& overrides)
      : file_(std::move(file)), overrides_(overrides) {}

  // Where the node at `path` came from: the --set that wrote it, or its place in the file.
  SourceLocation at(const YAML::Node& node, const std::string& path) const {
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      if (path == it->key || path.starts_with(it->key + "."))
        return SourceLocation{"--set " + it->key + "=" + it->value, 0, 0};
    }
    SourceLocation where{file_, 0, 0};
    if (node.IsDefined()) {
      const YAML::Mark mark = node.Mark();
      if (!mark.is_null()) {
        where.line = mark.line + 1;
        where.column = mark.column + 1;
      }
    }
    return where;
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& message) const {
    throw InputError(at(node, path), message);
  }

  // The entries of a map, keys checked against `spec` (unknown and repeated keys are errors).
  std::vector<std::pair<YAML::Node, YAML::Node>> entries(const YAML::Node& map,
                                                         const std::string& path,
                                                         const KeySpec* spec) const {
    const std::string what = path.empty() ? "the scenario" : "'" + path + "'";
    if (!map.IsMap()) fail(map, path, what + " must be a map of keys, got " + describe(map));
    std::vector<std::pair<YAML::Node, YAML::Node>> result;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node key = it->first;
      const std::string key_path = join(path, key.IsScalar() ? key.Scalar() : "?");
      if (!key.IsScalar()) fail(key, path, "a key must be a plain name, got " + describe(key));
      for (const auto& seen : result) {
        if (seen.first.Scalar() == key.Scalar())
          fail(key, key_path,
               fmt::format("duplicate key '{}' (first given at line {})", key.Scalar(),
                           at(seen.first, key_path).line));
      }
      if (spec != nullptr) {
        const bool known = std::any_of(spec->children.begin(), spec->children.end(),
                                       [&](const KeySpec& c) { return c.name == key.Scalar(); });
        if (!known)
          fail(key, key_path,
               fmt::format("unknown key '{}' in {}; expected one of: {}", key.Scalar(), what,
                           key_list(*spec)));
      }
      result.emplace_back(key, it->second);
    }
    return result;
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "'" + path + "' must be a number, got " + describe(node));
    const std::string& text = node.Scalar();
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    const bool whole = !text.empty() && end == text.c_str() + text.size();
    const bool special = text == ".nan" || text == ".NaN" || text == ".NAN" ||
                         text.ends_with(".inf") || text.ends_with(".Inf") ||
                         text.ends_with(".INF");
    if (special || (whole && !std::isfinite(value)))
      fail(node, path, "'" + path + "' must be a finite number, got '" + text + "'");
    if (!whole || errno == ERANGE)
      fail(node, path, "'" + path + "' must be a number, got '" + text + "'");
    return value;
  }

  double positive(const YAML::Node& node, const std::string& path) const {
    const double value = number(node, path);
    if (!(value > 0.0))
      fail(node, path, fmt::format("'{}' must be positive, got {}", path, value));
    return value;
  }

  std::string text(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "'" + path + "' must be a text, got " + describe(node));
    return node.Scalar();
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  const std::vector<Override>& overrides_;
};

// Checks an override's path against the format; throws InputError naming it.
void check_override_path(const Override& o) {
  const SourceLocation where{"--set " + o.key + "=" + o.value, 0, 0};
  const std::vector<std::string> parts = split_path(o.key);
  const KeySpec* spec = &kFormat;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (part.empty()) throw InputError(where, "'" + o.key + "' has an empty key between dots");
    if (spec->kind == KeySpec::Kind::any_names) {
      if (i + 1 != parts.size())
        throw InputError(where, fmt::format("unknown key path '{}': '{}.{}' takes a number", o.key,
                                            walked, part));
      return;  // a coordinate name: checked against the model when the tree is read
    }
    if (spec->kind == KeySpec::Kind::value)
      throw InputError(where,
                       fmt::format("unknown key path '{}': '{}' takes a value, not keys", o.key,
                                   walked));
    const KeySpec* next = nullptr;
    for (const KeySpec& child : spec->children)
      if (child.name == part) next = &child;
    if (next == nullptr)
      throw InputError(where, fmt::format("unknown key path '{}': '{}' is not a key of {}; "
                                          "expected one of: {}",
                                          o.key, part,
                                          walked.empty() ? "the scenario" : "'" + walked + "'",
                                          key_list(*spec)));
    walked = Reader::join(walked, part);
    spec = next;
  }
}

// Writes an override into the tree, making the maps on its path as needed.
void apply_override(YAML::Node& root, const Override& o) {
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw InputError(SourceLocation{"--set " + o.key + "=" + o.value, 0, 0},
                     "the value is not valid YAML: " + e.msg);
  }
  const std::vector<std::string> parts = split_path(o.key);
  YAML::Node current = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = current[parts[i]];
    if (!child.IsMap()) {
      current[parts[i]] = YAML::Node(YAML::NodeType::Map);
    }
    // reset(), not assignment: assigning a Node would overwrite the node it refers to.
    current.reset(current[parts[i]]);
  }
  current[parts.back()] = value;
}

// Resolves the model path against the scenario's folder.
std::filesystem::path resolve_model(const std::string& file, const std::string& model) {
  std::filesystem::path path(model);
  if (path.is_relative()) path = std::filesystem::path(file).parent_path() / path;
  return path.lexically_normal();
}

std::string coordinate_list(const Model& model) {
  std::string text;
  for (const auto& name : model.coordinate_names()) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

Scenario read_tree(const YAML::Node& root, const Reader& r) {
  Scenario s;
  s.file = r.file();
  if (!root.IsDefined() || root.IsNull())
    throw InputError(SourceLocation{r.file(), 0, 0},
                     "the scenario is empty; expected at least model and duration_s");
  const auto top = r.entries(root, "", &kFormat);
  auto find = [](const auto& list, std::string_view key) -> YAML::Node {
    for (const auto& [k, v] : list)
      if (k.Scalar() == key) return v;
    return YAML::Node(YAML::NodeType::Undefined);
  };
  auto require = [&](const auto& list, std::string_view key, const YAML::Node& map,
                     const std::string& map_path) {
    YAML::Node v = find(list, key);
    if (!v.IsDefined())
      r.fail(map, map_path,
             fmt::format("missing key '{}'{}", key,
                         map_path.empty() ? std::string(" in the scenario") : " in '" + map_path + "'"));
    return v;
  };

  // name: default from the file name.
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

  // model
  const YAML::Node model_node = require(top, "model", root, "");
  const std::string model_text = r.text(model_node, "model");
  s.model_path = resolve_model(r.file(), model_text);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(s.model_path, ec))
    r.fail(model_node, "model",
           fmt::format("model file '{}' not found (looked for {})", model_text,
                       s.model_path.string()));
  Model model = load_model(s.model_path.string());
  if (const YAML::Node g = find(top, "gravity_mps2"); g.IsDefined()) {
    ModelSpec spec = model.spec();
    spec.gravity_mps2 = r.number(g, "gravity_mps2");
    model = Model::compile(std::move(spec));
  }
  s.model = std::make_shared<const Model>(std::move(model));

  // duration, integrator, output
  s.options.duration_s = r.positive(require(top, "duration_s", root, ""), "duration_s");
  const YAML::Node integrator = require(top, "integrator", root, "");
  const KeySpec* integrator_spec = &child_spec(kFormat, "integrator");
  const auto integrator_entries = r.entries(integrator, "integrator", integrator_spec);
  if (const YAML::Node t = find(integrator_entries, "type"); t.IsDefined()) {
    const std::string type = r.text(t, "integrator.type");
    try {
      s.options.integrator = parse_integrator_kind(type);
    } catch (const InputError& e) {
      r.fail(t, "integrator.type", e.message());
    }
  }
  const YAML::Node dt = require(integrator_entries, "dt_s", integrator, "integrator");
  s.options.dt_s = r.positive(dt, "integrator.dt_s");
  if (const YAML::Node out = find(top, "output"); out.IsDefined()) {
    const auto output_entries = r.entries(out, "output", &child_spec(kFormat, "output"));
    if (const YAML::Node rate = find(output_entries, "rate_hz"); rate.IsDefined())
      s.options.output_rate_hz = r.positive(rate, "output.rate_hz");
  }
  try {
    (void)plan_steps(s.options);
  } catch (const InputError& e) {
    r.fail(dt, "integrator.dt_s", e.message());
  }

  // initial state
  s.initial = SimState(s.model->nq(), 0);
  if (const YAML::Node init = find(top, "initial"); init.IsDefined() && !init.IsNull()) {
    const auto init_entries = r.entries(init, "initial", &child_spec(kFormat, "initial"));
    for (const auto& [key, values] : init_entries) {
      const std::string path = "initial." + key.Scalar();
      VecX& target = key.Scalar() == "q" ? s.initial.q : s.initial.qd;
      if (values.IsNull()) continue;
      for (const auto& [name_node, value_node] : r.entries(values, path, nullptr)) {
        const std::string name = name_node.Scalar();
        const std::string value_path = path + "." + name;
        const int index = s.model->coordinate_index(name);
        if (index < 0)
          r.fail(name_node, value_path,
                 fmt::format("unknown coordinate '{}' in '{}'; model '{}' has: {}", name, path,
                             s.model->name(), coordinate_list(*s.model)));
        target[index] = r.number(value_node, value_path);
      }
    }
  }
  return s;
}

Scenario parse(const std::string& text, const std::string& file_name,
               const std::vector<Override>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    SourceLocation where{file_name, 0, 0};
    if (!e.mark.is_null()) {
      where.line = e.mark.line + 1;
      where.column = e.mark.column + 1;
    }
    throw InputError(where, "not valid YAML: " + e.msg);
  }
  for (const Override& o : overrides) {
    check_override_path(o);
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap())
      throw InputError(SourceLocation{file_name, 1, 1}, "the scenario must be a map of keys");
    apply_override(root, o);
  }
  const Reader reader(file_name, overrides);
  return read_tree(root, reader);
}

}  // namespace

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(SourceLocation{"--set " + text, 0, 0},
                     "expected key=value, e.g. integrator.dt_s=5e-5");
  return Override{text.substr(0, eq), text.substr(eq + 1)};
}

Scenario load_scenario(const std::filesystem::path& path, const std::vector<Override>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path.string(), 0, 0}, "cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path.string(), overrides);
}

Scenario load_scenario_from_string(const std::string& yaml_text, const std::string& file_name,
                                   const std::vector<Override>& overrides) {
  Scenario s = parse(yaml_text, file_name, overrides);
  return s;
}

}  // namespace bipedsim
