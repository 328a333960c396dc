// The studio's JSON API (src/studio, docs/studio.md), endpoint by endpoint, against a server in
// this process: the tune and run answers are the command line's, bit for bit.
#include <algorithm>
#include <cmath>
#include <fstream>

#include "io/csv.hpp"
#include "studio_fixture.hpp"

namespace bipedsim::studio_test {
namespace {

TEST_F(StudioTest, HealthSaysOkAndTheVersion) {
  const auto r = client().Get("/api/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(body(r), (Json{{"ok", true}, {"version", "test"}}));
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json; charset=utf-8");
}

TEST_F(StudioTest, TheIndexPageSetsTheTokenCookieAndTheCookieIsATokenToo) {
  httplib::Client c("127.0.0.1", server_->port());
  const auto page = c.Get(("/?token=" + server_->token()).c_str());
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("/api/tune/servo"), std::string::npos);
  const std::string cookie = page->get_header_value("Set-Cookie");
  EXPECT_EQ(cookie, "studio_token=" + server_->token() + "; HttpOnly; SameSite=Strict; Path=/");
  const auto health = c.Get("/api/health", {{"Cookie", "other=1; studio_token=" + server_->token()}});
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

// The CLI's --json for the same gains, with the wall time left out of both.
Json cli_tune(const std::string& name, const std::string& args) {
  const auto out = cli_test::run("studio_test", name, args + " --json");
  EXPECT_EQ(out.exit_code, 0) << out.err;
  Json j = Json::parse(out.out);
  drop_wall_time(j);
  return j;
}

TEST_F(StudioTest, TuneServoIsWhatTheCommandPrintsPlusTheResponseAndBode) {
  const auto r = client().Post("/api/tune/servo", R"({"kp": 1500, "kd": 60, "ki": 900})",
                               "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  Json j = body(r);
  const Json response = j["response"];
  const Json bode = j["bode"];
  j.erase("response");
  j.erase("bode");
  drop_wall_time(j);
  EXPECT_EQ(j, cli_tune("servo", "tune servo --kp 1500 --kd 60 --ki 900"));
  EXPECT_TRUE(j["frequency_response"]["margins"].contains("phase_margin_deg"));

  // The samples: time ordered, fewer than the 20001 simulated, the peak kept.
  EXPECT_EQ(response["value_column"], "angle_rad");
  const auto time = response["time_s"].get<std::vector<double>>();
  const auto value = response["value"].get<std::vector<double>>();
  ASSERT_EQ(time.size(), value.size());
  EXPECT_GT(time.size(), 50u);
  EXPECT_LE(time.size(), 2000u);
  EXPECT_TRUE(std::is_sorted(time.begin(), time.end()));
  EXPECT_EQ(response["angle_rad"], response["value"]);
  EXPECT_EQ(*std::max_element(value.begin(), value.end()), j["peak"].get<double>());
  EXPECT_EQ(bode["omega_rad_s"].size(), 400u);
  EXPECT_EQ(bode["L_phase_deg"].size(), 400u);
}

TEST_F(StudioTest, TuneGroundAndFrictionAreWhatTheCommandsPrint) {
  auto c = client();
  const auto ground = c.Post("/api/tune/ground", R"({"kp": 2e5, "kd": 3000, "ki": 0, "mass": 30})",
                             "application/json");
  ASSERT_TRUE(ground);
  ASSERT_EQ(ground->status, 200) << ground->body;
  Json g = body(ground);
  EXPECT_EQ(g["response"]["value_column"], "height_m");
  g.erase("response");
  drop_wall_time(g);
  EXPECT_EQ(g, cli_tune("ground", "tune ground --kp 2e5 --kd 3000 --ki 0 --mass 30"));

  const auto friction = c.Post("/api/tune/friction", R"({"duration": 1.5, "max_slide": 0.02})",
                               "application/json");
  ASSERT_TRUE(friction);
  ASSERT_EQ(friction->status, 200) << friction->body;
  Json f = body(friction);
  EXPECT_EQ(f["response"]["value_column"], "slide_m");
  f.erase("response");
  drop_wall_time(f);
  EXPECT_EQ(f, cli_tune("friction", "tune friction --duration 1.5 --max-slide 0.02"));
}

TEST_F(StudioTest, TuneErrorsAreTheLibrarysMessagesWithFieldNames) {
  auto c = client();
  const auto negative = c.Post("/api/tune/servo", R"({"kp": -1})", "application/json");
  ASSERT_TRUE(negative);
  EXPECT_EQ(negative->status, 400);
  EXPECT_EQ(body(negative)["error"], "gains.kp: servo gain kp is -1; expected a finite number >= 0");
  const auto unknown = c.Post("/api/tune/servo", R"({"kq": 1})", "application/json");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 400);
  EXPECT_NE(body(unknown)["error"].get<std::string>().find("unknown field 'kq'"), std::string::npos);
  const auto wrong_type = c.Post("/api/tune/servo", R"({"kp": "big"})", "application/json");
  ASSERT_TRUE(wrong_type);
  EXPECT_EQ(wrong_type->status, 400);
  EXPECT_EQ(body(wrong_type)["error"], "kp: expected a number");
  const auto too_long = c.Post("/api/tune/servo", R"({"duration": 1e6})", "application/json");
  ASSERT_TRUE(too_long);
  EXPECT_EQ(too_long->status, 400);
  const auto rig = c.Post("/api/tune/knee", "{}", "application/json");
  ASSERT_TRUE(rig);
  EXPECT_EQ(rig->status, 404);
  EXPECT_EQ(body(rig)["error"], "no rig 'knee'; expected servo, ground or friction");
}

TEST_F(StudioTest, AutoTuneAnswersWithTheSearchReport) {
  const auto r = client().Post("/api/tune/servo",
                               R"({"auto": true, "max_evals": 20, "margin": 0, "duration": 5,
                                   "max_overshoot": 20})",
                               "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const Json j = body(r);
  ASSERT_TRUE(j.contains("auto"));
  EXPECT_LE(j["auto"]["evaluations"].get<int>(), 20 + 15);
  EXPECT_TRUE(j["auto"].contains("found"));
}

TEST_F(StudioTest, ARunsSummaryIsTheCommandsAndItsLogKeepsThePeaks) {
  auto c = client();
  const auto posted = c.Post("/api/runs",
                             R"({"scenario": "scenarios/triple_pendulum.yaml",
                                 "set": {"duration_s": 0.5}})",
                             "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 202) << posted->body;
  const std::string id = body(posted)["id"];
  EXPECT_EQ(id.size(), 16u);
  const Json state = wait_for_run(id);
  ASSERT_EQ(state["state"], "done") << state.dump();
  EXPECT_EQ(state["progress"], 1.0);

