#pragma once
// Where the examples (the paper's model and scenarios) and the studio's page are for a bipedsim that may be installed:
// an installed bipedsim finds its own copy under <prefix>/share/bipedsim/examples, beside its
// bin/ folder, so it does not need the source tree it was built from (docs/library.md).
#include <filesystem>

namespace bipedsim {

/// The folder of the running executable (Linux: /proc/self/exe), empty when unknown. Why not
/// argv[0]: a program found on PATH has no folder in argv[0].
std::filesystem::path executable_folder();

/// The examples file `relative` (e.g. "models/paper_biped.yaml"), the first that exists of:
/// examples/<relative> under the working folder (a checkout), the installed copy beside the
/// executable, the source tree bipedsim was built from. When none exists, the last of them, so
/// that the error of whoever opens it names a path.
std::filesystem::path examples_file(const std::filesystem::path& relative);

/// The studio's page folder (index.html, js/, vendor/uPlot): the installed copy beside the
/// executable when there is one, else the build tree's (build/share/bipedsim/studio).
std::filesystem::path studio_page_folder();

}  // namespace bipedsim
