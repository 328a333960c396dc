#pragma once
// The page's files (index.html, CSS, JavaScript modules, the uPlot copy npm installed), read once
// from a folder when the server starts and served from memory by their relative path: only what
// the folder held then can be asked for, so no request path reaches the file system.
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace bipedsim::studio {

struct PageFile {
  std::string content_type;
  std::string body;
};

/// Relative path ("index.html", "js/main.js") → file.
using PageFiles = std::map<std::string, PageFile>;

/// Every regular file under `folder` (not following symlinks), by its path relative to it with
/// '/' separators; empty when the folder does not exist.
PageFiles read_page_files(const std::filesystem::path& folder);

/// The Content-Type for a file name by its extension (text types in UTF-8);
/// application/octet-stream for an unknown one.
std::string content_type_for(const std::string& name);

}  // namespace bipedsim::studio
