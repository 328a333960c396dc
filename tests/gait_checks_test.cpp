// The gait planner's refusals (src/analysis/gait_checks.hpp): a step beyond the legs' reach, a
// joint past the model's limits_rad, a swing foot through the ground; each names the parameter,
// the keyframe and what would fit, and every gait of the repo is still accepted.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "analysis/gait.hpp"
#include "analysis/gait_checks.hpp"
#include "core/input_error.hpp"
#include "model/model.hpp"

namespace bipedsim {
namespace {

using ::testing::HasSubstr;

Model paper() {
  return load_model(std::string(BIPEDSIM_SOURCE_DIR) + "/examples/models/paper_biped.yaml");
}

// The paper's biped on 0.30 m thighs and calves, with the paper's joint ranges.
Model short_legs() {
  return load_model(std::string(BIPEDSIM_SOURCE_DIR) + "/tests/data/models/short_legs_biped.yaml");
}

// The same model without limits_rad.
Model without_limits(const Model& model) {
  ModelSpec spec = model.spec();
  for (Joint& j : spec.joints) j.limits.reset();
  return Model::compile(spec);
}

GaitParameters step_of(double step_length_m) {
  GaitParameters p;
  p.step_length_m = step_length_m;
  return p;
}

// The refusal make_gait throws for p (a failure when it throws none).
InputError refusal(const Model& model, const GaitParameters& p) {
  try {
    make_gait(model, p);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "make_gait accepted the plan";
  return InputError("none");
}

// The number after `before` in `text`.
double number_after(const std::string& text, const std::string& before) {
  const size_t at = text.find(before);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no '" << before << "' in: " << text;
    return 0.0;
  }
  return std::strtod(text.c_str() + at + before.size(), nullptr);
}

double largest_angle(const Gait& gait, const std::string& joint) {
  const auto c = std::find(gait.joints.begin(), gait.joints.end(), joint) - gait.joints.begin();
  double largest = -1e9;
  for (const auto& row : gait.rows) largest = std::max(largest, row[static_cast<size_t>(c)]);
  return largest;
}

// Issue 22: `--step-length 0.6` on 0.6 m legs was planned with the knees bent to 2.76 rad.
TEST(GaitChecks, TheIssuesStepOnShortLegsIsRefusedAtTheJointsPastTheirLimits) {
  const Model model = short_legs();
  const Gait unlimited = make_gait(without_limits(model), step_of(0.6));
  EXPECT_NEAR(largest_angle(unlimited, "knee_l"), 2.76, 0.01);  // the issue's plan

  const InputError e = refusal(model, step_of(0.6));
  EXPECT_EQ(e.where().file, "step_length_m 0.6");  // the CLI says --step-length 0.6
  const std::string m = e.message();
  // The worst joint, its angle, its range and where the range is written; the keyframe.
  EXPECT_THAT(m, HasSubstr("hip_r would turn to 1.392 rad at F, the swing of step 2 (foot_r), "
                           "t = 2.0695 s, above its limits_rad [-2, 0.5] ("));
  EXPECT_THAT(m, HasSubstr("short_legs_biped.yaml:78)"));
  // The knees too, and what eases it.
  EXPECT_THAT(m, HasSubstr("also outside their limits_rad: hip_l at 1.392 rad, knee_l at 2.758"));
  EXPECT_THAT(m, HasSubstr("a smaller step_length_m would ease it; step_length_m "));
  // The step length it says fits does, and a little more does not.
  const double suggested = number_after(m, "ease it; step_length_m ");
  EXPECT_GT(suggested, 0.2);
  EXPECT_LT(suggested, 0.6);
  EXPECT_NO_THROW(make_gait(model, step_of(suggested)));
  EXPECT_THROW(make_gait(model, step_of(suggested + 0.01)), InputError);
}

TEST(GaitChecks, AStepBeyondTheLegsReachIsRefusedWithTheLongestThatReaches) {
  const Model model = short_legs();
  const InputError e = refusal(model, step_of(0.7));
  EXPECT_EQ(e.where().file, "step_length_m 0.7");
  const std::string m = e.message();
  EXPECT_THAT(m, HasSubstr("at F, the swing of step 2 (foot_r), t = 2.0695 s, the ankle of foot_r "
                           "would be 0.687 m behind its hip joint (hip_r) along x, beyond the "
                           "leg's reach of 0.600 m"));
  const double reaches = number_after(m, "\n  step_length_m ");
  EXPECT_THAT(m, HasSubstr(" reaches"));
  EXPECT_GT(reaches, 0.55);
  EXPECT_LT(reaches, 0.7);
  // Without the joint ranges the longest that reaches is planned, and a longer one is not.
  const Model unlimited = without_limits(model);
  EXPECT_NO_THROW(make_gait(unlimited, step_of(reaches)));
  EXPECT_FALSE(reach_shortfall(unlimited, step_of(reaches)));
  const std::optional<ReachShortfall> over = reach_shortfall(unlimited, step_of(reaches + 0.002));
  ASSERT_TRUE(over);
  EXPECT_NEAR(over->reach_m, 0.6, 1e-3);
  EXPECT_GE(std::abs(over->distance_m), over->reach_m);
  EXPECT_THROW(make_gait(unlimited, step_of(reaches + 0.002)), InputError);
}

TEST(GaitChecks, AHipHeldBeyondTheReachIsRefusedAtTheHipOffset) {
  GaitParameters p;
  p.hip_end_m = 0.9;
  const InputError e = refusal(paper(), p);
  EXPECT_EQ(e.where().file, "hip_end_m 0.9");
  EXPECT_THAT(e.message(), HasSubstr("beyond the leg's reach of 0.799 m"));
  EXPECT_THAT(e.message(), HasSubstr("no step length reaches with the hip 0.9 m from the stance "
                                     "ankle (hip_end_m)"));
}

TEST(GaitChecks, AJointPastItsRangeOnThePaperModelNamesTheParameterThatDrivesIt) {
  const Model model = paper();
  GaitParameters lean;
  lean.torso_lean_rad = 0.9;  // the hips extend with the lean
  const InputError e = refusal(model, lean);
  EXPECT_EQ(e.where().file, "torso_lean_rad 0.9");
  EXPECT_THAT(e.message(), HasSubstr("above its limits_rad [-2, 0.5] ("));
  EXPECT_THAT(e.message(), HasSubstr("paper_biped.yaml:"));
  EXPECT_THAT(e.message(), HasSubstr("a smaller torso_lean_rad would ease it"));
  GaitParameters lowered;
  lowered.hip_lowering_m = 0.3;  // a deep crouch: the ankles dorsiflex past 0.6 rad
  const InputError low = refusal(model, lowered);
  EXPECT_EQ(low.where().file, "hip_lowering_m 0.3");
  EXPECT_THAT(low.message(), HasSubstr("ankle_r would turn to -1.232 rad"));
  EXPECT_THAT(low.message(), HasSubstr("below its limits_rad [-0.6, 0.9]"));
  const double fits = number_after(low.message(), "; hip_lowering_m ");
  lowered.hip_lowering_m = fits;
  EXPECT_NO_THROW(make_gait(model, lowered));
  lowered.hip_lowering_m = fits + 0.005;
  EXPECT_THROW(make_gait(model, lowered), InputError);
}

TEST(GaitChecks, ASwingFootThroughTheGroundIsRefusedWithItsDepth) {
  const Model model = paper();
  GaitParameters p;
  p.landing_height_m = -0.03;  // aimed 3 cm into the ground
  const InputError e = refusal(model, p);
  EXPECT_EQ(e.where().file, "landing_height_m -0.03");
  EXPECT_THAT(e.message(), HasSubstr("the lowest contact point of foot_l would be 29.5 mm below "
                                     "the ground at C, the swing of step 1 (foot_l), t = "));
  EXPECT_THAT(e.message(), HasSubstr("more than the 6 mm a planted sole may be"));
  EXPECT_THAT(e.message(), HasSubstr("a larger landing_height_m would ease it"));
  // The tolerance: the planted soles' 5 mm and 1 mm.
  p.landing_height_m = -0.0055;
  EXPECT_NO_THROW(make_gait(model, p));
  p.landing_height_m = -0.0065;
  EXPECT_THROW(make_gait(model, p), InputError);
  // A deeper stance moves the allowance with it: the foot may go as deep as the planted soles.
  p.stance_compression_m = 0.01;
  EXPECT_NO_THROW(make_gait(model, p));
}

// The gaits of the repo: the paper's walk and its family (tests/walk_test.cpp,
// bench/walk_bench), docs/walking.md's examples, tests/gait_test.cpp's, and the corners of the
// ranges docs/optimize.md and docs/sweep.md vary.
TEST(GaitChecks, EveryGaitOfTheRepoIsAccepted) {
  const Model model = paper();
  std::vector<GaitParameters> gaits(1);
  GaitParameters g;
  g.step_length_m = 0.18;
  g.step_time_s = 0.5;
  g.steps = 20;
  gaits.push_back(g);
  GaitParameters slow;
  slow.step_time_s = 1.6;
  slow.double_support_s = 1.1;
  gaits.push_back(slow);
  for (double roll : {0.05, 0.08}) {
    g = slow;
    g.keyframe_interval_s = 0.01;
    g.toe_roll_rad = roll;
    gaits.push_back(g);
  }
  g = {};
  g.step_time_s = 0.6;
  gaits.push_back(g);
  g = {};
  g.step_length_m = 0.3;
  g.clearance_m = 0.06;
  g.stance_compression_m = 0.0;
  g.landing_height_m = 0.0;
  g.first_swing_foot = 1;
  gaits.push_back(g);
  for (double length : {0.1, 0.25})
    for (double step : {0.4, 0.55})
      for (double ds : {0.04, 0.14})
        for (double landing : {0.0, 0.02}) {
          g = {};
          g.step_length_m = length;
          g.step_time_s = step;
          g.double_support_s = ds;
          g.landing_height_m = landing;
          g.signal_lead_s = 0.0;
          gaits.push_back(g);
        }
  for (const GaitParameters& p : gaits) {
    SCOPED_TRACE(::testing::Message() << "step " << p.step_length_m << " m, " << p.step_time_s
                                      << " s, roll " << p.toe_roll_rad);
    EXPECT_NO_THROW(make_gait(model, p));
  }
}

TEST(GaitChecks, KeyframesAreNamedByThePapersPhases) {
  const Gait gait = make_gait(paper(), GaitParameters{});
  auto name = [&](double t) {
    return keyframe_name(gait.steps, gait.foot_names, gait.stand_end_s, t);
  };
  const GaitStep& first = gait.steps[0];
  const GaitStep& second = gait.steps[1];
  EXPECT_EQ(name(0.0), "A, the drop, t = 0.0000 s");
  EXPECT_EQ(name(1.0), "B, the stand, t = 1.0000 s");
  EXPECT_EQ(name(1.4), "B, the crouch and lean before the first step, t = 1.4000 s");
  EXPECT_EQ(name(first.liftoff_s), "C, the liftoff of step 1 (foot_l), t = 1.6000 s");
  EXPECT_EQ(name(first.liftoff_s + 0.1), "C, the swing of step 1 (foot_l), t = 1.7000 s");
  EXPECT_EQ(name(first.touchdown_s), "D, the touchdown of step 1 (foot_l), t = 1.9700 s");
  EXPECT_EQ(name(first.touchdown_s + 0.02),
            "E, the double support after step 1 (foot_l), t = 1.9900 s");
  EXPECT_EQ(name(second.liftoff_s + 0.1), "F, the swing of step 2 (foot_r), t = 2.1500 s");
  EXPECT_EQ(name(second.touchdown_s), "G, the touchdown of step 2 (foot_r), t = 2.4200 s");
  EXPECT_EQ(name(second.end_s - 0.01),
            "H, the double support after step 2 (foot_r), t = 2.4900 s");
  EXPECT_EQ(name(gait.steps.back().touchdown_s + 0.1),
            "the stop after step 10 (foot_r), t = 6.1200 s");
}

}  // namespace
}  // namespace bipedsim
