#pragma once
// `bipedsim import urdf FILE` and `bipedsim export urdf MODEL` (docs/urdf.md). Registered like
// the tune commands (see tune_commands.hpp): main.cpp calls register_urdf_commands once before
// parsing, giving it the `export` command to add `urdf` to, and runs the stored action if parsed.
#include <functional>

#include <CLI/CLI.hpp>

namespace bipedsim {

/// Adds `import urdf` to `app` and `urdf` to `export_command`.
void register_urdf_commands(CLI::App& app, CLI::App& export_command,
                            std::function<void(std::function<int()>)> set_action);

}  // namespace bipedsim
