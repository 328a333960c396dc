// The passive command of the bipedsim executable (src/cli/passive_commands), run as a user would:
// its JSON names, its plots, and its errors (exit code 2 with a message naming what is wrong).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using bipedsim::cli_test::Outcome;
using bipedsim::cli_test::slurp;

const fs::path kRoot = BIPEDSIM_SOURCE_DIR;
const std::string kSimplest = (kRoot / "examples" / "models" / "simplest_walker.yaml").string();

fs::path temp_dir(const std::string& name) {
  return bipedsim::cli_test::temp_dir("passive_cli_test", name);
}
Outcome run(const std::string& name, const std::string& args) {
  return bipedsim::cli_test::run("passive_cli_test", name, args);
}

TEST(PassiveCli, JsonNamesTheFixedPointEigenvaluesStabilityPeriodAndLength) {
  const Outcome o = run("json", "passive '" + kSimplest + "' --slope 0.009 --json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  for (const char* key : {"fixed_point", "eigenvalues", "stable", "step_period", "step_length"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"theta_rad", "theta_rate_radps", "phi_rad", "phi_rate_radps"})
    EXPECT_TRUE(j.at("fixed_point").contains(key)) << key;
  EXPECT_NEAR(j.at("fixed_point").at("theta_rad").get<double>(), 0.20031090049483, 1e-4);
  ASSERT_EQ(j.at("eigenvalues").size(), 4u);
  EXPECT_EQ(j.at("eigenvalues")[0].size(), 2u);  // [re, im]
  EXPECT_NEAR(j.at("eigenvalues")[0][0].get<double>(), -0.19, 2e-3);
  EXPECT_TRUE(j.at("stable").get<bool>());
  EXPECT_GT(j.at("step_period").get<double>(), 3.8);
}

TEST(PassiveCli, PlotWritesThePhasePlaneAndTheEigenvaluesAgainstSlope) {
  const fs::path dir = temp_dir("plot");
  const Outcome phase =
      run("phase", "passive '" + kSimplest + "' --plot '" + (dir / "phase").string() + "'");
  ASSERT_EQ(phase.exit_code, 0) << phase.err;
  EXPECT_TRUE(fs::exists(dir / "phase.csv"));
  EXPECT_TRUE(fs::exists(dir / "phase.gp"));
  EXPECT_NE(slurp(dir / "phase.csv").find("leg_angle_rad,leg_rate_radps"), std::string::npos);
  const Outcome eig = run("eig", "passive '" + kSimplest + "' --continue 0.009:0.010:2 --plot '" +
                                     (dir / "eig").string() + "'");
  ASSERT_EQ(eig.exit_code, 0) << eig.err;
  EXPECT_NE(slurp(dir / "eig.csv").find("slope_rad,abs_lambda_1"), std::string::npos);
  EXPECT_NE(eig.out.find("stability is not lost"), std::string::npos) << eig.out;
}

TEST(PassiveCli, TheStanceIntegratorIsChosenByItsFlag) {
  const Outcome rk4 = run("default", "passive '" + kSimplest + "' --json");
  ASSERT_EQ(rk4.exit_code, 0) << rk4.err;
  const Outcome cvode = run("cvode", "passive '" + kSimplest +
                                         "' --integrator '{type: cvode, rtol: 1e-10, atol: 1e-12}'"
                                         " --json");
  ASSERT_EQ(cvode.exit_code, 0) << cvode.err;
  const nlohmann::json a = nlohmann::json::parse(rk4.out), b = nlohmann::json::parse(cvode.out);
  EXPECT_EQ(a.at("integrator").get<std::string>(), "rk4 dt 0.01 s");
  EXPECT_EQ(b.at("integrator").get<std::string>().rfind("cvode rtol 1e-10 atol 1e-12", 0), 0u)
      << b.at("integrator");
  // The two fixed points agree as the library's test says (1.1e-9 measured).
  EXPECT_NEAR(a.at("fixed_point").at("theta_rad").get<double>(),
              b.at("fixed_point").at("theta_rad").get<double>(), 1e-8);
}

TEST(PassiveCli, ABadIntegratorIsAnErrorNamingTheFlag) {
  struct Bad {
    const char* name;
    const char* value;
    const char* says;
  };
  for (const Bad& bad : {Bad{"kind", "{type: rk5, dt_s: 1e-2}", "unknown integrator 'rk5'"},
                         Bad{"negative", "{type: rk4, dt_s: -1}", "must be positive"},
                         Bad{"no_dt", "{type: rk4}", "missing key 'dt_s'"},
                         Bad{"cvode_dt", "{type: cvode, dt_s: 1e-3}", "only for the fixed-step"},
                         Bad{"key", "{typo: rk4}", "unknown key 'typo'"},
                         Bad{"yaml", "[1, 2", "not valid YAML"}}) {
    const Outcome o =
        run(std::string("bad_") + bad.name,
            "passive '" + kSimplest + "' --integrator '" + std::string(bad.value) + "'");
    EXPECT_EQ(o.exit_code, 2) << bad.name << ": " << o.err;
    EXPECT_NE(o.err.find("--integrator"), std::string::npos) << bad.name << ": " << o.err;
    EXPECT_NE(o.err.find(bad.says), std::string::npos) << bad.name << ": " << o.err;
  }
}

TEST(PassiveCli, BadInputsAreClearErrors) {
  const Outcome flat = run("flat", "passive '" + kSimplest + "' --slope 0");
  EXPECT_EQ(flat.exit_code, 2);
  EXPECT_NE(flat.err.find("out of range"), std::string::npos) << flat.err;
  const Outcome steep = run("steep", "passive '" + kSimplest + "' --continue 0.01:2:3");
  EXPECT_EQ(steep.exit_code, 2);
  EXPECT_NE(steep.err.find("--continue"), std::string::npos) << steep.err;
  const std::string paper = (kRoot / "examples" / "models" / "paper_biped.yaml").string();
  const Outcome biped = run("biped", "passive '" + paper + "'");
  EXPECT_EQ(biped.exit_code, 2);
  EXPECT_NE(biped.err.find("not a two-legged passive walker"), std::string::npos) << biped.err;
  // The scenario key of the slope ground is range-checked too, naming the key.
  const std::string stand = (kRoot / "examples" / "scenarios" / "paper_stand.yaml").string();
  const Outcome slope = run("slope", "run '" + stand + "' --set ground.slope_rad=1.0 --out '" +
                                         temp_dir("slope_out").string() + "' --no-report");
  EXPECT_EQ(slope.exit_code, 2);
  EXPECT_NE(slope.err.find("ground.slope_rad"), std::string::npos) << slope.err;
}

}  // namespace
