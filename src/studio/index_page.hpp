#pragma once
// The page served at "/": for now a plain HTML page saying the API is up and listing its
// endpoints (docs/studio.md); the single-page app replaces it.
#include <string>

namespace bipedsim::studio {

/// The page; `initial_path` (the command's SCENARIO, "" for none) is shown, HTML-escaped.
std::string index_page_html(const std::string& initial_path);

}  // namespace bipedsim::studio
