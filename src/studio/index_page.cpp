#include "studio/index_page.hpp"

#include "core/xml_text.hpp"

namespace bipedsim::studio {

std::string index_page_html(const std::string& initial_path, const std::string& page_folder) {
  std::string page = R"(<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"><title>bipedsim studio</title></head>
<body>
<h1>bipedsim studio</h1>
<p>The studio's API is up, but the page's files were not found in
<code>)" + xml_escape(page_folder) + R"(</code> (the build copies them there from src/studio/page and
node_modules/uplot: build the <code>studio_page</code> target after <code>npm ci</code>). The JSON
API below answers (docs/studio.md). Requests need the token: this page's cookie, or the
<code>X-Studio-Token</code> header.</p>
)";
  if (!initial_path.empty()) page += "<p>Opened with: <code>" + xml_escape(initial_path) + "</code></p>\n";
  page += R"(<ul>
<li><code>GET /api/health</code></li>
<li><code>POST /api/tune/servo</code>, <code>/api/tune/ground</code>, <code>/api/tune/friction</code></li>
<li><code>POST /api/runs</code>, <code>GET /api/runs/ID</code>, <code>GET /api/runs/ID/summary</code>,
<code>GET /api/runs/ID/log?columns=time_s,a&amp;max_points=N</code>, <code>DELETE /api/runs/ID</code></li>
<li><code>GET /api/files?path=DIR</code>, <code>PUT /api/files?path=FILE</code>, <code>GET /api/model?path=FILE</code></li>
</ul>
</body>
</html>
)";
  return page;
}

}  // namespace bipedsim::studio
