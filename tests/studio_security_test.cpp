// The studio's refusals (docs/studio.md, "Security"), its behaviour under concurrent clients,
// and `bipedsim studio` stopped by SIGINT with a run in flight; the request checks alone.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "studio/request_checks.hpp"
#include "studio_fixture.hpp"

namespace bipedsim::studio_test {
namespace {

class StudioSecurityTest : public StudioTest {
  std::string program() const override { return "studio_security_test"; }
};

int status_of(const httplib::Result& r) { return r ? r->status : -1; }

// Percent-encoding of a query value (RFC 3986: all but the unreserved characters).
std::string query_encoded(const std::string& text) {
  std::string out;
  for (const unsigned char ch : text)
    out += std::isalnum(ch) || ch == '-' || ch == '_' || ch == '.' || ch == '~'
               ? std::string(1, static_cast<char>(ch))
               : fmt::format("%{:02X}", ch);
  return out;
}

TEST_F(StudioSecurityTest, TheTokenIsNeeded) {
  httplib::Client bare("127.0.0.1", server_->port());
  const auto none = bare.Get("/api/health");
  EXPECT_EQ(status_of(none), 403);
  EXPECT_NE(body(none)["error"].get<std::string>().find("no token"), std::string::npos);
  EXPECT_EQ(status_of(bare.Get("/api/health", {{"X-Studio-Token", std::string(32, '0')}})), 403);
  EXPECT_EQ(status_of(bare.Get("/api/health", {{"Cookie", "studio_token=abc"}})), 403);
  EXPECT_EQ(status_of(bare.Get("/")), 403);  // the page too, without ?token=
  EXPECT_EQ(status_of(bare.Get("/?token=wrong")), 403);
  EXPECT_EQ(status_of(bare.Post("/api/runs", "{}", "application/json")), 403);
}

TEST_F(StudioSecurityTest, AForeignHostOrOriginIsRefused) {
  auto c = client();
  const std::string port = std::to_string(server_->port());
  EXPECT_EQ(status_of(c.Get("/api/health", {{"Host", "evil.example:" + port}})), 403);
  EXPECT_EQ(status_of(c.Get("/api/health", {{"Host", "127.0.0.1:1"}})), 403);
  EXPECT_EQ(status_of(c.Get("/api/health", {{"Host", "localhost:" + port}})), 200);
  const char* tune = R"({"duration": 0.5})";
  EXPECT_EQ(status_of(c.Post("/api/tune/servo", {{"Origin", "http://evil.example"}}, tune,
                             "application/json")), 403);
  EXPECT_EQ(status_of(c.Post("/api/tune/servo", {{"Origin", "http://127.0.0.1:" + port}}, tune,
                             "application/json")), 200);
  EXPECT_EQ(status_of(c.Delete("/api/runs/0123", {{"Origin", "null"}})), 403);
}

TEST_F(StudioSecurityTest, PathsStayInsideTheWorkspace) {
  const fs::path outside = cli_test::temp_dir("studio_security_test", "outside");
  std::ofstream(outside / "secret.yaml") << "name: secret\n";
  fs::create_directory_symlink(outside, workspace_ / "link_out");
  fs::create_directory_symlink(workspace_ / "models", workspace_ / "link_in");
  auto c = client();
  for (const std::string& path : std::vector<std::string>{"..", "models/../..", "../" + outside.filename().string(),
                                 outside.string(), "/etc", "link_out", "link_out/secret.yaml"}) {
    const auto r = c.Get(("/api/files?path=" + query_encoded(path)).c_str());
    EXPECT_EQ(status_of(r), 403) << path;
  }
  EXPECT_EQ(status_of(c.Get("/api/model?path=link_out/secret.yaml")), 403);
  EXPECT_EQ(status_of(c.Put("/api/files?path=link_out/new.yaml", "name: x\n", "text/plain")), 403);
  EXPECT_FALSE(fs::exists(outside / "new.yaml"));
  EXPECT_EQ(status_of(c.Post("/api/runs", R"({"scenario": "../x.yaml"})", "application/json")), 403);
  EXPECT_EQ(status_of(c.Get("/api/files?path=link_in")), 200);  // a link that stays inside
  const auto listing = c.Get("/api/files");
  const Json entries = body(listing)["entries"];  // a copy: the parsed body is a temporary
  for (const auto& e : entries) EXPECT_NE(e["name"], "link_out");
}

// A scenario's model and trajectory are confined before any is opened: files outside whose text
// would make a distinctive error are refused with 403, and their text is not quoted.
TEST_F(StudioSecurityTest, AScenarioNamingFilesOutsideIsRefusedBeforeTheyAreRead) {
  const fs::path outside = cli_test::temp_dir("studio_security_test", "outside_files");
  std::ofstream(outside / "model.yaml") << "name: secret\nbodies: SECRET_BODIES_7f3a\n";
  std::ofstream(outside / "walk.csv") << "time_s,SECRET_TRAJ_9c1d\n0,0\n";
  fs::create_symlink(outside / "model.yaml", workspace_ / "models" / "link.yaml");
  const std::string model_out = (outside / "model.yaml").string();
  const std::string walk_out = (outside / "walk.csv").string();
  const std::string up = "../" + outside.filename().string();  // from the workspace's root
  const std::string inside = "model: models/triple_pendulum.yaml\nduration_s: 0.1\n";
  std::ofstream(workspace_ / "scenarios" / "uses_outside.yaml")
      << "model: ../" << up << "/model.yaml\nduration_s: 1\n";
  const std::vector<Json> requests = {
      {{"scenario_text", "model: " + model_out + "\nduration_s: 1\n"}},
      {{"scenario_text", "model: " + up + "/model.yaml\nduration_s: 1\n"}},
      {{"scenario_text", "model: models/link.yaml\nduration_s: 1\n"}},
      {{"scenario_text", inside}, {"set", {{"model", model_out}}}},
      {{"scenario_text", inside + "trajectory: {file: " + walk_out + "}\n"}},
      {{"scenario_text", inside}, {"set", {{"trajectory.file", up + "/walk.csv"}}}},
      {{"scenario", "scenarios/uses_outside.yaml"}},
  };
  auto c = client();
  for (const Json& request : requests) {
    const auto r = c.Post("/api/runs", json_text(request), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403) << request.dump() << " -> " << r->body;
    EXPECT_EQ(r->body.find("SECRET"), std::string::npos) << r->body;
  }
  const auto saved = c.Put("/api/files?path=scenarios/saved.yaml",
                           "model: " + model_out + "\nduration_s: 1\n", "text/plain");
  ASSERT_TRUE(saved);
  EXPECT_EQ(saved->status, 403);
  EXPECT_EQ(saved->body.find("SECRET"), std::string::npos) << saved->body;
  EXPECT_FALSE(fs::exists(workspace_ / "scenarios" / "saved.yaml"));
  const auto fine = c.Post("/api/runs", json_text(Json{{"scenario_text", inside}}), "application/json");
  ASSERT_TRUE(fine);
  EXPECT_EQ(fine->status, 202) << fine->body;
}

// A refusal quoting bytes of the request that are no UTF-8 (a path, a column, an endpoint) is
// still a JSON answer with its 4xx status, the bytes written as U+FFFD.
TEST_F(StudioSecurityTest, ARefusalQuotingBytesThatAreNoUtf8IsStillAnAnswer) {
  auto c = client();
  for (const char* target : {"/api/files?path=%FF%FE", "/api/model?path=a%C3", "/api/nothing%FF",
                             "/api/runs/0123456789abcdef/frames?fps=%FF"}) {
    const auto r = c.Get(target);
    ASSERT_TRUE(r) << target;
    EXPECT_GE(r->status, 400) << target;
    EXPECT_LT(r->status, 500) << target << ": " << r->body;
    const Json j = Json::parse(r->body);
    EXPECT_NE(j["error"].get<std::string>().find("\xEF\xBF\xBD"), std::string::npos) << target;
  }
}

TEST_F(StudioSecurityTest, BigBodiesAndBadJsonAreRefused) {
  auto c = client();
  const std::string big(studio::kMaxBodyBytes + 1, ' ');
  EXPECT_EQ(status_of(c.Post("/api/tune/servo", big, "application/json")), 413);
  EXPECT_EQ(status_of(c.Put("/api/files?path=models/big.yaml", big, "text/plain")), 413);
  const auto bad = c.Post("/api/tune/servo", "{\"kp\": ", "application/json");
  EXPECT_EQ(status_of(bad), 400);
  EXPECT_NE(body(bad)["error"].get<std::string>().find("no JSON"), std::string::npos);
  EXPECT_EQ(status_of(c.Post("/api/tune/servo", "[1, 2]", "application/json")), 400);
  EXPECT_EQ(status_of(c.Post("/api/tune/servo", R"({"kp": 1e500})", "application/json")), 400);
  EXPECT_EQ(status_of(c.Post("/api/runs", R"({"scenario": 3})", "application/json")), 400);
  EXPECT_EQ(status_of(c.Post("/api/runs", R"({"scenario": "scenarios/paper_walk.yaml",
      "set": {"limits.max_steps": 1e12}})", "application/json")), 403);
  EXPECT_EQ(status_of(c.Get("/api/nothing")), 404);
  EXPECT_EQ(body(c.Get("/api/nothing"))["error"], "no such endpoint: GET /api/nothing");
}

TEST_F(StudioSecurityTest, UnknownRunsAre404AndAFullQueueIs429) {
  auto c = client();
  EXPECT_EQ(status_of(c.Get("/api/runs/00ff")), 404);
  EXPECT_EQ(status_of(c.Get("/api/runs/00ff/summary")), 404);
  EXPECT_EQ(status_of(c.Delete("/api/runs/00ff")), 404);
  std::vector<std::string> ids;
  int refused = 0;
  const std::size_t tries = studio::kRunningAtOnce + studio::kMaxQueued + 3;
  for (std::size_t i = 0; i < tries; ++i) {
    const auto r = c.Post("/api/runs", kSlowRun, "application/json");  // still running when cancelled
    if (status_of(r) == 202) ids.push_back(body(r)["id"]);
    else if (status_of(r) == 429) ++refused;
  }
  // Two run, sixteen wait; the rest are refused.
  EXPECT_EQ(refused, 3);
  EXPECT_EQ(ids.size(), studio::kRunningAtOnce + studio::kMaxQueued);
  const auto queued = c.Get(("/api/runs/" + ids.back()).c_str());
  EXPECT_EQ(body(queued)["state"], "queued");
  EXPECT_EQ(status_of(c.Get(("/api/runs/" + ids.back() + "/summary").c_str())), 409);
  for (const auto& id : ids) EXPECT_EQ(status_of(c.Delete(("/api/runs/" + id).c_str())), 200);
  for (const auto& id : ids) EXPECT_EQ(wait_for_run(id)["state"], "failed");
  EXPECT_EQ(status_of(c.Get("/api/health")), 200);
}

// Each answer is checked against its own request: a tune's gains, a listing's folder.
TEST_F(StudioSecurityTest, EightClientsOfFiftyRequestsEachGetTheirOwnAnswers) {
  constexpr int kClients = 8, kRequests = 50;
  std::atomic<int> wrong{0};
  std::vector<std::vector<double>> tune_ms(kClients);
  std::vector<std::thread> threads;
  for (int t = 0; t < kClients; ++t)
    threads.emplace_back([&, t] {
      auto c = client();
      for (int i = 0; i < kRequests; ++i) {
        const double kp = 1000.0 + 10.0 * t + 0.01 * i;
        switch (i % 3) {
          case 0: {
            const auto start = std::chrono::steady_clock::now();
            const auto r = c.Post("/api/tune/servo", fmt::format(R"({{"kp": {}, "duration": 2}})", kp),
                                  "application/json");
            tune_ms[t].push_back(std::chrono::duration<double, std::milli>(
                                     std::chrono::steady_clock::now() - start).count());
            if (status_of(r) != 200 || body(r)["gains"]["kp"] != kp) ++wrong;
            break;
          }
          case 1: {
            const auto r = c.Get("/api/health");
            if (status_of(r) != 200 || !body(r)["ok"].get<bool>()) ++wrong;
            break;
          }
          default: {
            const std::string folder = (i + t) % 2 ? "models" : "scenarios";
            const auto r = c.Get(("/api/files?path=" + folder).c_str());
            if (status_of(r) != 200 || body(r)["path"] != folder) ++wrong;
          }
        }
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong.load(), 0);
  std::vector<double> all;
  for (const auto& v : tune_ms) all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  ASSERT_FALSE(all.empty());
  std::printf("tune servo (2 s rig), %d clients: %zu requests, p50 %.1f ms, p95 %.1f ms\n", kClients,
              all.size(), all[all.size() / 2], all[all.size() * 95 / 100]);
  EXPECT_EQ(status_of(client().Get("/api/health")), 200);
}

TEST(StudioChecks, PathsAreConfinedComponentByComponent) {
  const fs::path ws = cli_test::temp_dir("studio_security_test", "checks_ws");
  const fs::path sibling = ws.parent_path() / (ws.filename().string() + "2");
  fs::create_directories(sibling);
  EXPECT_EQ(studio::confine(ws, ""), ws);
  EXPECT_EQ(studio::confine(ws, "a/b.yaml"), ws / "a/b.yaml");
  EXPECT_FALSE(studio::inside_workspace(ws, sibling));
  EXPECT_THROW(studio::confine(ws, "../" + sibling.filename().string()), studio::Refusal);
  EXPECT_TRUE(studio::host_allowed("[::1]:8080", 8080));
  EXPECT_FALSE(studio::host_allowed("127.0.0.1.evil:8080", 8080));
  EXPECT_FALSE(studio::host_allowed("127.0.0.1:80800", 8080));
  EXPECT_TRUE(studio::origin_allowed("http://localhost:8080", 8080));
  EXPECT_FALSE(studio::origin_allowed("https://localhost:8080", 8080));
  EXPECT_EQ(studio::cookie_value("a=1; studio_token=xyz ;b=2", "studio_token"), "xyz");
  EXPECT_EQ(studio::new_token().size(), 32u);
  EXPECT_NE(studio::new_token(), studio::new_token());
}

// The files as load_scenario would resolve them, with the overrides, none of them opened.
TEST(StudioChecks, ScenarioFilesAreResolvedWithoutOpeningThem) {
  const ScenarioFiles files = scenario_files("model: ../m.yaml\ntrajectory: {file: w.csv}\n",
                                             "/no/such/s.yaml", {{"trajectory.file", "/x/t.csv"}});
  EXPECT_EQ(files.model, fs::path("/no/m.yaml"));
  EXPECT_EQ(files.trajectory, fs::path("/x/t.csv"));
  EXPECT_TRUE(scenario_files("duration_s: 1\nmodel: {a: 1}\n", "s.yaml").model.empty());
  EXPECT_THROW(scenario_files("x", "s.yaml", {{"no_such_key", "1"}}), InputError);
}

// The port and token of the one line `bipedsim studio` prints,
// "studio: http://127.0.0.1:PORT/?token=TOKEN\n" (32 hex digits); none when it is not that line.
std::optional<std::pair<int, std::string>> printed_url(const std::string& out) {
  const std::string head = "studio: http://127.0.0.1:", middle = "/?token=";
  if (!out.starts_with(head)) return std::nullopt;
  const std::size_t port_end = out.find(middle, head.size());
  if (port_end == std::string::npos || port_end == head.size() || port_end - head.size() > 5)
    return std::nullopt;
  const std::string port = out.substr(head.size(), port_end - head.size());
  const std::string token = out.substr(port_end + middle.size());
  const bool digits = std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; });
  const bool hex = token.size() == 33 && token.back() == '\n' &&
                   std::all_of(token.begin(), token.end() - 1, [](char c) {
                     return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
                   });
  if (!digits || !hex) return std::nullopt;
  return std::make_pair(std::stoi(port), token.substr(0, 32));
}

TEST(StudioCommand, SigintWithARunInFlightExitsZeroAndLeavesNoPartialFiles) {
  const fs::path ws = cli_test::temp_dir("studio_security_test", "sigint_ws");
  for (const char* folder : {"models", "scenarios"})
    fs::copy(fs::path(BIPEDSIM_SOURCE_DIR) / "examples" / folder, ws / folder, fs::copy_options::recursive);
  const auto started = cli_test::start("studio_security_test", "sigint",
                                       "studio --no-open --workspace '" + ws.string() + "'");
  std::string out;
  std::optional<std::pair<int, std::string>> url;
  for (int i = 0; i < 500 && !(url = printed_url(out)); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    out = cli_test::slurp(started.dir / "stdout");
  }
  ASSERT_TRUE(url) << out;
  httplib::Client c("127.0.0.1", url->first);
  c.set_default_headers({{"X-Studio-Token", url->second}});
  const auto posted = c.Post("/api/runs", R"({"scenario": "scenarios/paper_walk.yaml"})", "application/json");
  ASSERT_EQ(status_of(posted), 202);
  const std::string id = Json::parse(posted->body)["id"];
  for (int i = 0; i < 500 && Json::parse(c.Get(("/api/runs/" + id).c_str())->body)["state"] != "running"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(started.pid, SIGINT);
  const auto ended = cli_test::wait(started, 60);
  EXPECT_EQ(ended.exit_code, 0) << ended.err;
  EXPECT_NE(ended.err.find("stopped (SIGINT)"), std::string::npos) << ended.err;
  const fs::path folder = ws / "results" / "studio" / id;
  ASSERT_TRUE(fs::exists(folder / "summary.json"));
  EXPECT_TRUE(read_run_summary(folder / "summary.json")["interrupted"].get<bool>());
  for (const auto& e : fs::recursive_directory_iterator(ws / "results"))
    EXPECT_NE(e.path().extension(), ".partial") << e.path();
}

}  // namespace
}  // namespace bipedsim::studio_test
