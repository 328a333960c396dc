// Tests of the bipedsim executable (BIPEDSIM_EXECUTABLE), run as a user runs it: exit codes,
// stdout, stderr and the files it writes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = BIPEDSIM_SOURCE_DIR;
const std::string kBiped = (kRoot / "examples" / "models" / "paper_biped.yaml").string();

using bipedsim::cli_test::Outcome;
using bipedsim::cli_test::slurp;

fs::path temp_dir(const std::string& name) { return bipedsim::cli_test::temp_dir("cli_test", name); }

// The runs below skip the report (--no-report): tests/report_test.cpp checks it; here it would
// only add seconds.
Outcome run(const std::string& name, const std::string& args) {
  return bipedsim::cli_test::run("cli_test", name, args);
}

TEST(Cli, DynamicsJsonAtTheStandingStateIsFreeFall) {
  const Outcome o = run("dyn_json", "dynamics '" + kBiped + "' --q 0,0.85,0,0,0,0,0,0,0 --json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  // exactly these keys
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(keys, (std::vector<std::string>{"bias", "mass_matrix", "q", "qd", "qdd", "tau"}));
  ASSERT_EQ(j.at("q").size(), 9u);
  ASSERT_EQ(j.at("qd").size(), 9u);
  ASSERT_EQ(j.at("tau").size(), 6u);
  ASSERT_EQ(j.at("bias").size(), 9u);
  ASSERT_EQ(j.at("qdd").size(), 9u);
  EXPECT_DOUBLE_EQ(j.at("q")[1].get<double>(), 0.85);
  // No ground and no torques: the whole robot falls freely, without turning or bending.
  EXPECT_NEAR(j.at("qdd")[1].get<double>(), -9.81, 1e-12);  // z_hip
  for (int i : {0, 2, 3, 4, 5, 6, 7, 8}) EXPECT_NEAR(j.at("qdd")[i].get<double>(), 0.0, 1e-12) << i;
  // gravity on 37 kg, as a bias force on z_hip
  EXPECT_NEAR(j.at("bias")[1].get<double>(), 37.0 * 9.81, 1e-9);
  const auto& m = j.at("mass_matrix");
  ASSERT_EQ(m.size(), 9u);
  for (std::size_t r = 0; r < 9; ++r) {
    ASSERT_EQ(m[r].size(), 9u);
    for (std::size_t c = 0; c < 9; ++c)
      EXPECT_NEAR(m[r][c].get<double>(), m[c][r].get<double>(), 1e-12) << r << "," << c;
  }
  EXPECT_NEAR(m[0][0].get<double>(), 37.0, 1e-12);  // total mass on x_hip
  EXPECT_NEAR(m[1][1].get<double>(), 37.0, 1e-12);
}

TEST(Cli, DynamicsTorqueMapsToActuatedCoordinates) {
  // A torque at the left knee only, robot at a bent pose, with velocities; M qdd + h = tau.
  const Outcome o = run("dyn_tau",
                        "dynamics '" + kBiped +
                            "' --q 0.1,0.9,0.2,-0.3,0.6,-0.1,0.2,0.1,0.05"
                            " --qd 0.5,-0.2,0.3,1,-1,0.5,0,0.2,-0.3 --tau 0,12.5,0,0,0,0 --json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_DOUBLE_EQ(j.at("tau")[1].get<double>(), 12.5);
  // Residual of M qdd + h - tau with tau mapped to q: knee_l is q[4].
  for (std::size_t r = 0; r < 9; ++r) {
    double lhs = j.at("bias")[r].get<double>();
    for (std::size_t c = 0; c < 9; ++c)
      lhs += j.at("mass_matrix")[r][c].get<double>() * j.at("qdd")[c].get<double>();
    EXPECT_NEAR(lhs, r == 4 ? 12.5 : 0.0, 1e-9) << r;
  }
}

TEST(Cli, DynamicsHumanReadableNamesCoordinates) {
  const Outcome o = run("dyn_text", "dynamics '" + kBiped + "' --q=0,0.85,0,0,0,0,0,0,0");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const char* word : {"z_hip", "ankle_r", "mass matrix", "qdd", "-9.81"})
    EXPECT_NE(o.out.find(word), std::string::npos) << word << "\n" << o.out;
}

TEST(Cli, DynamicsBadVectorExits2) {
  const Outcome o = run("dyn_bad", "dynamics '" + kBiped + "' --q 0,0.85");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("--q"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("expected 9"), std::string::npos) << o.err;
  const Outcome nan = run("dyn_nan", "dynamics '" + kBiped + "' --tau 0,0,nan,0,0,0");
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.err.find("finite"), std::string::npos) << nan.err;
}

