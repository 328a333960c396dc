// The tune and stepinfo commands of the bipedsim executable (BIPEDSIM_EXECUTABLE), run as a user
// runs them: exit codes, JSON on stdout, messages on stderr, the files --plot and --bode write.
// They need src/cli/main.cpp to call register_tune_commands (src/cli/tune_commands.hpp).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = BIPEDSIM_SOURCE_DIR;
const std::string kResponses = (kRoot / "tests" / "data" / "responses").string();

using bipedsim::cli_test::Outcome;
using bipedsim::cli_test::slurp;

fs::path temp_dir(const std::string& name) {
  return bipedsim::cli_test::temp_dir("tune_cli_test", name);
}
Outcome run(const std::string& name, const std::string& args) {
  return bipedsim::cli_test::run("tune_cli_test", name, args);
}

constexpr const char* kNotWired =
    "bipedsim has no 'tune' command: src/cli/main.cpp must call register_tune_commands "
    "(src/cli/tune_commands.hpp)";

TEST(TuneCli, ServoJsonHasTheMetricsAndTheMargins) {
  const Outcome help = run("help", "tune --help");
  ASSERT_EQ(help.exit_code, 0) << kNotWired << "\n" << help.err;
  const Outcome o = run("servo", "tune servo --json --duration 10");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  for (const char* key : {"rise_time_s", "settling_time_s", "overshoot_pct", "peak", "peak_time_s",
                          "steady_state_error", "pass", "gains", "frequency_response"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.at("gains").at("kp").get<double>(), 241.0);
  EXPECT_TRUE(j.at("pass").get<bool>());
  EXPECT_GT(j.at("frequency_response").at("margins").at("phase_margin_deg").get<double>(), 85.0);
}

TEST(TuneCli, GroundAndFrictionPassThePapersRequirements) {
  const Outcome g = run("ground", "tune ground --json");
  ASSERT_EQ(g.exit_code, 0) << kNotWired << "\n" << g.err;
  const nlohmann::json gj = nlohmann::json::parse(g.out);
  EXPECT_TRUE(gj.at("pass").get<bool>());
  EXPECT_EQ(gj.at("bounces").get<int>(), 0);
  EXPECT_LT(gj.at("max_sink_m").get<double>(), 0.01);
  const Outcome f = run("friction", "tune friction --json --kp 8e4 --kd 5e3 --ki 1e5");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const nlohmann::json fj = nlohmann::json::parse(f.out);
  EXPECT_TRUE(fj.at("pass").get<bool>());
  EXPECT_LT(fj.at("max_slide_m").get<double>(), 0.01);
  // A table without --json, with its verdict.
  const Outcome t = run("ground_table", "tune ground --kp 1.8e4 --kd 300 --ki 0");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("max sink"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("result: FAIL"), std::string::npos) << t.out;
}

TEST(TuneCli, AutoFindsAndVerifiesOrSaysNoGainsFound) {
  const Outcome a = run("auto", "tune servo --auto --max-overshoot 5 --max-settling 1.0 "
                                "--max-evals 60 --duration 5 --json");
  ASSERT_EQ(a.exit_code, 0) << kNotWired << "\n" << a.err;
  const nlohmann::json j = nlohmann::json::parse(a.out);
  EXPECT_TRUE(j.at("auto").at("found").get<bool>());
  EXPECT_TRUE(j.at("pass").get<bool>());
  EXPECT_LE(j.at("overshoot_pct").get<double>(), 5.0);
  EXPECT_LE(j.at("settling_time_s").get<double>(), 1.0);

  const Outcome n = run("impossible", "tune servo --auto --max-settling 0.001 --max-evals 20 --duration 3");
  EXPECT_EQ(n.exit_code, 3) << n.err;
  EXPECT_NE(n.out.find("no gains found"), std::string::npos) << n.out;
}

// The gains --auto prints are the gains it simulated: run again from the printed text they give
// the same response. Its --margin report (JSON and text) holds over the 8 corners; a margin no
// gains can meet is exit 3 naming the requirement missed and the corner where.
TEST(TuneCli, AutoPrintsTheGainsItSimulatedAndTheirMargin) {
  const std::string req = "--max-overshoot 2 --max-settling 1.0 --duration 5 --max-evals 60";
  const Outcome a = run("auto_margin", "tune servo --auto " + req + " --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const nlohmann::json j = nlohmann::json::parse(a.out);
  const nlohmann::json& m = j.at("auto").at("margin");
  EXPECT_TRUE(m.at("pass").get<bool>());
  EXPECT_EQ(m.at("fraction").get<double>(), 0.05);
  EXPECT_EQ(m.at("runs").get<int>(), 8);
  const nlohmann::json& overshoot = m.at("requirements").at(0);
  EXPECT_EQ(overshoot.at("name").get<std::string>(), "max_overshoot_pct");
  EXPECT_LE(overshoot.at("worst_value").get<double>(), 2.0);
  EXPECT_GE(overshoot.at("worst_value").get<double>(), j.at("overshoot_pct").get<double>());
  EXPECT_GE(overshoot.at("slack").get<double>(), 0.0);
  // "gains found: kp 834, kd 63.67, ki 578.9 (cost ...)": run those digits as given.
  const std::string message = j.at("auto").at("message").get<std::string>();
  const auto at = message.find("kp ");
  ASSERT_NE(at, std::string::npos) << message;
  double kp = 0, kd = 0, ki = 0;
  ASSERT_EQ(std::sscanf(message.c_str() + at, "kp %lf, kd %lf, ki %lf", &kp, &kd, &ki), 3) << message;
  EXPECT_EQ(kp, j.at("gains").at("kp").get<double>());
  EXPECT_EQ(ki, j.at("gains").at("ki").get<double>());
  const std::string printed = message.substr(at, message.find(" (cost") - at);
  std::string given = printed;  // "kp 834, kd 63.67, ki 578.9" -> "--kp 834 --kd 63.67 --ki 578.9"
  for (const char* g : {"kp ", "kd ", "ki "}) given.replace(given.find(g), 3, std::string("--") + g);
  given.erase(std::remove(given.begin(), given.end(), ','), given.end());
  const Outcome again = run("auto_again", "tune servo " + given + " " + req + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json k = nlohmann::json::parse(again.out);
  EXPECT_EQ(k.at("overshoot_pct").get<double>(), j.at("overshoot_pct").get<double>()) << given;
  EXPECT_EQ(k.at("settling_time_s").get<double>(), j.at("settling_time_s").get<double>());
  // The table says the margin too.
  const Outcome t = run("auto_margin_table", "tune servo --auto " + req);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("margin: +-5 % of each gain"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("gains: " + printed + ";"), std::string::npos) << t.out;

  const Outcome none = run("auto_margin_none", "tune servo --auto --max-overshoot 0.5 "
                                               "--max-settling 0.25 --margin 0.3 --duration 5 "
                                               "--max-evals 60");
  EXPECT_EQ(none.exit_code, 3) << none.out << none.err;
  EXPECT_NE(none.out.find("no gains found meeting the requirements within +-30 % of each gain"),
            std::string::npos) << none.out;
  EXPECT_NE(none.out.find("(limit 0.5) at kp "), std::string::npos) << none.out;
  const Outcome bad = run("auto_margin_bad", "tune ground --auto --margin 2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("error: --margin: expected a fraction"), std::string::npos) << bad.err;
}

TEST(TuneCli, PlotAndBodeWriteTheirFiles) {
  const fs::path dir = temp_dir("plot");
  const Outcome o = run("plot", "tune servo --duration 2 --plot '" + (dir / "step.png").string() +
                                    "' --bode '" + (dir / "bode").string() + "'");
  ASSERT_EQ(o.exit_code, 0) << kNotWired << "\n" << o.err;
  for (const char* f : {"step.csv", "step.gp", "bode.csv", "bode.gp"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(slurp(dir / "bode.csv").substr(0, 24), "omega_rad_s,freq_hz,L_ma");
}

TEST(TuneCli, StepinfoOnAFileAndItsErrors) {
  const Outcome o = run("stepinfo", "stepinfo '" + kResponses + "/second_order.csv' --json --final 1 --reference 1");
  ASSERT_EQ(o.exit_code, 0) << kNotWired << "\n" << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("column").get<std::string>(), "y");
  EXPECT_NEAR(j.at("overshoot_pct").get<double>(), 37.23, 0.05);  // zeta = 0.3
  EXPECT_NEAR(j.at("peak_time_s").get<double>(), 1.6467, 0.006);  // pi / (2 sqrt(0.91))

  const Outcome missing = run("stepinfo_missing", "stepinfo '" + kResponses + "/second_order.csv' --column nope");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("second_order.csv:3: no column 'nope'"), std::string::npos) << missing.err;
  const Outcome bad = run("stepinfo_bad", "stepinfo '" + kResponses + "/non_numeric.csv'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("non_numeric.csv:4:5: column 'y' is 'abc'"), std::string::npos) << bad.err;
  const Outcome limits = run("stepinfo_limits", "stepinfo '" + kResponses + "/second_order.csv' --rise-limits 0.9,0.1");
  EXPECT_EQ(limits.exit_code, 2);
  const Outcome opt = run("tune_bad", "tune servo --kp abc");
  EXPECT_EQ(opt.exit_code, 2);
  const Outcome mass = run("tune_mass", "tune ground --mass -3");
  EXPECT_EQ(mass.exit_code, 2);
  EXPECT_NE(mass.err.find("--mass"), std::string::npos) << mass.err;
  // The library names its fields (max_evaluations, ground.kp); the command says its flags.
  const Outcome evals = run("tune_evals", "tune servo --auto --max-evals 0 --max-overshoot 5");
  EXPECT_EQ(evals.exit_code, 2);
  EXPECT_NE(evals.err.find("error: --max-evals: expected at least 1 evaluation"), std::string::npos)
      << evals.err;
  const Outcome ground = run("tune_ground_gain", "tune friction --ground-kp -1");
  EXPECT_EQ(ground.exit_code, 2);
  EXPECT_NE(ground.err.find("error: --ground-kp: ground gain kp is -1"), std::string::npos)
      << ground.err;
}

}  // namespace
