#include "report/results_folder.hpp"

#include <string>
#include <system_error>

#include "core/input_error.hpp"

namespace bipedsim {

void check_results_folder(const std::filesystem::path& dir,
                          std::initializer_list<std::string_view> result_files, bool force,
                          std::string_view what) {
  if (force) return;
  std::string found;
  for (std::string_view name : result_files) {
    std::error_code ec;
    if (!std::filesystem::exists(dir / name, ec)) continue;
    found += (found.empty() ? "" : ", ") + std::string(name);
  }
  if (found.empty()) return;
  throw InputError(SourceLocation{dir.string(), 0, 0},
                   "the folder holds " + std::string(what) + " (" + found +
                       "); pass --force to overwrite them, or --out another folder");
}

}  // namespace bipedsim
