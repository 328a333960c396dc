#pragma once
// The studio's checks of a request, without sockets (docs/studio.md, "Security"): the token, the
// Host and Origin headers, paths confined to the workspace, the body's size and JSON. Each
// refusal is a Refusal carrying its HTTP status and the message the client gets as
// {"error": MESSAGE}. Pure functions of their arguments, so they are unit tested and fuzzed
// (tests/fuzz/fuzz_studio_request.cpp) apart from the server.
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/json.hpp"

namespace bipedsim::studio {

inline constexpr std::size_t kMaxBodyBytes = 1 << 20;  ///< 1 MiB: larger bodies get 413
inline constexpr const char* kTokenHeader = "X-Studio-Token";
inline constexpr const char* kTokenCookie = "studio_token";

/// A request refused: HTTP status (4xx) and the message of {"error": ...}.
class Refusal : public std::runtime_error {
 public:
  Refusal(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

/// Header names as sent; looked up case-insensitively (RFC 9110).
using Headers = std::multimap<std::string, std::string>;

/// The first value of header `name` (any case), or nullopt.
std::optional<std::string> header_value(const Headers& headers, std::string_view name);

/// The value of cookie `name` in a Cookie header ("a=1; b=2"), or nullopt.
std::optional<std::string> cookie_value(std::string_view cookie_header, std::string_view name);

/// 32 lowercase hex characters from std::random_device.
std::string new_token();

/// Equal strings, compared in time independent of where they differ.
bool same_secret(std::string_view a, std::string_view b);

/// What a request must match: the token and the port the server listens on.
struct Expectations {
  std::string token;
  int port = 0;
};

/// The method, path and headers of a request (the body is checked by parse_json_body).
struct RequestHead {
  std::string method;  ///< "GET", "POST", ...
  std::string path;    ///< without the query
  Headers headers;
};

/// Host is 127.0.0.1, localhost or [::1], with ":port" (the port may be left out only when it is
/// 80). Why: a DNS-rebinding page reaches a loopback server under its own host name.
bool host_allowed(std::string_view host, int port);
/// An Origin header is the studio's own: http://127.0.0.1:PORT, http://localhost:PORT or
/// http://[::1]:PORT.
bool origin_allowed(std::string_view origin, int port);
/// Whether the method changes something (POST, PUT, DELETE, PATCH): its Origin, when sent, must
/// be the studio's.
bool changes_state(std::string_view method);

/// Throws Refusal(403) unless the request's Host is allowed, its token (X-Studio-Token, else the
/// studio_token cookie) is the server's, and a state-changing request's Origin, when present, is
/// the studio's. `index_token`: the ?token= of a request for "/" (the page's first load), which
/// counts as its token.
void check_head(const RequestHead& head, const Expectations& expected,
                const std::optional<std::string>& index_token = std::nullopt);

/// `relative` (a client's path, '/'-separated, relative to the workspace; "" or "." is the
/// workspace itself) resolved inside `workspace` (canonical, existing). Throws Refusal(403) for an
/// absolute path, a ".." component, or a path whose existing part resolves (through symlinks)
/// outside the workspace; components compared whole ("/ws2" is not inside "/ws").
std::filesystem::path confine(const std::filesystem::path& workspace, const std::string& relative);
/// Whether `path`, resolved through its symlinks (std::filesystem::weakly_canonical), lies in
/// `workspace` (canonical), compared component by component.
bool inside_workspace(const std::filesystem::path& workspace, const std::filesystem::path& path);
/// `path` (canonical) as the workspace-relative '/'-separated text the API speaks.
std::string workspace_relative(const std::filesystem::path& workspace,
                               const std::filesystem::path& path);

/// The body as a JSON object. Refusal(413) over kMaxBodyBytes, Refusal(400) unless it is JSON
/// and an object (the message says where the parser stopped).
Json parse_json_body(std::string_view body);

/// The query of GET /api/runs/ID/log: columns (comma-separated, at least one) and max_points.
struct LogQuery {
  std::vector<std::string> columns;
  int max_points = 2000;  ///< at most 4 samples a bucket are kept: buckets = max_points / 4
};
inline constexpr int kMaxLogPoints = 1000000;
/// Refusal(400) for an empty column list or max_points not an integer in [4, kMaxLogPoints].
LogQuery parse_log_query(const std::optional<std::string>& columns,
                         const std::optional<std::string>& max_points);

/// POST /api/runs: the scenario (a workspace path) or its text, and the --set overrides; or a
/// run folder (`bipedsim run`'s: log.csv, summary.json, model.yaml) to open as a finished run.
struct RunRequest {
  std::optional<std::string> scenario_path;
  std::optional<std::string> scenario_text;
  std::optional<std::string> folder;
  std::vector<std::pair<std::string, std::string>> sets;  ///< key, YAML value text
};
/// Refusal(400) unless exactly one of "scenario", "scenario_text" and "folder" (strings) is
/// given, "set" (optional, not with a folder) is an object of scalars, and nothing else is.
RunRequest parse_run_request(const Json& body);

/// PUT /api/files: the body is the file's text. Refusal(400) when it is not UTF-8 text (a NUL).
void check_text_body(std::string_view body);

}  // namespace bipedsim::studio