TEST(Cli, TyposGetTheNameTheyWereMeantToBeAndTheUsage) {
  // issue 22's cases: an unknown command or option names the closest known one (edit distance),
  // `--set key value` says how to write it; each with the command's usage line, exit 2.
  std::string walk = "'";  // appended, not concatenated: GCC 12's -Wrestrict misfires on that at -O3
  walk += (kRoot / "examples" / "scenarios" / "paper_walk.yaml").string();
  walk += "'";
  struct Case {
    std::string args, says, usage;
  };
  const std::vector<Case> cases = {
      {"rn " + walk, "unknown command 'rn' for 'bipedsim'; did you mean 'run'?",
       "Usage: bipedsim [OPTIONS] SUBCOMMAND"},
      {"tune sevro", "unknown command 'sevro' for 'bipedsim tune'; did you mean 'servo'?",
       "Usage: bipedsim tune [OPTIONS] SUBCOMMAND"},
      {"tune servo --kP 300",
       "unknown option '--kP' for 'bipedsim tune servo'; did you mean '--kp'?",
       "Usage: bipedsim tune servo [OPTIONS]"},
      {"run " + walk + " --set duration_s 1", "'--set duration_s 1': write --set duration_s=1",
       "Usage: bipedsim run [OPTIONS] scenario"},
      {"run " + walk + " --no-reprot",
       "unknown option '--no-reprot' for 'bipedsim run'; did you mean '--no-report'?",
       "Usage: bipedsim run [OPTIONS] scenario"},
      {"frobnicate", "unknown command 'frobnicate' for 'bipedsim' (its commands: run, dynamics,",
       "Usage: bipedsim"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const Outcome o = run("typo", c.args);
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_NE(o.err.find("error: " + c.says), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(c.usage), std::string::npos) << o.err;
  }
  // What is right still runs: the same options spelled correctly are accepted.
  const Outcome fine = run("typo_fine", "tune servo --kp 300 --duration 2");
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_EQ(fine.err.find("did you mean"), std::string::npos) << fine.err;
}

TEST(Cli, ExportMjcfWritesXml) {
  const Outcome o = run("mjcf_stdout", "export mjcf '" + kBiped + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("<mujoco"), std::string::npos);
  EXPECT_NE(o.out.find("</mujoco>"), std::string::npos);
  EXPECT_NE(o.out.find("hip_l"), std::string::npos);
  const fs::path dir = temp_dir("mjcf_file");
  const Outcome f = run("mjcf_file", "export mjcf '" + kBiped + "' -o '" +
                                         (dir / "biped.xml").string() + "'");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_TRUE(f.out.empty());
  EXPECT_EQ(slurp(dir / "biped.xml"), o.out);
}

TEST(Cli, BadModelExits2WithFileAndLine) {
  const fs::path dir = temp_dir("bad_model");
  std::ofstream(dir / "bad.yaml") << "name: bad\nbodies:\n  - name: a\n    mass_kg: -1\n";
  const Outcome o = run("bad_model", "dynamics '" + (dir / "bad.yaml").string() + "'");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find((dir / "bad.yaml").string() + ":"), std::string::npos) << o.err;
}

TEST(Cli, BadScenarioExits2WithFileLineMessage) {
  const std::string file = (kRoot / "tests" / "data" / "scenarios" / "unknown_key.yaml").string();
  const fs::path out = temp_dir("bad_scenario");
  const Outcome o = run("bad_scenario", "run '" + file + "' --out '" + out.string() + "'");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find(file + ":4:1:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("duraton_s"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out / "log.csv"));
}

TEST(Cli, BadSetPathExits2NamingIt) {
  const std::string file = (kRoot / "tests" / "data" / "scenarios" / "short_pendulum.yaml").string();
  const Outcome o = run("bad_set", "run '" + file + "' --out '" + temp_dir("bad_set").string() +
                                       "' --set integrator.dtt=1e-4");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("integrator.dtt"), std::string::npos) << o.err;
}

