// Tests of src/sim: the integrators against closed-form pendulum periods, energy conservation of
// the paper's biped as a passive chain, the run loop's step plan, divergence detection and replay.
#include "sim/simulate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dynamics/dynamics.hpp"
#include "core/input_error.hpp"
#include "model/model.hpp"
#include "passive_system.hpp"
#include "sim_options.hpp"
#include "sim/system.hpp"

namespace bipedsim {
namespace {


constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;

// Times of upward zero crossings of q[0], linearly interpolated between samples.
std::vector<double> upward_crossings(const std::vector<double>& t, const std::vector<double>& x) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < x.size(); ++i)
    if (x[i - 1] < 0.0 && x[i] >= 0.0)
      crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]));
  return crossings;
}

// Runs a one-hinge model from angle `amplitude` at rest and measures its period over the
// crossings seen in `duration` (the mean of full periods, first to last crossing).
double measured_period(const Model& model, double amplitude, double duration, double dt,
                       IntegratorKind kind) {
  PassiveSystem system(model);
  SimState state(model.nq(), 0);
  state.q[0] = amplitude;
  std::vector<double> t, x;
  SimOptions options = sim_options(duration, dt, kind, 1.0 / dt);
  const SimResult result = simulate(system, state, options, [&](const SimState& s) {
    t.push_back(s.time_s);
    x.push_back(s.q[0]);
  });
  EXPECT_TRUE(result.completed) << result.message;
  const std::vector<double> c = upward_crossings(t, x);
  EXPECT_GE(c.size(), 4u);
  if (c.size() < 2) return NAN;
  return (c.back() - c.front()) / static_cast<double>(c.size() - 1);
}

// A point-like bob: tiny inertia about its centre of mass at distance length below the pivot.
Model simple_pendulum(double mass, double length) {
  return ModelBuilder("simple_pendulum")
      .gravity(kG)
      .body("bob", mass, Vec2(0.0, -length), 1e-9)
      .revolute("hinge", "world", "bob")
      .build();
}

TEST(Pendulum, SimplePendulumSmallAnglePeriodRk4) {
  const double m = 1.0, length = 1.0, amplitude = 1e-3;
  const Model model = simple_pendulum(m, length);
  // Physical-pendulum formula T = 2 pi sqrt(I_O / (m g d)), I_O = I_c + m d^2: exact in the
  // small-angle limit (the finite-amplitude correction is amplitude^2 / 16 = 6e-8 here).
  const double i_o = 1e-9 + m * length * length;
  const double expected = 2.0 * kPi * std::sqrt(i_o / (m * kG * length));
  const double period = measured_period(model, amplitude, 6.0 * expected, 1e-4,
                                        IntegratorKind::rk4);
  const double rel = std::abs(period - expected) / expected;
  RecordProperty("relative_period_error", std::to_string(rel));
  EXPECT_LT(rel, 1e-4) << "period " << period << " expected " << expected;
  // and against the textbook 2 pi sqrt(L / g), which differs from the above by 5e-10
  const double textbook = 2.0 * kPi * std::sqrt(length / kG);
  EXPECT_LT(std::abs(period - textbook) / textbook, 1e-4);
  std::printf("simple pendulum: period %.12f s, expected %.12f s, relative error %.2e\n", period,
              expected, rel);
}

TEST(Pendulum, SimplePendulumSmallAnglePeriodSemiImplicitEuler) {
  const double m = 2.0, length = 0.7, amplitude = 1e-3;
  const Model model = simple_pendulum(m, length);
  const double expected = 2.0 * kPi * std::sqrt((1e-9 + m * length * length) / (m * kG * length));
  const double period = measured_period(model, amplitude, 6.0 * expected, 1e-4,
                                        IntegratorKind::semi_implicit_euler);
  // Symplectic Euler's frequency error is (omega dt)^2 / 24, about 6e-9 here.
  EXPECT_LT(std::abs(period - expected) / expected, 1e-4);
}

