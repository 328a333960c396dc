#pragma once
// The commands `bipedsim` hands to its sibling program, bipedsim-full: the whole command line
// again, with the commands that need large libraries (the studio's web server, which brings
// TLS and compression through cpp-httplib; MuJoCo's MJCF parser). Loading and relocating those
// at start cost every other command about a third of its start-up (docs/layers.md), so
// `bipedsim` leaves them out and, for those commands only, replaces itself by bipedsim-full
// with the same arguments: the same process, its output, exit code and signals.
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace bipedsim {

/// The sibling's file name, beside the bipedsim executable (build tree and installed bin/).
inline constexpr const char* kFullProgramName = "bipedsim-full";

/// Adds `name` with `description` under `parent`, for `--help` and typo suggestions: every word
/// after it, --help too, is bipedsim-full's to parse. When parsed, the stored action replaces
/// the process by bipedsim-full run with `argv` (run_full_program).
void register_forwarded_command(CLI::App& parent, const std::string& name,
                                const std::string& description, char** argv,
                                const std::function<void(std::function<int()>)>& set_action);

/// execv of bipedsim-full beside this executable with `argv` (argv[0] kept: its messages say
/// "bipedsim"). Returns only when it cannot: throws MissingToolError naming the path looked at.
void run_full_program(char** argv);

}  // namespace bipedsim
