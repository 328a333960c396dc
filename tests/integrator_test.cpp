// The fixed-step integrators of src/sim/integrator.hpp, rosenbrock2 above all: its order, its
// stability far beyond the explicit limit, the analytic Jacobian it relies on, and a step loop
// that never allocates (for every integrator, CVODE included).
#include "sim/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "allocation_counter.hpp"
#include "model/model.hpp"
#include "scenario/robot_system.hpp"
#include "sim/simulate.hpp"


namespace bipedsim {
namespace {

/// m x'' + c x' + k x = 0, with its analytic Jacobian (or without: the integrator differences).
class DampedOscillator final : public System {
 public:
  DampedOscillator(double m, double c, double k, bool analytic) : m_(m), c_(c), k_(k), analytic_(analytic) {}
  int nq() const override { return 1; }
  void derivatives(double, const SimState& s, VecX& qdd, VecX&) override {
    qdd[0] = -(c_ * s.qd[0] + k_ * s.q[0]) / m_;
  }
  bool stiff_jacobian(double, const SimState&, StiffJacobian& j) override {
    if (!analytic_) return false;
    j.mass(0, 0) = m_;
    j.tau_q(0, 0) = -k_;
    j.tau_v(0, 0) = -c_;
    return true;
  }
  /// x(t) from x(0) = 1, x'(0) = 0 (underdamped).
  double exact(double t) const {
    const double zeta_w = c_ / (2 * m_), w = std::sqrt(k_ / m_ - zeta_w * zeta_w);
    return std::exp(-zeta_w * t) * (std::cos(w * t) + zeta_w / w * std::sin(w * t));
  }

 private:
  double m_, c_, k_;
  bool analytic_;
};

double oscillator_error(bool analytic, double dt) {
  DampedOscillator system(2.0, 0.4, 50.0, analytic);
  SimState s(1, 0);
  s.q[0] = 1.0;
  FixedStepIntegrator integrator(IntegratorKind::rosenbrock2, 1, 0);
  const double duration = 2.0;
  const long steps = std::lround(duration / dt);
  for (long i = 0; i < steps; ++i) integrator.step(system, s, dt);
  return std::abs(s.q[0] - system.exact(duration));
}

TEST(Rosenbrock2, IsSecondOrder) {
  // Halving the step divides the error by 4 for a second-order method; the bounds allow for the
  // error constant's drift at the coarse end.
  for (bool analytic : {true, false}) {
    const double e1 = oscillator_error(analytic, 4e-3), e2 = oscillator_error(analytic, 2e-3),
                 e3 = oscillator_error(analytic, 1e-3);
    EXPECT_GT(e1 / e2, 3.6) << "analytic " << analytic;
    EXPECT_LT(e1 / e2, 4.4) << "analytic " << analytic;
    EXPECT_GT(e2 / e3, 3.6) << "analytic " << analytic;
    EXPECT_LT(e2 / e3, 4.4) << "analytic " << analytic;
    EXPECT_LT(e3, 1e-4) << "analytic " << analytic;
  }
  // Differencing the Jacobian changes W by ~1e-7 relative: the same answer to far below the error.
  EXPECT_NEAR(oscillator_error(true, 1e-3), oscillator_error(false, 1e-3), 1e-8);
}

TEST(Rosenbrock2, StaysStableAndDampsFarBeyondTheExplicitLimit) {
  // k/m = 1e8: explicit methods need dt < 2/ω = 2e-4 s. At 50x that step an L-stable method
  // damps the mode instead of blowing up; RK4 at the same step explodes (the contrast is the
  // point of the integrator).
  DampedOscillator system(1.0, 1e3, 1e8, true);
  SimState ros(1, 0), rk4(1, 0);
  ros.q[0] = rk4.q[0] = 1.0;
  FixedStepIntegrator rosenbrock(IntegratorKind::rosenbrock2, 1, 0), classic(IntegratorKind::rk4, 1, 0);
  for (int i = 0; i < 100; ++i) {
    rosenbrock.step(system, ros, 1e-2);
    classic.step(system, rk4, 1e-2);
    ASSERT_LE(std::abs(ros.q[0]), 1.0 + 1e-12) << "step " << i;
  }
  EXPECT_LT(std::abs(ros.q[0]), 1e-10);
  EXPECT_FALSE(std::abs(rk4.q[0]) < 1.0);  // grown without bound (or no longer finite)
}

/// m x'' = -K x for two coordinates with any 2 x 2 K (its analytic Jacobian given): a
/// non-symmetric K is a circulatory force, an indefinite one an unstable spring. Counts the
/// Jacobians asked for.
class TwoSprings final : public System {
 public:
  TwoSprings(double m, const Eigen::Matrix2d& k) : m_(m), k_(k) {}
  int nq() const override { return 2; }
  void derivatives(double, const SimState& s, VecX& qdd, VecX&) override {
    qdd = -(k_ * s.q) / m_;
  }
  bool stiff_jacobian(double, const SimState&, StiffJacobian& j) override {
    ++jacobians;
    j.mass = m_ * MatX::Identity(2, 2);
    j.tau_q = -k_;
    return true;
  }
  long jacobians = 0;

