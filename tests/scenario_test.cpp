// Tests of src/scenario: the example scenarios parse; every scenario error names the file and
// the line; --set overrides; the runner writes log.csv and summary.json as documented.
#include "scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "model/input_error.hpp"
#include "scenario/runner.hpp"

namespace bipedsim {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = BIPEDSIM_SOURCE_DIR;
const fs::path kData = kRoot / "tests" / "data" / "scenarios";

// A fresh empty folder under the build tree's temporary folder.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("bipedsim_scenario_test_" + name);
  fs::remove_all(dir);
  return dir;
}

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  return cells;
}

TEST(Scenario, ParsesTheTriplePendulumExample) {
  const Scenario s = load_scenario(kRoot / "examples" / "scenarios" / "triple_pendulum.yaml");
  EXPECT_EQ(s.name, "triple_pendulum");
  ASSERT_TRUE(s.model);
  EXPECT_EQ(s.model->nq(), 3);
  EXPECT_EQ(s.options.integrator, IntegratorKind::rk4);
  EXPECT_DOUBLE_EQ(s.options.dt_s, 1e-4);
  EXPECT_DOUBLE_EQ(s.options.duration_s, 10.0);
  EXPECT_DOUBLE_EQ(s.options.output_rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(s.initial.q[s.model->coordinate_index("hinge_1")], 1.2);
  EXPECT_DOUBLE_EQ(s.initial.q[s.model->coordinate_index("hinge_2")], -0.5);
  EXPECT_EQ(s.initial.qd, VecX::Zero(3));
  EXPECT_EQ(s.initial.z.size(), 0);
  EXPECT_TRUE(fs::equivalent(s.model_path, kRoot / "examples" / "models" / "triple_pendulum.yaml"));
}

TEST(Scenario, ParsesThePaperBipedSwingExample) {
  const Scenario s = load_scenario(kRoot / "examples" / "scenarios" / "paper_biped_swing.yaml");
  EXPECT_EQ(s.name, "paper_biped_swing");
  ASSERT_EQ(s.model->nq(), 9);
  EXPECT_EQ(s.model->name(), "paper_biped");
  EXPECT_DOUBLE_EQ(s.initial.q[s.model->coordinate_index("z_hip")], 0.95);
  EXPECT_DOUBLE_EQ(s.initial.q[s.model->coordinate_index("x_hip")], 0.0);  // not named: 0
  EXPECT_DOUBLE_EQ(s.options.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(s.model->gravity_mps2(), 9.81);
}

TEST(Scenario, DefaultsAndGravityOverride) {
  const std::string text =
      "model: ../../../examples/models/triple_pendulum.yaml\n"
      "duration_s: 1\n"
      "gravity_mps2: 0\n"
      "integrator: {dt_s: 0.001}\n";
  const Scenario s = load_scenario_from_string(text, (kData / "inline.yaml").string());
  EXPECT_EQ(s.name, "inline");  // from the file name
  EXPECT_EQ(s.options.integrator, IntegratorKind::rk4);
  EXPECT_DOUBLE_EQ(s.options.output_rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(s.model->gravity_mps2(), 0.0);
}

// Each bad file, and the line its error must name.
struct BadFile {
  const char* file;
  int line;
  const char* words;  // a piece of the message
};

void PrintTo(const BadFile& bad, std::ostream* os) { *os << bad.file; }

class ScenarioErrors : public ::testing::TestWithParam<BadFile> {};

TEST_P(ScenarioErrors, NameFileAndLine) {
  const BadFile& bad = GetParam();
  const fs::path path = kData / bad.file;
  try {
    load_scenario(path);
    FAIL() << bad.file << " was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where().file, path.string()) << what;
    EXPECT_EQ(e.where().line, bad.line) << what;
    EXPECT_NE(what.find(path.string() + ":" + std::to_string(bad.line) + ":"), std::string::npos)
        << what;
    EXPECT_NE(what.find(bad.words), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadFiles, ScenarioErrors,
    ::testing::Values(BadFile{"unknown_key.yaml", 4, "unknown key 'duraton_s'"},
                      BadFile{"unknown_nested_key.yaml", 5, "unknown key 'dt' in 'integrator'"},
                      BadFile{"missing_model_file.yaml", 3, "not found"},
                      BadFile{"no_model.yaml", 2, "missing key 'model'"},
                      BadFile{"bad_number.yaml", 6, "must be a number, got 'one millisecond'"},
                      BadFile{"nan_value.yaml", 3, "finite number"},
                      BadFile{"unknown_coordinate.yaml", 8, "unknown coordinate 'elbow'"},
                      BadFile{"bad_integrator.yaml", 4, "unknown integrator 'rk5'"},
                      BadFile{"negative_dt.yaml", 4, "must be positive"},
                      BadFile{"duplicate_key.yaml", 4, "duplicate key 'duration_s'"},
                      BadFile{"bad_yaml.yaml", 5, "not valid YAML"}),
    [](const auto& info) {
      std::string name = info.param.file;
      return name.substr(0, name.find('.'));
    });

TEST(ScenarioFileErrors, MissingScenarioFileNamesIt) {
  try {
    load_scenario(kData / "no_such_scenario.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scenario.yaml"), std::string::npos);
  }
}

TEST(ScenarioFileErrors, ModelErrorsNameTheModelFile) {
  const fs::path dir = fresh_dir("bad_model");
  fs::create_directories(dir);
  std::ofstream(dir / "model.yaml") << "name: broken\nbodies:\n  - name: a\n    mass_kg: -1\n";
  std::ofstream(dir / "s.yaml") << "model: model.yaml\nduration_s: 1\nintegrator: {dt_s: 1e-3}\n";
  try {
    load_scenario(dir / "s.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("model.yaml:"), std::string::npos) << e.what();
  }
}

TEST(Overrides, SetValuesBeforeParsing) {
  const Scenario s = load_scenario(kRoot / "examples" / "scenarios" / "paper_biped_swing.yaml",
                                   {parse_override("integrator.dt_s=5e-5"),
                                    parse_override("initial.q.hip_l=0.3"),
                                    parse_override("initial.qd.pitch=-1.5"),
                                    parse_override("integrator.type=semi_implicit_euler"),
                                    parse_override("duration_s=0.25"),
                                    parse_override("name=swing_test")});
  EXPECT_DOUBLE_EQ(s.options.dt_s, 5e-5);
  EXPECT_EQ(s.options.integrator, IntegratorKind::semi_implicit_euler);
  EXPECT_DOUBLE_EQ(s.options.duration_s, 0.25);
  EXPECT_EQ(s.name, "swing_test");
  EXPECT_DOUBLE_EQ(s.initial.q[s.model->coordinate_index("hip_l")], 0.3);
  EXPECT_DOUBLE_EQ(s.initial.qd[s.model->coordinate_index("pitch")], -1.5);
  // untouched values stay
  EXPECT_DOUBLE_EQ(s.initial.q[s.model->coordinate_index("z_hip")], 0.95);
}

TEST(Overrides, CreateKeysTheFileDoesNotHave) {
  // short_pendulum.yaml has no qd and no gravity; the triple pendulum example has no output.
  const Scenario s = load_scenario(kData / "short_pendulum.yaml",
                                   {parse_override("initial.qd.hinge_3=2"),
                                    parse_override("gravity_mps2=1.62"),
                                    parse_override("output={rate_hz: 50}")});
  EXPECT_DOUBLE_EQ(s.initial.qd[2], 2.0);
  EXPECT_DOUBLE_EQ(s.initial.q[0], 0.4);
  EXPECT_DOUBLE_EQ(s.model->gravity_mps2(), 1.62);
  EXPECT_DOUBLE_EQ(s.options.output_rate_hz, 50.0);
}

TEST(Overrides, LaterOverridesWin) {
  const Scenario s = load_scenario(kData / "short_pendulum.yaml",
                                   {parse_override("duration_s=2"), parse_override("duration_s=3")});
  EXPECT_DOUBLE_EQ(s.options.duration_s, 3.0);
}

// A bad --set: the error names the override (as its "file") and what was wrong.
void expect_override_error(const std::string& text, const std::string& words) {
  try {
    load_scenario(kData / "short_pendulum.yaml", {parse_override(text)});
    FAIL() << text << " was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--set " + text), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

TEST(Overrides, BadPathsAndValuesAreErrorsNamingThem) {
  expect_override_error("integrator.dt=1e-4", "unknown key path 'integrator.dt'");
  expect_override_error("intgrator.dt_s=1e-4", "unknown key path 'intgrator.dt_s'");
  expect_override_error("duration_s.x=1", "unknown key path 'duration_s.x'");
  expect_override_error("initial.q.hinge_1.x=1", "unknown key path 'initial.q.hinge_1.x'");
  expect_override_error("initial.q..x=1", "empty key");
  expect_override_error("initial.q.elbow=1", "unknown coordinate 'elbow'");
  expect_override_error("integrator.dt_s=fast", "must be a number, got 'fast'");
  expect_override_error("duration_s=nan", "finite number");
  expect_override_error("integrator.dt_s=[1, 2", "not valid YAML");
  EXPECT_THROW(parse_override("no_equals_sign"), InputError);
  EXPECT_THROW(parse_override("=5"), InputError);
}

TEST(Runner, WritesLogAndSummary) {
  const fs::path out = fresh_dir("runner");
  const std::vector<Override> sets{parse_override("duration_s=0.5")};
  const Scenario s = load_scenario(kRoot / "examples" / "scenarios" / "paper_biped_swing.yaml",
                                   sets);
  const RunResult r = run_scenario(s, out, sets);
  ASSERT_TRUE(r.sim.completed) << r.sim.message;
  EXPECT_FALSE(fs::exists(out / "log.csv.partial"));
  EXPECT_FALSE(fs::exists(out / "summary.json.partial"));

  const auto lines = read_lines(out / "log.csv");
  ASSERT_FALSE(lines.empty());
  const auto header = split(lines[0]);
  const std::vector<std::string> expected_header{
      "time_s",       "x_hip",        "z_hip",        "pitch",        "hip_l",
      "knee_l",       "ankle_l",      "hip_r",        "knee_r",       "ankle_r",
      "x_hip_rate",   "z_hip_rate",   "pitch_rate",   "hip_l_rate",   "knee_l_rate",
      "ankle_l_rate", "hip_r_rate",   "knee_r_rate",  "ankle_r_rate", "kinetic_J",
      "potential_J",  "energy_J"};
  EXPECT_EQ(header, expected_header);
  // duration x rate + 1 rows (the initial state, then every 1/rate)
  EXPECT_EQ(lines.size() - 1, static_cast<std::size_t>(0.5 * 200 + 1));
  EXPECT_EQ(r.rows, 101);
  const auto first = split(lines[1]);
  ASSERT_EQ(first.size(), header.size());
  EXPECT_EQ(std::stod(first[0]), 0.0);
  EXPECT_EQ(std::stod(first[2]), 0.95);  // z_hip
  const auto last = split(lines.back());
  EXPECT_EQ(std::stod(last[0]), 0.5);
  // Numbers round-trip: the logged last row equals the energy the summary reports.
  EXPECT_EQ(std::stod(last.back()), r.energy_final_J);

  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("completed"), true);
  EXPECT_EQ(j.at("diverged"), false);
  EXPECT_EQ(j.at("steps"), 5000);
  EXPECT_DOUBLE_EQ(j.at("duration_s").get<double>(), 0.5);
  EXPECT_GE(j.at("wall_time_s").get<double>(), 0.0);
  EXPECT_TRUE(j.at("message").is_string());
  EXPECT_EQ(j.at("integrator"), "rk4");
  EXPECT_EQ(j.at("rows"), 101);
  EXPECT_EQ(j.at("overrides"), nlohmann::json::array({"duration_s=0.5"}));
  EXPECT_LT(j.at("energy_drift_rel").get<double>(), 1e-8);
  EXPECT_GT(j.at("energy_scale_J").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j.at("energy_initial_J").get<double>(), std::stod(first.back()));
}

TEST(Runner, DivergedRunKeepsItsLogMarkedIncomplete) {
  const fs::path out = fresh_dir("diverged");
  const Scenario s = load_scenario(kData / "diverging.yaml");
  const RunResult r = run_scenario(s, out);
  EXPECT_FALSE(r.sim.completed);
  EXPECT_TRUE(r.sim.diverged);
  const auto lines = read_lines(out / "log.csv");
  EXPECT_GE(lines.size(), 2u);
  EXPECT_EQ(static_cast<long long>(lines.size()) - 1, r.rows);
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("completed"), false);
  EXPECT_EQ(j.at("diverged"), true);
  const std::string message = j.at("message");
  EXPECT_NE(message.find("diverged at t = "), std::string::npos) << message;
  EXPECT_NE(message.find("'hinge_"), std::string::npos) << message;
}

TEST(Runner, RoundedDurationIsReported) {
  const fs::path out = fresh_dir("rounded");
  const Scenario s = load_scenario(kData / "short_pendulum.yaml",
                                   {parse_override("duration_s=0.1234")});
  const RunResult r = run_scenario(s, out);
  ASSERT_TRUE(r.sim.completed);
  EXPECT_EQ(r.sim.steps, 123);
  EXPECT_NE(r.sim.message.find("duration rounded"), std::string::npos) << r.sim.message;
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_DOUBLE_EQ(j.at("duration_s").get<double>(), 0.123);
  EXPECT_DOUBLE_EQ(j.at("duration_requested_s").get<double>(), 0.1234);
}

}  // namespace
}  // namespace bipedsim