  const fs::path folder = workspace_ / "results" / "studio" / id;
  EXPECT_TRUE(fs::exists(folder / "log.csv"));
  const auto summary = c.Get(("/api/runs/" + id + "/summary").c_str());
  ASSERT_TRUE(summary);
  ASSERT_EQ(summary->status, 200);
  Json studio_summary = body(summary);
  drop_wall_time(studio_summary);

  const fs::path cli_out = cli_test::temp_dir("studio_test", "cli_run");
  const auto run = cli_test::run(
      "studio_test", "run", "run '" + (workspace_ / "scenarios/triple_pendulum.yaml").string() +
                                "' --set duration_s=0.5 --no-report --quiet --out '" +
                                (cli_out / "r").string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  Json cli_summary = read_run_summary(cli_out / "r" / "summary.json");
  drop_wall_time(cli_summary);
  EXPECT_EQ(studio_summary, cli_summary);

  // The log, reduced: time ordered, at most max_points rows, every column's extremes kept.
  const auto log = c.Get(("/api/runs/" + id + "/log?columns=time_s,hinge_1,hinge_3_rate&max_points=40").c_str());
  ASSERT_TRUE(log);
  ASSERT_EQ(log->status, 200) << log->body;
  const Json columns = body(log);
  const CsvTable full = read_csv_table(folder / "log.csv");
  const auto time = columns["time_s"].get<std::vector<double>>();
  EXPECT_LE(time.size(), 40u);
  EXPECT_TRUE(std::is_sorted(time.begin(), time.end()));
  for (const char* name : {"hinge_1", "hinge_3_rate"}) {
    const auto kept = columns[name].get<std::vector<double>>();
    const auto& all = full.column(name);
    EXPECT_EQ(kept.size(), time.size());
    EXPECT_EQ(*std::max_element(kept.begin(), kept.end()), *std::max_element(all.begin(), all.end()));
    EXPECT_EQ(*std::min_element(kept.begin(), kept.end()), *std::min_element(all.begin(), all.end()));
  }
  const auto missing = c.Get(("/api/runs/" + id + "/log?columns=time_s,nope").c_str());
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 400);

