// The paper's tuning rigs (analysis/tuning_rigs, auto_tune, frequency_response): run through the same RobotSystem and integrators as
// the robot, the paper's gains meet the paper's requirements, the automatic tuning's answers hold
// when simulated again, an impossible requirement gets "no gains found", and the frequency
// response has the margins of loops whose margins are known in closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include "analysis/auto_tune.hpp"
#include "analysis/frequency_response.hpp"
#include "analysis/transfer_function.hpp"
#include "analysis/tuning_json.hpp"
#include "core/input_error.hpp"
#include "io/external_tool.hpp"
#include "io/gnuplot.hpp"
#include "cli_run.hpp"

namespace bipedsim {
namespace {

constexpr double kG = 9.81;
constexpr double kDeg = 180.0 / std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// The paper's gains on the paper's rigs

TEST(GroundRig, PaperGainsNeitherBounceNorSinkMoreThanOneCentimetre) {
  // RK4 at 1e-4 s (the default), RK4 at 1e-3 s (docs/paper_biped.md: the rig is fine up to 1e-3) and
  // CVODE: the same answer.
  for (const auto& [kind, dt] : {std::pair{IntegratorKind::rk4, 1e-4}, std::pair{IntegratorKind::rk4, 1e-3},
                                 std::pair{IntegratorKind::cvode, 1e-4}}) {
    SCOPED_TRACE(std::string(to_string(kind)) + " dt " + std::to_string(dt));
    GroundRig rig;
    rig.sim.integrator = kind;
    rig.sim.dt_s = dt;
    const GroundRigResult r = run_ground_rig(rig);
    ASSERT_TRUE(r.sim.completed) << r.sim.message;
    const auto checks = check(r, GroundRequirements::paper());
    ASSERT_EQ(checks.size(), 2u);
    EXPECT_TRUE(all_pass(checks));
    EXPECT_EQ(r.bounces, 0);
    EXPECT_EQ(r.liftoffs, 0);
    EXPECT_EQ(r.touchdowns, 1);
    EXPECT_GT(r.max_sink_m, 5e-4);
    EXPECT_LT(r.max_sink_m, 0.01);
    // Free fall: touchdown at sqrt(2 h / g); the integral brings it back to the surface.
    EXPECT_NEAR(r.touchdown_time_s, std::sqrt(2 * 0.10 / kG), 1e-6);
    EXPECT_NEAR(r.final_height_m, 0.0, 1e-4);
    EXPECT_LT(r.settling_time_s, 0.5);
    // The impact force of a 35 kg body landing at 1.4 m/s on Kd = 3e4: about Kd v.
    EXPECT_GT(r.peak_force_N, 0.8 * 3e4 * std::sqrt(2 * kG * 0.10));
  }
}

TEST(GroundRig, SoftGroundBouncesAndSinksAndFails) {
  GroundRig rig;
  rig.gains = {1.8e4, 300.0, 0.0};
  const GroundRigResult r = run_ground_rig(rig);
  ASSERT_TRUE(r.sim.completed) << r.sim.message;
  EXPECT_GT(r.max_sink_m, 0.01);
  EXPECT_GE(r.bounces, 1);
  EXPECT_GT(r.max_rise_after_touchdown_m, 1e-3);
  const auto checks = check(r, GroundRequirements::paper());
  EXPECT_FALSE(checks[0].pass);
  EXPECT_FALSE(checks[1].pass);
}

TEST(FrictionRig, PaperGainsHoldTheFourHundredNewtonPushWithinOneCentimetre) {
  for (IntegratorKind kind : {IntegratorKind::rk4, IntegratorKind::cvode}) {
    SCOPED_TRACE(to_string(kind));
    FrictionRig rig;
    rig.sim.integrator = kind;
    const FrictionRigResult r = run_friction_rig(rig);
    ASSERT_TRUE(r.sim.completed) << r.sim.message;
    EXPECT_TRUE(all_pass(check(r, FrictionRequirements::paper())));
    // Static deflection F / Kp = 5 mm bounds the slide; the integral pulls it back toward 0.
    EXPECT_GT(r.max_slide_m, 3e-3);
    EXPECT_LT(r.max_slide_m, 400.0 / 8e4);
    EXPECT_LT(std::abs(r.final_slide_m), 1e-3);
    EXPECT_GT(r.peak_friction_N, 400.0);
    EXPECT_GT(r.settling_time_s, 0.0);
  }
}

TEST(FrictionRig, CoulombLimitLetsItSlideAndFail) {
  FrictionRig rig;
  rig.coulomb_mu = 0.2;  // 0.2 * 35 * 9.81 = 69 N against 400 N
  rig.sim.duration_s = 1.0;
  const FrictionRigResult r = run_friction_rig(rig);
  ASSERT_TRUE(r.sim.completed) << r.sim.message;
  const double a = (400.0 - 0.2 * 35.0 * kG) / 35.0;
  EXPECT_NEAR(r.final_slide_m, 0.5 * a * 0.5 * 0.5, 0.05 * 0.5 * a * 0.25);
  EXPECT_FALSE(all_pass(check(r, FrictionRequirements::paper())));
}

ServoRigResult run_servo(double step, PidGains g = paper_servo_gains) {
  ServoRig rig;
  rig.step_rad = step;
  rig.gains = g;
  return run_servo_rig(rig);
}

TEST(ServoRig, PaperGainsReachTheStepWithoutOvershoot) {
  // The paper states no numbers for the servo; what its step response shows (and what the
  // paper's gains do here): it reaches the step without overshoot and settles within the run.
  const ServoRigResult r = run_servo(0.1);
  ASSERT_TRUE(r.sim.completed) << r.sim.message;
  EXPECT_TRUE(r.info.settled);
  EXPECT_DOUBLE_EQ(r.info.overshoot_pct, 0.0);
  EXPECT_LT(std::abs(r.info.steady_state_error), 1e-3);
  EXPECT_GT(r.info.rise_time_s, 0.5);
  EXPECT_LT(r.info.settling_time_s, 10.0);
  // No derivative kick: the desired rate of a step is 0, so the first torque is Kp * step.
  EXPECT_NEAR(r.response.column("torque_Nm").front(), 241.0 * 0.1, 1e-12);
  EXPECT_NEAR(r.peak_torque_Nm, 24.1, 1e-9);
  ServoRequirements q;
  q.max_overshoot_pct = 5.0;
  q.max_settling_s = 10.0;
  EXPECT_TRUE(all_pass(check(r, q)));
}

// The closed loop of the linearized rig, integrated by hand: the reference path of a step.
StepInfo linear_servo_step(const ServoLinearization& p, const PidGains& g, double step) {
  double th = 0, w = 0, integral = 0;
  std::vector<double> t{0.0}, y{0.0};
  const double h = 1e-3;
  auto f = [&](double a, double b, double c, double& da, double& db, double& dc) {
    const double e = step - a;
    da = b;
    db = (g.kp * e - g.kd * b + g.ki * c - p.stiffness_Nm_per_rad * a - p.damping_Nms * b) /
         p.inertia_kgm2;
    dc = e;
  };
  for (int i = 1; i <= 20000; ++i) {
    double k1[3], k2[3], k3[3], k4[3];
    f(th, w, integral, k1[0], k1[1], k1[2]);
    f(th + h / 2 * k1[0], w + h / 2 * k1[1], integral + h / 2 * k1[2], k2[0], k2[1], k2[2]);
    f(th + h / 2 * k2[0], w + h / 2 * k2[1], integral + h / 2 * k2[2], k3[0], k3[1], k3[2]);
    f(th + h * k3[0], w + h * k3[1], integral + h * k3[2], k4[0], k4[1], k4[2]);
    th += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    w += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    integral += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
    t.push_back(i * h);
    y.push_back(th);
  }
  StepInfoOptions o;
  o.final_value = step;
  return step_info(t, y, o);
}

TEST(ServoRig, SmallStepMatchesTheLinearizedLoop) {
  // At 0.01 rad sin(theta) = theta to 2e-5: the engine's rig and the loop built from its
  // linearization must give the same metrics (both RK4 at 1 ms, so to well under a step).
  ServoRig rig;
  const ServoLinearization lin = linearize_servo_rig(rig);
  for (const PidGains& g : {paper_servo_gains, PidGains{800.0, 60.0, 650.0}}) {
    const ServoRigResult r = run_servo(0.01, g);
    const StepInfo l = linear_servo_step(lin, g, 0.01);
    EXPECT_NEAR(r.info.rise_time_s, l.rise_time_s, 1e-3);
    EXPECT_NEAR(r.info.settling_time_s, l.settling_time_s, 1e-3);
    EXPECT_NEAR(r.info.overshoot_pct, l.overshoot_pct, 1e-2);
    EXPECT_NEAR(r.info.peak_time_s, l.peak_time_s, 1e-3);
  }
}

TEST(ServoRig, WithoutIntegralItStopsShortAndDoesNotSettle) {
  // Kp e = m g l sin(theta): it stops at about Kp/(Kp + m g l) of the step, outside the 2 % band
  // of the commanded angle (the rig's yfinal).
  const ServoRigResult r = run_servo(0.1, {241.0, 110.0, 0.0});
  ASSERT_TRUE(r.sim.completed);
  EXPECT_FALSE(r.info.settled);
  EXPECT_TRUE(std::isnan(r.info.settling_time_s));
  const double mgl = 10.0 * kG * 0.40;
  EXPECT_NEAR(r.info.steady_state_error, 0.1 * mgl / (241.0 + mgl), 2e-4);
  ServoRequirements q;
  q.max_settling_s = 10.0;
  EXPECT_FALSE(all_pass(check(r, q)));
}

// What analysis says of a bad value names the field of the options it was given, not a flag of
// the command line (the CLI and the Python module translate: tune_cli_test, test_tuning.py).
TEST(Rigs, ABadValueIsLocatedAtTheRigsField) {
  auto message = [](const auto& run) {
    try {
      run();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ServoRig s;
  s.step_rad = 0.0;
  EXPECT_EQ(message([&] { run_servo_rig(s); }),
            "step_rad: the step is 0 rad; expected a finite non-zero angle");
  s = {};
  s.sim.dt_s = -1.0;
  EXPECT_EQ(message([&] { run_servo_rig(s); }).rfind("sim.dt_s: ", 0), 0u);
  s = {};
  s.stepinfo.settling_threshold = 2.0;
  EXPECT_EQ(message([&] { run_servo_rig(s); }).rfind("stepinfo.settling_threshold: ", 0), 0u);
  FrictionRig f;
  f.ground.kd = -1.0;
  EXPECT_EQ(message([&] { run_friction_rig(f); }).rfind("ground.kd: ground gain kd is -1", 0), 0u);
  AutoTuneOptions o;
  o.max_evaluations = 0;
  const std::string evals = message([&] { auto_tune_servo(ServoRig{}, {}, o); });
  EXPECT_EQ(evals, "max_evaluations: expected at least 1 evaluation");
  EXPECT_EQ(evals.find("--"), std::string::npos);
  StepInfoOptions i;
  i.rise_low = 0.9;
  i.rise_high = 0.1;
  EXPECT_EQ(message([&] { validate(i); }).rfind("rise_high: ", 0), 0u);
}

TEST(Rigs, BadParametersAreInputErrors) {
  ServoRig s;
  s.mass_kg = -1;
  EXPECT_THROW(run_servo_rig(s), InputError);
  s = {};
  s.step_rad = 0.0;
  EXPECT_THROW(run_servo_rig(s), InputError);
  s = {};
  s.gains.kd = -1;
  EXPECT_THROW(run_servo_rig(s), InputError);
  s = {};
  s.sim.dt_s = 0;
  EXPECT_THROW(run_servo_rig(s), InputError);
  GroundRig g;
  g.drop_m = 0;
  EXPECT_THROW(run_ground_rig(g), InputError);
  FrictionRig f;
  f.push_start_s = 5.0;  // after the end
  EXPECT_THROW(run_friction_rig(f), InputError);
  f = {};
  f.force_N = std::nan("");
  EXPECT_THROW(run_friction_rig(f), InputError);
}

TEST(Rigs, JsonHasTheIssuesNames) {
  ServoRig s;
  s.sim.duration_s = 2.0;
  const Json sj = servo_json(s, run_servo_rig(s), {});
  for (const char* key : {"rise_time_s", "settling_time_s", "overshoot_pct", "peak", "peak_time_s",
                          "steady_state_error", "pass", "gains"})
    EXPECT_TRUE(sj.contains(key)) << key;
  EXPECT_DOUBLE_EQ(sj.at("gains").at("kp").get<double>(), 241.0);
  GroundRig g;
  g.sim.duration_s = 0.5;
  const Json gj = ground_json(g, run_ground_rig(g), GroundRequirements::paper());
  for (const char* key : {"max_sink_m", "bounces", "settling_time_s", "pass", "gains", "chatter"})
    EXPECT_TRUE(gj.contains(key)) << key;
  EXPECT_TRUE(gj.at("pass").get<bool>());
  FrictionRig f;
  f.sim.duration_s = 1.0;
  const Json fj = friction_json(f, run_friction_rig(f), FrictionRequirements::paper());
  for (const char* key : {"max_slide_m", "final_slide_m", "pass", "gains"})
    EXPECT_TRUE(fj.contains(key)) << key;
  EXPECT_DOUBLE_EQ(fj.at("gains").at("ki").get<double>(), 1e5);
}

// ---------------------------------------------------------------------------------------------
// Automatic tuning (small budgets keep the tests quick)

TEST(AutoTune, ServoGainsMeetOvershootAndSettlingWhenSimulatedAgain) {
  ServoRig rig;
  rig.sim.duration_s = 5.0;
  ServoRequirements q;
  q.max_overshoot_pct = 5.0;
  q.max_settling_s = 1.0;
  AutoTuneOptions o;
  o.max_evaluations = 60;
  const ServoAutoResult a = auto_tune_servo(rig, q, o);
  ASSERT_TRUE(a.report.found) << a.report.message;
  // Each phase keeps to its budget: the search, then the search on with the margin.
  EXPECT_LE(a.report.margin_evaluations, 60);
  EXPECT_LE(a.report.evaluations - a.report.margin_evaluations, 60);
  // Simulated again, independently of the search, as given and with a quarter of the step.
  for (double dt : {1e-3, 2.5e-4}) {
    ServoRig again = rig;
    again.gains = a.report.gains;
    again.sim.dt_s = dt;
    const ServoRigResult r = run_servo_rig(again);
    ASSERT_TRUE(r.sim.completed);
    EXPECT_TRUE(all_pass(check(r, q))) << "dt " << dt << ": overshoot " << r.info.overshoot_pct
                                       << " settling " << r.info.settling_time_s;
  }
  // The paper's gains miss the 1 s settling: the search had to move.
  ServoRig paper = rig;
  EXPECT_FALSE(all_pass(check(run_servo_rig(paper), q)));
}

// The requirements at every corner of gains x (1 +- margin), simulated here, apart from the
// search; returns the worst (highest) value of requirement `index` there.
template <class Rig, class Req, class Run>
double check_corners(const Rig& rig, const PidGains& g, const Req& q, double margin, Run run,
                     std::size_t index, bool expect_pass) {
  double worst = -std::numeric_limits<double>::infinity();
  for (double fp : {1.0 - margin, 1.0 + margin})
    for (double fd : {1.0 - margin, 1.0 + margin})
      for (double fi : {1.0 - margin, 1.0 + margin}) {
        Rig r = rig;
        r.gains = {g.kp * fp, g.kd * fd, g.ki * fi};
        const auto checks = check(run(r), q);
        if (expect_pass) {
          EXPECT_TRUE(all_pass(checks)) << "at kp x " << fp << ", kd x " << fd << ", ki x " << fi
                                        << ": " << checks[index].name << " " << checks[index].value;
        }
        worst = std::max(worst, checks[index].value);
      }
  return worst;
}

// What the issue saw: minimizing the cost puts the answer on the edge of a requirement (1.997 %
// overshoot against 2 %), where the digits printed or a small error in a gain break it. The
// answer's gains are the digits printed, and the requirements hold at them and at every corner
// of gains x (1 +- 5 %), simulated again here; without the margin some corner misses.
TEST(AutoTune, RequirementsHoldAtThePrintedGainsAndWithinTheMargin) {
  ServoRig rig;
  rig.sim.duration_s = 5.0;
  ServoRequirements q;
  q.max_overshoot_pct = 2.0;
  q.max_settling_s = 1.0;
  AutoTuneOptions o;  // the default budget: enough for the search to reach the edge
  const ServoAutoResult a = auto_tune_servo(rig, q, o);
  ASSERT_TRUE(a.report.found) << a.report.message;
  const PidGains& g = a.report.gains;
  for (double v : {g.kp, g.kd, g.ki}) EXPECT_EQ(std::stod(gain_text(v)), v) << gain_text(v);
  EXPECT_NE(a.report.message.find("kp " + gain_text(g.kp) + ", kd " + gain_text(g.kd)),
            std::string::npos) << a.report.message;
  const double worst = check_corners(rig, g, q, 0.05, run_servo_rig, 0, true);
  // The report's worst is of the same runs, and the answer is off the edge.
  ASSERT_TRUE(a.report.margin);
  ASSERT_EQ(a.report.margin->checks.size(), 2u);
  EXPECT_EQ(a.report.margin->checks[0].worst_value, worst);
  EXPECT_DOUBLE_EQ(a.report.margin->checks[0].slack, 2.0 - worst);
  EXPECT_GE(a.report.margin->worst_cost, a.report.margin->cost);

  o.gain_margin = 0.0;
  const ServoAutoResult edge = auto_tune_servo(rig, q, o);
  ASSERT_TRUE(edge.report.found) << edge.report.message;
  EXPECT_FALSE(edge.report.margin);
  EXPECT_GT(check_corners(rig, edge.report.gains, q, 0.05, run_servo_rig, 0, false), 2.0);
}

// The same for the ground rig and a requirement set of the user's (not the paper's).
TEST(AutoTune, GroundRequirementsHoldWithinTheMargin) {
  GroundRig g;
  g.sim.duration_s = 0.6;
  GroundRequirements q;
  q.max_sink_m = 0.005;
  q.no_bounce = true;
  AutoTuneOptions o;
  o.max_evaluations = 30;
  o.gain_margin = 0.1;
  const GroundAutoResult a = auto_tune_ground(g, q, o);
  ASSERT_TRUE(a.report.found) << a.report.message;
  const double worst = check_corners(g, a.report.gains, q, 0.1, run_ground_rig, 0, true);
  EXPECT_EQ(a.report.margin->checks[0].worst_value, worst);
  EXPECT_LE(worst, 0.005);
}

TEST(AutoTune, GroundAndFrictionGainsMeetThePapersRequirementsWhenSimulatedAgain) {
  AutoTuneOptions o;
  o.max_evaluations = 30;
  GroundRig g;
  g.sim.duration_s = 0.6;
  const GroundAutoResult ga = auto_tune_ground(g, GroundRequirements::paper(), o);
  ASSERT_TRUE(ga.report.found) << ga.report.message;
  GroundRig g2 = g;
  g2.gains = ga.report.gains;
  const GroundRigResult gr = run_ground_rig(g2);
  EXPECT_TRUE(all_pass(check(gr, GroundRequirements::paper())));
  EXPECT_EQ(gr.bounces, 0);
  // The start (the paper's gains) meets them too: the answer costs no more.
  EXPECT_LE(ga.report.cost, ground_cost(g, run_ground_rig(g), o.effort_weight) + 1e-12);

  FrictionRig f;
  f.sim.duration_s = 2.0;
  const FrictionAutoResult fa = auto_tune_friction(f, FrictionRequirements::paper(), o);
  ASSERT_TRUE(fa.report.found) << fa.report.message;
  FrictionRig f2 = f;
  f2.gains = fa.report.gains;
  f2.sim.dt_s /= 4;
  EXPECT_TRUE(all_pass(check(run_friction_rig(f2), FrictionRequirements::paper())));
}

TEST(AutoTune, ImpossibleRequirementSaysNoGainsFound) {
  AutoTuneOptions o;
  o.max_evaluations = 25;
  ServoRig rig;
  rig.sim.duration_s = 3.0;
  ServoRequirements q;
  q.max_settling_s = 1e-3;  // 1 ms for a 1.6 kg m^2 pendulum, within the box: no
  const ServoAutoResult a = auto_tune_servo(rig, q, o);
  EXPECT_FALSE(a.report.found);
  EXPECT_EQ(a.report.message.rfind("no gains found", 0), 0u) << a.report.message;
  EXPECT_NE(a.report.message.find("max_settling_s"), std::string::npos) << a.report.message;
  ASSERT_EQ(a.report.checks.size(), 1u);
  EXPECT_FALSE(a.report.checks[0].pass);
  EXPECT_FALSE(all_pass(check(a.result, q)));  // the run reported is the failing best attempt

  GroundRig g;
  g.sim.duration_s = 0.4;
  GroundRequirements gq;
  gq.max_sink_m = 1e-6;  // stiffer than 100 x the paper's ground allows
  gq.no_bounce = true;
  const GroundAutoResult ga = auto_tune_ground(g, gq, o);
  EXPECT_FALSE(ga.report.found);
  EXPECT_EQ(ga.report.message.rfind("no gains found", 0), 0u) << ga.report.message;
}

TEST(AutoTune, GainsThatStartAtZeroStayZero) {
  AutoTuneOptions o;
  o.max_evaluations = 12;
  ServoRig rig;
  rig.sim.duration_s = 3.0;
  rig.gains = {241.0, 110.0, 0.0};
  ServoRequirements q;
  q.max_overshoot_pct = 5.0;
  const ServoAutoResult a = auto_tune_servo(rig, q, o);
  EXPECT_DOUBLE_EQ(a.report.gains.ki, 0.0);
  rig.gains = {0.0, 0.0, 0.0};
  EXPECT_THROW(auto_tune_servo(rig, q, o), InputError);
}

// ---------------------------------------------------------------------------------------------
// Frequency response

TransferFunction third_order_loop(double k) {  // K / (s (s + 1) (s + 2))
  return {{k}, {0.0, 2.0, 3.0, 1.0}};
}

TEST(Margins, KnownLoopKOverSTimesSPlusOneTimesSPlusTwo) {
  // Phase -90 - atan(w) - atan(w/2) = -180 at w = sqrt(2), where |L| = K / 6: GM = 6 / K.
  // With K = sqrt(10), |L(j1)| = sqrt(10) / (1 * sqrt(2) * sqrt(5)) = 1: the gain crossover is at
  // w = 1, PM = 180 - 90 - 45 - atan(1/2) = 45 - atan(0.5) degrees.
  const Margins m = margins(third_order_loop(std::sqrt(10.0)), 1e-3, 1e3);
  EXPECT_NEAR(m.phase_crossover_rad_s, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(m.gain_margin, 6.0 / std::sqrt(10.0), 1e-9);
  EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(6.0 / std::sqrt(10.0)), 1e-8);
  EXPECT_NEAR(m.gain_crossover_rad_s, 1.0, 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, 45.0 - std::atan(0.5) * kDeg, 1e-7);

  // K = 2: GM = 3 (9.54 dB). K = 8: GM = 0.75 < 1 and a negative phase margin: unstable.
  EXPECT_NEAR(margins(third_order_loop(2.0), 1e-3, 1e3).gain_margin, 3.0, 1e-9);
  const Margins u = margins(third_order_loop(8.0), 1e-3, 1e3);
  EXPECT_NEAR(u.gain_margin, 0.75, 1e-9);
  EXPECT_LT(u.phase_margin_deg, 0.0);
  const auto poles = polynomial_roots(feedback(third_order_loop(8.0)).den);
  EXPECT_FALSE(std::all_of(poles.begin(), poles.end(), [](auto p) { return p.real() < 0; }));
}

TEST(Margins, LoopWithoutPhaseCrossoverHasInfiniteGainMargin) {
  // L = 1 / (s (s + 1)): the phase tends to -180 without reaching it. |L| = 1 at
  // w^2 = (sqrt(5) - 1) / 2, PM = 90 - atan(w).
  const Margins m = margins({{1.0}, {0.0, 1.0, 1.0}}, 1e-3, 1e3);
  EXPECT_TRUE(std::isinf(m.gain_margin));
  EXPECT_TRUE(std::isnan(m.phase_crossover_rad_s));
  const double w = std::sqrt((std::sqrt(5.0) - 1.0) / 2.0);
  EXPECT_NEAR(m.gain_crossover_rad_s, w, 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - std::atan(w) * kDeg, 1e-7);
}

TEST(Margins, BandwidthOfFirstAndSecondOrderSystems) {
  EXPECT_NEAR(bandwidth({{1.0}, {1.0, 1.0}}, 1e-3, 1e3), 1.0, 1e-9);
  const double z = 0.4, wn = 3.0;
  const double expected = wn * std::sqrt(1 - 2 * z * z + std::sqrt(4 * std::pow(z, 4) - 4 * z * z + 2));
  EXPECT_NEAR(bandwidth({{wn * wn}, {wn * wn, 2 * z * wn, 1.0}}, 1e-3, 1e3), expected, 1e-8);
  EXPECT_NEAR(dc_gain({{0.0, 2.0}, {0.0, 4.0, 1.0}}), 0.5, 1e-15);  // common s removed
}

TEST(Margins, PhaseOfAnUndampedPlantTurnsBy180AtItsFrequency) {
  const TransferFunction p{{1.0}, {39.24, 0.0, 1.6}};
  const double w0 = std::sqrt(39.24 / 1.6);
  EXPECT_NEAR(phase_deg(p, 0.5 * w0), 0.0, 1e-12);
  EXPECT_NEAR(phase_deg(p, 2.0 * w0), -180.0, 1e-9);
  // A PID's phase: atan((Kd w - Ki / w) / Kp).
  const PidGains g{241, 110, 55};
  for (double w : {0.1, 1.0, 10.0})
    EXPECT_NEAR(phase_deg(pid_transfer(g), w), std::atan((g.kd * w - g.ki / w) / g.kp) * kDeg, 1e-9);
}

TEST(ServoFrequencyResponse, LinearizedFromTheEngineAsAPointPendulum) {
  ServoRig rig;
  const ServoLinearization lin = linearize_servo_rig(rig);
  EXPECT_NEAR(lin.inertia_kgm2, 10.0 * 0.4 * 0.4 + 1e-9, 1e-7);
  EXPECT_NEAR(lin.stiffness_Nm_per_rad, 10.0 * kG * 0.4, 1e-6);
  EXPECT_NEAR(lin.damping_Nms, 0.0, 1e-9);

  const FrequencyResponse f = servo_frequency_response(rig);
  // Closed loop: I s^3 + Kd s^2 + (Kp + m g l) s + Ki, stable (Routh: Kd (Kp + mgl) > I Ki).
  EXPECT_TRUE(f.closed_loop_stable);
  ASSERT_EQ(f.closed_loop_poles.size(), 3u);
  std::complex<double> product = 1.0;
  for (const auto& p : f.closed_loop_poles) product *= -p;
  EXPECT_NEAR(product.real(), 55.0 / lin.inertia_kgm2, 1e-6);
  // Stable for every loop-gain scaling (Routh holds for all k > 0): no phase crossover, GM = inf.
  EXPECT_TRUE(std::isinf(f.margins.gain_margin));
  // |L| = 1 where Kd dominates, about Kd / I = 69 rad/s; the phase margin near 90 degrees.
  EXPECT_NEAR(f.margins.gain_crossover_rad_s, 110.0 / 1.6, 2.0);
  EXPECT_NEAR(std::abs(f.loop(std::complex<double>(0.0, f.margins.gain_crossover_rad_s))), 1.0, 1e-9);
  EXPECT_GT(f.margins.phase_margin_deg, 85.0);
  EXPECT_LT(f.margins.phase_margin_deg, 90.0);
  // The step's path (Kd on the motion only) is far slower than T.
  EXPECT_LT(f.reference_bandwidth_rad_s, f.bandwidth_rad_s / 10);
  const ResponseTable b = bode_table(f);
  EXPECT_EQ(b.columns.front(), "omega_rad_s");
  EXPECT_EQ(b.rows(), f.omega_rad_s.size());
}

TEST(Plot, WritesTheCsvAndAGnuplotScript) {
  const auto dir = cli_test::temp_dir("tuning_test", "plot");
  ServoRig rig;
  rig.sim.duration_s = 0.5;
  const ServoRigResult r = run_servo_rig(rig);
  const PlotFiles files =
      write_plot(dir / "servo.png", r.response, "test", {{"angle_rad", "desired_rad"}, {"torque_Nm"}});
  EXPECT_EQ(files.csv, dir / "servo.csv");
  EXPECT_EQ(files.script, dir / "servo.gp");
  std::ifstream csv(files.csv);
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "time_s,angle_rad,desired_rad,error_rad,torque_Nm");
  EXPECT_TRUE(std::filesystem::exists(files.script));
  if (find_on_path("gnuplot")) {
    EXPECT_TRUE(std::filesystem::exists(dir / "servo.png")) << files.note;
  } else {
    EXPECT_TRUE(files.png.empty());
    EXPECT_NE(files.note.find("gnuplot not found"), std::string::npos);
  }
}

}  // namespace
}  // namespace bipedsim