 private:
  double m_;
  Eigen::Matrix2d k_;
};

TEST(Rosenbrock2, OneStepIsROS2WhateverTheReducedMatrix) {
  // The step solves M - g² Kq (g = γ h). Symmetric positive definite (a spring) it is solved by
  // Cholesky; with a circulatory force (K non-symmetric) or an unstable spring stiff enough that
  // M - g² Kq is indefinite at this step, Cholesky does not apply and LU does. Either way the
  // step must be ROS2's formula on x = (q, qd), x' = A x: W = I - γ h A, W k1 = A x,
  // W k2 = A (x + h k1) - 2 k1, x+ = x + h (3/2 k1 + 1/2 k2), computed here with a full-pivot LU
  // of the 4 x 4 W. Agreement to 1e-12 relative is round-off; a Cholesky that read one triangle of
  // the non-symmetric matrix would be off by ~1e-2.
  const double m = 2.0, h = 0.01, gamma = 1.0 - 1.0 / std::sqrt(2.0);
  Eigen::Matrix2d spring, circulatory, unstable;
  spring << 50.0, 10.0, 10.0, 30.0;
  circulatory << 5e3, 2.5e3, -2.5e3, 3e3;
  unstable << -1e6, 0.0, 0.0, 30.0;  // 2 - g²·1e6 < 0 for g = 0.0029
  for (const auto& [name, k] : {std::pair{"spring", spring}, std::pair{"circulatory", circulatory},
                                std::pair{"unstable", unstable}}) {
    TwoSprings system(m, k);
    SimState s(2, 0);
    s.q << 1.0, 0.5;
    s.qd << -0.3, 0.2;
    Eigen::Vector4d x;
    x << s.q, s.qd;
    FixedStepIntegrator integrator(IntegratorKind::rosenbrock2, 2, 0);
    integrator.step(system, s, h);
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a.topRightCorner<2, 2>().setIdentity();
    a.bottomLeftCorner<2, 2>() = -k / m;
    const Eigen::Matrix4d w = Eigen::Matrix4d::Identity() - gamma * h * a;
    const Eigen::FullPivLU<Eigen::Matrix4d> lu(w);
    const Eigen::Vector4d k1 = lu.solve(a * x);
    const Eigen::Vector4d k2 = lu.solve(a * (x + h * k1) - 2.0 * k1);
    const Eigen::Vector4d expected = x + h * (1.5 * k1 + 0.5 * k2);
    Eigen::Vector4d got;
    got << s.q, s.qd;
    EXPECT_LT((got - expected).norm(), 1e-12 * expected.norm()) << name;
  }
}

TEST(Rosenbrock2, KeepsOneLinearisationThroughAGridStepsSubsteps) {
  // With error control a grid step is split into substeps; being a W-method, rosenbrock2 keeps
  // the linearisation made at the grid step's start for all of them (no contact set changes in
  // this system). So a run asks for exactly one Jacobian a grid step however many substeps it
  // takes, and is still accurate to its tolerance's order.
  Eigen::Matrix2d k;
  k << 50.0, 25.0, -25.0, 30.0;
  TwoSprings system(2.0, k);
  SimState s(2, 0);
  s.q << 1.0, 0.5;
  SimOptions o;
  o.integrator = IntegratorKind::rosenbrock2;
  o.dt_s = 0.1;  // 10 grid steps of 0.1 s, each far too long for 1e-6
  o.duration_s = 1.0;
  o.output_rate_hz = 10.0;
  o.error_control = ErrorControl{1e-6, 1e-8};
  const SimResult r = simulate(system, s, o, {});
  ASSERT_TRUE(r.completed) << r.message;
  EXPECT_EQ(system.jacobians, 10);
  // Against RK4 at 1e-5 (exact here): the local tolerance 1e-6 over ~10² substeps.
  TwoSprings exact_system(2.0, k);
  SimState exact(2, 0);
  exact.q << 1.0, 0.5;
  FixedStepIntegrator rk4(IntegratorKind::rk4, 2, 0);
  for (int i = 0; i < 100000; ++i) rk4.step(exact_system, exact, 1e-5);
  EXPECT_LT((s.q - exact.q).norm(), 1e-4);
  std::printf("10 grid steps: %ld Jacobians, error %.2e\n", system.jacobians,
              (s.q - exact.q).norm());
}

/// q'' = -c (q' - 1): a velocity relaxing to 1 with rate c (a servo's damping on a light foot).
class VelocityRelaxation final : public System {
 public:
  explicit VelocityRelaxation(double c) : c_(c) {}
  int nq() const override { return 1; }
  void derivatives(double, const SimState& s, VecX& qdd, VecX&) override {
    qdd[0] = -c_ * (s.qd[0] - 1.0);
  }
  bool stiff_jacobian(double, const SimState&, StiffJacobian& j) override {
    j.mass(0, 0) = 1.0;
    j.tau_v(0, 0) = -c_;
    return true;
  }

