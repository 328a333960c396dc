#pragma once
// Passive dynamic walking (the paper's "further work"): a two-legged walker with no
// motors on a slope of angle γ, its stride map and its period-one limit cycles.
//
// The walker is any model of the shape of examples/models/simplest_walker.yaml and
// compass_gait.yaml: a planar base joint whose origin is the foot of leg A (the first contact
// point), one revolute hip carrying leg B with the second foot, the legs alike. One stride (one
// step) starts just after a heel strike with leg A as the stance leg pinned to the slope, swings
// leg B through (its scuffing of the ground near mid-stance is ignored, as by Garcia et al.), and
// ends when foot B strikes the slope ahead of foot A. The heel strike is either
//   - rigid: the classic plastic impact, M (qd+ − qd−) = Jᵀ Λ at the new stance foot
//     (plastic_impact in dynamics), which keeps the angular momentum about that foot; or
//   - compliant: the project's ground (src/contact, the PID ground and friction with the
//     no-pull clamp) on the slope carries both feet through the impact, and the section is
//     reached when the trailing foot leaves the ground.
// The Poincaré section is "just after heel strike", in Garcia et al.'s coordinates (θ, θ̇, φ, φ̇)
// with the new stance leg relabelled as leg A, so one stride is one application of the map.
//
// Everything is a value: a stride or a limit cycle is a function of (model, options, state).
#include <array>
#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contact/ground_contact.hpp"
#include "model/model.hpp"
#include "sim/simulate.hpp"