TEST(Pendulum, PhysicalPendulumUniformRod) {
  const double m = 2.0, length = 0.8, d = length / 2.0;
  const double i_c = m * length * length / 12.0;
  const Model model = ModelBuilder("rod")
                          .gravity(kG)
                          .body("rod", m, Vec2(0.0, -d), i_c)
                          .revolute("hinge", "world", "rod", Vec2(0.3, 1.5))
                          .build();
  const double i_o = i_c + m * d * d;  // = m L^2 / 3
  const double expected = 2.0 * kPi * std::sqrt(i_o / (m * kG * d));
  const double period = measured_period(model, 1e-3, 6.0 * expected, 1e-4, IntegratorKind::rk4);
  const double rel = std::abs(period - expected) / expected;
  EXPECT_LT(rel, 1e-4) << "period " << period << " expected " << expected;
  std::printf("physical pendulum: period %.12f s, expected %.12f s, relative error %.2e\n",
              period, expected, rel);
}

// ---------------------------------------------------------------------------------------------
// Energy

struct EnergyTrace {
  double initial = 0.0, max_drift = 0.0, max_kinetic = 0.0, first_half_drift = 0.0;
  bool completed = false;
};

EnergyTrace energy_trace(const Model& model, SimState state, double duration, double dt,
                         IntegratorKind kind) {
  PassiveSystem system(model);
  DynamicsData data(model);
  EnergyTrace trace;
  bool first = true;
  SimOptions options = sim_options(duration, dt, kind, 100.0);
  const SimResult result = simulate(system, state, options, [&](const SimState& s) {
    forward_kinematics(model, s.q, s.qd, data);
    const double kinetic = kinetic_energy(model, data);
    const double e = kinetic + potential_energy(model, data);
    if (first) trace.initial = e;
    first = false;
    trace.max_drift = std::max(trace.max_drift, std::abs(e - trace.initial));
    if (s.time_s <= 0.5 * duration) trace.first_half_drift = trace.max_drift;
    trace.max_kinetic = std::max(trace.max_kinetic, kinetic);
  });
  trace.completed = result.completed;
  return trace;
}

Model with_gravity(const Model& model, double g) {
  ModelSpec spec = model.spec();
  spec.gravity_mps2 = g;
  return Model::compile(std::move(spec));
}

// The paper's biped with its pelvis welded to the world at (0, 1): two passive triple pendulums.
Model pinned_biped() {
  ModelSpec spec = paper_biped().spec();
  for (Joint& j : spec.joints) {
    if (j.type == JointType::planar) {
      j.type = JointType::weld;
      j.origin_m = Vec2(0.0, 1.0);
      j.coordinates.clear();
      j.actuated = false;
    }
  }
  return Model::compile(std::move(spec));
}

SimState biped_state(const Model& model, bool free_base) {
  SimState s(model.nq(), 0);
  auto set = [&](const char* name, double q, double qd) {
    const int i = model.coordinate_index(name);
    ASSERT_GE(i, 0) << name;
    s.q[i] = q;
    s.qd[i] = qd;
  };
  if (free_base) {
    set("x_hip", 0.0, 0.4);
    set("z_hip", 0.95, -0.3);
    set("pitch", 0.2, 1.3);
  }
  set("hip_l", -0.7, 2.1);
  set("knee_l", 0.9, -1.7);
  set("ankle_l", -0.3, 3.2);
  set("hip_r", 0.4, -1.1);
  set("knee_r", 0.2, 2.4);
  set("ankle_r", 0.5, -2.6);
  return s;
}

TEST(Energy, PaperBipedTumblingInZeroGravityRk4) {
  const Model model = with_gravity(paper_biped(), 0.0);
  const SimState s = biped_state(model, true);
  const EnergyTrace trace = energy_trace(model, s, 10.0, 1e-4, IntegratorKind::rk4);
  ASSERT_TRUE(trace.completed);
  // With no gravity the energy is all kinetic and constant: E0 (= the initial kinetic energy)
  // is the natural scale, and it is what the motion carries.
  ASSERT_GT(trace.initial, 1.0);
  const double rel = trace.max_drift / trace.initial;
  EXPECT_LT(rel, 1e-8);
  std::printf("zero-gravity tumble: E0 %.6f J, max drift %.3e J, relative %.2e\n", trace.initial,
              trace.max_drift, rel);
}

