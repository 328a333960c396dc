#include "cli/mjcf_commands.hpp"

#include <memory>

#include "cli/urdf_commands.hpp"
#include "mjcf/mjcf_import.hpp"

namespace bipedsim {

void register_import_mjcf_command(CLI::App& import_command,
                                  std::function<void(std::function<int()>)> set_action) {
  auto args = std::make_shared<ImportArgs>();
  auto* mjcf = import_command.add_subcommand("mjcf", kImportMjcfDescription);
  mjcf->add_option("file", args->input, "MJCF file")->required()->type_name("FILE");
  mjcf->add_option("-o,--output", args->output,
                   "Model file to write (YAML; default: standard output)")
      ->type_name("FILE");
  mjcf->callback([args, set_action] {
    set_action([args] {
      const MjcfImport imported = import_mjcf(args->input);
      return write_import(*args, imported.model, "mjcf", imported.mapped, imported.left_out);
    });
  });
}

}  // namespace bipedsim
