// libFuzzer target: a request to the studio's checks and parsers (src/studio/request_checks,
// tune_api, walk_api's frames query), without sockets. The input is
//
//   METHOD\nPATH\nName: value\n...\n\nBODY
//
// (headers up to the first empty line). Each check may refuse only with a Refusal (an HTTP 4xx)
// or the library's InputError; a path that confine() lets through lies inside the workspace.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "fuzz_input.hpp"
#include "studio/request_checks.hpp"
#include "studio/tune_api.hpp"
#include "studio/walk_api.hpp"

namespace {

namespace fs = std::filesystem;
namespace studio = bipedsim::studio;

const fs::path& workspace() {
  static const fs::path w = fs::canonical(BIPEDSIM_FUZZ_EXAMPLES);
  return w;
}

template <class Check>
void refused_only_as_http(Check&& check) {
  try {
    check();
  } catch (const studio::Refusal& e) {
    if (e.status() < 400 || e.status() > 499) std::abort();
  } catch (const bipedsim::InputError&) {
  }
}

studio::RequestHead read_head(std::istringstream& in) {
  studio::RequestHead head;
  std::getline(in, head.method);
  std::getline(in, head.path);
  for (std::string line; std::getline(in, line) && !line.empty();) {
    const std::size_t colon = line.find(':');
    head.headers.emplace(line.substr(0, colon),
                         colon == std::string::npos ? "" : line.substr(colon + 1));
  }
  return head;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(bipedsim::fuzz::as_text(data, size));
  const studio::RequestHead head = read_head(in);
  const std::string body(std::istreambuf_iterator<char>(in), {});
  const studio::Expectations expected{"0123456789abcdef0123456789abcdef", 8080};
  refused_only_as_http([&] { studio::check_head(head, expected, head.path); });
  refused_only_as_http([&] {
    const fs::path p = studio::confine(workspace(), head.path);
    if (!studio::inside_workspace(workspace(), p)) {
      fmt::print(stderr, "confine let '{}' out: {}\n", head.path, p.string());
      std::abort();
    }
  });
  refused_only_as_http([&] { (void)studio::parse_log_query(head.path, body.substr(0, 16)); });
  refused_only_as_http([&] {
    const std::size_t split = std::min<std::size_t>(12, body.size());
    (void)studio::parse_frames_query(head.path, body.substr(0, split), body.substr(split, 8));
  });
  refused_only_as_http([&] { studio::check_text_body(body); });
  refused_only_as_http([&] {
    const bipedsim::Json j = studio::parse_json_body(body);
    refused_only_as_http([&] { (void)studio::parse_run_request(j); });
    for (const char* rig : {"servo", "ground", "friction"})
      refused_only_as_http([&] { (void)studio::parse_tune_request(rig, j); });
  });
  return 0;
}
