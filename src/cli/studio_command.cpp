#include "cli/studio_command.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "cli/examples_folder.hpp"
#include "cli/interrupt.hpp"
#include "core/input_error.hpp"
#include "io/external_tool.hpp"
#include "studio/request_checks.hpp"
#include "studio/server.hpp"

#ifndef BIPEDSIM_VERSION
#define BIPEDSIM_VERSION "0.1.0"
#endif

namespace bipedsim {
namespace {

namespace fs = std::filesystem;

struct StudioArgs {
  std::string scenario;
  std::string workspace = ".";
  int port = 0;
  std::string host = "127.0.0.1";
  bool no_open = false;
  double client_timeout_s = studio::kDefaultClientTimeout_s;
};

// SCENARIO as the workspace-relative path the page opens; InputError when it lies outside.
std::string initial_path(const StudioArgs& a, const fs::path& workspace) {
  if (a.scenario.empty()) return "";
  const fs::path resolved = fs::weakly_canonical(a.scenario);
  if (!studio::inside_workspace(workspace, resolved))
    throw InputError(SourceLocation{"SCENARIO", 0, 0},
                     fmt::format("'{}' is outside the workspace {}", a.scenario, workspace.string()));
  return studio::workspace_relative(workspace, resolved);
}

// The browser, when there is one: xdg-open in the background (it may wait for the browser).
void open_browser(const std::string& url) {
  const auto xdg_open = find_on_path("xdg-open");
  if (!xdg_open) return;
  const std::string command = shell_quote(xdg_open->string()) + " " + shell_quote(url) +
                              " >/dev/null 2>&1 &";
  if (std::system(command.c_str()) != 0)
    fmt::print(stderr, "studio: xdg-open did not start; open the address above\n");
}

int cmd_studio(const StudioArgs& a) {
  if (!studio::loopback_host(a.host))
    fmt::print(stderr, "warning: --host {} lets other machines reach the studio; anyone who "
                       "learns the token can read and write the workspace\n", a.host);
  studio::StudioOptions options;
  options.workspace = a.workspace;
  options.host = a.host;
  options.port = a.port;
  options.version = BIPEDSIM_VERSION;
  options.client_timeout_s = a.client_timeout_s;
  options.page_folder = studio_page_folder();
  std::error_code error;
  options.initial_path = initial_path(a, fs::canonical(a.workspace, error));
  studio::StudioServer server(options);
  const InterruptFlag interrupt;  // Ctrl-C: cancel the runs, let them write their files, stop
  std::atomic<bool> ended{false};
  std::thread serving([&] {
    if (!server.serve()) fmt::print(stderr, "studio: the server stopped listening\n");
    ended.store(true);
  });
  fmt::print("studio: {}\n", server.url());
  std::fflush(stdout);
  if (!a.no_open) open_browser(server.url());
  while (!interrupt.flag()->load() && !ended.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server.stop();
  serving.join();
  if (interrupt.flag()->load()) fmt::print(stderr, "studio: stopped ({})\n", interrupt.signal_name());
  return 0;
}

}  // namespace

void register_studio_command(CLI::App& app, std::function<void(std::function<int()>)> set_action) {
  auto a = std::make_shared<StudioArgs>();
  auto* sub = app.add_subcommand("studio", kStudioCommandDescription);
  sub->footer(
      "Prints one line, studio: http://127.0.0.1:PORT/?token=TOKEN, and serves until Ctrl-C\n"
      "(runs in flight are cancelled, their files kept whole; exit 0). Every request needs the\n"
      "token. The workspace holds the files the studio may read and write. See docs/studio.md.");
  sub->add_option("scenario", a->scenario, "A scenario or run folder in the workspace to open")
      ->type_name("SCENARIO");
  sub->add_option("--workspace", a->workspace, "The folder the studio reads and writes")
      ->capture_default_str();
  sub->add_option("--port", a->port, "Port to listen on (0: a free one)")->capture_default_str();
  sub->add_option("--host", a->host, "Address to listen on (another than loopback: a warning)")
      ->capture_default_str();
  sub->add_flag("--no-open", a->no_open, "Do not open the browser (xdg-open)");
  sub->add_option("--client-timeout", a->client_timeout_s,
                  "Cancel a run nobody has asked about for this many seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->callback([a, set_action] { set_action([a] { return cmd_studio(*a); }); });
}

}  // namespace bipedsim