namespace bipedsim {

/// The state on the Poincaré section, just after heel strike (Garcia et al. 1998's coordinates):
/// θ the stance leg's angle from the slope normal (positive: the hip behind the stance foot, as
/// just after heel strike), φ the angle between the legs (swing minus stance, positive while the
/// swing foot is behind), and their rates. Angles rad, rates rad/s (per unit of the model's time:
/// the simplest walker is nondimensional, time in units of sqrt(l/g)).
using SectionState = Eigen::Vector4d;
/// The names of SectionState's entries, as the JSON output writes them.
inline constexpr std::array<const char*, 4> kSectionNames = {"theta_rad", "theta_rate_radps",
                                                             "phi_rad", "phi_rate_radps"};

/// The two legs of a walker model, found in its tree by find_walker_legs.
struct WalkerLegs {
  int base_x = 0, base_z = 1, base_pitch = 2;  ///< q indices of the planar base (foot A)
  int hip = 3;                                  ///< q index of the hip
  int foot_a_point = -1, foot_b_point = -1;     ///< indices in Model::spec().points
  Model::LinkPoint foot_a, foot_b;
  double leg_length_m = 0.0;  ///< foot to hip
  /// World angles ψ of the foot-to-hip vectors are affine in q: ψ_A = pitch + offset_a,
  /// ψ_B = pitch + hip + offset_b (ψ = 0 upright, positive leaning forward, toward +x).
  double offset_a_rad = 0.0, offset_b_rad = 0.0;
  /// The unit of time, sqrt(l / g): steps and limits scale with it.
  double time_unit_s = 1.0;
};

/// Reads the legs off a model; InputError naming the model and what is missing when it is not a
/// two-legged walker (a planar base joint at the first foot, one revolute hip, two points, legs of
/// equal length, four coordinates).
WalkerLegs find_walker_legs(const Model& model);

enum class HeelStrike { rigid, compliant };
HeelStrike parse_heel_strike(const std::string& text);  ///< "rigid" | "compliant"; InputError else
const char* to_string(HeelStrike h);

/// The compliant heel strike's ground: the project's ground and friction PIDs (no integral), with
/// the no-pull clamp, at both feet. In the walker's own units, so one setting serves any walker:
/// stiffness k in units of m g / l (m the walker's total mass), damping c = k τ with τ in units of
/// sqrt(l / g). A fixed τ makes the contact more dissipative as k grows (damping ratio ∝ sqrt(k)),
/// so the impact tends to the plastic one; a fixed damping ratio would keep a fixed restitution.
struct CompliantGround {
  double stiffness_mg_per_l = 1e5;
  double damping_time_units = 1e-2;
  /// Coulomb limit |F_t| <= μ F_n: without it the friction PID would hold the trailing foot
  /// along the slope until it has risen out of its sink, which the rigid impact does not do.
  double friction_mu = 1.0;
  double rtol = 1e-10, atol = 1e-12;  ///< the default stance integrator's (CVODE) tolerances
};

/// The compliant impact is over (the section reached) when the new stance foot sinks slower than
/// this fraction of sqrt(g l).
inline constexpr double kSettledRateFraction = 1e-4;

/// The contact settings of the compliant heel strike for `model` (SI gains from `g`'s units).
ContactSettings compliant_settings(const Model& model, const WalkerLegs& legs,
                                   const CompliantGround& g, const GroundPlane& plane);

/// How to find strides and limit cycles.
struct PassiveWalkOptions {
  double slope_rad = 0.009;
  HeelStrike heel_strike = HeelStrike::rigid;
  CompliantGround compliant;
  /// The rigid stance phase's default RK4 step, in sqrt(l/g): its fixed point agrees with CVODE's
  /// at rtol 1e-10 as well as 2e-3's did (docs/passive_walking.md, "The stance integrator").
  double step_time_units = 1e-2;
  /// The stance phase's integrator: its kind, dt_s (s of the model's time; CVODE: the output
  /// grid only), CVODE's tolerances and rosenbrock2's error control (SimOptions' integrator
  /// fields; the stride sets the duration and the output rate). nullopt: the heel strike's own,
  /// as stance_integrator says.
  std::optional<SimOptions> integrator;
  double max_stride_time_units = 12;  ///< no heel strike by then: the walker fell or stopped
  double newton_tolerance = 1e-10;    ///< on max |F(x) − x| (the map is computed to ~1e-11)
  int newton_max_iterations = 30;
  double jacobian_step = 1e-5;        ///< central finite differences of the stride map
};

/// The stance phase's integrator of `options`: options.integrator, or the heel strike's default:
/// rigid, RK4 at step_time_units; compliant, CVODE at compliant.rtol and atol.
SimOptions stance_integrator(const PassiveWalkOptions& options, const WalkerLegs& legs);

/// One sample of a stride, for the phase-plane plot: the stance leg's (θ, θ̇) and the swing leg's.
struct StrideSample {
  double time_s = 0.0;
  SectionState state = SectionState::Zero();
};

/// One stride from a section state.
struct Stride {
  bool ok = false;
  std::string failure;                        ///< why not ok: fell, no heel strike, ...
  SectionState end = SectionState::Zero();    ///< the next section state (leg B relabelled A)
  double step_period_s = 0.0;                 ///< heel strike to heel strike (compliant: liftoff)
  double step_length_m = 0.0;                 ///< foot A to foot B along the slope at the strike
  double energy_drift_J = 0.0;                ///< max |E − E0| over the stance phase (sampled)
  double energy_lost_at_impact_J = 0.0;       ///< E just before the heel strike − E just after
  /// The rigid impact's velocity jump: kinetic energy ½ Δqdᵀ M Δqd, which a plastic impact loses.
  double impact_jump_energy_J = 0.0;
  double trailing_foot_normal_rate = 0.0;     ///< of foot A just after the strike (> 0: leaves)
  std::vector<StrideSample> samples;          ///< filled when asked for (sample_interval_s > 0)
  std::string integrator;                     ///< describe_integrator of the stance integrator
  long long integrator_steps = 0;             ///< its steps (CVODE: internal steps)
};

/// Simulates one stride with the project's engine (System + simulate()). `sample_interval_s` > 0
/// records samples at that interval.
Stride simulate_stride(const Model& model, const WalkerLegs& legs, const SectionState& start,
                       const PassiveWalkOptions& options, double sample_interval_s = 0.0);

/// The generalized state (q, qd) of a section state, leg A stance, foot A at the origin.
void section_to_state(const Model& model, const WalkerLegs& legs, double slope_rad,
                      const SectionState& section, VecX& q, VecX& qd);
/// The section state of (q, qd) with leg B as the stance leg (just after a strike of foot B).
SectionState state_to_section_after_strike(const WalkerLegs& legs, double slope_rad,
                                           const VecX& q, const VecX& qd);

/// The section state of (q, qd) with leg A as the stance leg (the same coordinates).
SectionState state_to_section_stance_a(const WalkerLegs& legs, double slope_rad, const VecX& q,
                                       const VecX& qd);

/// A period-one limit cycle: a fixed point of the stride map.
struct LimitCycle {
  bool converged = false;
  std::string message;            ///< how Newton ended
  int iterations = 0;
  double residual = 0.0;          ///< max |F(x*) − x*|
  SectionState fixed_point = SectionState::Zero();
  Eigen::Matrix4d jacobian = Eigen::Matrix4d::Zero();  ///< dF/dx at x* (central differences)
  std::vector<std::complex<double>> eigenvalues;        ///< of the Jacobian, largest |λ| first
  double max_abs_eigenvalue = 0.0;
  bool stable = false;            ///< every |λ| < 1
  double step_period_s = 0.0, step_length_m = 0.0, speed_mps = 0.0;
  double energy_lost_per_step_J = 0.0;
};

/// Newton's method on F(x) − x = 0 from `guess`, with a finite-difference Jacobian (damped when a
/// full step would not reduce the residual).
LimitCycle find_limit_cycle(const Model& model, const WalkerLegs& legs, const SectionState& guess,
                            const PassiveWalkOptions& options);

/// A starting guess for the stable gait on `slope_rad`: Garcia et al.'s scaling, stance angle
/// ∝ γ^(1/3) (0.2003 at γ = 0.009), rates in the walker's time unit, then a few strides of the
/// map itself (a stable gait attracts) when they walk. For the compliant heel strike: the rigid
/// one's limit cycle, when it has one.
SectionState initial_guess(const Model& model, const WalkerLegs& legs,
                           const PassiveWalkOptions& options);

/// The cycle followed over slopes γ0 → γ1 in n points, each Newton started from the last
/// cycles' extrapolation (afresh from initial_guess when that fails).
struct ContinuationPoint {
  double slope_rad = 0.0;
  LimitCycle cycle;
};
struct Continuation {
  std::vector<ContinuationPoint> points;
  /// Where max |λ| first crosses 1 (interpolated), if it does among the converged points.
  std::optional<double> stability_lost_at_rad;
  /// "period doubling (a real eigenvalue crossed −1)", "a real eigenvalue crossed +1", or "a
  /// complex pair left the unit circle"; empty when stability is not lost.
  std::string how;
};
Continuation continue_limit_cycle(const Model& model, const WalkerLegs& legs, double slope0_rad,
                                  double slope1_rad, int count, const SectionState& guess,
                                  const PassiveWalkOptions& options);

}  // namespace bipedsim
