// Passive dynamic walking (src/analysis/passive_walker): the simplest walking model and the
// compass gait on a slope, their heel strikes, stride maps and limit cycles.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cstdio>

#include "analysis/passive_walker.hpp"
#include "dynamics/dynamics.hpp"
#include "core/input_error.hpp"

namespace bipedsim {
namespace {

const std::string kModels = std::string(BIPEDSIM_SOURCE_DIR) + "/examples/models/";

// --- An independent oracle: Garcia et al.'s own equations of the β → 0 limit, integrated by
// hand (RK4 and bisection), with their heel-strike law. Written for this test from the paper's
// equations: θ̈ = sin(θ − γ), φ̈ = sin(θ − γ) + (θ̇² − cos(θ − γ)) sin φ; heel strike at φ = 2θ
// (stance leg past vertical); θ+ = −θ−, θ̇+ = cos(2θ−) θ̇−, φ+ = −2θ−,
// φ̇+ = cos(2θ−)(1 − cos 2θ−) θ̇−. The reduced section state is (θ, θ̇).
struct GarciaStride {
  double theta = 0, theta_rate = 0, period = 0;
};

GarciaStride garcia_stride(double theta0, double rate0, double slope) {
  using V = Eigen::Vector4d;  // θ, θ̇, φ, φ̇
  auto f = [slope](const V& y) {
    const double s = std::sin(y[0] - slope), c = std::cos(y[0] - slope);
    return V(y[1], s, y[3], s + (y[1] * y[1] - c) * std::sin(y[2]));
  };
  auto rk4 = [&](const V& y, double h) {
    const V k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2), k4 = f(y + h * k3);
    return V(y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
  };
  auto strike = [](const V& y) { return y[2] - 2 * y[0]; };  // swing foot on the slope: 0
  V y(theta0, rate0, 2 * theta0, (1 - std::cos(2 * theta0)) * rate0);
  const double dt = 1e-3;
  double t = 0;
  for (int i = 0; i < 20000; ++i) {
    const V next = rk4(y, dt);
    // The real strike: φ − 2θ rises through 0 with the stance leg well past vertical.
    if (next[0] < -0.02 && strike(y) < 0 && strike(next) >= 0) {
      double lo = 0, hi = dt;
      for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
        const double mid = 0.5 * (lo + hi);
        (strike(rk4(y, mid)) < 0 ? lo : hi) = mid;
      }
      const V hit = rk4(y, hi);
      const double c2 = std::cos(2 * hit[0]);
      return {-hit[0], c2 * hit[1], t + hi};
    }
    y = next;
    t += dt;
  }
  return {};
}

// Newton on the oracle's (θ, θ̇) map; its Jacobian's eigenvalues.
struct GarciaCycle {
  double theta = 0, theta_rate = 0, period = 0;
  std::complex<double> eigenvalue;
};

GarciaCycle garcia_cycle(double slope, double theta, double rate) {
  GarciaCycle c;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const GarciaStride s0 = garcia_stride(theta, rate, slope);
    Eigen::Matrix2d jacobian;
    const double h = 1e-6;
    for (int j = 0; j < 2; ++j) {
      const double dt = j == 0 ? h : 0, dr = j == 1 ? h : 0;
      const GarciaStride p = garcia_stride(theta + dt, rate + dr, slope);
      const GarciaStride m = garcia_stride(theta - dt, rate - dr, slope);
      jacobian.col(j) = Eigen::Vector2d(p.theta - m.theta, p.theta_rate - m.theta_rate) / (2 * h);
    }
    const Eigen::Vector2d residual(s0.theta - theta, s0.theta_rate - rate);
    if (residual.norm() < 1e-14) {
      c = {theta, rate, s0.period, Eigen::EigenSolver<Eigen::Matrix2d>(jacobian).eigenvalues()[0]};
      return c;
    }
    const Eigen::Vector2d step = (jacobian - Eigen::Matrix2d::Identity()).lu().solve(-residual);
    theta += step[0];
    rate += step[1];
  }
  return c;
}