TEST(Cli, ParseErrorsExit2AndHelpExits0) {
  EXPECT_EQ(run("no_args", "").exit_code, 2);
  EXPECT_EQ(run("bad_cmd", "fly").exit_code, 2);
  EXPECT_EQ(run("no_scenario", "run").exit_code, 2);
  EXPECT_EQ(run("bad_option", "dynamics '" + kBiped + "' --frobnicate").exit_code, 2);
  const Outcome help = run("help", "--help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"run", "dynamics", "export"})
    EXPECT_NE(help.out.find(word), std::string::npos) << help.out;
  const Outcome run_help = run("run_help", "run --help");
  EXPECT_EQ(run_help.exit_code, 0);
  EXPECT_NE(run_help.out.find("--set"), std::string::npos);
  const Outcome version = run("version", "--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("bipedsim"), std::string::npos);
}

TEST(Cli, TheStudioAndTheMjcfImportAreHandedToBipedsimFull) {
  // bipedsim links neither cpp-httplib nor MuJoCo (forwarded_command.hpp): their commands run in
  // bipedsim-full, with every word after the command, --help too, and its exit code.
  const Outcome help = run("fwd_help", "--help");
  EXPECT_NE(help.out.find("studio"), std::string::npos) << help.out;
  const Outcome studio = run("fwd_studio_help", "studio --help");
  EXPECT_EQ(studio.exit_code, 0) << studio.err;
  for (const char* option : {"--workspace", "--port", "--client-timeout"})
    EXPECT_NE(studio.out.find(option), std::string::npos) << studio.out;
  const Outcome mjcf = run("fwd_mjcf_bad", "import mjcf '" + (temp_dir("fwd") / "none.xml").string() + "'");
  EXPECT_EQ(mjcf.exit_code, 2) << mjcf.err;
  EXPECT_NE(mjcf.err.find("none.xml"), std::string::npos) << mjcf.err;
  const Outcome typo = run("fwd_studio_typo", "studio --prot 1");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("--port"), std::string::npos) << typo.err;
  // Alone in a folder, without its sibling: exit 4 (a program it needs is missing), named.
  const fs::path alone = temp_dir("fwd_alone");
  fs::copy_file(BIPEDSIM_EXECUTABLE, alone / "bipedsim");
  const std::string command = "'" + (alone / "bipedsim").string() + "' studio --help >'" +
                              (alone / "stdout").string() + "' 2>'" + (alone / "stderr").string() + "'";
  const Outcome missing = bipedsim::cli_test::outcome(std::system(command.c_str()), alone);
  EXPECT_EQ(missing.exit_code, 4);
  EXPECT_NE(missing.err.find("bipedsim-full"), std::string::npos) << missing.err;
  const Outcome version = bipedsim::cli_test::outcome(
      std::system(("'" + (alone / "bipedsim").string() + "' --version >'" + (alone / "stdout").string() +
                   "' 2>'" + (alone / "stderr").string() + "'").c_str()),
      alone);
  EXPECT_EQ(version.exit_code, 0) << "the other commands need no sibling";
}

TEST(Cli, RunWritesLogAndSummary) {
  const fs::path out = temp_dir("run");
  const std::string file =
      (kRoot / "examples" / "scenarios" / "triple_pendulum.yaml").string();
  // --set before and after the scenario: each takes exactly one KEY=VALUE.
  const Outcome o = run("run", "run --set duration_s=1 '" + file + "' --out '" + out.string() +
                                   "' --set integrator.dt_s=5e-4 --no-report");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("triple_pendulum"), std::string::npos) << o.out;
  ASSERT_TRUE(fs::exists(out / "log.csv"));
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  std::ifstream log(out / "log.csv");
  std::string header;
  std::getline(log, header);
  EXPECT_EQ(header,
            "time_s,hinge_1,hinge_2,hinge_3,hinge_1_rate,hinge_2_rate,hinge_3_rate,com_x_m,"
            "com_z_m,cop_x_m,kinetic_J,potential_J,energy_J");
  int rows = 0;
  for (std::string line; std::getline(log, line);) ++rows;
  EXPECT_EQ(rows, 201);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j.at("completed"), true);
  EXPECT_EQ(j.at("steps"), 2000);
}