 private:
  double c_;
};

TEST(Rosenbrock2, ErrorEstimateTracksTheTrueErrorOfAStiffTransient) {
  // One step from rest, c = 1e6 (a 1 µs transient), h from 1e-3 to 1e-5 (h c = 1000 to 10). The
  // filtered estimate W⁻¹ h/2 (k1 + k2) must be of the size of the step's true error in qd at
  // each h, 1 to 3 times it: an estimate, not a bound. The unfiltered h/2 (k1 + k2) would stay
  // O(1) whatever h (the embedded x + h k1 is not L-stable), far above the error at large h c.
  const double c = 1e6;
  for (double h : {1e-3, 1e-4, 1e-5}) {
    VelocityRelaxation system(c);
    SimState s(1, 0);
    FixedStepIntegrator integrator(IntegratorKind::rosenbrock2, 1, 0);
    const ErrorControl control{1e-12, 1e-6};  // the error relative to 1e-6 (rtol: on, negligible)
    const double estimate = integrator.step_estimated(system, s, h, control);
    const double qd_exact = -std::expm1(-c * h);
    const double actual = std::abs(s.qd[0] - qd_exact) / 1e-6;
    EXPECT_GT(estimate, 1.0 * actual) << "h " << h;
    EXPECT_LT(estimate, 3.0 * actual) << "h " << h;
  }
}

/// q'' = u(t), u a step from 0 to 1 at a scheduled event t = 1 (right-continuous, as a servo's
/// desired rate at a trajectory knot): q = (t - 1)² / 2 after it.
class KnotForcing final : public System {
 public:
  int nq() const override { return 1; }
  void derivatives(double t, const SimState&, VecX& qdd, VecX&) override {
    qdd[0] = t >= 1.0 ? 1.0 : 0.0;
  }
  double next_event_time(double after_s) const override {
    return after_s < 1.0 ? 1.0 : std::numeric_limits<double>::infinity();
  }
};

TEST(StepEnd, AStepEndingAtAKnotSeesTheSegmentItIntegrates) {
  // Grid steps of 0.3 s: the third ends at 0.9, a step of 0.1 s ends at the knot, the rest lie
  // after it. Evaluated at t + h itself, the end stage of the step ending at the knot saw the
  // next segment's u = 1: an error of h/6 = 0.017 m/s in RK4's qd there, h/2 in ROS2's, carried
  // to the end. At step_end_time (the double before) it sees u = 0 as the step's interval does.
  // RK4 and ROS2 (Heun's method for this J) integrate the quadratic after the knot exactly:
  // what is left is round-off.
  for (IntegratorKind kind : {IntegratorKind::rk4, IntegratorKind::rosenbrock2}) {
    KnotForcing system;
    SimState s(1, 0);
    SimOptions o;
    o.integrator = kind;
    o.dt_s = 0.3;
    o.duration_s = 1.5;
    o.output_rate_hz = 1.0 / 0.3;
    const SimResult r = simulate(system, s, o, {});
    ASSERT_TRUE(r.completed) << r.message;
    EXPECT_NEAR(s.qd[0], 0.5, 1e-12) << to_string(kind);
    EXPECT_NEAR(s.q[0], 0.125, 1e-12) << to_string(kind);
  }
  EXPECT_LT(step_end_time(0.9, 0.1), 1.0);
  EXPECT_EQ(std::nextafter(step_end_time(0.9, 0.1), 2.0), 1.0);
}

// The paper's biped standing in the ground at a state where every PID is busy.
struct BusyStand {
  std::unique_ptr<RobotSystem> system;
  SimState state;
};

BusyStand busy_stand() {
  RobotSetup setup;
  setup.model = std::make_shared<const Model>(
      load_model(std::string(BIPEDSIM_SOURCE_DIR) + "/examples/models/paper_biped.yaml"));
  const Model& m = *setup.model;
  for (size_t j = 0; j < m.actuated_coordinates().size(); ++j) {
    JointServo s;
    s.joint = m.actuated_joint_names()[j];
    s.coordinate = m.actuated_coordinates()[j];
    s.hold_angle_rad = 0.05 * static_cast<double>(j + 1);
    setup.servos.push_back(s);
  }
  BusyStand b;
  b.system = std::make_unique<RobotSystem>(setup);
  VecX q = VecX::Zero(9), qd = VecX::Zero(9);
  q[1] = 0.845;  // every sole point 5 mm deep
  b.state = b.system->initial_state(0.0, q, qd);
  for (int i = 0; i < 9; ++i) {
    b.state.q[i] += 1e-3 * std::sin(1.0 + i);
    b.state.qd[i] = 0.05 * std::cos(2.0 + i);
  }
  for (int i = 0; i < b.system->nz(); ++i) b.state.z[i] = 1e-5 * std::sin(3.0 + i);
  return b;
}

TEST(StiffJacobian, MatchesDifferencesOfTheRobotsForces) {
  // M ∂qdd/∂x by central differences against the analytic ∂τ/∂x. They differ by the terms the
  // analytic one leaves out (∂h/∂q, ∂M/∂q qdd, the points' Jacobians turning): gravity and
  // inertia, ~1e2 N·m/rad, and the geometric stiffness F ∂Jᵀ/∂q of the 9 kN point forces of a
  // 5 mm sink, ~1e3 N·m/rad, against the ground's 1.8e6 N/m on levers of 0.1-1 m. So ∂τ/∂q
  // agrees to 2e-2 of its size, ∂τ/∂qd to 1e-4; ∂τ/∂z and ∂ż/∂x are exact up to the
  // differences' round-off.
  BusyStand b = busy_stand();
  RobotSystem& system = *b.system;
  const int nq = system.nq(), nz = system.nz();
  StiffJacobian analytic(nq, nz);
  ASSERT_TRUE(system.stiff_jacobian(0.0, b.state, analytic));
  MatX dq(nq, nq), dv(nq, nq), dz(nq, nz), zq(nz, nq), zv(nz, nq);
  VecX qdd_p(nq), qdd_m(nq), zd_p(nz), zd_m(nz);
  auto difference = [&](double& x, double delta, MatX& force, MatX* rate, int col) {
    const double saved = x;
    x = saved + delta;
    system.derivatives(0.0, b.state, qdd_p, zd_p);
    x = saved - delta;
    system.derivatives(0.0, b.state, qdd_m, zd_m);
    x = saved;
    force.col(col) = analytic.mass * (qdd_p - qdd_m) / (2 * delta);
    if (rate) rate->col(col) = (zd_p - zd_m) / (2 * delta);
  };
  for (int j = 0; j < nq; ++j) difference(b.state.q[j], 1e-7, dq, &zq, j);
  for (int j = 0; j < nq; ++j) difference(b.state.qd[j], 1e-6, dv, &zv, j);
  for (int j = 0; j < nz; ++j) difference(b.state.z[j], 1e-9, dz, nullptr, j);
  // Anchors have no rate between events (see StiffJacobian): their ż column is left out.
  auto relative = [](const MatX& a, const MatX& fd) { return (a - fd).norm() / a.norm(); };
  EXPECT_LT(relative(analytic.tau_q, dq), 2e-2);
  EXPECT_LT(relative(analytic.tau_v, dv), 1e-4);
  EXPECT_LT(relative(analytic.tau_z, dz), 1e-6);
  EXPECT_LT(relative(analytic.zdot_q, zq), 1e-6);
  EXPECT_LT(analytic.zdot_v.norm(), 1e-12);  // no integral's rate depends on a velocity
  EXPECT_LT(zv.norm(), 1e-6);
  std::printf("relative differences: tau_q %.2e tau_v %.2e tau_z %.2e zdot_q %.2e\n",
              relative(analytic.tau_q, dq), relative(analytic.tau_v, dv),
              relative(analytic.tau_z, dz), relative(analytic.zdot_q, zq));
}

TEST(StepLoop, AllocatesNothingWhateverTheDuration) {
  // simulate() allocates its scratch once (states, the integrator, CVODE's memory). Then a run
  // 5x longer, through the same drop, touchdowns, chatter and standing, allocates no more: the
  // steps, event location and resets allocate nothing.
  struct Case {
    IntegratorKind kind;
    double dt;
    ErrorControl control;
  };
  for (const Case& c : {Case{IntegratorKind::semi_implicit_euler, 2e-5, {}},
                        Case{IntegratorKind::rk4, 2e-5, {}},
                        Case{IntegratorKind::rosenbrock2, 1e-3, {}},
                        Case{IntegratorKind::rosenbrock2, 1e-3, ErrorControl{1e-4, 1e-6}},
                        Case{IntegratorKind::cvode, 1e-3, {}}}) {
    auto run = [&](double duration) {
      BusyStand b = busy_stand();
      b.state.q[1] = 0.9;  // a 5 cm drop: the touchdowns are inside both runs
      b.state.qd.setZero();
      SimOptions o;
      o.integrator = c.kind;
      o.dt_s = c.dt;
      o.error_control = c.control;
      o.duration_s = duration;
      o.output_rate_hz = 1000.0;
      long samples = 0;
      const LogSink sink = [&](const SimState&) { ++samples; };
      SimResult result;
      const long allocated =
          testing::allocations_of([&] { result = simulate(*b.system, b.state, o, sink); });
      EXPECT_TRUE(result.completed) << result.message;
      EXPECT_GT(result.guard_events, 5);
      return allocated;
    };
    const long short_run = run(0.2), long_run = run(1.0);
    EXPECT_EQ(short_run, long_run) << to_string(c.kind) << (c.control.enabled() ? " controlled" : "")
                                   << ": 0.2 s allocated " << short_run << ", 1.0 s " << long_run;
  }
}

}  // namespace
}  // namespace bipedsim