// --- The published values ---------------------------------------------------------------------
// Garcia, Chatterjee, Ruina, Coleman 1998, "The simplest walking model: stability, complexity,
// and scaling", J. Biomech. Eng. 120(2):281-288, at γ = 0.009, the stable (long-period) gait:
// θ* = 0.20031090049483, θ̇* = −0.19983247291764 (φ* = 2θ*, φ̇* = (1 − cos 2θ*) θ̇*), the
// stride map's eigenvalues −0.191 ± 0.556i (|λ| ≈ 0.588), stable for 0 < γ < 0.015 and
// unstable beyond by period doubling. (Values of Garcia et al.'s Table 1 as quoted in the public
// floquet_Garcia.m; the abstract says "one of which is stable when 0 < γ < 0.015 rad ...
// chaotic through a sequence of period doublings".)
constexpr double kGarciaTheta = 0.20031090049483, kGarciaThetaRate = -0.19983247291764;
const std::complex<double> kGarciaEigenvalue(-0.191, 0.556);

const LimitCycle& simplest_walker_cycle() {
  static const LimitCycle cycle = [] {
    const Model model = load_model(kModels + "simplest_walker.yaml");
    PassiveWalkOptions o;
    o.slope_rad = 0.009;
    const WalkerLegs legs = find_walker_legs(model);
    return find_limit_cycle(model, legs, initial_guess(model, legs, o), o);
  }();
  return cycle;
}

TEST(SimplestWalker, PublishedFixedPointAndEigenvaluesAtSlope0009) {
  const LimitCycle& c = simplest_walker_cycle();
  ASSERT_TRUE(c.converged) << c.message;
  // The model's feet weigh β = 1e-6 of the hip, not 0: the fixed point moves by O(β); the stride
  // map is computed to ~1e-11. So 1e-4 holds with a wide margin.
  EXPECT_NEAR(c.fixed_point[0], kGarciaTheta, 1e-4);
  EXPECT_NEAR(c.fixed_point[1], kGarciaThetaRate, 1e-4);
  EXPECT_NEAR(c.fixed_point[2], 2 * kGarciaTheta, 1e-4);
  EXPECT_NEAR(c.fixed_point[3], (1 - std::cos(2 * kGarciaTheta)) * kGarciaThetaRate, 1e-4);
  // The published eigenvalues carry three digits, and finite-difference eigenvalues of a
  // stride map are only moderately accurate (Bhounsule 2014, "Numerical accuracy of two
  // benchmark models of walking"): ours must agree with them to 2e-3 and with the oracle below
  // to 1e-4. The other two are ~0: the section constraint φ = 2θ, and the
  // swing leg's rate, which massless legs forget.
  ASSERT_EQ(c.eigenvalues.size(), 4u);
  EXPECT_NEAR(c.eigenvalues[0].real(), kGarciaEigenvalue.real(), 2e-3);
  EXPECT_NEAR(std::abs(c.eigenvalues[0].imag()), kGarciaEigenvalue.imag(), 2e-3);
  EXPECT_NEAR(c.eigenvalues[0].imag(), -c.eigenvalues[1].imag(), 1e-9);
  EXPECT_NEAR(std::abs(c.eigenvalues[0]), 0.588, 2e-3);
  EXPECT_LT(std::abs(c.eigenvalues[2]), 1e-3);
  EXPECT_TRUE(c.stable);
  // Step length 2 sin θ* along the slope.
  EXPECT_NEAR(c.step_length_m, 2 * std::sin(kGarciaTheta), 1e-6);
  std::printf("simplest walker at 0.009: theta* %.10f theta_rate* %.10f lambda %.6f%+.6fi "
              "period %.6f length %.6f\n",
              c.fixed_point[0], c.fixed_point[1], c.eigenvalues[0].real(),
              c.eigenvalues[0].imag(), c.step_period_s, c.step_length_m);
}

TEST(SimplestWalker, EngineAgreesWithGarciasEquationsIntegratedByHand) {
  // The oracle reproduces the published fixed point to 1e-10, so it checks itself; the engine
  // (model file, CRBA/RNEA, RK4 with located events, the KKT impact) must then agree with it on
  // the fixed point, the step period and the eigenvalues to O(β) + the finite differences.
  const GarciaCycle oracle = garcia_cycle(0.009, 0.2, -0.2);
  EXPECT_NEAR(oracle.theta, kGarciaTheta, 1e-9);
  EXPECT_NEAR(oracle.theta_rate, kGarciaThetaRate, 1e-9);
  const LimitCycle& c = simplest_walker_cycle();
  ASSERT_TRUE(c.converged) << c.message;
  EXPECT_NEAR(c.fixed_point[0], oracle.theta, 1e-6);
  EXPECT_NEAR(c.fixed_point[1], oracle.theta_rate, 1e-6);
  EXPECT_NEAR(c.step_period_s, oracle.period, 1e-5);
  EXPECT_NEAR(c.eigenvalues[0].real(), oracle.eigenvalue.real(), 1e-4);
  EXPECT_NEAR(std::abs(c.eigenvalues[0].imag()), std::abs(oracle.eigenvalue.imag()), 1e-4);
  std::printf("oracle: theta* %.12f theta_rate* %.12f period %.9f lambda %.7f%+.7fi\n",
              oracle.theta, oracle.theta_rate, oracle.period, oracle.eigenvalue.real(),
              std::abs(oracle.eigenvalue.imag()));
}

