#include "studio/page_files.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

namespace bipedsim::studio {
namespace fs = std::filesystem;

std::string content_type_for(const std::string& name) {
  static const std::map<std::string, std::string> by_extension = {
      {".html", "text/html; charset=utf-8"},    {".css", "text/css; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"}, {".mjs", "text/javascript; charset=utf-8"},
      {".json", "application/json"},            {".svg", "image/svg+xml"},
      {".png", "image/png"},                    {".txt", "text/plain; charset=utf-8"}};
  const auto found = by_extension.find(fs::path(name).extension().string());
  return found == by_extension.end() ? "application/octet-stream" : found->second;
}

PageFiles read_page_files(const fs::path& folder) {
  PageFiles files;
  std::error_code error;
  if (!fs::is_directory(folder, error)) return files;
  for (auto it = fs::recursive_directory_iterator(folder, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (!it->is_regular_file(error) || it->is_symlink(error)) continue;
    std::ifstream in(it->path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const std::string relative = it->path().lexically_relative(folder).generic_string();
    files.emplace(relative, PageFile{content_type_for(relative), text.str()});
  }
  return files;
}

}  // namespace bipedsim::studio
