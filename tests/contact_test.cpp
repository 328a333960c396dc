// The paper's ground and friction on their own rigs (paper, "Tuning the coefficients"): a 35 kg
// body dropped 10 cm must neither bounce nor sink more than 1 cm; pushed by 400 N it must not
// slide more than 1 cm. Run through the same RobotSystem and integrators as the robot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "core/input_error.hpp"
#include "scenario/robot_system.hpp"
#include "sim/simulate.hpp"
#include "sim_options.hpp"

namespace bipedsim {
namespace {

constexpr double kMass = 35.0, kDrop = 0.10, kG = 9.81;

// A block free in the plane with one contact point at its centre of mass (so contact forces
// make no moment), marked as its foot's friction point.
std::shared_ptr<const Model> block_model() {
  return std::make_shared<const Model>(ModelBuilder("block")
                                           .body("block", kMass, {0.0, 0.0}, kMass * 0.02 / 6.0)
                                           .planar("base", "world", "block", {"x", "z", "pitch"})
                                           .point("sole", "block", {0.0, 0.0}, true)
                                           .build());
}

SimOptions options(IntegratorKind kind, double duration_s, double dt_s, double rate_hz) {
  SimOptions o = sim_options(duration_s, dt_s, kind, rate_hz);
  o.cvode.rtol = 1e-9;
  o.cvode.atol = 1e-11;
  return o;
}

struct DropRun {
  std::vector<GuardEvent> events;
  double min_z = 1e9, final_z = 0.0;
  SimResult result;
};

DropRun drop(IntegratorKind kind, double dt_s) {
  RobotSetup setup;
  setup.model = block_model();
  RobotSystem system(setup);
  VecX q = VecX::Zero(3), qd = VecX::Zero(3);
  q[1] = kDrop;
  SimState state = system.initial_state(0.0, q, qd);
  DropRun run;
  run.result = simulate(
      system, state, options(kind, 2.0, dt_s, 10000.0),
      [&](const SimState& s) { run.min_z = std::min(run.min_z, s.q[1]); },
      [&](const GuardEvent& e, const SimState&) { run.events.push_back(e); });
  run.final_z = state.q[1];
  return run;
}

TEST(GroundDrop, PaperGainsNeitherBounceNorSinkWithCvode) {
  const DropRun run = drop(IntegratorKind::cvode, 1e-4);
  ASSERT_TRUE(run.result.completed) << run.result.message;
  ASSERT_GE(run.events.size(), 1u);
  // Free fall to the ground: t = sqrt(2 h / g), located by CVODE's root finding.
  EXPECT_NEAR(run.events[0].time_s, std::sqrt(2 * kDrop / kG), 1e-6);
  EXPECT_EQ(run.events[0].direction, -1);
  // No bounce: the only contact event is the touchdown.
  EXPECT_EQ(run.events.size(), 1u);
  // The paper's requirement: sink less than 1 cm; the integral brings it back to the surface.
  EXPECT_GT(run.min_z, -0.01);
  EXPECT_LT(run.min_z, 0.0);
  EXPECT_NEAR(run.final_z, 0.0, 1e-4);
  std::printf("cvode drop: touchdown error %.2e s, max sink %.3e m, contact events %zu\n",
              run.events[0].time_s - std::sqrt(2 * kDrop / kG), -run.min_z, run.events.size());
}

TEST(GroundDrop, FixedStepLocatesTouchdownWithinTheStep) {
  // RK4 integrates free fall (a quadratic) exactly, so the located touchdown is exact too,
  // although dt = 1e-3 puts grid points 1 ms apart.
  for (IntegratorKind kind : {IntegratorKind::rk4, IntegratorKind::semi_implicit_euler}) {
    const double dt = kind == IntegratorKind::rk4 ? 1e-3 : 1e-4;
    const DropRun run = drop(kind, dt);
    ASSERT_TRUE(run.result.completed) << run.result.message;
    ASSERT_GE(run.events.size(), 1u);
    // Semi-implicit Euler's free fall is off by O(g t dt) = 1e-4 s in time.
    const double tolerance = kind == IntegratorKind::rk4 ? 1e-9 : 2e-4;
    EXPECT_NEAR(run.events[0].time_s, std::sqrt(2 * kDrop / kG), tolerance) << to_string(kind);
    EXPECT_EQ(run.events.size(), 1u) << to_string(kind);
    EXPECT_GT(run.min_z, -0.01) << to_string(kind);
  }
}

TEST(GroundDrop, TheWorkCountsSayWhatTheStepsWereFor) {
  // RK4 at 1 ms: four right-hand sides a step, no Jacobian, every grid step taken once and the
  // touchdown located by re-integrations on top. CVODE: its own counters, a restart at the
  // touchdown, more right-hand sides than steps.
  const DropRun rk4 = drop(IntegratorKind::rk4, 1e-3);
  ASSERT_TRUE(rk4.result.completed) << rk4.result.message;
  const IntegratorWork& w = rk4.result.work;
  EXPECT_EQ(w.rate_evaluations, 4 * w.steps);
  EXPECT_EQ(w.linearisations, 0);
  EXPECT_EQ(w.rejected_steps, 0);
  EXPECT_EQ(w.scheduled_stops, 0);
  EXPECT_GT(w.locate_steps, 0);
  EXPECT_GE(w.steps, rk4.result.plan.steps + w.locate_steps);

  const DropRun cvode = drop(IntegratorKind::cvode, 1e-3);
  ASSERT_TRUE(cvode.result.completed) << cvode.result.message;
  const IntegratorWork& c = cvode.result.work;
  EXPECT_EQ(c.steps, cvode.result.steps);
  EXPECT_GE(c.scheduled_stops, static_cast<long long>(cvode.events.size()));
  EXPECT_GT(c.rate_evaluations, c.steps);
  EXPECT_GT(c.linearisations, 0);
  EXPECT_GE(c.factorisations, c.linearisations);
}

TEST(GroundDrop, TheStepSinkSeesBetweenTheSamplesAndChangesNothing) {
  // The 35 kg block dropped 10 cm, logged at 10 Hz: the samples miss most of the landing, the
  // steps handed to the step sink (in time order) see it; the run's end state is the same bits
  // with and without the sink (CVODE then steps one internal step at a time: the same steps).
  for (IntegratorKind kind : {IntegratorKind::rosenbrock2, IntegratorKind::cvode}) {
    SCOPED_TRACE(to_string(kind));
    RobotSetup setup;
    setup.model = block_model();
    SimOptions o = options(kind, 1.0, 1e-3, 10.0);
    if (kind == IntegratorKind::rosenbrock2) o.error_control = {1e-3, 1e-5};
    auto run = [&](bool with_steps, double& min_z_samples, double& min_z_steps, int& steps) {
      RobotSystem system(setup);
      VecX q = VecX::Zero(3), qd = VecX::Zero(3);
      q[1] = kDrop;
      SimState state = system.initial_state(0.0, q, qd);
      double last_t = -1.0;
      const LogSink on_step = [&](const SimState& s) {
        EXPECT_GE(s.time_s, last_t);
        last_t = s.time_s;
        min_z_steps = std::min(min_z_steps, s.q[1]);
        ++steps;
      };
      const SimResult r = simulate(
          system, state, o, [&](const SimState& s) { min_z_samples = std::min(min_z_samples, s.q[1]); },
          {}, nullptr, with_steps ? on_step : LogSink{});
      EXPECT_TRUE(r.completed) << r.message;
      return state;
    };
    double samples_a = 1.0, steps_a = 1.0, samples_b = 1.0, steps_b = 1.0;
    int handed_a = 0, handed_b = 0;
    const SimState with = run(true, samples_a, steps_a, handed_a);
    const SimState without = run(false, samples_b, steps_b, handed_b);
    std::printf("lowest: samples %.3e m, steps %.3e m, %d steps handed\n", samples_a, steps_a, handed_a);
    EXPECT_TRUE(same_state(with, without));
    EXPECT_EQ(samples_a, samples_b);
    EXPECT_GT(handed_a, 100);
    // The landing sinks the block 1.44 mm (the paper's ground rig, `bipedsim tune ground`,
    // which CVODE at rtol 1e-9 gives to 3 digits); the 10 Hz samples see 0.07 mm of it.
    EXPECT_NEAR(steps_a, -1.44e-3, 0.02e-3);
    EXPECT_GT(samples_a, -2e-4);
  }
}

TEST(GroundContact, LiftoffWaitsForTheHysteresisBand) {
  // A point touches down when its height crosses 0 downward but lifts off only once it is
  // kLiftoffHeight_m (0.1 µm) above the ground: a toe resting within round-off of the ground
  // must not chatter. The guard is the height, less the band while in contact.
  RobotSetup setup;
  setup.model = block_model();
  RobotSystem system(setup);
  VecX q = VecX::Zero(3), qd = VecX::Zero(3);
  SimState state = system.initial_state(0.0, q, qd);  // standing at z = 0: in contact
  ASSERT_EQ(system.guard_direction(0, state), +1);    // what matters now is a liftoff
  std::vector<double> g(1);
  for (const double z : {0.0, 0.5 * kLiftoffHeight_m, 2.0 * kLiftoffHeight_m}) {
    state.q[1] = z;
    system.guards(state, g);
    EXPECT_DOUBLE_EQ(g[0], z - kLiftoffHeight_m) << "in contact at z = " << z;
  }
  // Out of contact the guard is the plain height: a touchdown at zero.
  q[1] = 0.5 * kLiftoffHeight_m;
  SimState above = system.initial_state(0.0, q, qd);
  ASSERT_EQ(system.guard_direction(0, above), -1);
  system.guards(above, g);
  EXPECT_DOUBLE_EQ(g[0], 0.5 * kLiftoffHeight_m);
}

struct PushRun {
  double max_slide = 0.0, final_x = 0.0;
  SimResult result;
};

PushRun push(std::optional<double> mu, IntegratorKind kind) {
  RobotSetup setup;
  setup.model = block_model();
  setup.contact.coulomb_mu = mu;
  // 400 N along +x at the centre of mass from t = 0.5 s on (the paper's friction rig).
  setup.pushes.push_back({2, Vec2::Zero(), Vec2(400.0, 0.0), 0.5, 3.0});
  RobotSystem system(setup);
  VecX q = VecX::Zero(3), qd = VecX::Zero(3);  // standing on the ground, z = 0
  SimState state = system.initial_state(0.0, q, qd);
  PushRun run;
  run.result = simulate(system, state, options(kind, 3.0, 1e-4, 1000.0), [&](const SimState& s) {
    run.max_slide = std::max(run.max_slide, std::abs(s.q[0]));
  });
  run.final_x = state.q[0];
  return run;
}

TEST(Friction, PaperGainsHoldA400NewtonPushWithinOneCentimetre) {
  for (IntegratorKind kind : {IntegratorKind::cvode, IntegratorKind::rk4}) {
    const PushRun run = push(std::nullopt, kind);
    ASSERT_TRUE(run.result.completed) << run.result.message;
    EXPECT_LT(run.max_slide, 0.01) << to_string(kind);
    // Static deflection F / Kp = 5 mm at most; the integral then pulls it back toward 0.
    EXPECT_GT(run.max_slide, 1e-3) << to_string(kind);
    EXPECT_LT(std::abs(run.final_x), 2e-3) << to_string(kind);
    std::printf("%s push: max slide %.3e m, final %.3e m\n", std::string(to_string(kind)).c_str(),
                run.max_slide, run.final_x);
  }
}

TEST(Friction, CoulombLimitLetsItSlide) {
  // mu = 0.2: at most 0.2 * 35 * 9.81 = 69 N resists 400 N, so it accelerates at >= 9.5 m/s^2
  // for 2.5 s: well over a metre.
  const PushRun run = push(0.2, IntegratorKind::rk4);
  ASSERT_TRUE(run.result.completed) << run.result.message;
  EXPECT_GT(run.final_x, 1.0);
  const double a_min = (400.0 - 0.2 * kMass * kG) / kMass;
  EXPECT_GT(run.final_x, 0.5 * a_min * 2.5 * 2.5 * 0.95);
}

// The block of block_model() on its own ground contact, sunk 1 mm (in contact), at rest, its
// kinematics made: for checks of the contact's laws at one state.
struct SunkBlock {
  std::shared_ptr<const Model> model;
  GroundContact contact;
  SimState state;
  DynamicsData data;
  explicit SunkBlock(const ContactSettings& settings)
      : model(block_model()),
        contact(make_contact_layout(*model), settings, 0, 0),
        state(3, contact.state_layout().z_size(), contact.state_layout().mode_size()),
        data(*model) {
    contact.init_state(state);
    state.q[1] = -1e-3;
    forward_kinematics(*model, state.q, state.qd, data);
    contact.settle_initial_contacts(data, state);
  }
};

TEST(Friction, OneFrictionForceForTheForcesTheJacobianAndTheRelatching) {
  // A block sunk 1 mm (in contact) and 5 cm from its anchor, mu = 0.2: the friction PID asks for
  // 4000 N, far beyond mu Fz, so the foot slips: the forces apply the limit and stop the
  // integral, the Jacobian leaves the friction out, and the relatching moves the anchor so that
  // the PID asks for exactly the limit.
  ContactSettings settings;
  settings.coulomb_mu = 0.2;
  SunkBlock block(settings);
  auto& [model, contact, state, data] = block;
  const ContactStateLayout& cs = contact.state_layout();
  ASSERT_TRUE(contact.foot_in_contact(state, 0));
  state.z[cs.anchor(0)] = 0.05;

  const FootFriction friction = contact.friction_force(data, state, 0);
  ASSERT_TRUE(friction.acting);
  EXPECT_TRUE(friction.slipping);
  EXPECT_DOUBLE_EQ(friction.pid_N, settings.friction.kp * 0.05);
  EXPECT_DOUBLE_EQ(friction.limit_N, 0.2 * settings.ground.kp * 1e-3);
  EXPECT_EQ(friction.force_N, friction.limit_N);

  VecX zdot = VecX::Zero(cs.z_size());
  ContactOutput out(contact.layout());
  contact.forces(data, state, zdot, out);
  EXPECT_EQ(out.friction_N[0], friction.force_N);
  EXPECT_EQ(out.normal_total_N[0], out.normal_N[0]);
  EXPECT_EQ(zdot[cs.friction_integral(0)], 0.0);  // anti-windup while slipping

  StiffJacobian jacobian(3, cs.z_size());
  jacobian.clear_stiffness();
  contact.add_jacobian(*model, data, state, jacobian);
  EXPECT_EQ(jacobian.tau_z.col(cs.anchor(0)).norm(), 0.0);  // no friction derivative
  EXPECT_NE(jacobian.tau_q.norm(), 0.0);                     // the ground's

  ASSERT_TRUE(contact.relatch_slipping_anchors(data, state));
  const FootFriction relatched = contact.friction_force(data, state, 0);
  EXPECT_NEAR(relatched.pid_N, friction.limit_N, 1e-9 * friction.limit_N);
  EXPECT_LT(std::abs(state.z[cs.anchor(0)]), 0.05);
}

TEST(GroundContact, TheSmoothBranchMarksHeldPointsAndSlippingFeet) {
  // A block sunk 1 mm (in contact) on the no_pull ground: pushing, its point is on the smooth
  // branch (bit 0 clear, and bit 1 clear while its friction holds); rising at 1 m/s the PID pulls
  // (-Kd · 1 m/s + Kp · 1 mm < 0), the force is held at zero: bit 0. Far from its anchor with
  // mu = 0.2 the foot slips: bit 1. The bits start at the offset asked for.
  ContactSettings settings;
  settings.mode = GroundMode::no_pull;
  settings.coulomb_mu = 0.2;
  SunkBlock block(settings);
  auto& [model, contact, state, data] = block;
  const ContactStateLayout& cs = contact.state_layout();
  ASSERT_TRUE(contact.foot_in_contact(state, 0));
  EXPECT_EQ(contact.smooth_branch(data, state, 0), 0u);
  state.qd[1] = 1.0;
  forward_kinematics(*model, state.q, state.qd, data);
  EXPECT_EQ(contact.smooth_branch(data, state, 0), 1u);
  EXPECT_EQ(contact.smooth_branch(data, state, 5), 1u << 5);
  state.qd[1] = 0.0;
  state.z[cs.anchor(0)] = 0.05;
  forward_kinematics(*model, state.q, state.qd, data);
  EXPECT_EQ(contact.smooth_branch(data, state, 0), 2u);
}

TEST(ContactSignal, ForcedOffTheFootFallsThroughAndOnItTouchesDownAtOnce) {
  // The paper's "digital signal": with the signal off the ground ignores the foot entirely.
  RobotSetup setup;
  setup.model = block_model();
  setup.signals = {{0.5, 0, false}, {0.6, 0, true}};
  RobotSystem system(setup);
  SimState state = system.initial_state(0.0, VecX::Zero(3), VecX::Zero(3));
  const ContactStateLayout& cs = system.contact_state();
  EXPECT_EQ(state.mode[cs.in_contact(0)], 1);  // starts on the ground, in contact
  double z_before_off = 0.0, z_at_on = 0.0;
  std::vector<GuardEvent> events;
  bool contact_while_off = false;
  const SimResult r = simulate(
      system, state, options(IntegratorKind::rk4, 0.8, 1e-5, 10000.0),
      [&](const SimState& s) {
        if (std::abs(s.time_s - 0.5) < 1e-9) z_before_off = s.q[1];
        if (std::abs(s.time_s - 0.6) < 1e-9) z_at_on = s.q[1];
        if (s.time_s > 0.5 && s.time_s < 0.6 && s.mode[cs.in_contact(0)]) contact_while_off = true;
      },
      [&](const GuardEvent& e, const SimState&) { events.push_back(e); });
  ASSERT_TRUE(r.completed) << r.message;
  EXPECT_EQ(r.scheduled_events, 2);
  EXPECT_FALSE(contact_while_off);
  // Free fall for 0.1 s: z drops by g t^2 / 2 = 0.049 m (it started at rest on the ground).
  EXPECT_NEAR(z_at_on - z_before_off, -0.5 * kG * 0.1 * 0.1, 1e-4);
  // Switched on 5 cm below ground, the point is in contact at once (no guard crossing needed);
  // the stiff ground then throws it out (a liftoff follows).
  EXPECT_EQ(state.mode[cs.signal(0)], 1);
  ASSERT_FALSE(events.empty());
  EXPECT_GT(events.front().time_s, 0.6);
  EXPECT_EQ(events.front().direction, +1);
}

TEST(Divergence, PenetrationBeyondTheLimitStopsTheRun) {
  // Ground gains 1000x too soft: the block sinks far below the 10 cm limit.
  RobotSetup setup;
  setup.model = block_model();
  setup.contact.ground = {1.8e3, 3e1, 0.0};
  RobotSystem system(setup);
  VecX q = VecX::Zero(3);
  q[1] = kDrop;
  SimState state = system.initial_state(0.0, q, VecX::Zero(3));
  long long rows = 0;
  const SimResult r = simulate(system, state, options(IntegratorKind::rk4, 3.0, 1e-4, 100.0),
                               [&](const SimState&) { ++rows; });
  EXPECT_FALSE(r.completed);
  EXPECT_TRUE(r.diverged);
  EXPECT_NE(r.message.find("contact point 'sole'"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("below the ground"), std::string::npos) << r.message;
  EXPECT_GT(rows, 10);  // the log up to the failure is kept
  EXPECT_GT(state.q[1], -0.10 - 0.05);  // the state returned is the last sound one
}

// --- The ground on a slope: heights along the plane's normal, slides along it. ---

TEST(GroundSlope, ZeroSlopeIsTheFlatGroundBitForBit) {
  const GroundPlane flat = GroundPlane::inclined(0.0);
  EXPECT_EQ(flat.normal, Vec2(0.0, 1.0));
  EXPECT_EQ(flat.tangent, Vec2(1.0, 0.0));
  // The same drop and push with the default settings and with an explicit slope of 0.
  auto final_q = [&](bool explicit_zero) {
    RobotSetup setup;
    setup.model = block_model();
    if (explicit_zero) setup.contact.plane = flat;
    setup.pushes.push_back({2, Vec2::Zero(), Vec2(400.0, 0.0), 0.3, 0.6});
    RobotSystem system(setup);
    VecX q = VecX::Zero(3);
    q[1] = kDrop;
    SimState state = system.initial_state(0.0, q, VecX::Zero(3));
    const SimResult r = simulate(system, state, options(IntegratorKind::rk4, 0.8, 1e-4, 100.0), {});
    EXPECT_TRUE(r.completed) << r.message;
    return state.q;
  };
  const VecX q_default = final_q(false), q_zero = final_q(true);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(q_zero[i], q_default[i]) << i;  // bit for bit
}

TEST(GroundSlope, ABlockRestsOnASlopeHeldByFriction) {
  // On a slope of 0.2 rad the ground pushes m g cos γ along the normal and friction holds
  // m g sin γ along the tangent; the integrals bring both errors back to zero.
  const double slope = 0.2;
  RobotSetup setup;
  setup.model = block_model();
  setup.contact.plane = GroundPlane::inclined(slope);
  RobotSystem system(setup);
  SimState state = system.initial_state(0.0, VecX::Zero(3), VecX::Zero(3));
  const SimResult r = simulate(system, state, options(IntegratorKind::cvode, 3.0, 1e-3, 100.0), {});
  ASSERT_TRUE(r.completed) << r.message;
  RobotOutputs out = system.make_outputs();
  system.evaluate(state.time_s, state, out);
  EXPECT_NEAR(out.contact.normal_N[0], kMass * kG * std::cos(slope), 1e-2);
  // Friction on the robot along the downhill tangent: uphill, -m g sin γ.
  EXPECT_NEAR(out.contact.friction_N[0], -kMass * kG * std::sin(slope), 1e-2);
  EXPECT_LT(std::abs(out.contact.slide_m[0]), 1e-3);
  EXPECT_NEAR(out.contact.height_m[0], 0.0, 1e-4);
}

TEST(GroundSlope, BelowTheFrictionAngleItHoldsAboveItSlides) {
  // Coulomb: the block slides when tan γ > μ; measured along the plane's tangent.
  for (const double mu : {0.3, 0.1}) {
    const double slope = 0.2;  // tan 0.2 = 0.203
    RobotSetup setup;
    setup.model = block_model();
    setup.contact.plane = GroundPlane::inclined(slope);
    setup.contact.coulomb_mu = mu;
    RobotSystem system(setup);
    SimState state = system.initial_state(0.0, VecX::Zero(3), VecX::Zero(3));
    const SimResult r = simulate(system, state, options(IntegratorKind::rk4, 1.0, 1e-4, 100.0), {});
    ASSERT_TRUE(r.completed) << r.message;
    const double along = setup.contact.plane.along_m(Vec2(state.q[0], state.q[1]));
    if (mu > std::tan(slope)) {
      EXPECT_LT(std::abs(along), 0.01) << mu;
    } else {
      // a = g (sin γ - μ cos γ) = 0.97 m/s^2 down the slope: about 0.49 m in 1 s.
      const double a = kG * (std::sin(slope) - mu * std::cos(slope));
      EXPECT_NEAR(along, 0.5 * a, 0.05) << mu;
    }
  }
}

TEST(GroundSlope, OutOfRangeSlopesAreInputErrors) {
  EXPECT_THROW(GroundPlane::inclined(0.9), InputError);
  EXPECT_THROW(GroundPlane::inclined(-1.0), InputError);
  EXPECT_THROW(GroundPlane::inclined(std::nan("")), InputError);
  try {
    GroundPlane::inclined(2.0);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bipedsim
