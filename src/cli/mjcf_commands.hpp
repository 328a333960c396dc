#pragma once
// `bipedsim import mjcf FILE` (docs/mjcf.md), through MuJoCo's own parser: a command of
// bipedsim-full only (forwarded_command.hpp), registered beside `import urdf`.
#include <functional>

#include <CLI/CLI.hpp>

namespace bipedsim {

/// `import mjcf`'s line in `bipedsim import --help`, the same in bipedsim and in bipedsim-full.
inline constexpr const char* kImportMjcfDescription =
    "Read a MuJoCo MJCF model (through MuJoCo's own parser) whose joints move in the x-z plane as "
    "a bipedsim model file (docs/mjcf.md)";

/// Adds `mjcf` to the `import` command.
void register_import_mjcf_command(CLI::App& import_command,
                                  std::function<void(std::function<int()>)> set_action);

}  // namespace bipedsim
