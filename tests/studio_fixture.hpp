#pragma once
// A studio server started in-process on a free port, over a workspace holding a copy of the
// examples (models/, scenarios/), for the tests of the studio's API; an httplib::Client that
// sends the token.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "cli_run.hpp"
#include "io/json.hpp"
#include "studio/server.hpp"  // and httplib.h

namespace bipedsim::studio_test {

namespace fs = std::filesystem;

/// Keys naming wall-clock figures (they differ between any two runs), removed everywhere.
inline void drop_wall_time(Json& j) {
  if (j.is_object()) {
    for (const char* key : {"wall_time_s", "realtime_factor"}) j.erase(key);
    for (auto& [key, value] : j.items()) drop_wall_time(value);
  } else if (j.is_array()) {
    for (auto& value : j) drop_wall_time(value);
  }
}

/// A workspace with examples/models and examples/scenarios copied in, and a server over it.
class StudioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    workspace_ = cli_test::temp_dir(program(), info->name());
    for (const char* folder : {"models", "scenarios"})
      fs::copy(fs::path(BIPEDSIM_SOURCE_DIR) / "examples" / folder, workspace_ / folder,
               fs::copy_options::recursive);
    studio::StudioOptions options;
    options.workspace = workspace_;
    options.version = "test";
    configure(options);
    server_ = std::make_unique<studio::StudioServer>(options);
    serving_ = std::thread([this] { server_->serve(); });
    for (int i = 0; i < 200 && !client().Get("/api/health"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  void TearDown() override {
    server_->stop();
    serving_.join();
  }
  virtual std::string program() const { return "studio_test"; }
  /// Options beyond the workspace and version, for a test's own server.
  virtual void configure(studio::StudioOptions&) const {}

  /// A client sending the token (a new one a call: a client a thread).
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_default_headers({{"X-Studio-Token", server_->token()}});
    c.set_read_timeout(60, 0);
    return c;
  }
  static Json body(const httplib::Result& r) { return Json::parse(r->body); }
  static std::string json_text(const Json& j) { return j.dump(); }

  /// Polls GET /api/runs/ID until the run is done or failed (at most timeout_s).
  Json wait_for_run(const std::string& id, double timeout_s = 60) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    auto c = client();
    while (std::chrono::steady_clock::now() < deadline) {
      const auto r = c.Get(("/api/runs/" + id).c_str());
      if (!r || r->status != 200) return Json{{"state", "no answer"}};
      const Json s = Json::parse(r->body);
      if (s["state"] == "done" || s["state"] == "failed") return s;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return Json{{"state", "timed out"}};
  }

  /// The paper's walk with a fine fixed step: several seconds of wall time, for runs watched or
  /// cancelled while they run.
  static constexpr const char* kSlowRun =
      R"({"scenario": "scenarios/paper_walk.yaml", "set": {"integrator": "{type: rk4, dt_s: 5.0e-6}"}})";

  fs::path workspace_;
  std::unique_ptr<studio::StudioServer> server_;
  std::thread serving_;
};

}  // namespace bipedsim::studio_test