TEST(Energy, PaperBipedPinnedSwingingUnderGravityRk4) {
  const Model model = pinned_biped();
  ASSERT_EQ(model.nq(), 6);
  const SimState s = biped_state(model, false);
  const EnergyTrace trace = energy_trace(model, s, 10.0, 1e-4, IntegratorKind::rk4);
  ASSERT_TRUE(trace.completed);
  // Scale: the largest kinetic energy of the swing, i.e. the energy the chain exchanges between
  // potential and kinetic. |E0| would be arbitrary (potential energy is zero at z = 0, not at
  // the pendulum's lowest pose) and here is larger, so this is the stricter choice.
  ASSERT_GT(trace.max_kinetic, 1.0);
  const double rel = trace.max_drift / trace.max_kinetic;
  EXPECT_LT(rel, 1e-8);
  std::printf("pinned swing: E0 %.6f J, max kinetic %.3f J, max drift %.3e J, relative %.2e\n",
              trace.initial, trace.max_kinetic, trace.max_drift, rel);
}

TEST(Energy, PaperBipedFreeBaseFallingUnderGravityRk4) {
  const Model model = paper_biped();
  const SimState s = biped_state(model, true);
  const EnergyTrace trace = energy_trace(model, s, 10.0, 1e-4, IntegratorKind::rk4);
  ASSERT_TRUE(trace.completed);
  // Falling freely, potential energy turns into kinetic energy (about 180 kJ after 10 s); the
  // scale is the largest kinetic energy, the energy exchanged. The internal swing alone is
  // checked, more strictly, by the pinned and the zero-gravity tests.
  const double rel = trace.max_drift / trace.max_kinetic;
  EXPECT_LT(rel, 1e-8);
  const double rel_e0 = trace.max_drift / std::abs(trace.initial);
  EXPECT_LT(rel_e0, 1e-8);
  std::printf("free fall: E0 %.6f J, max kinetic %.1f J, max drift %.3e J, rel %.2e (of |E0| "
              "%.2e)\n",
              trace.initial, trace.max_kinetic, trace.max_drift, rel, rel_e0);
}

TEST(Energy, SemiImplicitEulerStaysBounded) {
  // qd += dt qdd(q, qd); q += dt qd is symplectic only while the mass matrix is constant; with
  // M(q) of a chain it is not exactly, and the energy wanders slowly, not monotonically in dt (the
  // swing is chaotic, so each dt follows another trajectory). The check is therefore loose: the error stays a
  // small fraction of the energy the swing exchanges (its largest kinetic energy; |E0| for the
  // zero-gravity tumble, where all energy is kinetic) and nothing blows up.
  {
    const Model model = pinned_biped();
    const EnergyTrace trace = energy_trace(model, biped_state(model, false), 10.0, 1e-4,
                                           IntegratorKind::semi_implicit_euler);
    ASSERT_TRUE(trace.completed);
    const double rel = trace.max_drift / trace.max_kinetic;
    EXPECT_LT(rel, 5e-2);
    EXPECT_LT(trace.max_drift / std::abs(trace.initial), 5e-3);
    std::printf("semi-implicit Euler pinned swing: max drift %.3e J, %.2e of max kinetic, "
                "%.2e of |E0|\n",
                trace.max_drift, rel, trace.max_drift / std::abs(trace.initial));
  }
  {
    const Model model = with_gravity(paper_biped(), 0.0);
    const EnergyTrace trace = energy_trace(model, biped_state(model, true), 10.0, 1e-4,
                                           IntegratorKind::semi_implicit_euler);
    ASSERT_TRUE(trace.completed);
    const double rel = trace.max_drift / trace.initial;
    EXPECT_LT(rel, 5e-3);
    std::printf("semi-implicit Euler zero-gravity tumble: relative drift %.2e\n", rel);
  }
}

// ---------------------------------------------------------------------------------------------
// The run loop

