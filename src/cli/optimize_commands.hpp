#pragma once
// `bipedsim optimize`: lowers one figure of a scenario (a walk's peak ankle torque) over some
// gait parameters or scenario keys while requirements hold (ten steps); writes DIR/optimize.csv,
// DIR/optimize.json and DIR/best.yaml (docs/optimize.md; the logic is src/analysis/optimize).
// Registered like the sweep command: main.cpp calls register_optimize_command once before
// parsing and runs the stored action if it was parsed.
#include <functional>

#include <CLI/CLI.hpp>

namespace bipedsim {

/// Adds `optimize` to `app`.
void register_optimize_command(CLI::App& app,
                               std::function<void(std::function<int()>)> set_action);

}  // namespace bipedsim
