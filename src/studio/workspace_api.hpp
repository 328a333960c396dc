#pragma once
// The workspace's files as the studio serves them (docs/studio.md): listings, a model to draw,
// saving a file. Paths are already confined (request_checks.hpp: confine); errors are Refusals
// (404 for what does not exist) or the library's InputErrors (a model that does not load).
#include <filesystem>
#include <string>
#include <vector>

#include "io/json.hpp"
#include "scenario/scenario.hpp"

namespace bipedsim::studio {

/// GET /api/files?path=DIR: {"path", "entries": [{"name", "kind", "size"}]}, entries sorted by
/// name; kind is folder, run (a folder with summary.json), scenario, model, trajectory, log,
/// json or other; size in bytes (0 for folders). Entries that are symlinks leading out of the
/// workspace are left out.
Json list_folder(const std::filesystem::path& workspace, const std::filesystem::path& folder);

/// GET /api/model?path=FILE: the model file's bodies, joints and points (what the page draws:
/// shapes in body frames, joint origins in parent frames), its total mass and the plausibility
/// warnings (model/plausibility.hpp), and "standing" (scene_json.hpp: standing_scene_json).
/// Throws InputError when the file does not load.
Json model_json(const std::filesystem::path& workspace, const std::filesystem::path& file);
/// The same for the model `text` named `name` (workspace-relative) in messages and "path".
Json model_text_json(const std::string& name, const std::string& text);

/// Refusal(409) when `file` exists and not `overwrite` (a save never replaces a file unasked).
void refuse_to_replace(const std::filesystem::path& workspace, const std::filesystem::path& file,
                       bool overwrite);

/// What a save of a YAML file (`what`: "a model", "a scenario") checks before anything else:
/// Refusal(400) unless `to` ends in .yaml or .yml, then refuse_to_replace.
void check_yaml_save(const std::filesystem::path& workspace, const std::filesystem::path& to,
                     bool overwrite, const char* what);

/// The scenario `text` (named `file`, whose folder resolves its paths) loaded with `overrides`,
/// after its model and trajectory files (scenario_files: the keys and the overrides) are found
/// in the workspace: Refusal(403) before any of them is opened otherwise. InputError for a
/// scenario the library refuses.
Scenario load_confined_scenario(const std::filesystem::path& workspace, const std::string& text,
                                const std::filesystem::path& file,
                                const std::vector<Override>& overrides = {});
/// The same for the scenario file `file` (confined already).
Scenario load_confined_scenario(const std::filesystem::path& workspace,
                                const std::filesystem::path& file,
                                const std::vector<Override>& overrides = {});

/// PUT /api/files?path=FILE: writes `text` through FILE.partial and a rename, after parsing a
/// .yaml/.yml file as what it is (a model: it has bodies:, loaded as `bipedsim` loads one; a
/// scenario: it has model:, loaded by load_confined_scenario) and a .csv as CSV. Returns
/// {"path", "bytes", "kind"}. Refusal(400) for another extension; InputError for text the
/// library refuses (then nothing is written).
Json save_file(const std::filesystem::path& workspace, const std::filesystem::path& file,
               const std::string& text);

}  // namespace bipedsim::studio
