#pragma once
// What went wrong on the command line, said as plainly as the files' errors: where CLI11's own
// message is generic ("A subcommand is required", "The following arguments were not expected"),
// the command line is read again against the commands' tree to name the word that is wrong and
// the name it was most likely meant to be.
#include <string>

#include <CLI/CLI.hpp>

namespace bipedsim {

/// For a command line `app` refused: "unknown command 'rn'; did you mean 'run'?", "unknown
/// option '--kP' for 'bipedsim tune servo'; did you mean '--kp'?", "'--set duration_s 1': write
/// --set duration_s=1", each followed by the usage line of the command concerned. Empty when
/// the line holds none of these (CLI11's message is then the one to give).
std::string explain_command_line(const CLI::App& app, int argc, const char* const* argv);

}  // namespace bipedsim