TEST(StepPlan, RoundsTheDurationToWholeStepsAndKeepsTheRate) {
  StepPlan exact = plan_steps(sim_options(2.0, 1e-4, IntegratorKind::rk4, 200.0));
  EXPECT_EQ(exact.steps, 20000);
  EXPECT_EQ(exact.steps_per_output, 50);
  EXPECT_EQ(exact.samples, 401);
  EXPECT_TRUE(exact.note.empty()) << exact.note;
  StepPlan rounded = plan_steps(sim_options(0.10004, 1e-4, IntegratorKind::rk4, 300.0));
  EXPECT_EQ(rounded.steps, 1000);
  EXPECT_DOUBLE_EQ(rounded.duration_s, 0.1);
  EXPECT_EQ(rounded.steps_per_output, 0);  // 33.3 steps a sample: interpolated samples
  EXPECT_DOUBLE_EQ(rounded.output_rate_hz, 300.0);
  EXPECT_NE(rounded.note.find("duration rounded"), std::string::npos) << rounded.note;
  EXPECT_EQ(rounded.note.find("output rate"), std::string::npos) << rounded.note;
  EXPECT_THROW(plan_steps(sim_options(1.0, 0.0, IntegratorKind::rk4, 100.0)), InputError);
  EXPECT_THROW(plan_steps(sim_options(1.0, NAN, IntegratorKind::rk4, 100.0)), InputError);
  EXPECT_THROW(plan_steps(sim_options(1e-6, 1e-3, IntegratorKind::rk4, 100.0)), InputError);
  EXPECT_THROW(plan_steps(sim_options(1.0, 1e-3, IntegratorKind::rk4, -1.0)), InputError);
}

TEST(StepPlan, SamplesAtTheOutputRateIncludingStartAndEnd) {
  const Model model = simple_pendulum(1.0, 1.0);
  PassiveSystem system(model);
  SimState state(1, 0);
  state.q[0] = 0.1;
  std::vector<double> times;
  const SimResult r = simulate(system, state, sim_options(1.0, 1e-3, IntegratorKind::rk4, 100.0),
                               [&](const SimState& s) { times.push_back(s.time_s); });
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.steps, 1000);
  ASSERT_EQ(times.size(), 101u);
  EXPECT_EQ(r.samples, 101);
  EXPECT_EQ(times.front(), 0.0);
  EXPECT_EQ(times.back(), 1.0);  // time from the step count: exact
  EXPECT_DOUBLE_EQ(times[37], 0.37);
}

TEST(IntegratorKind, ParsesNames) {
  EXPECT_EQ(parse_integrator_kind("rk4"), IntegratorKind::rk4);
  EXPECT_EQ(parse_integrator_kind("semi_implicit_euler"), IntegratorKind::semi_implicit_euler);
  EXPECT_EQ(to_string(IntegratorKind::rk4), "rk4");
  EXPECT_EQ(to_string(IntegratorKind::semi_implicit_euler), "semi_implicit_euler");
  EXPECT_THROW(parse_integrator_kind("euler"), InputError);
  EXPECT_EQ(parse_integrator_kind("cvode"), IntegratorKind::cvode);
  EXPECT_EQ(to_string(IntegratorKind::cvode), "cvode");
}

// a' = -a; b'' = 1e4 b^3 blows up in finite time (about 0.014 s from b = 1).
class ExplodingSystem final : public System {
 public:
  int nq() const override { return 2; }
  void derivatives(double, const SimState& s, VecX& qdd, VecX&) override {
    qdd[0] = -s.q[0];
    qdd[1] = 1e4 * s.q[1] * s.q[1] * s.q[1];
  }
  std::string coordinate_name(int i) const override { return i == 0 ? "steady" : "runaway"; }
};

