// libFuzzer target: the URDF import (docs/urdf.md; urdfdom and tinyxml underneath), as a
// floating and as a fixed base. A URDF that imports must export as URDF that imports again to a
// model of the same size: the round trip `bipedsim export urdf` promises.
#include <cstdlib>

#include <fmt/format.h>

#include "fuzz_input.hpp"
#include "model/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = bipedsim::fuzz::as_text(data, size);
  for (const bool fixed_base : {false, true}) {
    bipedsim::fuzz::refuse_only_with_input_error([&] {
      const bipedsim::UrdfImport imported =
          bipedsim::import_urdf_from_string(text, "fuzz.urdf", {fixed_base});
      std::string exported;
      try {
        exported = bipedsim::export_urdf(imported.model);
      } catch (const bipedsim::InputError&) {
        return;  // a model URDF cannot name (a point and a body sharing a name): said clearly
      }
      try {
        const bipedsim::UrdfImport again =
            bipedsim::import_urdf_from_string(exported, "exported.urdf");
        if (again.model.nq() != imported.model.nq()) {
          fmt::print(stderr, "the exported URDF imports with nq {} instead of {}\n",
                     again.model.nq(), imported.model.nq());
          std::abort();
        }
      } catch (const bipedsim::InputError& e) {
        fmt::print(stderr, "an imported URDF exports as one that does not import: {}\n",
                   e.what());
        std::abort();
      }
    });
  }
  return 0;
}
