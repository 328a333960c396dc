#pragma once
// `bipedsim import urdf FILE` and `bipedsim export urdf MODEL` (docs/urdf.md). Registered like
// the tune commands (see tune_commands.hpp): main.cpp calls register_urdf_commands once before
// parsing, giving it the `export` command to add `urdf` to, and runs the stored action if parsed.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace bipedsim {

class Model;

/// What an import command reads and writes.
struct ImportArgs {
  std::string input;
  std::string output;  ///< empty or "-": standard output
  bool fixed_base = false;
};

/// Writes an imported model file, then the import's summary: what it mapped and what it left
/// out (on standard error when the model goes to standard output, so that the YAML stays
/// clean). Returns the exit code, 0.
int write_import(const ImportArgs& args, const Model& model, const std::string& format,
                 const std::vector<std::string>& mapped, const std::vector<std::string>& left_out);

/// Adds `import urdf` to `app` and `urdf` to `export_command`.
void register_urdf_commands(CLI::App& app, CLI::App& export_command,
                            std::function<void(std::function<int()>)> set_action);

}  // namespace bipedsim
