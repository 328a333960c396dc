// Tests of src/analysis/sweep (variants, rows) and of `bipedsim sweep` as a user runs it:
// identical sweep.csv for any --jobs and under mpirun, bad input exit 2, a failing variant is a
// row. The runs are paper_stand cut to 0.3 s so the suite stays short under the sanitizers.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/sweep.hpp"
#include "core/input_error.hpp"
#include "scenario/runner.hpp"
#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using namespace bipedsim;

const fs::path kRoot = BIPEDSIM_SOURCE_DIR;
const std::string kStand = (kRoot / "examples" / "scenarios" / "paper_stand.yaml").string();
const std::string kShort = "--set duration_s=0.3";

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_dir(const std::string& name) {
  return cli_test::temp_dir("sweep_test", name);
}

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

// Runs `<prefix> bipedsim <args>` in a shell (prefix: e.g. an mpirun command line).
Outcome run(const fs::path& dir, const std::string& args, const std::string& prefix = "") {
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const std::string command = prefix + " '" + BIPEDSIM_EXECUTABLE + "' " + args + " >'" +
                              out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = slurp(out);
  o.err = slurp(err);
  return o;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> cells_of(const std::string& line) {  // no quoted cells expected
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

TEST(SweepVariants, GridIsTheProductWithEndpointsExactAndTheLastKeyFastest) {
  const SweepVariants v = grid_variants({parse_vary("servos.gains.kp=100:300:3", false),
                                         parse_vary("ground.gains.kd=0.1:0.7:7", false)});
  ASSERT_EQ(v.size(), 21U);
  EXPECT_EQ(v.keys, (std::vector<std::string>{"servos.gains.kp", "ground.gains.kd"}));
  EXPECT_EQ(v.values[0], (std::vector<double>{100, 0.1}));
  EXPECT_EQ(v.values[1][0], 100);  // the last key varies fastest
  EXPECT_EQ(v.values[6], (std::vector<double>{100, 0.7}));  // stop exactly, not 0.1 + 6 * 0.1
  EXPECT_EQ(v.values[7], (std::vector<double>{200, 0.1}));
  EXPECT_EQ(v.values[20], (std::vector<double>{300, 0.7}));
  const SweepVariants one = grid_variants({parse_vary("duration_s=0.5:0.5:1", false)});
  ASSERT_EQ(one.size(), 1U);
  EXPECT_EQ(one.values[0][0], 0.5);
}

TEST(SweepVariants, RandomDependsOnSeedAndIndexAloneAndStaysInRange) {
  const std::vector<VaryRange> ranges{parse_vary("servos.gains.kp=200:300", true),
                                      parse_vary("initial.q.z_hip=0.9:1", true)};
  const SweepVariants ten = random_variants(ranges, 10, 42);
  const SweepVariants three = random_variants(ranges, 3, 42);
  const SweepVariants other = random_variants(ranges, 10, 43);
  ASSERT_EQ(ten.size(), 10U);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(ten.values[i], three.values[i]);
  EXPECT_EQ(ten.values, random_variants(ranges, 10, 42).values);
  EXPECT_NE(ten.values, other.values);
  for (const auto& values : ten.values) {
    EXPECT_GE(values[0], 200);
    EXPECT_LT(values[0], 300);
    EXPECT_GE(values[1], 0.9);
    EXPECT_LT(values[1], 1.0);
  }
  double sum = 0;  // uniform: the mean of many draws is near 0.5
  for (std::uint64_t i = 0; i < 10000; ++i) sum += sweep_uniform(7, i, 0);
  EXPECT_NEAR(sum / 10000, 0.5, 0.02);
}

TEST(SweepVariants, BadVaryTextsAndUnknownKeysAreInputErrors) {
  for (const char* text : {"servos.gains.kp", "servos.gains.kp=1:2", "servos.gains.kp=1:2:x",
                           "servos.gains.kp=1:2:0", "servos.gains.kp=1:2:2.5", "=1:2:3",
                           "servos.gains.kp=a:2:3", "servos.gains.kp=1:2:1"})
    EXPECT_THROW(parse_vary(text, false), InputError) << text;
  EXPECT_THROW(parse_vary("servos.gains.kp=1:2:3", true), InputError);  // random: no count
  try {
    parse_vary("servos.gains.kq=1:2:3", false);
    FAIL() << "an unknown key was accepted";
  } catch (const InputError& e) {
    // The library names its own field; the sweep command says --vary (SweepCli below).
    EXPECT_EQ(std::string(e.what()).rfind("ranges servos.gains.kq=1:2:3: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("kq"), std::string::npos) << e.what();
  }
}

TEST(SweepRunner, RunWithoutFilesGivesTheSameFiguresAndWritesNothing) {
  const Scenario s = load_scenario(kStand, {parse_override("duration_s=0.3")});
  const fs::path dir = temp_dir("no_files");
  const RunResult with_files = run_scenario(s, dir / "with");
  const RunResult without = run_scenario(s, dir / "without", {}, RunFiles{false, false});
  EXPECT_FALSE(fs::exists(dir / "without"));
  EXPECT_TRUE(without.log_path.empty());
  EXPECT_EQ(without.rows, with_files.rows);
  ASSERT_EQ(without.joints.size(), with_files.joints.size());
  for (std::size_t i = 0; i < without.joints.size(); ++i) {
    EXPECT_EQ(without.joints[i].torque_peak_abs_Nm, with_files.joints[i].torque_peak_abs_Nm);
    EXPECT_EQ(without.joints[i].tracking_rms_rad, with_files.joints[i].tracking_rms_rad);
  }
  EXPECT_EQ(without.feet[0].max_penetration_m, with_files.feet[0].max_penetration_m);
}

TEST(SweepCli, OneThreadAndTwoThreadsWriteTheSameBytes) {
  const fs::path dir = temp_dir("jobs");
  const std::string common = "sweep '" + kStand + "' " + kShort +
                             " --vary servos.gains.kp=200:300:3 --vary initial.q.z_hip=0.9:0.95:2"
                             " --quiet --out '";
  const Outcome one = run(dir, common + (dir / "one").string() + "' --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const Outcome two = run(dir, common + (dir / "two").string() + "' --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const std::string csv = slurp(dir / "one" / "sweep.csv");
  EXPECT_EQ(csv, slurp(dir / "two" / "sweep.csv"));
  const std::vector<std::string> lines = lines_of(csv);
  ASSERT_EQ(lines.size(), 7U);  // header + 3 x 2 variants
  const std::vector<std::string> header = cells_of(lines[0]);
  EXPECT_EQ(header[0], "variant");
  EXPECT_EQ(header[1], "servos.gains.kp");
  EXPECT_EQ(header[2], "initial.q.z_hip");
  EXPECT_EQ(header[3], "completed");
  EXPECT_EQ(header.back(), "message");
  EXPECT_NE(lines[0].find("ankle_r_torque_peak_abs_Nm"), std::string::npos);
  EXPECT_NE(lines[0].find("foot_l_max_penetration_m"), std::string::npos);
  EXPECT_EQ(lines[0].find("wall"), std::string::npos);  // timing lives elsewhere
  EXPECT_EQ(cells_of(lines[6])[1], "300");
  EXPECT_EQ(cells_of(lines[6])[2], "0.95");
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(cells_of(lines[i])[3], "true");
  EXPECT_TRUE(fs::exists(dir / "one" / "sweep_timing.json"));
  EXPECT_FALSE(fs::exists(dir / "one" / "runs"));  // no per-variant files unless --keep-runs
  EXPECT_NE(one.out.find("6 completed, 0 failed"), std::string::npos) << one.out;
}

TEST(SweepCli, BadVarySyntaxOrUnknownKeyIsExit2BeforeAnythingRuns) {
  const fs::path dir = temp_dir("bad");
  for (const std::string vary : {"servos.gains.kp=200:300", "servos.gains.kp=2:3:x",
                                 "servos.gainz.kp=200:300:3"}) {
    const Outcome o = run(dir, "sweep '" + kStand + "' --vary " + vary + " --out '" +
                                   (dir / "out").string() + "'");
    EXPECT_EQ(o.exit_code, 2) << vary << ": " << o.err;
    EXPECT_NE(o.err.find("--vary " + vary), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "sweep.csv"));
  }
}

TEST(SweepCli, AFailingVariantIsARowAndKeepRunsKeepsEachRun) {
  const fs::path dir = temp_dir("failing");
  // duration_s -0.1 is a bad value; rk4 at 1e-3 s diverges on the paper's stiff ground.
  const Outcome o =
      run(dir, "sweep '" + kStand + "' --vary duration_s=-0.1:0.2:2 --vary integrator.dt_s=2e-5:1e-3:2 "
               "--set integrator.type=rk4 --keep-runs --quiet --out '" + (dir / "out").string() + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::vector<std::string> lines = lines_of(slurp(dir / "out" / "sweep.csv"));
  ASSERT_EQ(lines.size(), 5U);
  for (int i : {1, 2}) {  // duration -0.1: no run
    EXPECT_EQ(cells_of(lines[i])[3], "false") << lines[i];
    EXPECT_NE(lines[i].find("duration_s"), std::string::npos) << lines[i];
  }
  EXPECT_EQ(cells_of(lines[3])[3], "true") << lines[3];   // 0.2 s at 2e-5: completes
  EXPECT_EQ(cells_of(lines[4])[3], "false") << lines[4];  // 0.2 s at 1e-3: diverges
  EXPECT_EQ(cells_of(lines[4])[4], "true") << lines[4];
  EXPECT_NE(o.out.find("1 completed, 3 failed"), std::string::npos) << o.out;
  EXPECT_TRUE(fs::exists(dir / "out" / "runs" / "0002" / "log.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "runs" / "0002" / "summary.json"));
}

TEST(SweepCli, TwoMpiRanksWriteTheSingleProcessBytes) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const fs::path dir = temp_dir("mpi");
  const std::string common = "sweep '" + kStand + "' " + kShort +
                             " --random 5 --seed 3 --vary servos.gains.kp=150:350"
                             " --vary initial.q.z_hip=0.9:1 --jobs 1 --quiet --out '";
  const Outcome single = run(dir, common + (dir / "single").string() + "'");
  ASSERT_EQ(single.exit_code, 0) << single.err;
  // As root mpirun wants both variables; --oversubscribe: two ranks on however few cores.
  // Under AddressSanitizer, leak checking is off for the two ranks alone: Open MPI keeps
  // allocations past MPI_Finalize in plugins it has unloaded by exit, so LeakSanitizer can
  // neither be told which they are nor stay quiet. Every other check stays on, and the
  // single-process run above is leak-checked as usual.
  const std::string asan = std::getenv("ASAN_OPTIONS") ? std::getenv("ASAN_OPTIONS") : "";
  const std::string mpirun =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS='" + asan +
      (asan.empty() ? "" : ":") + "detect_leaks=0' mpirun -n 2 --oversubscribe -x ASAN_OPTIONS";
  const Outcome ranks = run(dir, common + (dir / "ranks").string() + "'", mpirun);
  ASSERT_EQ(ranks.exit_code, 0) << ranks.out << ranks.err;
  EXPECT_NE(ranks.out.find("on 2 ranks"), std::string::npos) << ranks.out;
  EXPECT_EQ(slurp(dir / "single" / "sweep.csv"), slurp(dir / "ranks" / "sweep.csv"));
  EXPECT_EQ(lines_of(slurp(dir / "ranks" / "sweep.csv")).size(), 6U);
}

}  // namespace