TEST(SimplestWalker, LosesStabilityByPeriodDoublingNearThePublishedSlope) {
  const Model model = load_model(kModels + "simplest_walker.yaml");
  const WalkerLegs legs = find_walker_legs(model);
  PassiveWalkOptions o;
  o.slope_rad = 0.0140;
  o.step_time_units = 4e-3;  // RK4's error stays ~1e-9: far below what moves the crossing
  const Continuation c =
      continue_limit_cycle(model, legs, 0.0140, 0.0160, 3, initial_guess(model, legs, o), o);
  for (const auto& p : c.points) ASSERT_TRUE(p.cycle.converged) << p.slope_rad << p.cycle.message;
  ASSERT_TRUE(c.stability_lost_at_rad.has_value());
  // Garcia et al.: stable for γ < 0.015 (their figure: period doubling at γ ≈ 0.0151).
  EXPECT_NEAR(*c.stability_lost_at_rad, 0.0151, 5e-4);
  EXPECT_NE(c.how.find("period doubling"), std::string::npos) << c.how;
  std::printf("stability lost at slope %.6f rad: %s\n", *c.stability_lost_at_rad, c.how.c_str());
}

// Goswami, Thuilot and Espiau 1998 ("A study of the passive gait of a compass-like biped
// robot: symmetry and chaos", IJRR 17(12); and the INRIA report RR-2996, 1996): a = b = 0.5 m,
// m = 5 kg, M = 10 kg, slope φ = 3°, the stable gait just after impact
// (θ_ns, θ_s, θ̇_ns, θ̇_s) = (−0.3234, 0.2187, −0.3772, −1.0918) rad, rad/s, angles from the
// vertical (the values commonly quoted from the paper). In section coordinates: θ = θ_s + γ,
// φ = θ_s − θ_ns, θ̇ = θ̇_s, φ̇ = θ̇_s − θ̇_ns. Four digits published: tolerance 1e-3 rad,
// 2e-3 rad/s.
TEST(CompassGait, GoswamisFixedPointAtThreeDegrees) {
  const Model model = load_model(kModels + "compass_gait.yaml");
  const WalkerLegs legs = find_walker_legs(model);
  PassiveWalkOptions o;
  o.slope_rad = 3.0 * std::numbers::pi / 180.0;
  const LimitCycle c = find_limit_cycle(model, legs, initial_guess(model, legs, o), o);
  ASSERT_TRUE(c.converged) << c.message;
  EXPECT_NEAR(c.fixed_point[0], 0.2187 + o.slope_rad, 1e-3);
  EXPECT_NEAR(c.fixed_point[2], 0.2187 + 0.3234, 1e-3);
  EXPECT_NEAR(c.fixed_point[1], -1.0918, 2e-3);
  EXPECT_NEAR(c.fixed_point[3], -1.0918 + 0.3772, 2e-3);
  EXPECT_TRUE(c.stable);
  // A periodic gait loses at each impact what it gains going down one step: m g L sin γ.
  EXPECT_NEAR(c.energy_lost_per_step_J, 20.0 * 9.81 * c.step_length_m * std::sin(o.slope_rad),
              1e-6);
  std::printf("compass gait at 3 deg: theta %.6f theta_rate %.6f phi %.6f phi_rate %.6f "
              "|lambda| %.6f period %.6f s length %.6f m\n",
              c.fixed_point[0], c.fixed_point[1], c.fixed_point[2], c.fixed_point[3],
              c.max_abs_eigenvalue, c.step_period_s, c.step_length_m);
}

// --- The heel strike ----------------------------------------------------------------------------

