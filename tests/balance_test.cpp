// `controller: {type: balance}` (issue 20, part 3; docs/controllers.md): standing, the paper's
// robot with the paper's servo gains holds 10 N·s pushes forward and backward without a step; a
// push the ankles cannot hold (it falls with stepping switched off) is recovered by a capture
// step, after which it stands again on both feet; the same on a second biped of the paper's
// topology; 20 N·s pushes (the target) are recovered by stepping on both robots, and
// every push up to it is survived; the capture point it steers by is the LIPM's closed form from
// the sensors; bad parameters are exit-2 errors naming the key. docs/controllers.md has the
// measured limits.
//
// "Fell" is the project's: the run's summary says `"fell": true` when at a logged sample the hip
// was below fall.min_hip_height_m or |pitch| above fall.max_pitch_rad (src/scenario/runner.cpp,
// docs/scenario_format.md#fall); these scenarios set 0.6 m and 0.5 rad, as zmp_walk_test does.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "biped_model_text.hpp"
#include "cli_run.hpp"
#include "control/biped_kinematics.hpp"
#include "control/zmp_preview.hpp"
#include "dynamics/dynamics.hpp"
#include "io/csv.hpp"
#include "model/model.hpp"

namespace {

namespace fs = std::filesystem;
using bipedsim::cli_test::Outcome;
using bipedsim::cli_test::slurp;
using bipedsim::biped_model_text::long_legged_model;  // the second biped of zmp_walk_test

using bipedsim::biped_model_text::kPaperModel;

// The stand as the log shows it.
struct Stand {
  int exit_code = -1;
  bool fell = true;
  int liftoffs = 0;             // a foot's contact signal switched off (a step's start)
  int touchdowns = 0;           // and back on
  bool both_feet_down = false;  // at the end: both signals on, both feet in contact
  double end_pitch_rad = 1e9, max_pitch_rad = 0.0, end_hip_m = 0.0, end_hip_rate_mps = 1e9;
  double end_feet_apart_m = 1e9;  // |ankle_l x − ankle_r x| at the end
  std::string err;
};

// The ankles' x at a row of the log, by the model's forward kinematics.
double ankles_apart_m(const bipedsim::Model& model, const bipedsim::CsvTable& log, size_t row) {
  bipedsim::VecX q = bipedsim::VecX::Zero(model.nq());
  for (int i = 0; i < model.nq(); ++i) q[i] = log.column(model.coordinate_names()[i])[row];
  bipedsim::DynamicsData data(model);
  bipedsim::forward_kinematics(model, q, bipedsim::VecX(), data);
  const auto ankle_x = [&](const char* joint) {
    const int link = model.joint_coordinate(joint);
    return bipedsim::point_position(data, link, bipedsim::Vec2::Zero()).x();
  };
  return std::abs(ankle_x("ankle_l") - ankle_x("ankle_r"));
}

// Writes the model and a stand of duration_s (the hip at z_hip, all angles 0) with a push of
// force_N on the torso, 0.25 m above its bottom, from 1.5 s for push_s; runs it; reads the log.
Stand stand(const std::string& name, const std::string& model_text, double force_N,
            const std::string& controller = "{type: balance}", const std::string& z_hip = "0.85",
            double push_s = 0.2, const std::string& duration_s = "6") {
  const fs::path dir = bipedsim::cli_test::temp_dir("balance_test", name);
  std::ofstream(dir / "model.yaml") << model_text;
  std::ofstream(dir / "stand.yaml")
      << "model: model.yaml\nduration_s: " + duration_s + "\noutput: {rate_hz: 200}\n"
         "initial: {q: {z_hip: " + z_hip + "}}\nfall: {min_hip_height_m: 0.6, max_pitch_rad: "
         "0.5}\ncontroller: " + controller + "\n" +
             fmt::format("pushes: [{{body: torso, point_m: [0, 0.25], force_N: [{}, 0], "
                         "start_s: 1.5, end_s: {}}}]\n",
                         force_N, 1.5 + push_s);
  const Outcome o = bipedsim::cli_test::run(
      "balance_test", name, "run '" + (dir / "stand.yaml").string() + "' -o '" +
                                (dir / "out").string() + "' --no-report -q");
  Stand s;
  s.exit_code = o.exit_code;
  s.err = o.err;
  if (o.exit_code != 0) return s;
  s.fell = slurp(dir / "out" / "summary.json").find("\"fell\": false") == std::string::npos;
  const bipedsim::CsvTable log = bipedsim::read_csv_table(dir / "out" / "log.csv");
  const auto& pitch = log.column("pitch");
  const size_t end = pitch.size() - 1;
  s.both_feet_down = true;
  for (const char* foot : {"foot_l", "foot_r"}) {
    const auto& signal = log.column(std::string(foot) + "_signal");
    for (size_t i = 1; i < signal.size(); ++i) {
      s.liftoffs += signal[i - 1] == 1 && signal[i] == 0;
      s.touchdowns += signal[i - 1] == 0 && signal[i] == 1;
    }
    s.both_feet_down = s.both_feet_down && signal[end] == 1 &&
                       log.column(std::string(foot) + "_contact")[end] == 1;
  }
  for (const double p : pitch) s.max_pitch_rad = std::max(s.max_pitch_rad, std::abs(p));
  s.end_pitch_rad = pitch[end];
  s.end_hip_m = log.column("z_hip")[end];
  s.end_hip_rate_mps = log.column("x_hip_rate")[end];
  s.end_feet_apart_m =
      ankles_apart_m(bipedsim::load_model_from_string(model_text, "model.yaml"), log, end);
  return s;
}

// Held without a step: no foot left the ground, it did not fall, it ends upright on both feet.
void expect_held(const Stand& s, const std::string& what) {
  ASSERT_EQ(s.exit_code, 0) << what << ": " << s.err;
  EXPECT_FALSE(s.fell) << what;
  EXPECT_EQ(s.liftoffs, 0) << what;
  EXPECT_TRUE(s.both_feet_down) << what;
  EXPECT_LT(std::abs(s.end_pitch_rad), 0.05) << what;
}

// Recovered by stepping: with stepping switched off (step_margin_m: 10 m, which ξ never leaves)
// the same push fells it; with it, it takes a capture step (the other foot closes beside it,
// perhaps after a second step: measured 2 to 5 liftoffs), does not fall, and ends standing at
// 7 s (the close waits for ξ to rest on the staying sole: at 6 s the second biped was still
// stepping after 100 N): both feet down and overlapping by more than half a sole (measured
// 0.7-9.6 cm apart: the closing foot lands where it came down), the torso upright within 0.1 rad
// (measured |pitch| <= 0.004 rad) and at rest (hip speed < 0.02 m/s; measured <= 0.009 m/s),
// with and without the integrator's solve changed at round-off.
void expect_stepped_and_stood(const std::string& name, const std::string& model, double force_N,
                              const std::string& z_hip, double push_s = 0.2) {
  const Stand held = stand(name + "_no_step", model, force_N, "{type: balance, step_margin_m: 10}",
                           z_hip, push_s);
  ASSERT_EQ(held.exit_code, 0) << name << ": " << held.err;
  EXPECT_TRUE(held.fell) << name << ": the ankles and hips alone hold it";
  EXPECT_EQ(held.liftoffs, 0) << name;
  const Stand s = stand(name, model, force_N, "{type: balance}", z_hip, push_s, "7");
  ASSERT_EQ(s.exit_code, 0) << name << ": " << s.err;
  EXPECT_FALSE(s.fell) << name;
  EXPECT_GE(s.liftoffs, 2) << name;
  EXPECT_EQ(s.touchdowns, s.liftoffs) << name;
  EXPECT_TRUE(s.both_feet_down) << name;
  EXPECT_LT(s.end_feet_apart_m, 0.125) << name;
  EXPECT_LT(std::abs(s.end_pitch_rad), 0.1) << name;
  EXPECT_LT(std::abs(s.end_hip_rate_mps), 0.02) << name;
}

TEST(Balance, PaperRobotHoldsTenNewtonSecondsWithoutAStep) {
  const std::string model = slurp(kPaperModel);
  expect_held(stand("hold_forward", model, 50), "50 N forward for 0.2 s");
  expect_held(stand("hold_backward", model, -50), "50 N backward for 0.2 s");
}

// 66 N for 0.2 s (13.2 N·s) forward and backward: beyond what the ankles and hips hold
// (measured without a step: 63 N forward and 61 N backward held, 64 N and -62 N fell).
TEST(Balance, PaperRobotStepsWhenTheAnklesCannotHoldAndStandsAgain) {
  const std::string model = slurp(kPaperModel);
  expect_stepped_and_stood("step_forward", model, 66, "0.85");
  expect_stepped_and_stood("step_backward", model, -66, "0.85");
}

// The target: 20 N·s with a step, 100 N for 0.2 s forward and backward, and as a
// shorter push, -200 N for 0.1 s and 180 N forward (measured every 0.5 N, docs/controllers.md:
// every push survived to 102 N and -108.5 N for 0.2 s, to 180.5 N and -200 N for 0.1 s).
TEST(Balance, PaperRobotRecoversFromTwentyNewtonSecondsByStepping) {
  const std::string model = slurp(kPaperModel);
  expect_stepped_and_stood("twenty_forward", model, 100, "0.85");
  expect_stepped_and_stood("twenty_backward", model, -100, "0.85");
  expect_stepped_and_stood("twenty_short_backward", model, -200, "0.85", 0.1);
  expect_stepped_and_stood("eighteen_short_forward", model, 180, "0.85", 0.1);
}

// Every push between 12 and 20 N·s (60 to 100 N for 0.2 s, 10 N apart) either way is survived:
// the limit is not one lucky force.
TEST(Balance, PaperRobotSurvivesEveryPushUpToTwentyNewtonSeconds) {
  const std::string model = slurp(kPaperModel);
  for (const double force_N : {60.0, 70.0, 80.0, 90.0, -60.0, -70.0, -80.0, -90.0}) {
    const Stand s = stand(fmt::format("survive_{}", force_N), model, force_N);
    ASSERT_EQ(s.exit_code, 0) << force_N << ": " << s.err;
    EXPECT_FALSE(s.fell) << force_N << " N for 0.2 s";
    EXPECT_TRUE(s.both_feet_down) << force_N;
  }
}

// Every push from from_N to to_N, 0.5 N apart, for push_s: survived. The recovery's outcome had
// been chaotic in these bands (at 0.5 N resolution falls scattered among survivals, and a
// round-off-level change of the integrator's linear solve moved them; docs/controllers.md); a
// band, not one force, checks that it no longer hangs on a hair. The end state is checked by
// expect_stepped_and_stood at single forces: in a band some runs still take a step near 6 s.
void expect_band_survived(const std::string& name, const std::string& model,
                          const std::string& z_hip, double from_N, double to_N, double push_s) {
  for (double force_N = from_N; force_N <= to_N + 1e-9; force_N += 0.5) {
    const Stand s = stand(fmt::format("{}_{}", name, force_N), model, force_N, "{type: balance}",
                          z_hip, push_s);
    ASSERT_EQ(s.exit_code, 0) << name << " " << force_N << ": " << s.err;
    EXPECT_FALSE(s.fell) << name << ": " << force_N << " N for " << push_s << " s";
  }
}

// 18.6-20 N·s as 0.2 s pushes (93-100 N forward, 97-100 N backward) and as 0.1 s pushes
// (176-180 N forward, 198-200 N backward), every 0.5 N, on one robot standing at z_hip.
void expect_bands_near_twenty_survived(const std::string& prefix, const std::string& model,
                                       const std::string& z_hip) {
  expect_band_survived(prefix + "band_forward", model, z_hip, 93, 100, 0.2);
  expect_band_survived(prefix + "band_backward", model, z_hip, -100, -97, 0.2);
  expect_band_survived(prefix + "band_short_forward", model, z_hip, 176, 180, 0.1);
  expect_band_survived(prefix + "band_short_backward", model, z_hip, -200, -198, 0.1);
}

// Before the fixes of docs/controllers.md 93 N forward fell here, and with the integrator's
// solve changed at round-off 93.5, 96.5, 97, 99.5, 177, 178 and 180 N. 181 N for 0.1 s still
// falls (docs/controllers.md).
TEST(Balance, PaperRobotSurvivesEveryHalfNewtonNearTwentyNewtonSeconds) {
  expect_bands_near_twenty_survived("", slurp(kPaperModel), "0.85");
}

// The same bands on the second biped (before the fixes 176 and 177 N for 0.1 s fell here).
TEST(Balance, AnotherBipedSurvivesEveryHalfNewtonNearTwentyNewtonSeconds) {
  expect_bands_near_twenty_survived("long_", long_legged_model(), "0.95");
}

// The controller's parameters as for the paper's robot: its heights, reach and feet follow
// the model.
TEST(Balance, AnotherBipedOfThePapersTopologyHoldsAndSteps) {
  const std::string model = long_legged_model();
  expect_held(stand("long_hold_forward", model, 50, "{type: balance}", "0.95"),
              "long legs, 10 N·s");
  expect_held(stand("long_hold_backward", model, -50, "{type: balance}", "0.95"),
              "long legs, -10 N·s");
  expect_stepped_and_stood("long_step_forward", model, 66, "0.95");
  expect_stepped_and_stood("long_step_backward", model, -66, "0.95");
}

// 20 N·s on the second biped: 100 N for 0.2 s forward and backward, and -200 N for 0.1 s and
// 180 N forward (measured every 0.5 N: to 115 N, 105 N with the integrator's solve changed at
// round-off, and -109.5 N for 0.2 s; to 180.5 N and -200 N for 0.1 s).
TEST(Balance, AnotherBipedRecoversFromTwentyNewtonSecondsByStepping) {
  const std::string model = long_legged_model();
  expect_stepped_and_stood("long_twenty_forward", model, 100, "0.95");
  expect_stepped_and_stood("long_twenty_backward", model, -100, "0.95");
  expect_stepped_and_stood("long_twenty_short_backward", model, -200, "0.95", 0.1);
  expect_stepped_and_stood("long_eighteen_short_forward", model, 180, "0.95", 0.1);
}

// The capture point the controller steers by, from what the sensors give (joint angles and
// rates, pelvis pitch and rate; not the base's position or velocity), against the closed form
// ξ = x + ẋ/ω, ω = √(g/z), from the model's CoM and its velocity in the world with the stance
// ankle at rest (the base's velocity solved for it), x and z taken from that ankle and the sole.
TEST(Balance, CapturePointIsTheClosedFormFromTheSensors) {
  const auto model = std::make_shared<const bipedsim::Model>(bipedsim::load_model(kPaperModel.string()));
  const bipedsim::ControllerJoints joints{
      {"hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"}, {"foot_l", "foot_r"}};
  const bipedsim::BipedKinematics biped = bipedsim::biped_kinematics(model, joints, "balance");
  const double angle[6] = {-0.3, 0.5, -0.15, 0.1, 0.2, -0.25};
  const double rate[6] = {0.8, -1.1, 0.4, -0.6, 0.9, 0.3};
  for (const double pitch : {0.0, 0.12, -0.2}) {
    bipedsim::VecX q = bipedsim::VecX::Zero(model->nq()), qd = q;
    q[biped.base_x] = 1.7;  // anywhere: no sensor sees it
    q[biped.base_z] = 0.8;
    q[biped.base_pitch] = pitch;
    qd[biped.base_pitch] = -0.7;
    for (int s = 0; s < 6; ++s) {
      q[model->joint_coordinate(joints.joints[s])] = angle[s];
      qd[model->joint_coordinate(joints.joints[s])] = rate[s];
    }
    bipedsim::DynamicsData data(*model);
    const int ankle = biped.legs[0].q[2];
    bipedsim::forward_kinematics(*model, q, qd, data);
    const bipedsim::Vec2 drift = bipedsim::point_velocity(data, ankle, bipedsim::Vec2::Zero());
    qd[biped.base_x] = -drift.x();  // the base's translation moves every point alike
    qd[biped.base_z] = -drift.y();
    bipedsim::forward_kinematics(*model, q, qd, data);
    ASSERT_LT(bipedsim::point_velocity(data, ankle, bipedsim::Vec2::Zero()).norm(), 1e-12);
    const bipedsim::Vec2 at = bipedsim::point_position(data, ankle, bipedsim::Vec2::Zero());
    const double x = bipedsim::center_of_mass(*model, data).x() - at.x();
    const double z =
        bipedsim::center_of_mass(*model, data).y() - at.y() + biped.legs[0].ankle_height_m;
    const double xdot = bipedsim::center_of_mass_velocity(*model, data).x();
    const double closed_form = x + xdot / std::sqrt(model->gravity_mps2() / z);

    std::vector<double> angles(angle, angle + 6), rates(rate, rate + 6);
    bipedsim::SensorReadings r;
    r.joint_angle_rad = angles;
    r.joint_rate_radps = rates;
    r.pelvis_pitch_rad = pitch;
    r.pelvis_rate_radps = -0.7;
    const bipedsim::BipedComEstimate e = bipedsim::estimate_com(biped, r, 0);
    const double height = e.com_m.y() + biped.legs[0].ankle_height_m;
    EXPECT_NEAR(height, z, 1e-12);
    const double xi = bipedsim::capture_point_m(
        {e.com_m.x(), e.com_velocity_mps.x()},
        bipedsim::lipm_time_constant_s(height, model->gravity_mps2()));
    EXPECT_NEAR(xi, closed_form, 1e-12) << "pitch " << pitch;
    EXPECT_GT(std::abs(xi - x), 0.05);  // the rates matter here
  }
}

TEST(Balance, BadParametersNameTheKey) {
  const struct {
    const char* controller;
    const char* says;
  } cases[] = {
      {"{type: balance, step_time_s: -1}", "'controller.step_time_s': -1 must be > 0"},
      {"{type: balance, settle_s: 0}", "'controller.settle_s': 0 must be > 0"},
      {"{type: balance, max_step_m: 1.2}", "'controller.max_step_m': 1.2 m: the legs cannot reach"},
      {"{type: balance, com_height_m: 0.8}", "'controller.com_height_m': 0.8 m: the legs cannot"},
      {"{type: balance, ankle_gain: -0.5}", "'controller.ankle_gain': -0.5 must be >= 0"},
      {"{type: balance, max_pitch_rad: 1.5}", "'controller.max_pitch_rad': 1.5 must be < 1 rad"},
      {"{type: balance, step_margin_m: -0.2}", "'controller.step_margin_m': -0.2 m must be >"},
      {"{type: balance, step_time_s: 0.04}", "'controller.step_time_s': 0.04 s must be longer"},
      {"{type: balance, close_time_s: 0.04}", "'controller.close_time_s': 0.04 s must be longer"},
      {"{type: balance, close_time_s: -1}", "'controller.close_time_s': -1 must be > 0"},
      {"{type: balance, rate_filter_s: -0.01}", "'controller.rate_filter_s': -0.01 must be > 0"},
      {"{type: balance, step_lookahead_s: -0.1}", "'controller.step_lookahead_s': -0.1 must be >= 0"},
      {"{type: balance, sag_time_s: -1}", "'controller.sag_time_s': -1 must be >= 0"},
      {"{type: balance, ankle_gian: 1}", "(did you mean 'ankle_gain'?)"},
      {"{type: balanse}", "unknown controller type 'balanse' (did you mean 'balance'?)"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const Stand s = stand("bad" + std::to_string(i++), slurp(kPaperModel), 0, c.controller);
    EXPECT_EQ(s.exit_code, 2) << c.controller;
    EXPECT_NE(s.err.find(c.says), std::string::npos) << c.controller << ": " << s.err;
    EXPECT_NE(s.err.find("stand.yaml:6:"), std::string::npos) << s.err;
  }
}

}  // namespace
