#include "studio/robot_api.hpp"

#include <algorithm>
#include <array>
#include <set>
#include <span>
#include <string_view>
#include <tuple>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/closest_name.hpp"
#include "core/input_file.hpp"
#include "studio/workspace_api.hpp"

namespace bipedsim::studio {
namespace fs = std::filesystem;
namespace {

// Where a field lives in a body's or joint's map: its key, and the element of a [x, z] or
// [lower, upper] list (-1: the key's own scalar).
struct FieldPlace {
  std::string_view kind, field, key;
  int element;
};
constexpr std::array<FieldPlace, 6> kFields{{
    {"body", "mass_kg", "mass_kg", -1},
    {"body", "inertia_kgm2", "inertia_kgm2", -1},
    {"body", "com_x_m", "com_m", 0},
    {"body", "com_z_m", "com_m", 1},
    {"joint", "lower_rad", "limits_rad", 0},
    {"joint", "upper_rad", "limits_rad", 1},
}};

Json field_json(const ModelEdit& e) { return Json{{e.kind, e.name}, {"field", e.field}}; }

// The value as a YAML scalar: numbers and booleans as JSON writes them, a string double-quoted
// (so no text can add a key or a list), without control characters.
std::string scalar_text(const Json& value, std::size_t index) {
  if (value.is_number() || value.is_boolean()) return value.dump();
  if (!value.is_string())
    throw Refusal(400, fmt::format("edits[{}].value: expected a number or a string", index));
  const std::string& s = value.get_ref<const std::string&>();
  if (s.size() > kMaxEditValueChars)
    throw Refusal(400, fmt::format("edits[{}].value: over {} characters", index, kMaxEditValueChars));
  std::string quoted = "\"";
  for (const char c : s) {
    if (static_cast<unsigned char>(c) < 0x20)
      throw Refusal(400, fmt::format("edits[{}].value: a control character", index));
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

ModelEdit parse_edit(const Json& e, std::size_t index) {
  if (!e.is_object()) throw Refusal(400, fmt::format("edits[{}]: expected an object", index));
  ModelEdit edit;
  for (const auto& [key, value] : e.items()) {
    if ((key == "body" || key == "joint" || key == "field") && value.is_string()) {
      if (key == "field") edit.field = value.get<std::string>();
      else if (edit.kind.empty()) edit.kind = key, edit.name = value.get<std::string>();
      else throw Refusal(400, fmt::format("edits[{}]: a body or a joint, not both", index));
    } else if (key == "value") {
      edit.value = scalar_text(value, index);
    } else {
      throw Refusal(400, fmt::format("edits[{}].{}: expected body or joint, field, value", index, key));
    }
  }
  if (edit.kind.empty() || edit.field.empty() || edit.value.empty())
    throw Refusal(400, fmt::format("edits[{}]: expected {{\"body\" or \"joint\": NAME, \"field\", \"value\"}}", index));
  return edit;
}

// A line and column in the text (0-based, as yaml-cpp's marks).
struct Spot {
  int line = -1, column = -1;
  bool operator==(const Spot&) const = default;
};

// One edit located in the text: the scalar's bytes [begin, end) and where the loader's messages
// about it may point: the scalar, its [x, z] or [lower, upper] list (none: line -1), the body's
// or joint's map (Model::compile's messages).
struct Placed {
  std::size_t begin = 0, end = 0;
  Spot value, list, entry;
  std::size_t edit = 0;
  std::string_view key;
};

Spot spot(const YAML::Node& node) { return Spot{node.Mark().line, node.Mark().column}; }

// The end of the scalar starting at `pos` (one line; npos when it goes on past the line).
std::size_t scalar_end(const std::string& text, std::size_t pos, bool flow) {
  const char open = text[pos];
  if (open == '"' || open == '\'') {
    for (std::size_t i = pos + 1; i < text.size() && text[i] != '\n'; ++i) {
      if (open == '"' && text[i] == '\\') ++i;
      else if (text[i] == open && open == '\'' && i + 1 < text.size() && text[i + 1] == '\'') ++i;
      else if (text[i] == open) return i + 1;
    }
    return std::string::npos;
  }
  std::size_t i = pos;
  for (; i < text.size() && text[i] != '\n' && text[i] != '\r'; ++i) {
    if (flow && (text[i] == ',' || text[i] == ']' || text[i] == '}')) break;
    if (text[i] == '#' && i > pos && (text[i - 1] == ' ' || text[i - 1] == '\t')) break;
  }
  while (i > pos && (text[i - 1] == ' ' || text[i - 1] == '\t')) --i;
  return i;
}

// The map of the body or joint named e.name; ModelEditError naming the closest when none is.
YAML::Node find_entry(const YAML::Node& root, const ModelEdit& e, const std::string& file) {
  const YAML::Node list = root.IsMap() ? root[e.kind == "body" ? "bodies" : "joints"] : YAML::Node();
  std::vector<std::string> names;
  if (list.IsDefined() && list.IsSequence())
    for (const YAML::Node& item : list) {
      const YAML::Node name = item.IsMap() ? item["name"] : YAML::Node();
      if (!name.IsDefined() || !name.IsScalar()) continue;
      if (name.Scalar() == e.name) return item;
      names.push_back(name.Scalar());
    }
  const std::vector<std::string_view> views(names.begin(), names.end());
  const std::string_view best = closest_name(e.name, std::span<const std::string_view>(views));
  throw ModelEditError(fmt::format("{}: no {} '{}'{}", file, e.kind, e.name,
                                   best.empty() ? "" : fmt::format("; did you mean '{}'?", best)),
                       field_json(e));
}

Placed place(const std::string& text, const YAML::Node& root, const ModelEdit& e,
             const std::string& file) {
  const auto at = std::find_if(kFields.begin(), kFields.end(), [&](const FieldPlace& f) {
    return f.kind == e.kind && f.field == e.field;
  });
  if (at == kFields.end()) {
    std::string expected;
    for (const FieldPlace& f : kFields)
      if (f.kind == e.kind) expected += (expected.empty() ? "" : ", ") + std::string(f.field);
    throw ModelEditError(fmt::format("{}: no {} field '{}' the studio edits (expected one of: {})",
                                     file, e.kind, e.field, expected), field_json(e));
  }
  const YAML::Node entry = find_entry(root, e, file);
  // Copies only: assigning a yaml-cpp Node to another would rewrite the tree it refers to.
  const YAML::Node listed = entry[std::string(at->key)];
  const bool in_list = at->element >= 0;
  const bool pair = listed.IsDefined() && listed.IsSequence() && listed.size() == 2;
  const YAML::Node value = !in_list ? listed : pair ? listed[at->element] : YAML::Node();
  const auto refuse = [&](const char* why) {
    throw ModelEditError(fmt::format("{}: {} '{}': its {} {}", file, e.kind, e.name, at->key, why),
                         field_json(e));
  };
  if (!value.IsDefined() || value.IsNull()) refuse(in_list ? "is no list of 2 to edit" : "is not given");
  if (!value.IsScalar() || value.Mark().is_null()) refuse("is no single number to edit");
  const bool flow = (in_list ? listed : entry).Style() == YAML::EmitterStyle::Flow;
  Placed p;
  p.begin = static_cast<std::size_t>(value.Mark().pos);
  const char first = p.begin < text.size() ? text[p.begin] : '\0';
  p.end = first == '*' || first == '&' || first == '!' || first == '|' || first == '>'
              ? std::string::npos : scalar_end(text, p.begin, flow);
  const bool quoted = first == '"' || first == '\'';
  if (p.end == std::string::npos || (!quoted && text.substr(p.begin, p.end - p.begin) != value.Scalar()))
    refuse("cannot be rewritten in place (an alias, a tag or a value over several lines); edit the file");
  p.value = spot(value);
  if (in_list) p.list = spot(listed);
  p.entry = spot(entry);
  p.key = at->key;
  return p;
}

struct EditedText {
  std::string text;
  std::vector<Placed> placed;  ///< by position, lines and columns those of the edited text
};

EditedText edit_text(const std::string& text, const std::string& file,
                     const std::vector<ModelEdit>& edits) {
  const YAML::Node root = load_single_yaml_document(text, file, "YAML syntax error: ");
  EditedText out;
  for (std::size_t i = 0; i < edits.size(); ++i) {
    out.placed.push_back(place(text, root, edits[i], file));
    out.placed.back().edit = i;
  }
  std::sort(out.placed.begin(), out.placed.end(),
            [](const Placed& a, const Placed& b) { return a.begin < b.begin; });
  std::size_t copied = 0;
  for (std::size_t k = 0; k < out.placed.size(); ++k) {
    const Placed& p = out.placed[k];
    if (p.begin < copied)
      throw ModelEditError(fmt::format("{}: the same number edited twice", file), field_json(edits[p.edit]));
    out.text.append(text, copied, p.begin - copied).append(edits[p.edit].value);
    copied = p.end;
  }
  out.text.append(text, copied, std::string::npos);
  // The edits before a mark on its line move its column by their change of length.
  std::vector<Placed> shifted = out.placed;
  for (std::size_t i = 0; i < shifted.size(); ++i)
    for (const Placed& p : out.placed) {
      const int change = static_cast<int>(edits[p.edit].value.size()) - static_cast<int>(p.end - p.begin);
      const Placed& before = out.placed[i];
      for (Spot Placed::*mark : {&Placed::value, &Placed::list, &Placed::entry})
        if (p.value.line == (before.*mark).line && p.value.column < (before.*mark).column)
          (shifted[i].*mark).column += change;
    }
  out.placed = shifted;
  return out;
}

// The edit the loader's error is at: the scalar it names by line and column, else the first edit
// of the list it names, else an edit of the body or joint whose map it names (the one whose key
// the message says, else the first); null when none.
Json field_at(const InputError& error, const EditedText& edited, const std::vector<ModelEdit>& edits) {
  const Spot at{error.where().line - 1, error.where().column - 1};
  for (Spot Placed::*mark : {&Placed::value, &Placed::list})
    for (const Placed& p : edited.placed)
      if (p.*mark == at) return field_json(edits[p.edit]);
  const Placed* on_entry = nullptr;
  for (const Placed& p : edited.placed) {
    if (!(p.entry == at)) continue;
    if (error.message().find(std::string(p.key)) != std::string::npos) return field_json(edits[p.edit]);
    if (!on_entry) on_entry = &p;
  }
  return on_entry ? field_json(edits[on_entry->edit]) : Json(nullptr);
}

// model_text_json of the edited text; the loader's refusal as a ModelEditError at its edit.
Json checked_json(const std::string& name, const EditedText& edited, const std::vector<ModelEdit>& edits) {
  try {
    return model_text_json(name, edited.text);
  } catch (const InputError& e) {
    throw ModelEditError(e.what(), field_at(e, edited, edits));
  }
}

}  // namespace

std::vector<ModelEdit> parse_model_edits(const Json& edits) {
  if (edits.is_null()) return {};
  if (!edits.is_array()) throw Refusal(400, "edits: expected a list of {\"body\" or \"joint\", \"field\", \"value\"}");
  if (edits.size() > kMaxModelEdits)
    throw Refusal(400, fmt::format("edits: {} of them, more than {}", edits.size(), kMaxModelEdits));
  std::vector<ModelEdit> out;
  std::set<std::tuple<std::string, std::string, std::string>> seen;
  for (std::size_t i = 0; i < edits.size(); ++i) {
    out.push_back(parse_edit(edits[i], i));
    if (!seen.insert({out.back().kind, out.back().name, out.back().field}).second)
      throw Refusal(400, fmt::format("edits[{}]: {} '{}' {} is edited twice", i, out.back().kind,
                                     out.back().name, out.back().field));
  }
  return out;
}

std::string edited_model_text(const std::string& text, const std::string& name,
                              const std::vector<ModelEdit>& edits) {
  return edit_text(text, name, edits).text;
}

Json check_model_edits(const fs::path& workspace, const fs::path& file,
                       const std::vector<ModelEdit>& edits) {
  const std::string name = workspace_relative(workspace, file);
  const std::string text = read_input_file(file, "the model file", "a YAML model file", kMaxYamlFileBytes);
  Json j = checked_json(name, edit_text(text, name, edits), edits);
  j["edits"] = edits.size();
  return j;
}

Json save_edited_model(const fs::path& workspace, const fs::path& file,
                       const std::vector<ModelEdit>& edits, const fs::path& to, bool overwrite) {
  const std::string name = workspace_relative(workspace, file);
  check_yaml_save(workspace, to, overwrite, "a model");
  const std::string text = read_input_file(file, "the model file", "a YAML model file", kMaxYamlFileBytes);
  const EditedText edited = edit_text(text, name, edits);
  (void)checked_json(name, edited, edits);  // refused at its field before anything is written
  std::error_code error;
  fs::create_directories(to.parent_path(), error);  // confined: inside the workspace
  Json j = save_file(workspace, to, edited.text);
  j["from"] = name;
  j["edits"] = edits.size();
  return j;
}

}  // namespace bipedsim::studio
