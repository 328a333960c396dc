// The gait generator (src/analysis/gait.hpp): its keyframes put the feet where the parameters
// say, it refuses bad parameters, its CSV and scenario read back. That the default gait walks:
// tests/walk_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "analysis/gait.hpp"
#include "contact/ground_contact.hpp"
#include "dynamics/dynamics.hpp"
#include "core/input_error.hpp"
#include "model/model.hpp"
#include "scenario/scenario.hpp"
#include "cli_run.hpp"

namespace bipedsim {
namespace {

std::shared_ptr<const Model> paper_model() {
  return std::make_shared<const Model>(
      load_model(std::string(BIPEDSIM_SOURCE_DIR) + "/examples/models/paper_biped.yaml"));
}

// Another biped of the same topology: longer thighs, shorter calves, hips below and behind the
// base point, a higher ankle and a shorter sole. Nothing of 0.4 m or 0.05 m in it.
Model other_biped() {
  ModelBuilder b("other_biped");
  b.body("pelvis", 6.0, {0.0, 0.05}, 0.01).body("torso", 8.0, {0.0, 0.2}, 0.1);
  for (const std::string s : {"l", "r"}) {
    b.body("thigh_" + s, 4.0, {0.0, -0.22}, 0.07)
        .body("calf_" + s, 3.0, {0.0, -0.18}, 0.04)
        .body("foot_" + s, 0.8, {0.05, -0.03}, 0.004);
  }
  b.planar("base", "world", "pelvis").weld("torso_weld", "pelvis", "torso", {0.0, 0.1});
  for (const std::string s : {"l", "r"}) {
    b.revolute("hip_" + s, "pelvis", "thigh_" + s, {-0.01, -0.03})
        .revolute("knee_" + s, "thigh_" + s, "calf_" + s, {0.0, -0.45})
        .revolute("ankle_" + s, "calf_" + s, "foot_" + s, {0.0, -0.36});
    b.point("heel_" + s, "foot_" + s, {-0.04, -0.07})
        .point("center_" + s, "foot_" + s, {0.05, -0.07}, true)
        .point("toe_" + s, "foot_" + s, {0.15, -0.07});
  }
  return b.build();
}

struct FootPose {
  double ankle_x = 0.0;
  double sole_min_z = 0.0, sole_max_z = 0.0;  // over its contact points
  double angle = 0.0;                         // world angle of the foot
};

FootPose foot_pose(const Model& model, const Gait& gait, const VecX& q, int foot) {
  DynamicsData data(model);
  forward_kinematics(model, q, VecX(), data);
  const ContactLayout layout = make_contact_layout(model);
  FootPose pose;
  const int link = gait.legs[foot].ankle;  // the foot's link is its ankle's coordinate
  pose.ankle_x = point_position(data, link, Vec2::Zero()).x();
  pose.angle = link_angle(data, link);
  pose.sole_min_z = 1e9;
  pose.sole_max_z = -1e9;
  for (int p : layout.feet[foot].points) {
    const auto& at = layout.points[p].at;
    const double z = point_position(data, at.link, at.position_m).y();
    pose.sole_min_z = std::min(pose.sole_min_z, z);
    pose.sole_max_z = std::max(pose.sole_max_z, z);
  }
  return pose;
}

size_t keyframe_at(const Gait& gait, double t) {
  for (size_t k = 0; k < gait.time_s.size(); ++k)
    if (std::abs(gait.time_s[k] - t) < 1e-9) return k;
  ADD_FAILURE() << "no keyframe at t = " << t;
  return 0;
}

void expect_feet_where_parameters_say(const Model& model, const GaitParameters& p,
                                      const std::string& what) {
  const Gait gait = make_gait(model, p);
  ASSERT_EQ(gait.steps.size(), static_cast<size_t>(p.steps)) << what;
  // The keyframes are the trajectory's rows, and the planned q holds them.
  const auto& coords = model.actuated_coordinates();
  for (size_t k = 0; k < gait.time_s.size(); ++k)
    for (size_t j = 0; j < coords.size(); ++j) {
      ASSERT_DOUBLE_EQ(gait.rows[k][j], gait.planned_q[k][coords[j]]);
      ASSERT_DOUBLE_EQ(gait.trajectory.angles_rad(static_cast<int>(j))[k], gait.rows[k][j]);
    }
  // Both soles flat at every keyframe.
  for (size_t k = 0; k < gait.time_s.size(); ++k)
    for (int f = 0; f < 2; ++f) {
      const FootPose pose = foot_pose(model, gait, gait.planned_q[k], f);
      ASSERT_NEAR(pose.angle, 0.0, 1e-9) << what << " foot " << f << " t " << gait.time_s[k];
      ASSERT_NEAR(pose.sole_max_z - pose.sole_min_z, 0.0, 1e-9) << what;
    }
  const double depth = -p.stance_compression_m;
  for (size_t i = 0; i < gait.steps.size(); ++i) {
    const GaitStep& s = gait.steps[i];
    EXPECT_EQ(s.swing_foot, i % 2 == 0 ? p.first_swing_foot : 1 - p.first_swing_foot);
    EXPECT_NEAR(s.to_x_m - s.stance_x_m, p.step_length_m, 1e-12) << what;  // step length
    EXPECT_NEAR(s.touchdown_s - s.liftoff_s, p.step_time_s - p.double_support_s, 1e-9);
    // At liftoff: both soles on the ground (the stance one pressed in by the compression),
    // ankles where the plan has them.
    const size_t k0 = keyframe_at(gait, s.liftoff_s);
    const FootPose stance0 = foot_pose(model, gait, gait.planned_q[k0], s.stance_foot);
    const FootPose swing0 = foot_pose(model, gait, gait.planned_q[k0], s.swing_foot);
    EXPECT_NEAR(stance0.sole_min_z, depth, 1e-9) << what << " step " << i;
    EXPECT_NEAR(swing0.sole_min_z, depth, 1e-9) << what << " step " << i;
    EXPECT_NEAR(stance0.ankle_x, s.stance_x_m, 1e-9) << what;
    EXPECT_NEAR(swing0.ankle_x, s.from_x_m, 1e-9) << what;
    // Through the swing the stance sole stays put and the swing sole clears the ground by
    // clearance_m at its highest.
    double highest = -1e9;
    for (size_t k = k0; gait.time_s[k] <= s.touchdown_s + 1e-9; ++k) {
      const FootPose stance = foot_pose(model, gait, gait.planned_q[k], s.stance_foot);
      EXPECT_NEAR(stance.sole_min_z, depth, 1e-9) << what;
      EXPECT_NEAR(stance.ankle_x, s.stance_x_m, 1e-9) << what;
      highest = std::max(highest, foot_pose(model, gait, gait.planned_q[k], s.swing_foot).sole_min_z);
    }
    EXPECT_NEAR(highest, p.clearance_m, 0.003) << what << " step " << i;
    // At the planned touchdown the swing sole is landing_height_m above the ground, one step
    // ahead of the stance ankle.
    const size_t k1 = keyframe_at(gait, s.touchdown_s);
    const FootPose landed = foot_pose(model, gait, gait.planned_q[k1], s.swing_foot);
    EXPECT_NEAR(landed.sole_min_z, p.landing_height_m, 1e-9) << what;
    EXPECT_NEAR(landed.ankle_x, s.to_x_m, 1e-9) << what;
  }
  // Every swing has its signal off at liftoff and back on signal_lead_s before touchdown.
  ASSERT_EQ(gait.events.size(), 2 * gait.steps.size());
  for (const GaitStep& s : gait.steps) {
    int found = 0;
    for (const auto& e : gait.events) {
      if (e.foot != s.swing_foot) continue;
      if (!e.on && std::abs(e.time_s - (s.liftoff_s + p.signal_off_delay_s)) < 1e-9) ++found;
      if (e.on && std::abs(e.time_s - (s.touchdown_s - p.signal_lead_s)) < 1e-9) ++found;
    }
    EXPECT_EQ(found, 2) << what;
  }
  // The run starts with the soles drop_height_m above the ground, everything else straight.
  EXPECT_NEAR(foot_pose(model, gait, gait.initial_q, 0).sole_min_z, p.drop_height_m, 1e-12);
  EXPECT_NEAR(foot_pose(model, gait, gait.initial_q, 1).sole_min_z, p.drop_height_m, 1e-12);
  EXPECT_GT(gait.duration_s, gait.steps.back().touchdown_s);
}

TEST(Gait, KeyframesPutTheFeetWhereTheParametersSay) {
  expect_feet_where_parameters_say(*paper_model(), GaitParameters{}, "paper defaults");
  GaitParameters p;
  p.step_length_m = 0.3;
  p.clearance_m = 0.06;
  p.stance_compression_m = 0.0;
  p.landing_height_m = 0.0;
  p.steps = 3;
  p.first_swing_foot = 1;
  expect_feet_where_parameters_say(*paper_model(), p, "paper, longer steps");
}

TEST(Gait, WorksForAnotherBipedOfTheSameTopology) {
  const Model other = other_biped();
  GaitParameters p;
  p.step_length_m = 0.25;
  expect_feet_where_parameters_say(other, p, "other biped");
  // Its standing height comes from its own links: 0.03 + 0.45 + 0.36 + 0.07.
  const Gait gait = make_gait(other, p);
  EXPECT_NEAR(gait.initial_q[gait.base_z], 0.91 + p.drop_height_m, 1e-12);
}

TEST(Gait, WritesACsvThatReadsBack) {
  const auto model = paper_model();
  const Gait gait = make_gait(*model, GaitParameters{});
  const std::string path =
      (std::filesystem::temp_directory_path() / "bipedsim_gait_test.csv").string();
  write_trajectory_csv(gait, path);
  const Trajectory back = load_trajectory(path, std::nullopt, model.get());
  std::filesystem::remove(path);
  EXPECT_EQ(back.interpolation(), Interpolation::linear);
  ASSERT_EQ(back.rows(), gait.time_s.size());
  ASSERT_EQ(back.joints(), gait.joints);
  for (size_t k = 0; k < back.rows(); ++k) {
    ASSERT_NEAR(back.time_s()[k], gait.time_s[k], 1e-12);
    for (int c = 0; c < back.columns(); ++c) ASSERT_NEAR(back.angles_rad(c)[k], gait.rows[k][c], 5e-7);
  }
  const std::string text = trajectory_csv(gait);
  EXPECT_NE(text.find("# units: rad"), std::string::npos);
  EXPECT_NE(text.find("foot_l, off"), std::string::npos);
  EXPECT_NE(text.find("duration_s"), std::string::npos);
}

// The CSV's `# parameters:` block reads back into the parameters that wrote it (the gait.<name>
// keys of sweep and optimize start from it); a trajectory without the block has no gait.
TEST(Gait, ParameterBlockReadsBack) {
  const auto model = paper_model();
  GaitParameters p;
  p.step_length_m = 0.1875;
  p.steps = 3;
  p.signal_lead_s = 0.0125;
  p.toe_roll_rad = 0.05;  // optional: written because it is not 0
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "bipedsim_gait_params";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "walk.csv";
  write_trajectory_csv(make_gait(*model, p), path.string());
  const std::optional<GaitParameters> back = read_gait_parameters(path);
  ASSERT_TRUE(back.has_value());
  for (const GaitParameterField& field : gait_parameter_fields())
    EXPECT_EQ(gait_parameter(*back, field), gait_parameter(p, field)) << field.name;
  EXPECT_EQ(gait_parameter_fields().size(), 23u);  // every field of GaitParameters but the foot

  std::ofstream(dir / "plain.csv") << "time,hip_l\n0,0\n1,0.1\n";
  EXPECT_FALSE(read_gait_parameters(dir / "plain.csv").has_value());
  std::ofstream(dir / "cut.csv") << "# parameters: step_length_m 0.2\ntime,hip_l\n0,0\n";
  EXPECT_THROW(read_gait_parameters(dir / "cut.csv"), InputError);  // names the missing ones
  std::ofstream(dir / "odd.csv") << "# parameters: step_lenght_m 0.2\ntime,hip_l\n0,0\n";
  EXPECT_THROW(read_gait_parameters(dir / "odd.csv"), InputError);
  std::filesystem::remove_all(dir);
}

TEST(Gait, BadParametersAreInputErrors) {
  const auto model = paper_model();
  auto bad = [&](auto change, const char* what) {
    GaitParameters p;
    change(p);
    EXPECT_THROW(make_gait(*model, p), InputError) << what;
  };
  bad([](GaitParameters& p) { p.step_time_s = 0.0; }, "zero step time");
  bad([](GaitParameters& p) { p.step_time_s = -0.4; }, "negative step time");
  bad([](GaitParameters& p) { p.step_time_s = std::nan(""); }, "NaN step time");
  bad([](GaitParameters& p) { p.step_length_m = 0.0; }, "zero step length");
  bad([](GaitParameters& p) { p.step_length_m = 2.0; }, "a step the legs cannot reach");
  bad([](GaitParameters& p) { p.clearance_m = -0.01; }, "negative clearance");
  bad([](GaitParameters& p) { p.steps = 0; }, "no steps");
  bad([](GaitParameters& p) { p.double_support_s = p.step_time_s; }, "no single support");
  bad([](GaitParameters& p) { p.double_support_s = -0.1; }, "negative double support");
  bad([](GaitParameters& p) { p.stand_time_s = 0.1; }, "moving before the drop has landed");
  bad([](GaitParameters& p) { p.drop_height_m = -0.1; }, "negative drop");
  bad([](GaitParameters& p) { p.landing_height_m = p.clearance_m; }, "landing above clearance");
  bad([](GaitParameters& p) { p.signal_lead_s = 1.0; }, "signal never off");
  bad([](GaitParameters& p) { p.keyframe_interval_s = 0.0; }, "zero keyframe interval");
  bad([](GaitParameters& p) { p.hip_speed_ratio = 0.0; }, "zero hip speed");
  bad([](GaitParameters& p) { p.first_swing_foot = 2; }, "a third foot");
  bad([](GaitParameters& p) { p.toe_roll_rad = -0.1; }, "a negative toe roll");
  bad([](GaitParameters& p) { p.toe_roll_rad = 1.0; }, "a toe roll past the toe");
  bad([](GaitParameters& p) { p.torso_lean_rad = 2.0; }, "lying down");
  // A model that is not a biped.
  const Model pendulum =
      load_model(std::string(BIPEDSIM_SOURCE_DIR) + "/examples/models/triple_pendulum.yaml");
  EXPECT_THROW(make_gait(pendulum, GaitParameters{}), InputError);
}

// The scenario it writes loads and runs the gait: its trajectory, the drop pose, the signals.
TEST(Gait, WritesAScenarioThatLoads) {
  const auto model = paper_model();
  const std::string model_file = std::string(BIPEDSIM_SOURCE_DIR) + "/examples/models/paper_biped.yaml";
  const Gait gait = make_gait(*model, GaitParameters{});
  const auto dir = cli_test::temp_dir("gait_test", "files");
  const GaitFiles files = write_gait_files(*model, gait, model_file, dir / "sub", "mywalk");
  EXPECT_EQ(files.scenario.filename(), "mywalk.yaml");
  const Scenario s = load_scenario(files.scenario);
  EXPECT_EQ(s.name, "mywalk");
  EXPECT_EQ(std::filesystem::canonical(s.model_path), std::filesystem::canonical(model_file));
  EXPECT_DOUBLE_EQ(s.options.duration_s, gait.duration_s);
  EXPECT_EQ(s.options.integrator, kDefaultIntegrator.kind);  // the scenario names none
  EXPECT_TRUE(s.options.error_control.enabled());
  ASSERT_TRUE(s.setup.trajectory.has_value());
  EXPECT_EQ(s.setup.trajectory->rows(), gait.time_s.size());
  ASSERT_EQ(s.setup.signals.size(), gait.events.size());
  for (size_t i = 0; i < gait.events.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.setup.signals[i].time_s, gait.events[i].time_s);
    EXPECT_EQ(s.setup.signals[i].foot, gait.events[i].foot);
    EXPECT_EQ(s.setup.signals[i].on, gait.events[i].on);
  }
  for (int i = 0; i < model->nq(); ++i) EXPECT_DOUBLE_EQ(s.initial.q[i], gait.initial_q[i]);
  for (const auto& servo : s.setup.servos) EXPECT_EQ(servo.gains.kp, paper_servo_gains.kp);
  EXPECT_EQ(s.setup.contact.mode, GroundMode::paper);
  std::filesystem::remove_all(dir);
}

// examples/scenarios/paper_walk.csv is exactly what the generator makes with its defaults (so
// the example and `bipedsim gait` cannot drift apart). Regenerate with
//   bipedsim gait --name paper_walk -o examples/scenarios
TEST(Gait, PaperWalkExampleIsTheDefaultGait) {
  const auto model = paper_model();
  std::ifstream in(std::string(BIPEDSIM_SOURCE_DIR) + "/examples/scenarios/paper_walk.csv");
  ASSERT_TRUE(in) << "examples/scenarios/paper_walk.csv";
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, trajectory_csv(make_gait(*model, GaitParameters{})));
}

}  // namespace
}  // namespace bipedsim
