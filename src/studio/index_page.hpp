#pragma once
// The page served at "/" when the page's files are missing (a build without the studio_page
// target, or a moved executable): a plain HTML page saying where they were looked for, that the
// JSON API is up, and its endpoints (docs/studio.md).
#include <string>

namespace bipedsim::studio {

/// The page; `initial_path` (the command's SCENARIO, "" for none) and `page_folder` are shown,
/// HTML-escaped.
std::string index_page_html(const std::string& initial_path, const std::string& page_folder);

}  // namespace bipedsim::studio