TEST(RigidImpact, KeepsAngularMomentumAboutTheNewStanceFoot) {
  for (const char* file : {"compass_gait.yaml", "simplest_walker.yaml"}) {
    const Model model = load_model(kModels + file);
    const WalkerLegs legs = find_walker_legs(model);
    // Just before a strike: legs symmetric about the slope normal (φ = 2θ, θ < 0), foot A
    // pinned, some rates.
    const double slope = 0.05, theta = -0.25, rate = -1.3;
    VecX q, qd;
    section_to_state(model, legs, slope, SectionState(theta, rate, 2 * theta, 0.4), q, qd);
    DynamicsData data(model);
    forward_kinematics(model, q, qd, data);
    const Vec2 foot_b = point_position(data, legs.foot_b.link, legs.foot_b.position_m);
    EXPECT_NEAR(GroundPlane::inclined(slope).height_m(foot_b), 0.0, 1e-12) << file;
    const double momentum_before = angular_momentum_about(model, data, foot_b);
    const double energy_before = kinetic_energy(model, data);
    const Model::LinkPoint strike[] = {legs.foot_b};
    const VecX qd_plus = plastic_impact(model, q, qd, strike, data);
    forward_kinematics(model, q, qd_plus, data);
    const double momentum_after = angular_momentum_about(model, data, foot_b);
    EXPECT_NEAR(momentum_after, momentum_before, 1e-12 * std::abs(momentum_before)) << file;
    EXPECT_LT(point_velocity(data, legs.foot_b.link, legs.foot_b.position_m).norm(), 1e-12);
    const double energy_after = kinetic_energy(model, data);
    // A plastic impact loses exactly the kinetic energy of the velocity jump.
    MatX mass;
    mass_matrix(model, q, mass, data);
    const VecX jump = qd_plus - qd;
    EXPECT_NEAR(energy_before - energy_after, 0.5 * jump.dot(mass * jump),
                1e-12 * energy_before)
        << file;
    if (file[0] == 's') {
      // Massless legs: Garcia et al.'s transition θ̇+ = cos 2θ θ̇−, φ̇+ = cos 2θ (1 − cos 2θ) θ̇−.
      const SectionState after = state_to_section_after_strike(legs, slope, q, qd_plus);
      const double c2 = std::cos(2 * theta);
      EXPECT_NEAR(after[0], -theta, 1e-12);
      EXPECT_NEAR(after[1], c2 * rate, 1e-5);
      EXPECT_NEAR(after[3], c2 * (1 - c2) * rate, 1e-5);
    }
  }
}

TEST(Energy, ConservedBetweenImpactsAndLostAtImpactAsTheImpactMapSays) {
  const Model model = load_model(kModels + "compass_gait.yaml");
  const WalkerLegs legs = find_walker_legs(model);
  PassiveWalkOptions o;
  o.slope_rad = 0.05;
  const Stride s = simulate_stride(model, legs, SectionState(0.27, -1.1, 0.54, -0.7), o);
  ASSERT_TRUE(s.ok) << s.failure;
  const double scale = 20.0 * 9.81 * 1.0;  // m g l, J
  EXPECT_LT(s.energy_drift_J, 1e-10 * scale);
  EXPECT_GT(s.energy_lost_at_impact_J, 0.01 * scale * 0.05);
  EXPECT_NEAR(s.energy_lost_at_impact_J, s.impact_jump_energy_J, 1e-9 * scale);
  std::printf("compass stride: energy drift %.3g J, lost at impact %.6g J (map: %.6g J)\n",
              s.energy_drift_J, s.energy_lost_at_impact_J, s.impact_jump_energy_J);
}

// The same stride through the project's compliant ground: as the ground stiffens (damping
// time fixed), the next section state approaches the rigid impact's.
TEST(CompliantHeelStrike, ApproachesTheRigidOneAsTheGroundGetsStiffer) {
  const Model model = load_model(kModels + "compass_gait.yaml");
  const WalkerLegs legs = find_walker_legs(model);
  PassiveWalkOptions o;
  o.slope_rad = 3.0 * std::numbers::pi / 180.0;
  const SectionState start(0.271028680500, -1.092383589890, 0.542057361004, -0.715009640999);
  const Stride rigid = simulate_stride(model, legs, start, o);
  ASSERT_TRUE(rigid.ok) << rigid.failure;
  o.heel_strike = HeelStrike::compliant;
  double last = 1e9;
  for (const double stiffness : {1e4, 1e5, 1e6}) {
    o.compliant.stiffness_mg_per_l = stiffness;
    const Stride s = simulate_stride(model, legs, start, o);
    ASSERT_TRUE(s.ok) << stiffness << ": " << s.failure;
    const double error = (s.end - rigid.end).cwiseAbs().maxCoeff();
    EXPECT_LT(error, 0.5 * last) << stiffness;
    last = error;
    std::printf("compliant k = %g m g / l: max |section - rigid| = %.3g, period %.6f vs %.6f\n",
                stiffness, error, s.step_period_s, rigid.step_period_s);
  }
  EXPECT_LT(last, 2e-3);
}

