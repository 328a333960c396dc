#include "cli/urdf_commands.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "model/model.hpp"
#include "model/model_writer.hpp"
#include "model/urdf.hpp"
#include "io/csv.hpp"

namespace bipedsim {
namespace {

// Text to the output file, or to standard output.
void emit(const std::string& output, const std::string& text) {
  if (output.empty() || output == "-") {
    std::cout << text;
    std::cout.flush();
  } else {
    write_file_atomically(output, text);
  }
}

}  // namespace

int write_import(const ImportArgs& args, const Model& model, const std::string& format,
                 const std::vector<std::string>& mapped, const std::vector<std::string>& left_out) {
  emit(args.output, model_to_yaml(model.spec(), "Imported by `bipedsim import " + format + "` from " + args.input +
                                                    " (docs/" + format + ".md).\nThe format: docs/model_format.md."));
  const bool to_stdout = args.output.empty() || args.output == "-";
  std::FILE* out = to_stdout ? stderr : stdout;
  if (!to_stdout) fmt::print(out, "wrote {}\n", args.output);
  fmt::print(out, "imported {} bodies, {} joints, {} points; nq = {} ({}); {} actuated ({})\n",
             model.spec().bodies.size(), model.spec().joints.size(), model.spec().points.size(), model.nq(),
             fmt::join(model.coordinate_names(), ", "), model.actuated_joint_names().size(),
             fmt::join(model.actuated_joint_names(), ", "));
  fmt::print(out, "mapped ({}):\n", mapped.size());
  for (const std::string& line : mapped) fmt::print(out, "  {}\n", line);
  fmt::print(out, "left out ({}){}\n", left_out.size(), left_out.empty() ? " nothing" : ":");
  for (const std::string& line : left_out) fmt::print(out, "  {}\n", line);
  return 0;
}

namespace {

int cmd_import_urdf(const ImportArgs& args) {
  const UrdfImport imported = import_urdf(args.input, UrdfImportOptions{args.fixed_base});
  return write_import(args, imported.model, "urdf", imported.mapped, imported.warnings);
}

int cmd_export_urdf(const ImportArgs& args) {
  emit(args.output, export_urdf(load_model(args.input)));
  return 0;
}

}  // namespace

void register_urdf_commands(CLI::App& app, CLI::App& export_command,
                            std::function<void(std::function<int()>)> set_action) {
  auto args = std::make_shared<ImportArgs>();
  auto* import = app.add_subcommand("import", "Read a model from another format");
  import->require_subcommand(1);
  auto* urdf = import->add_subcommand(
      "urdf", "Read a URDF robot whose joints all turn about y (the sagittal plane) as a bipedsim model "
              "file (docs/urdf.md)");
  urdf->add_option("file", args->input, "URDF file")->required()->type_name("FILE");
  urdf->add_option("-o,--output", args->output, "Model file to write (YAML; default: standard output)")
      ->type_name("FILE");
  urdf->add_flag("--fixed-base", args->fixed_base,
                 "Weld the root link to the world at the origin (default: it floats in the plane; a root "
                 "link named 'world' is always the fixed world)");
  urdf->callback([args, set_action] { set_action([args] { return cmd_import_urdf(*args); }); });

  auto* out = export_command.add_subcommand("urdf", "Write the model as URDF (XML; docs/urdf.md)");
  out->add_option("model", args->input, "Model file (YAML)")->required()->type_name("FILE");
  out->add_option("-o,--output", args->output, "Output file (default: standard output)")->type_name("FILE");
  out->callback([args, set_action] { set_action([args] { return cmd_export_urdf(*args); }); });
}

}  // namespace bipedsim
