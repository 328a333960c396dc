#include "studio/request_checks.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <random>

#include <fmt/format.h>

namespace bipedsim::studio {
namespace fs = std::filesystem;
namespace {

bool same_text_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

constexpr std::array<std::string_view, 3> kLoopbackNames = {"127.0.0.1", "localhost", "[::1]"};

// "name:port" with a loopback name and this port (or no port when it is 80).
bool loopback_authority(std::string_view authority, int port) {
  const std::string with_port = fmt::format(":{}", port);
  for (const std::string_view name : kLoopbackNames) {
    if (authority.size() < name.size() || !same_text_ignoring_case(authority.substr(0, name.size()), name))
      continue;
    const std::string_view rest = authority.substr(name.size());
    if (rest == with_port || (rest.empty() && port == 80)) return true;
  }
  return false;
}

}  // namespace

std::optional<std::string> header_value(const Headers& headers, std::string_view name) {
  for (const auto& [key, value] : headers)
    if (same_text_ignoring_case(key, name)) return value;
  return std::nullopt;
}

std::optional<std::string> cookie_value(std::string_view cookie_header, std::string_view name) {
  while (!cookie_header.empty()) {
    const std::size_t end = std::min(cookie_header.find(';'), cookie_header.size());
    const std::string_view pair = trimmed(cookie_header.substr(0, end));
    const std::size_t eq = pair.find('=');
    if (eq != std::string_view::npos && trimmed(pair.substr(0, eq)) == name)
      return std::string(trimmed(pair.substr(eq + 1)));
    cookie_header.remove_prefix(std::min(end + 1, cookie_header.size()));
  }
  return std::nullopt;
}

std::string new_token() {
  std::random_device device;
  std::string token;
  for (int i = 0; i < 4; ++i) token += fmt::format("{:08x}", static_cast<std::uint32_t>(device()));
  return token;
}

bool same_secret(std::string_view a, std::string_view b) {
  unsigned difference = a.size() == b.size() ? 0u : 1u;
  for (std::size_t i = 0; i < a.size(); ++i)
    difference |= static_cast<unsigned char>(a[i]) ^
                  static_cast<unsigned char>(i < b.size() ? b[i] : 0);
  return difference == 0;
}

bool host_allowed(std::string_view host, int port) { return loopback_authority(trimmed(host), port); }

bool origin_allowed(std::string_view origin, int port) {
  constexpr std::string_view scheme = "http://";
  origin = trimmed(origin);
  return origin.size() > scheme.size() && same_text_ignoring_case(origin.substr(0, scheme.size()), scheme) &&
         loopback_authority(origin.substr(scheme.size()), port);
}

bool changes_state(std::string_view method) {
  return method == "POST" || method == "PUT" || method == "DELETE" || method == "PATCH";
}

void check_head(const RequestHead& head, const Expectations& expected,
                const std::optional<std::string>& index_token) {
  const auto host = header_value(head.headers, "Host");
  if (!host || !host_allowed(*host, expected.port))
    throw Refusal(403, fmt::format("the Host header must be 127.0.0.1:{0}, localhost:{0} or "
                                   "[::1]:{0}", expected.port));
  std::optional<std::string> token = header_value(head.headers, kTokenHeader);
  if (!token) {
    if (const auto cookies = header_value(head.headers, "Cookie"))
      token = cookie_value(*cookies, kTokenCookie);
  }
  if (!token && index_token) token = index_token;
  if (!token) throw Refusal(403, "no token: send the X-Studio-Token header (the token the studio printed)");
  if (!same_secret(*token, expected.token)) throw Refusal(403, "wrong token");
  if (changes_state(head.method)) {
    const auto origin = header_value(head.headers, "Origin");
    if (origin && !origin_allowed(*origin, expected.port))
      throw Refusal(403, fmt::format("a {} from the origin '{}' is refused: only the studio's own "
                                     "page may change things", head.method, *origin));
  }
}

fs::path confine(const fs::path& workspace, const std::string& relative) {
  const fs::path asked(relative);
  if (asked.is_absolute() || asked.has_root_name() || asked.has_root_directory())
    throw Refusal(403, fmt::format("'{}' is an absolute path; paths are relative to the workspace",
                                   relative));
  for (const fs::path& part : asked)
    if (part == "..")
      throw Refusal(403, fmt::format("'{}' has a '..': paths stay inside the workspace", relative));
  if (relative.find('\0') != std::string::npos)
    throw Refusal(403, "a path with a NUL character");
  if (!inside_workspace(workspace, workspace / asked))
    throw Refusal(403, fmt::format("'{}' leads outside the workspace (through a symlink)", relative));
  return fs::weakly_canonical(workspace / asked);
}

bool inside_workspace(const fs::path& workspace, const fs::path& path) {
  std::error_code error;
  const fs::path resolved = fs::weakly_canonical(path, error);
  if (error) return false;
  auto r = resolved.begin();
  for (auto w = workspace.begin(); w != workspace.end(); ++w, ++r)
    if (r == resolved.end() || *w != *r) return false;
  return true;
}

std::string workspace_relative(const fs::path& workspace, const fs::path& path) {
  const std::string text = path.lexically_relative(workspace).generic_string();
  return text.empty() ? "." : text;
}

Json parse_json_body(std::string_view body) {
  if (body.size() > kMaxBodyBytes)
    throw Refusal(413, fmt::format("the body is {} bytes; at most {} are read", body.size(),
                                   kMaxBodyBytes));
  Json parsed;
  try {
    parsed = Json::parse(body.begin(), body.end());
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number like 1e500
    throw Refusal(400, fmt::format("the body is no JSON: {}", e.what()));
  }
  if (!parsed.is_object()) throw Refusal(400, "the body must be a JSON object");
  return parsed;
}

LogQuery parse_log_query(const std::optional<std::string>& columns,
                         const std::optional<std::string>& max_points) {
  LogQuery q;
  if (!columns || columns->empty())
    throw Refusal(400, "columns: expected the log's column names, comma-separated (columns=time_s,a)");
  std::string_view rest = *columns;
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view name = trimmed(rest.substr(0, comma));
    if (name.empty()) throw Refusal(400, fmt::format("columns: an empty name in '{}'", *columns));
    q.columns.emplace_back(name);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (max_points) {
    int value = 0;
    const char* end = max_points->data() + max_points->size();
    const auto [stop, error] = std::from_chars(max_points->data(), end, value);
    if (error != std::errc() || stop != end || value < 4 || value > kMaxLogPoints)
      throw Refusal(400, fmt::format("max_points is '{}'; expected an integer from 4 to {}",
                                     *max_points, kMaxLogPoints));
    q.max_points = value;
  }
  return q;
}

RunRequest parse_run_request(const Json& body) {
  RunRequest r;
  for (auto it = body.begin(); it != body.end(); ++it) {
    const std::string& key = it.key();
    const Json& value = it.value();
    if (key == "scenario" || key == "scenario_text" || key == "folder") {
      if (!value.is_string()) throw Refusal(400, fmt::format("{}: expected a string", key));
      (key == "scenario" ? r.scenario_path : key == "folder" ? r.folder : r.scenario_text) =
          value.get<std::string>();
    } else if (key == "set") {
      if (!value.is_object()) throw Refusal(400, "set: expected an object {key: value}");
      for (auto s = value.begin(); s != value.end(); ++s) {
        if (s.value().is_structured())
          throw Refusal(400, fmt::format("set.{}: expected a number, string, boolean or null", s.key()));
        r.sets.emplace_back(s.key(), s.value().is_string() ? s.value().get<std::string>()
                                                           : s.value().dump());
      }
    } else {
      throw Refusal(400, fmt::format("unknown field '{}'; expected scenario, scenario_text or "
                                     "folder, and set", key));
    }
  }
  if (r.scenario_path.has_value() + r.scenario_text.has_value() + r.folder.has_value() != 1)
    throw Refusal(400, "expected exactly one of scenario (a path in the workspace), scenario_text "
                       "and folder (a run folder in the workspace)");
  if (r.folder && !r.sets.empty())
    throw Refusal(400, "set: a run folder opens as it was run, without overrides");
  return r;
}

void check_text_body(std::string_view body) {
  if (body.size() > kMaxBodyBytes)
    throw Refusal(413, fmt::format("the body is {} bytes; at most {} are read", body.size(),
                                   kMaxBodyBytes));
  if (body.find('\0') != std::string_view::npos) throw Refusal(400, "the file's text has a NUL byte");
}

}  // namespace bipedsim::studio