// The rigid-impact and compliant-ground versions of the simplest walker agree on the fixed
// point. The compliant ground (k = 1e6 m g / l, τ = 0.01 sqrt(l/g)) sinks the stance foot by
// m g / k = 1e-6 l and spreads the impact over ~τ, which moves one stride's section well below
// 1e-3 from the rigid one's; the fixed point moves by that over (1 − λ) ≈ 1, within 1e-3.
TEST(CompliantHeelStrike, FixedPointAgreesWithTheRigidOne) {
  const Model model = load_model(kModels + "simplest_walker.yaml");
  const WalkerLegs legs = find_walker_legs(model);
  PassiveWalkOptions o;
  o.slope_rad = 0.009;
  o.heel_strike = HeelStrike::compliant;
  o.compliant.stiffness_mg_per_l = 1e6;
  o.newton_tolerance = 1e-8;  // CVODE at rtol 1e-10 computes the map to ~1e-9
  const LimitCycle& rigid = simplest_walker_cycle();
  const LimitCycle c = find_limit_cycle(model, legs, rigid.fixed_point, o);
  ASSERT_TRUE(c.converged) << c.message;
  EXPECT_NEAR(c.fixed_point[0], rigid.fixed_point[0], 1e-3);
  EXPECT_NEAR(c.fixed_point[1], rigid.fixed_point[1], 1e-3);
  EXPECT_NEAR(c.fixed_point[2], rigid.fixed_point[2], 1e-3);
  EXPECT_NEAR(c.step_period_s, rigid.step_period_s, 1e-2);
  EXPECT_TRUE(c.stable);
  std::printf("compliant fixed point %.6f %.6f %.6f %.6f (rigid %.6f %.6f %.6f %.6f), |lambda| "
              "%.4f vs %.4f\n",
              c.fixed_point[0], c.fixed_point[1], c.fixed_point[2], c.fixed_point[3],
              rigid.fixed_point[0], rigid.fixed_point[1], rigid.fixed_point[2],
              rigid.fixed_point[3], c.max_abs_eigenvalue, rigid.max_abs_eigenvalue);
}

// --- The stance integrator -------------------------------------------------------------------

SimOptions cvode_reference(const PassiveWalkOptions& o, const WalkerLegs& legs) {
  SimOptions sim = stance_integrator(o, legs);
  sim.integrator = IntegratorKind::cvode;
  sim.cvode.rtol = 1e-10;
  sim.cvode.atol = 1e-12;
  return sim;
}

