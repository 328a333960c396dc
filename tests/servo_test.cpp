// Joint servos (paper figure 2) on the tuning rig's pendulum: a 10 kg point mass at 0.40 m.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "control/pid.hpp"
#include "scenario/robot_system.hpp"
#include "sim/simulate.hpp"

namespace bipedsim {
namespace {

constexpr double kMass = 10.0, kLength = 0.40;

struct ServoRun {
  double max_error_on_ramp = 0.0, final_error = 0.0, peak_torque = 0.0, max_integral = 0.0;
  SimResult result;
};

ServoRun track_ramp(std::optional<double> torque_limit) {
  RobotSetup setup;
  setup.model = std::make_shared<const Model>(
      ModelBuilder("pendulum")
          .body("bob", kMass, {0.0, -kLength}, 1e-9)  // a point mass (tiny inertia)
          .revolute("swing", "world", "bob")
          .build());
  // A ramp from 0 to 0.5 rad over 1 s, then hold (piecewise linear, as in the paper).
  setup.trajectory = Trajectory::from_columns({"swing"}, {0.0, 0.5, 1.5, 15.0},
                                              {{0.0, 0.0, 0.5, 0.5}}, Interpolation::linear);
  JointServo servo;
  servo.joint = "swing";
  servo.coordinate = 0;
  servo.trajectory_column = 0;
  servo.torque_limit_Nm = torque_limit;
  setup.servos.push_back(servo);
  RobotSystem system(setup);
  SimState state = system.initial_state(0.0, VecX::Zero(1), VecX::Zero(1));
  SimOptions o;
  o.integrator = IntegratorKind::rk4;
  o.dt_s = 1e-4;
  o.duration_s = 15.0;
  o.output_rate_hz = 1000.0;
  ServoRun run;
  RobotOutputs out = system.make_outputs();
  run.result = simulate(system, state, o, [&](const SimState& s) {
    system.evaluate(s.time_s, s, out);
    const double error = out.desired_rad[0] - s.q[0];
    if (s.time_s > 0.7 && s.time_s < 1.5) run.max_error_on_ramp = std::max(run.max_error_on_ramp, std::abs(error));
    run.final_error = error;
    run.peak_torque = std::max(run.peak_torque, std::abs(out.torque_Nm[0]));
    run.max_integral = std::max(run.max_integral, std::abs(s.z[0]));
  });
  return run;
}

TEST(JointServo, PaperGainsTrackARampOnThePendulum) {
  const ServoRun run = track_ramp(std::nullopt);
  ASSERT_TRUE(run.result.completed) << run.result.message;
  // Gravity's pull m g l sin(0.5) = 18.8 N·m against Kp + m g l cos(0.5) = 275 N·m/rad leaves
  // an error of 0.07 rad; the integral removes it with time constant (Kp + m g l cos)/Ki = 5 s,
  // so 13.5 s after the ramp it is below 0.068 e^(-2.7) = 0.005 rad.
  EXPECT_LT(run.max_error_on_ramp, 0.1);
  EXPECT_LT(std::abs(run.final_error), 0.01);
  // Holding 0.5 rad needs at least the gravity torque.
  EXPECT_GT(run.peak_torque, kMass * 9.81 * kLength * std::sin(0.5));
}

TEST(JointServo, TorqueLimitHoldsAndTheIntegralDoesNotWindUp) {
  const ServoRun free = track_ramp(std::nullopt);
  const ServoRun limited = track_ramp(25.0);
  ASSERT_TRUE(limited.result.completed);
  EXPECT_LE(limited.peak_torque, 25.0 + 1e-12);
  EXPECT_GT(free.peak_torque, 25.0);  // the limit really bites
  // 25 N·m still exceeds the 18.8 N·m gravity torque, so it gets there in the end.
  EXPECT_LT(std::abs(limited.final_error), 0.02);
  EXPECT_LT(limited.max_integral, 1.0);
}

TEST(Pid, LimitedPidStopsIntegratingIntoTheLimit) {
  const PidGains g{100.0, 0.0, 10.0};
  const LimitedPid free = limited_pid(g, 1.0, 0.0, 0.0, std::nullopt);
  EXPECT_DOUBLE_EQ(free.output, 100.0);
  EXPECT_DOUBLE_EQ(free.integral_rate, 1.0);
  const LimitedPid held = limited_pid(g, 1.0, 0.0, 0.0, 50.0);
  EXPECT_DOUBLE_EQ(held.output, 50.0);
  EXPECT_TRUE(held.saturated);
  EXPECT_DOUBLE_EQ(held.integral_rate, 0.0);
  // Saturated high but the error has turned: integrating now helps leave the limit.
  const LimitedPid leaving = limited_pid(g, -0.1, 0.0, 100.0, 50.0);
  EXPECT_DOUBLE_EQ(leaving.integral_rate, -0.1);
}

}  // namespace
}  // namespace bipedsim
