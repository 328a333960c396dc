// A fall is a result (issue 22, part 1): the paper's walk with a 20 kg torso falls; the run
// stops at the fall, says so first, exits 0 (5 with --fail-on-fall), and its summary, log,
// report and animation end where it ended. fall: {stop: false} runs on to watch the fall.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <fmt/format.h>
#include <string>

#include "cli_run.hpp"
#include "io/csv.hpp"

namespace {

namespace fs = std::filesystem;
using bipedsim::cli_test::Outcome;
using bipedsim::cli_test::slurp;

const fs::path kRoot = BIPEDSIM_SOURCE_DIR;
const fs::path kExamples = kRoot / "examples";

fs::path temp_dir(const std::string& name) {
  return bipedsim::cli_test::temp_dir("fall_test", name);
}
Outcome run(const std::string& name, const std::string& args) {
  return bipedsim::cli_test::run("fall_test", name, args);
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

// The paper's walk on the paper's model with the torso at `torso_kg` (its inertia as written for
// 10 kg), in `dir`: returns the scenario file.
fs::path heavy_torso_walk(const fs::path& dir, const std::string& torso_kg) {
  std::string model = slurp(kExamples / "models" / "paper_biped.yaml");
  const std::size_t torso = model.find("- name: torso");
  const std::size_t mass = model.find("mass_kg: 10", torso);
  EXPECT_NE(mass, std::string::npos);
  model.replace(mass, std::string("mass_kg: 10").size(), "mass_kg: " + torso_kg);
  write(dir / "heavy.yaml", model);
  std::string scenario = slurp(kExamples / "scenarios" / "paper_walk.yaml");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = scenario.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    scenario.replace(at, from.size(), to);
  };
  replace("../models/paper_biped.yaml", "heavy.yaml");
  replace("file: paper_walk.csv", "file: '" + (kExamples / "scenarios" / "paper_walk.csv").string() + "'");
  write(dir / "walk.yaml", scenario);
  return dir / "walk.yaml";
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

double last_log_time_s(const fs::path& log) {
  const bipedsim::CsvTable table = bipedsim::read_csv_table(log);
  return table.column("time_s").back();
}

// The walk falls at its pitch criterion (|pitch| > 0.5 rad) a little after 2.7 s; the run
// ends at the integrator step that reached that sample (steps of at most 3 ms by default).
TEST(Fall, TheHeavyTorsoWalkStopsAtItsFallAndSaysSoFirst) {
  const fs::path dir = temp_dir("heavy");
  const fs::path scenario = heavy_torso_walk(dir, "20");
  const Outcome o = run("heavy", "run '" + scenario.string() + "' --out '" + (dir / "out").string() +
                                     "' --fps 10 --video-size 160x90 --quiet");
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
  const std::string first = first_line(o.out);
  EXPECT_EQ(first.rfind("FELL at t = ", 0), 0u) << o.out;
  EXPECT_NE(first.find("rad > 0.5 rad)"), std::string::npos) << first;  // the criterion it met

  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(j.at("fell"), true);
  EXPECT_EQ(j.at("stopped_at_fall"), true);
  EXPECT_EQ(j.at("completed"), false);
  EXPECT_EQ(j.at("diverged"), false);
  const double fall_s = j.at("fall_time_s").get<double>();
  const double end_s = j.at("end_time_s").get<double>();
  EXPECT_GT(fall_s, 2.0);
  EXPECT_LT(fall_s, 3.5);
  EXPECT_GE(end_s, fall_s);
  EXPECT_LE(end_s - fall_s, 3e-3 + 1e-12);
  EXPECT_DOUBLE_EQ(j.at("simulated_s").get<double>(), end_s);
  EXPECT_DOUBLE_EQ(last_log_time_s(dir / "out" / "log.csv"), end_s);
  EXPECT_NE(j.at("message").get<std::string>().find("FELL at t = "), std::string::npos);
  // Distance and speed over one interval: the same sign.
  const auto& walk = j.at("walk");
  EXPECT_EQ(walk.at("fell"), true);
  EXPECT_GT(walk.at("distance_m").get<double>() * walk.at("mean_speed_mps").get<double>(), 0.0)
      << walk.dump();

  // The report says the run stopped at the fall and what it simulated; the animation ends there.
  const std::string html = slurp(dir / "out" / "report.html");
  EXPECT_NE(html.find("no (stopped at the fall)"), std::string::npos);
  EXPECT_NE(html.find("<tr><th>simulated time</th><td>" + fmt::format("{:.4g}", end_s) + " s"),
            std::string::npos);
  const long frames = std::lround(end_s * 10.0) + 1;  // --fps 10 over [0, end]
  EXPECT_NE(o.out.find(fmt::format("animation {} frames", frames)), std::string::npos) << o.out;
}

TEST(Fall, FailOnFallExits5) {
  const fs::path dir = temp_dir("fail_on_fall");
  const fs::path scenario = heavy_torso_walk(dir, "20");
  const Outcome o = run("fail_on_fall", "run '" + scenario.string() + "' --out '" +
                                            (dir / "out").string() + "' --no-report --fail-on-fall");
  EXPECT_EQ(o.exit_code, 5) << o.out << o.err;
  EXPECT_EQ(first_line(o.out).rfind("FELL at t = ", 0), 0u) << o.out;
  // A walk that does not fall exits 0 under the flag.
  const Outcome walk = run("fail_on_fall_walk",
                           "run '" + (kExamples / "scenarios" / "paper_walk.yaml").string() +
                               "' --out '" + (dir / "walk").string() + "' --no-report --fail-on-fall");
  EXPECT_EQ(walk.exit_code, 0) << walk.out << walk.err;
  EXPECT_EQ(walk.out.find("FELL"), std::string::npos) << walk.out;
}

// fall: {stop: false} goes on past the fall; up to the fall, its log is the stopped run's, row
// for row (stopping changes nothing before it).
TEST(Fall, StopFalseRunsOnAndAgreesUpToTheFall) {
  const fs::path dir = temp_dir("stop_false");
  const fs::path scenario = heavy_torso_walk(dir, "20");
  const Outcome stopped = run("stop_false_a", "run '" + scenario.string() + "' --out '" +
                                                  (dir / "stopped").string() + "' --no-report");
  ASSERT_EQ(stopped.exit_code, 0) << stopped.err;
  const Outcome on = run("stop_false_b", "run '" + scenario.string() + "' --out '" +
                                             (dir / "on").string() +
                                             "' --no-report --set fall.stop=false");
  // On the ground the robot may diverge (exit 3) or lie there to the end (exit 0): either way
  // the fall is said first.
  EXPECT_TRUE(on.exit_code == 0 || on.exit_code == 3) << on.out << on.err;
  EXPECT_EQ(first_line(on.out).rfind("FELL at t = ", 0), 0u) << on.out;
  const nlohmann::json a = nlohmann::json::parse(slurp(dir / "stopped" / "summary.json"));
  const nlohmann::json b = nlohmann::json::parse(slurp(dir / "on" / "summary.json"));
  EXPECT_EQ(b.at("stopped_at_fall"), false);
  EXPECT_EQ(b.at("fall_time_s"), a.at("fall_time_s"));
  EXPECT_GT(b.at("end_time_s").get<double>(), a.at("end_time_s").get<double>() + 0.5);
  std::istringstream rows_a(slurp(dir / "stopped" / "log.csv"));
  std::istringstream rows_b(slurp(dir / "on" / "log.csv"));
  std::string line_a, line_b;
  long rows = 0;
  while (std::getline(rows_a, line_a)) {
    ASSERT_TRUE(std::getline(rows_b, line_b));
    EXPECT_EQ(line_a, line_b) << "row " << rows;
    ++rows;
  }
  EXPECT_GT(rows, 2000);
}

// A bad value for fall.stop is refused, naming it.
TEST(Fall, StopMustBeTrueOrFalse) {
  const fs::path dir = temp_dir("stop_bad");
  const fs::path scenario = heavy_torso_walk(dir, "20");
  const Outcome o = run("stop_bad", "run '" + scenario.string() + "' --out '" +
                                        (dir / "out").string() + "' --no-report --set fall.stop=maybe");
  EXPECT_EQ(o.exit_code, 2) << o.out << o.err;
  EXPECT_NE(o.err.find("fall.stop"), std::string::npos) << o.err;
}

}  // namespace