TEST(Cli, RunPaperStandPrintsTheJointAndFootTables) {
  const fs::path out = temp_dir("paper_stand");
  const std::string file = (kRoot / "examples" / "scenarios" / "paper_stand.yaml").string();
  const Outcome o = run("paper_stand", "run '" + file + "' --out '" + out.string() +
                                           "' --set duration_s=0.3 --no-report");
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("paper_stand: 0.3 s simulated"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("rosenbrock2 rtol 0.01 atol 0.001 (steps <= 0.003 s)"), std::string::npos)
      << o.out;  // the default integrator, said as it is
  EXPECT_NE(o.out.find("did not fall"), std::string::npos) << o.out;
  // The joint table: a header, then one row per servo with three numbers.
  for (const char* word : {"peak |torque| N*m", "tracking rms rad", "tracking max rad",
                           "peak normal force N", "max penetration m", "bounces", "chatter"})
    EXPECT_NE(o.out.find(word), std::string::npos) << word << "\n" << o.out;
  for (const char* joint : {"hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"}) {
    const std::string row_start = std::string("\n").append(joint).append(" ");
    const auto at = o.out.find(row_start);
    ASSERT_NE(at, std::string::npos) << joint << "\n" << o.out;
    std::istringstream line(o.out.substr(at + 1, o.out.find('\n', at + 1) - at - 1));
    std::string name;
    double peak = -1, rms = -1, max = -1;
    line >> name >> peak >> rms >> max;
    EXPECT_FALSE(line.fail()) << joint << "\n" << o.out;
    EXPECT_GT(peak, 0.0) << joint;
    EXPECT_GE(max, rms) << joint;
  }
  for (const char* foot : {"foot_l", "foot_r"})
    EXPECT_NE(o.out.find(std::string("\n").append(foot).append(" ")), std::string::npos) << foot;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j.at("completed"), true);
  EXPECT_EQ(j.at("joints").size(), 6u);
}

TEST(Cli, RunPrintsNotesAboutLeftOutKeys) {
  const fs::path out = temp_dir("notes");
  const std::string file = (kRoot / "tests" / "data" / "scenarios" / "short_pendulum.yaml").string();
  const Outcome o = run("notes", "run '" + file + "' --out '" + out.string() +
                                     "' --set integrator.type=cvode --no-report");
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
  EXPECT_NE(o.err.find("note: integrator.dt_s"), std::string::npos) << o.err;
  // A passive run reports its energy drift instead of the tables.
  EXPECT_NE(o.out.find("energy drift"), std::string::npos) << o.out;
  EXPECT_EQ(o.out.find("peak |torque|"), std::string::npos) << o.out;
}

TEST(Cli, BadNewKeysExit2WithFileAndLine) {
  const std::string file =
      (kRoot / "tests" / "data" / "scenarios" / "unknown_servo_joint.yaml").string();
  const Outcome o = run("bad_servo", "run '" + file + "' --out '" +
                                         temp_dir("bad_servo").string() + "'");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find(file + ":7:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("elbow"), std::string::npos) << o.err;
  const std::string stand = (kRoot / "examples" / "scenarios" / "paper_stand.yaml").string();
  const Outcome set = run("bad_mode", "run '" + stand + "' --out '" +
                                          temp_dir("bad_mode").string() +
                                          "' --set ground.mode=soft");
  EXPECT_EQ(set.exit_code, 2);
  EXPECT_NE(set.err.find("--set ground.mode=soft"), std::string::npos) << set.err;
}

TEST(Cli, RunDefaultsToResultsFolderUnderTheWorkingDirectory) {
  const fs::path cwd = temp_dir("default_out");
  const std::string file = (kRoot / "tests" / "data" / "scenarios" / "short_pendulum.yaml").string();
  const std::string command = "cd '" + cwd.string() + "' && '" + BIPEDSIM_EXECUTABLE + "' run '" +
                              file + "' --no-report >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_TRUE(fs::exists(cwd / "results" / "short_pendulum" / "log.csv"));
  EXPECT_TRUE(fs::exists(cwd / "results" / "short_pendulum" / "summary.json"));
}

TEST(Cli, DivergedRunExits3AndKeepsTheLog) {
  const fs::path out = temp_dir("diverged");
  const std::string file = (kRoot / "tests" / "data" / "scenarios" / "diverging.yaml").string();
  const Outcome o = run("diverged", "run '" + file + "' --out '" + out.string() + "' --no-report");
  EXPECT_EQ(o.exit_code, 3) << o.out << o.err;
  EXPECT_NE(o.err.find("diverged at t = "), std::string::npos) << o.err;
  EXPECT_TRUE(fs::exists(out / "log.csv"));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j.at("completed"), false);
}

