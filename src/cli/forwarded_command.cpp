#include "cli/forwarded_command.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "cli/examples_folder.hpp"
#include "io/external_tool.hpp"

namespace bipedsim {

void register_forwarded_command(CLI::App& parent, const std::string& name,
                                const std::string& description, char** argv,
                                const std::function<void(std::function<int()>)>& set_action) {
  auto* sub = parent.add_subcommand(name, description);
  sub->set_help_flag();  // bipedsim-full prints the command's help
  sub->allow_extras();
  sub->prefix_command();
  sub->callback([argv, set_action] {
    set_action([argv] {
      run_full_program(argv);
      return 0;  // not reached: run_full_program returns only by throwing
    });
  });
}

void run_full_program(char** argv) {
  const std::filesystem::path folder = executable_folder();
  const std::filesystem::path full = (folder.empty() ? std::filesystem::path(".") : folder) /
                                     kFullProgramName;
  ::execv(full.c_str(), argv);
  throw MissingToolError(fmt::format(
      "this command is run by {}, which was not found beside bipedsim ({}: {}); build or "
      "install it with bipedsim (cmake --build, cmake --install)",
      kFullProgramName, full.string(), std::strerror(errno)));
}

}  // namespace bipedsim