TEST(Divergence, StopsNamesCoordinateAndTimeAndKeepsTheLog) {
  ExplodingSystem system;
  SimState state(2, 0);
  state.q << 1.0, 1.0;
  std::vector<SimState> log;
  const SimResult r = simulate(system, state, sim_options(1.0, 1e-4, IntegratorKind::rk4, 1000.0),
                               [&](const SimState& s) { log.push_back(s); });
  EXPECT_FALSE(r.completed);
  EXPECT_TRUE(r.diverged);
  EXPECT_NE(r.message.find("'runaway'"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("t = "), std::string::npos) << r.message;
  EXPECT_LT(r.steps, 10000);
  ASSERT_GE(log.size(), 2u);
  // The log ends at the last finite state, which is also what `state` holds now.
  EXPECT_TRUE(log.back().q.allFinite());
  EXPECT_TRUE(log.back().qd.allFinite());
  EXPECT_EQ(log.back().time_s, r.end_time_s);
  EXPECT_EQ(state.time_s, r.end_time_s);
  EXPECT_TRUE(state.q.allFinite());
  EXPECT_NEAR(r.end_time_s, static_cast<double>(r.steps - 1) * 1e-4, 1e-12);
  std::printf("divergence message: %s\n", r.message.c_str());
}

// A stop flag set by the log sink ends the run after the step that handed over that sample: the
// pendulum released from 0.5 rad is stopped at its first sample below 0 rad (a quarter period,
// about 0.5 s), with every integrator, and the log ends where the state stands.
TEST(Stop, TheSinksFlagEndsTheRunAtThatSample) {
  const Model model = simple_pendulum(1.0, 1.0);
  for (const IntegratorKind kind :
       {IntegratorKind::rk4, IntegratorKind::rosenbrock2, IntegratorKind::cvode}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    PassiveSystem system(model);
    SimState state(model.nq(), 0);
    state.q[0] = 0.5;
    // Samples every 10 ms between steps of 4 ms: the stop sample is interpolated inside a step.
    SimOptions options = sim_options(3.0, 4e-3, kind, 100.0);
    bool stop = false;
    double stop_sample_s = NAN;
    std::vector<double> times;
    const SimResult r = simulate(
        system, state, options,
        [&](const SimState& s) {
          times.push_back(s.time_s);
          if (!stop && s.q[0] < 0.0) {
            stop = true;
            stop_sample_s = s.time_s;
          }
        },
        {}, StopRequest{nullptr, &stop});
    EXPECT_TRUE(r.stopped) << r.message;
    EXPECT_FALSE(r.completed);
    EXPECT_FALSE(r.interrupted);
    EXPECT_FALSE(r.diverged);
    EXPECT_NEAR(stop_sample_s, 0.5, 0.02);  // a quarter of 2 pi sqrt(1 / 9.81) = 2.006 s
    EXPECT_GE(r.end_time_s, stop_sample_s);
    EXPECT_LE(r.end_time_s, stop_sample_s + options.dt_s + 1e-12);
    EXPECT_EQ(times.back(), r.end_time_s);
    EXPECT_EQ(state.time_s, r.end_time_s);
    EXPECT_NE(r.message.find("stopped as asked"), std::string::npos) << r.message;
  }
}

TEST(Divergence, NonFiniteInitialStateIsAnInputError) {
  ExplodingSystem system;
  SimState state(2, 0);
  state.q[0] = NAN;
  EXPECT_THROW(simulate(system, state, sim_options(1.0, 1e-3, IntegratorKind::rk4, 10.0), nullptr),
               InputError);
}

TEST(Replay, PausingAndResumingACopyGivesTheSameBits) {
  const Model model = paper_biped();
  PassiveSystem system(model);
  const SimState start = biped_state(model, true);
  SimState whole = start;
  simulate(system, whole, sim_options(0.2, 1e-4, IntegratorKind::rk4, 10.0), nullptr);
  SimState half = start;
  simulate(system, half, sim_options(0.1, 1e-4, IntegratorKind::rk4, 10.0), nullptr);
  SimState copy = half;  // a paused run is a value: copy it and go on
  simulate(system, copy, sim_options(0.1, 1e-4, IntegratorKind::rk4, 10.0), nullptr);
  EXPECT_EQ(copy.q, whole.q);
  EXPECT_EQ(copy.qd, whole.qd);
  EXPECT_DOUBLE_EQ(copy.time_s, whole.time_s);
}

}  // namespace
}  // namespace bipedsim
