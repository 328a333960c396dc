#pragma once
// The Robot tab's endpoints (docs/studio.md): a model file's numbers edited, checked and saved by
// the loader's own code. An edit rewrites one scalar of the file's text in place, so comments,
// layout and line numbers stay: the loader's message for the edited text is its message for the
// file edited by hand, and the saved file is the original with those numbers changed. Paths are
// confined already (request_checks.hpp: confine).
#include <filesystem>
#include <string>
#include <vector>

#include "io/json.hpp"
#include "studio/request_checks.hpp"

namespace bipedsim::studio {

inline constexpr std::size_t kMaxModelEdits = 4000;        ///< four numbers a body of the most
inline constexpr std::size_t kMaxEditValueChars = 100;     ///< a number's text is far shorter

/// One number of a body or joint: body fields mass_kg, inertia_kgm2, com_x_m, com_z_m (com_m's
/// elements); joint fields lower_rad, upper_rad (limits_rad's, where the joint has them).
struct ModelEdit {
  std::string kind;   ///< "body" or "joint"
  std::string name;   ///< the body's or joint's name
  std::string field;
  std::string value;  ///< the YAML scalar written: a JSON number as JSON writes it, a string as given
};

/// The request's "edits": [{"body"|"joint": NAME, "field": FIELD, "value": number|string|bool}].
/// Refusal(400) for anything else (a missing name, a value of another type or over
/// kMaxEditValueChars, more than kMaxModelEdits, a field edited twice).
std::vector<ModelEdit> parse_model_edits(const Json& edits);

/// A model edit the loader refused (or one naming no body, joint or field): status 400, the
/// library's message, and the edit it is at ({"body"|"joint": NAME, "field": FIELD}; null when
/// the message is at no edit).
class ModelEditError : public Refusal {
 public:
  ModelEditError(const std::string& message, Json field)
      : Refusal(400, message), field_(std::move(field)) {}
  const Json& field() const { return field_; }

 private:
  Json field_;
};

/// `text` (a model file's, named `name` in messages) with `edits` written in place. Throws
/// ModelEditError naming an unknown body, joint or field, or a value that cannot be rewritten in
/// place (an alias, a multi-line scalar); InputError when `text` is no YAML.
std::string edited_model_text(const std::string& text, const std::string& name,
                              const std::vector<ModelEdit>& edits);

/// POST /api/model/check: model_text_json (workspace_api.hpp) of the model file `file` with
/// `edits`, loaded by load_model_from_string as a file is; ModelEditError with the loader's
/// message and the edit it is at.
Json check_model_edits(const std::filesystem::path& workspace, const std::filesystem::path& file,
                       const std::vector<ModelEdit>& edits);

/// POST /api/model/save: the edited model (checked as above) written as `to` (.yaml or .yml)
/// through save_file (its folder made); Refusal(409) when `to` exists and not `overwrite`.
/// Returns {"path", "bytes", "kind": "model", "from", "edits"}.
Json save_edited_model(const std::filesystem::path& workspace, const std::filesystem::path& file,
                       const std::vector<ModelEdit>& edits, const std::filesystem::path& to,
                       bool overwrite);

}  // namespace bipedsim::studio