// The integrator a stride names is the one it ran: a fixed step's count is the stride's period
// over the step (the run stops within 10 steps of the section), CVODE's and rosenbrock2's are
// their own.
TEST(StanceIntegrator, TheChosenIntegratorIsTheOneThatRuns) {
  const Model model = load_model(kModels + "simplest_walker.yaml");
  const WalkerLegs legs = find_walker_legs(model);
  const LimitCycle& cycle = simplest_walker_cycle();
  ASSERT_TRUE(cycle.converged) << cycle.message;
  PassiveWalkOptions o;
  o.slope_rad = 0.009;
  const Stride by_default = simulate_stride(model, legs, cycle.fixed_point, o);
  ASSERT_TRUE(by_default.ok) << by_default.failure;
  EXPECT_EQ(by_default.integrator, "rk4 dt 0.01 s");
  for (const double dt_s : {1e-2, 4e-3}) {
    SimOptions rk4 = stance_integrator(o, legs);
    rk4.dt_s = dt_s;
    o.integrator = rk4;
    const Stride s = simulate_stride(model, legs, cycle.fixed_point, o);
    ASSERT_TRUE(s.ok) << s.failure;
    const double steps = s.step_period_s / dt_s;
    EXPECT_GE(static_cast<double>(s.integrator_steps), std::floor(steps)) << dt_s;
    EXPECT_LE(static_cast<double>(s.integrator_steps), std::ceil(steps) + 10) << dt_s;
  }
  o.integrator = cvode_reference(o, legs);
  const Stride cvode = simulate_stride(model, legs, cycle.fixed_point, o);
  ASSERT_TRUE(cvode.ok) << cvode.failure;
  EXPECT_EQ(cvode.integrator.rfind("cvode rtol 1e-10 atol 1e-12", 0), 0u) << cvode.integrator;
  SimOptions rosenbrock = stance_integrator(o, legs);
  rosenbrock.integrator = IntegratorKind::rosenbrock2;
  rosenbrock.dt_s = 0.05;
  rosenbrock.error_control = {1e-6, 1e-9};
  o.integrator = rosenbrock;
  const Stride ros2 = simulate_stride(model, legs, cycle.fixed_point, o);
  ASSERT_TRUE(ros2.ok) << ros2.failure;
  EXPECT_EQ(ros2.integrator.rfind("rosenbrock2", 0), 0u) << ros2.integrator;
  // The strides agree: all three integrate the same stance phase.
  EXPECT_LT((ros2.end - cvode.end).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((by_default.end - cvode.end).cwiseAbs().maxCoeff(), 1e-8);
}

// The default stance integrator's limit cycle against CVODE at rtol 1e-10 on both walkers (the
// simplest walker at 0.009 rad, the compass gait at 3°). Measured (docs/passive_walking.md):
// the fixed points differ by 1.1e-9 and 3.1e-9, the periods by 8e-9 and 8e-10 s; CVODE at rtol
// 1e-12 differs from 1e-10 itself by 2.1e-9 and 7e-9 s, and CVODE's Newton stops at 1e-9.
// 1e-8 and 3e-8 s hold with a margin of about 3 over both, and a step 5 times coarser fails them
// on the compass gait (6.3e-8).
TEST(StanceIntegrator, TheDefaultsFixedPointAgreesWithCvodes) {
  struct Case {
    const char* model;
    double slope_rad;
  };
  for (const Case& c : {Case{"simplest_walker.yaml", 0.009}, Case{"compass_gait.yaml", 0.0523599}}) {
    const Model model = load_model(kModels + c.model);
    const WalkerLegs legs = find_walker_legs(model);
    PassiveWalkOptions o;
    o.slope_rad = c.slope_rad;
    const LimitCycle ours = find_limit_cycle(model, legs, initial_guess(model, legs, o), o);
    ASSERT_TRUE(ours.converged) << c.model << ": " << ours.message;
    PassiveWalkOptions reference = o;
    reference.integrator = cvode_reference(o, legs);
    reference.newton_tolerance = 1e-9;  // CVODE computes the map to ~1e-10: 1e-10 may stall
    const LimitCycle cvode = find_limit_cycle(model, legs, ours.fixed_point, reference);
    ASSERT_TRUE(cvode.converged) << c.model << ": " << cvode.message;
    const double error = (ours.fixed_point - cvode.fixed_point).cwiseAbs().maxCoeff();
    EXPECT_LT(error, 1e-8) << c.model;
    EXPECT_NEAR(ours.step_period_s, cvode.step_period_s, 3e-8) << c.model;
    EXPECT_NEAR(ours.step_length_m, cvode.step_length_m, 1e-8) << c.model;
    std::printf("%s: default's fixed point %.3g from CVODE 1e-10's, period %.3g s\n", c.model,
                error, std::abs(ours.step_period_s - cvode.step_period_s));
  }
}

// --- Bad inputs ---------------------------------------------------------------------------------

TEST(PassiveWalkerInput, AModelWithoutTwoLegsIsAClearError) {
  for (const char* file : {"paper_biped.yaml", "triple_pendulum.yaml"}) {
    const Model model = load_model(kModels + file);
    try {
      find_walker_legs(model);
      ADD_FAILURE() << file << " was taken for a walker";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is not a two-legged passive walker"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  }
}

TEST(PassiveWalkerInput, ASlopeOutOfRangeIsAnError) {
  const Model model = load_model(kModels + "simplest_walker.yaml");
  const WalkerLegs legs = find_walker_legs(model);
  PassiveWalkOptions o;
  o.slope_rad = 1.2;
  EXPECT_THROW(simulate_stride(model, legs, SectionState(0.2, -0.2, 0.4, 0.0), o), InputError);
  EXPECT_THROW(parse_heel_strike("soft"), InputError);
}

}  // namespace
}  // namespace bipedsim
