#pragma once
// `bipedsim studio [SCENARIO] [--workspace DIR] [--port N] [--host ADDR] [--no-open]
// [--client-timeout S]`: the local web server of src/studio (docs/studio.md) until Ctrl-C.
#include <functional>

#include <CLI/CLI.hpp>

namespace bipedsim {

/// `studio`'s line in `bipedsim --help`, the same in bipedsim and in bipedsim-full.
inline constexpr const char* kStudioCommandDescription =
    "Tune, edit and run in the browser: a local web server and its JSON API";

void register_studio_command(CLI::App& app, std::function<void(std::function<int()>)> set_action);

}  // namespace bipedsim