// `bipedsim gait` with its defaults, run from a folder that is not the checkout (so the paper's
// model comes from the source tree), writes a walk that `bipedsim run` walks: ten steps.
TEST(Cli, GaitDefaultsWalkTenSteps) {
  const fs::path dir = temp_dir("gait_defaults");
  const Outcome g = run("gait_defaults", "gait -o '" + (dir / "walk").string() + "'");
  ASSERT_EQ(g.exit_code, 0) << g.out << g.err;
  EXPECT_NE(g.out.find("10 steps of 0.22 m every 0.45 s"), std::string::npos) << g.out;
  ASSERT_TRUE(fs::exists(dir / "walk" / "walk.yaml"));
  ASSERT_TRUE(fs::exists(dir / "walk" / "walk.csv"));
  const Outcome r = run("gait_defaults_run", "run '" + (dir / "walk" / "walk.yaml").string() +
                                                 "' --out '" + (dir / "out").string() +
                                                 "' --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // The end-of-run tables: per joint peak torque and tracking; the walk and the paper's figures.
  for (const char* word : {"peak |torque| N*m", "tracking rms rad", "walk: ", "first step (B-E)",
                           "ankle_r peak", "(paper: 80 N*m)", "hip_l "})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  ASSERT_TRUE(j.contains("walk")) << j.dump(2);
  const auto& walk = j.at("walk");
  EXPECT_GE(walk.at("steps").get<int>(), 10);
  EXPECT_EQ(walk.at("fell"), false);
  EXPECT_GE(walk.at("distance_m").get<double>(), 1.5);
  EXPECT_GT(walk.at("mean_speed_mps").get<double>(), 0.0);
  for (const char* key : {"ankle_r_peak_torque_Nm", "hip_l_torque_min_Nm", "hip_l_torque_max_Nm"})
    EXPECT_TRUE(walk.at("first_step").contains(key)) << key;
  EXPECT_LT(walk.at("first_step").at("hip_l_torque_min_Nm").get<double>(),
            walk.at("first_step").at("hip_l_torque_max_Nm").get<double>());
  // Logged at 1 kHz, the 5 ms averages stand as they are; logged at 250 Hz the run says they
  // come from too few samples.
  const std::string coarse_note = "the log has a sample every";
  EXPECT_EQ(r.out.find(coarse_note), std::string::npos) << r.out;
  const Outcome coarse = run("gait_defaults_coarse",
                             "run '" + (dir / "walk" / "walk.yaml").string() + "' --out '" +
                                 (dir / "coarse").string() +
                                 "' --no-report --set output.rate_hz=250");
  ASSERT_EQ(coarse.exit_code, 0) << coarse.out << coarse.err;
  EXPECT_NE(coarse.out.find(coarse_note + " 4 ms"), std::string::npos) << coarse.out;
}

TEST(Cli, GaitBadParametersExit2) {
  const fs::path dir = temp_dir("gait_bad");
  const Outcome o = run("gait_bad", "gait -o '" + dir.string() + "' --step-time=-0.4");
  EXPECT_EQ(o.exit_code, 2) << o.out << o.err;
  EXPECT_NE(o.err.find("--step-time must be a positive number"), std::string::npos) << o.err;
  const std::string pendulum = (kRoot / "examples" / "models" / "triple_pendulum.yaml").string();
  const Outcome m = run("gait_model", "gait -o '" + dir.string() + "' --model '" + pendulum + "'");
  EXPECT_EQ(m.exit_code, 2) << m.out << m.err;
  EXPECT_NE(m.err.find("not a biped"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(dir / (dir.filename().string() + ".yaml")));
}

// Issue 22, part 3: a plan the robot cannot follow exits 2 and writes nothing, its message naming
// the flag, the joint or foot, the keyframe and what would fit; a plan it can follow is written.
TEST(Cli, GaitRefusesWhatTheRobotCannotDo) {
  const fs::path dir = temp_dir("gait_refusals");
  const std::string out = " -o '" + dir.string() + "'";
  const std::string short_legs =
      (kRoot / "tests" / "data" / "models" / "short_legs_biped.yaml").string();
  auto refused = [&](const std::string& name, const std::string& args,
                     const std::vector<std::string>& says) {
    const Outcome o = run(name, "gait" + out + " " + args);
    EXPECT_EQ(o.exit_code, 2) << args << "\n" << o.out << o.err;
    for (const std::string& s : says)
      EXPECT_NE(o.err.find(s), std::string::npos) << s << "\n" << o.err;
    EXPECT_LE(std::count(o.err.begin(), o.err.end(), '\n'), 3) << o.err;  // one to three lines
    EXPECT_FALSE(fs::exists(dir / (dir.filename().string() + ".csv"))) << args;
  };
  // The step on 0.6 m legs: the joints past their ranges, the knees among them.
  refused("gait_refusals_joint", "--model '" + short_legs + "' --step-length 0.6",
          {"error: --step-length 0.6: hip_r would turn to 1.392 rad at F, the swing of step 2",
           "above its limits_rad [-2, 0.5] (", "short_legs_biped.yaml:78)", "knee_l at 2.758 rad",
           "a smaller --step-length would ease it; --step-length 0.", " fits"});
  refused("gait_refusals_reach", "--model '" + short_legs + "' --step-length 0.7",
          {"error: --step-length 0.7: at F, the swing of step 2 (foot_r)",
           "beyond the leg's reach of 0.600 m", "\n  --step-length 0.", " reaches"});
  refused("gait_refusals_ground", "--landing-height -0.03",
          {"error: --landing-height -0.03: the lowest contact point of foot_l would be 29.5 mm "
           "below the ground at C, the swing of step 1 (foot_l)",
           "(--compression and 1 mm)", "a larger --landing-height would ease it"});
  refused("gait_refusals_paper", "--step-length 0.4",
          {"error: --step-length 0.4: hip_", "above its limits_rad [-2, 0.5]",
           "--step-length 0.385 fits"});
  // What fits is accepted.
  const Outcome ok = run("gait_refusals_ok", "gait" + out + " --step-length 0.385");
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_TRUE(fs::exists(dir / (dir.filename().string() + ".csv")));
}

TEST(Cli, GaitNamesThePlanAfterItsFolderAndKeepsAnEarlierOne) {
  // issue 22, part 6: without --name the plan (its files, its scenario's name and so its
  // results folder) is named after the output folder; an earlier plan there is not overwritten
  // without --force, and the message says which flags go on.
  const fs::path dir = temp_dir("gait_names") / "slow_gait";
  fs::remove_all(dir);
  const Outcome first = run("gait_names", "gait -o '" + dir.string() + "/' --steps 2");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_TRUE(fs::exists(dir / "slow_gait.yaml"));
  EXPECT_TRUE(fs::exists(dir / "slow_gait.csv"));
  EXPECT_NE(slurp(dir / "slow_gait.yaml").find("\nname: slow_gait\n"), std::string::npos);
  const std::string before = slurp(dir / "slow_gait.csv");
  const Outcome again = run("gait_names", "gait -o '" + dir.string() + "' --steps 3");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("the files of an earlier plan (slow_gait.yaml, slow_gait.csv); pass "
                           "--force to overwrite them, or --out another folder"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(slurp(dir / "slow_gait.csv"), before);
  const Outcome forced = run("gait_names", "gait -o '" + dir.string() + "' --steps 3 --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NE(slurp(dir / "slow_gait.csv"), before);
  const Outcome named = run("gait_names", "gait -o '" + dir.string() + "' --name other");
  EXPECT_EQ(named.exit_code, 0) << named.err;
  EXPECT_TRUE(fs::exists(dir / "other.yaml"));
}

}  // namespace
