#include "cli/examples_folder.hpp"

#include <system_error>

// Set by the build (CMakeLists.txt, cmake/Install.cmake); these defaults serve a build without
// them: examples in the working folder only.
#ifndef BIPEDSIM_EXAMPLES_DIR
#define BIPEDSIM_EXAMPLES_DIR "examples"
#endif
#ifndef BIPEDSIM_INSTALLED_EXAMPLES_FROM_BIN
#define BIPEDSIM_INSTALLED_EXAMPLES_FROM_BIN "../share/bipedsim/examples"
#endif
#ifndef BIPEDSIM_STUDIO_PAGE_DIR
#define BIPEDSIM_STUDIO_PAGE_DIR "share/bipedsim/studio"
#endif
#ifndef BIPEDSIM_INSTALLED_STUDIO_PAGE_FROM_BIN
#define BIPEDSIM_INSTALLED_STUDIO_PAGE_FROM_BIN "../share/bipedsim/studio"
#endif

namespace bipedsim {

std::filesystem::path executable_folder() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

std::filesystem::path examples_file(const std::filesystem::path& relative) {
  const std::filesystem::path here = std::filesystem::path("examples") / relative;
  if (std::filesystem::exists(here)) return here;
  const std::filesystem::path bin = executable_folder();
  if (!bin.empty()) {
    const std::filesystem::path installed =
        (bin / BIPEDSIM_INSTALLED_EXAMPLES_FROM_BIN / relative).lexically_normal();
    if (std::filesystem::exists(installed)) return installed;
  }
  return std::filesystem::path(BIPEDSIM_EXAMPLES_DIR) / relative;
}

std::filesystem::path studio_page_folder() {
  const std::filesystem::path bin = executable_folder();
  if (!bin.empty()) {
    const std::filesystem::path installed =
        (bin / BIPEDSIM_INSTALLED_STUDIO_PAGE_FROM_BIN).lexically_normal();
    if (std::filesystem::exists(installed / "index.html")) return installed;
  }
  return BIPEDSIM_STUDIO_PAGE_DIR;
}

}  // namespace bipedsim