  // Its columns: the log's header, in order.
  const auto header = c.Get(("/api/runs/" + id + "/columns").c_str());
  ASSERT_TRUE(header);
  ASSERT_EQ(header->status, 200);
  EXPECT_EQ(body(header)["columns"].get<std::vector<std::string>>(), read_csv_header(folder / "log.csv"));
}

TEST_F(StudioTest, AScenarioTextRunsWithItsPathsFromTheWorkspace) {
  std::ifstream in(workspace_ / "scenarios/triple_pendulum.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "../models/triple_pendulum.yaml";
  text.replace(text.find(from), from.size(), "models/triple_pendulum.yaml");
  const auto posted = client().Post(
      "/api/runs", json_text(Json{{"scenario_text", text}, {"set", {{"duration_s", "0.2"}}}}),
      "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 202) << posted->body;
  EXPECT_EQ(wait_for_run(body(posted)["id"])["state"], "done");

  const auto bad = client().Post("/api/runs", json_text(Json{{"scenario_text", "name: x\n"}}),
                                 "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_FALSE(body(bad)["error"].get<std::string>().empty());
}

TEST_F(StudioTest, ACancelledRunKeepsWholeFilesAndSaysSo) {
  auto c = client();
  const auto posted = c.Post("/api/runs", R"({"scenario": "scenarios/paper_walk.yaml"})",
                             "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 202) << posted->body;
  const std::string id = body(posted)["id"];
  for (int i = 0; i < 500 && body(c.Get(("/api/runs/" + id).c_str()))["state"] == "queued"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto cancelled = c.Delete(("/api/runs/" + id).c_str());
  ASSERT_TRUE(cancelled);
  EXPECT_EQ(cancelled->status, 200);
  const Json state = wait_for_run(id);
  EXPECT_EQ(state["state"], "failed");
  EXPECT_NE(state["error"].get<std::string>().find("cancelled"), std::string::npos);
  ASSERT_TRUE(fs::exists(workspace_ / "results" / "studio" / id / "summary.json"));
  for (const auto& e : fs::recursive_directory_iterator(workspace_ / "results"))
    EXPECT_NE(e.path().extension(), ".partial") << e.path();
}

// While a run runs, its progress is its simulated time and its log the rows written so far:
// final rows, the same as the first rows of the log.csv it ends with.
TEST_F(StudioTest, ARunningRunShowsItsProgressAndTheRowsSoFar) {
  auto c = client();
  const auto posted = c.Post("/api/runs", kSlowRun, "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 202) << posted->body;
  const std::string id = body(posted)["id"];
  const std::string url = "/api/runs/" + id;
  const auto progress = [&] { return body(c.Get(url.c_str()))["progress"].get<double>(); };
  const std::string log_url = url + "/log?columns=time_s,hip_l,hip_l_torque_Nm&max_points=1000000";
  Json state;
  for (int i = 0; i < 1000; ++i) {
    state = body(c.Get(url.c_str()));
    if (state["state"] != "queued" && state["progress"].get<double>() > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(state["state"], "running") << state.dump();
  const double duration_s = 7.62;  // scenarios/paper_walk.yaml
  const double before = progress();
  const auto live = c.Get(log_url.c_str());
  const double after = progress();
  ASSERT_TRUE(live);
  ASSERT_EQ(live->status, 200) << live->body;
  const Json rows = body(live);
  const auto time = rows["time_s"].get<std::vector<double>>();
  ASSERT_FALSE(time.empty());
  EXPECT_GT(before, 0.0);
  EXPECT_LT(after, 1.0);
  EXPECT_LE(before * duration_s, time.back() + 1e-9);
  EXPECT_LE(time.back(), after * duration_s + 1e-9);

  ASSERT_EQ(c.Delete(url.c_str())->status, 200);
  EXPECT_EQ(wait_for_run(id)["state"], "failed");
  const CsvTable full = read_csv_table(workspace_ / "results" / "studio" / id / "log.csv");
  ASSERT_LE(time.size(), full.rows());
  for (const char* name : {"time_s", "hip_l", "hip_l_torque_Nm"}) {
    const auto seen = rows[name].get<std::vector<double>>();
    const auto& all = full.column(name);
    ASSERT_EQ(seen.size(), time.size());
    EXPECT_TRUE(std::equal(seen.begin(), seen.end(), all.begin())) << name;
  }
}

class StudioClientTimeoutTest : public StudioTest {
  void configure(studio::StudioOptions& options) const override { options.client_timeout_s = 0.4; }
};

// Polled, a run goes on past the timeout; left alone, it is cancelled and keeps whole files.
TEST_F(StudioClientTimeoutTest, ARunNobodyAsksAboutIsCancelled) {
  auto c = client();
  const auto posted = c.Post("/api/runs", kSlowRun, "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 202) << posted->body;
  const std::string id = body(posted)["id"];
  const std::string url = "/api/runs/" + id;
  Json s;
  const auto polled_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1200);
  while (std::chrono::steady_clock::now() < polled_until) {
    s = body(c.Get(url.c_str()));
    ASSERT_NE(s["state"], "failed") << s.dump();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(s["state"], "running") << s.dump();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  s = body(c.Get(url.c_str()));
  EXPECT_EQ(s["state"], "failed") << s.dump();
  EXPECT_EQ(s.value("error", "").rfind("cancelled (no client asked about it for 0.4 s): ", 0), 0u)
      << s.dump();
  const fs::path summary = workspace_ / "results" / "studio" / id / "summary.json";
  ASSERT_TRUE(fs::exists(summary));
  EXPECT_TRUE(read_run_summary(summary)["interrupted"].get<bool>());
}

TEST_F(StudioTest, FilesAreListedModelsDescribedAndSavesValidated) {
  auto c = client();
  const auto list = c.Get("/api/files?path=scenarios");
  ASSERT_TRUE(list);
  ASSERT_EQ(list->status, 200) << list->body;
  const Json l = body(list);
  EXPECT_EQ(l["path"], "scenarios");
  std::map<std::string, std::string> kinds;
  for (const auto& e : l["entries"]) kinds[e["name"]] = e["kind"];
  EXPECT_EQ(kinds["paper_walk.yaml"], "scenario");
  EXPECT_EQ(kinds["paper_walk.csv"], "trajectory");
  const auto top = c.Get("/api/files");
  ASSERT_TRUE(top);
  EXPECT_EQ(body(top)["entries"][0]["kind"], "folder");

  const auto model = c.Get("/api/model?path=models/paper_biped.yaml");
  ASSERT_TRUE(model);
  ASSERT_EQ(model->status, 200) << model->body;
  const Json m = body(model);
  EXPECT_GE(m["bodies"].size(), 5u);
  EXPECT_GE(m["joints"].size(), 4u);
  EXPECT_GE(m["points"].size(), 6u);
  EXPECT_TRUE(m["warnings"].is_array());
  EXPECT_TRUE(m["bodies"][0].contains("shape"));

  std::ifstream in(workspace_ / "models/triple_pendulum.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto saved = c.Put("/api/files?path=models/copy.yaml", text, "text/plain");
  ASSERT_TRUE(saved);
  ASSERT_EQ(saved->status, 200) << saved->body;
  EXPECT_EQ(body(saved)["kind"], "model");
  EXPECT_EQ(cli_test::slurp(workspace_ / "models/copy.yaml"), text);

  const auto refused = c.Put("/api/files?path=models/bad.yaml", "name: x\nbodies: 3\n", "text/plain");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 400);
  EXPECT_NE(body(refused)["error"].get<std::string>().find("models/bad.yaml"), std::string::npos);
  EXPECT_FALSE(fs::exists(workspace_ / "models/bad.yaml"));
  const auto other = c.Put("/api/files?path=run.sh", "echo", "text/plain");
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 400);
}


// The page's files: read from the page folder when the server starts and served by their exact
// relative path with their type; nothing else, not even a symlink that was in the folder.
class StudioPageTest : public StudioTest {
 protected:
  std::string program() const override { return "studio_page_test"; }
  void configure(studio::StudioOptions& options) const override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path page = cli_test::temp_dir("studio_page_files", info->name());
    fs::create_directories(page / "js");
    std::ofstream(page / "index.html") << "<!DOCTYPE html><title>the page</title>";
    std::ofstream(page / "js" / "main.js") << "export const x = 1;";
    fs::create_symlink("/etc/hostname", page / "js" / "host.js");
    options.page_folder = page;
  }
};

TEST_F(StudioPageTest, ServesThePagesFilesByTheirPathsAndNothingElse) {
  auto c = client();
  const auto index = c.Get(("/?token=" + server_->token()).c_str());
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_EQ(index->body, "<!DOCTYPE html><title>the page</title>");
  EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
  const auto script = c.Get("/page/js/main.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->status, 200);
  EXPECT_EQ(script->body, "export const x = 1;");
  EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  for (const char* refused : {"/page/js/host.js", "/page/../index.html", "/page/js/../../x",
                              "/page/nothing.js", "/page/%2e%2e/index.html"}) {
    const auto r = c.Get(refused);
    ASSERT_TRUE(r) << refused;
    EXPECT_EQ(r->status, 404) << refused;
    EXPECT_EQ(r->body.find("localhost"), std::string::npos) << refused;
  }
  const auto session = c.Get("/api/session");
  ASSERT_TRUE(session);
  EXPECT_EQ(body(session)["version"], "test");
  EXPECT_EQ(body(session)["initial_path"], "");
}

TEST_F(StudioTest, WithoutThePagesFilesTheIndexSaysWhereTheyWereLookedFor) {
  const auto page = client().Get(("/?token=" + server_->token()).c_str());
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("the page's files were not found"), std::string::npos);
}

}  // namespace
}  // namespace bipedsim::studio_test
