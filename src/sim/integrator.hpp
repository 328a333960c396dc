#pragma once
// Fixed-step integrators over a System. Each integrator owns the scratch it needs, sized once
// for the system, so step() never allocates.
//
// rosenbrock2 is the one for stiff gains: the paper's ground (Kp 1.8e6 N/m) and servos make the
// explicit methods take 1e-5 s steps; a linearly implicit method takes 1e-3 s ones. It is ROS2
// (Verwer, Spee, Blom, Hundsdorfer, SIAM J. Sci. Comput. 20 (1999) 1456): two stages sharing one
// matrix W = I - γ h J, second order for any W (a W-method, so the Jacobian may be approximate),
// L-stable. γ = 1 - 1/√2: its error constant is 34 times smaller than that of γ = 1 + 1/√2.
// J comes from System::stiff_jacobian (the analytic derivatives of the contact and servo
// forces); the step's linear system is reduced to the nq velocity increments, so it costs one
// nq x nq factorisation (9 x 9 for the paper's biped: Cholesky, the reduced matrix being
// symmetric positive definite for a mass matrix plus stabilising gains; LU otherwise).
// Being a W-method, it may keep a linearisation while the contact mode and the force laws'
// smooth branch (System::smooth_branch) hold: the substeps, event re-integrations and retries
// of one grid step share the one made at the step's start (see renew_linearisation).
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/LU>

#include "sim/dense_output.hpp"
#include "sim/small_dense.hpp"
#include "sim/system.hpp"
#include "sim/work.hpp"

namespace bipedsim {

/// The integrators a scenario can name.
enum class IntegratorKind {
  semi_implicit_euler,  ///< symplectic Euler: qd += dt qdd; q += dt qd_new; z += dt zdot
  rk4,                  ///< classic fourth-order Runge-Kutta on (q, qd, z)
  rosenbrock2,          ///< linearly implicit, second order, L-stable (ROS2): stiff gains at large steps
  cvode,                ///< SUNDIALS CVODE, variable-step BDF with root finding (stiff contact)
};

/// The name a scenario file uses: "semi_implicit_euler", "rk4", "rosenbrock2" or "cvode".
std::string_view to_string(IntegratorKind kind);
/// Parses a name as written by to_string. Throws InputError (without location) listing the valid
/// names when the name is unknown.
IntegratorKind parse_integrator_kind(std::string_view name);

/// Error control of rosenbrock2 inside each step (off when rtol is 0): the step is split into
/// substeps whose estimated local error (max over q and qd; the embedded first-order solution's
/// difference, filtered by W⁻¹) is at most atol + rtol |x|.
struct ErrorControl {
  double rtol = 0.0;
  double atol = 1e-6;
  bool enabled() const { return rtol > 0.0; }
};

/// The nonzero entries of a matrix, for products with matrices that are mostly zeros (the
/// integrals' rows and columns of a Jacobian: a servo's couples one joint, a contact point's a
/// few coordinates). Its storage is sized for a whole matrix once, so gathering never allocates.
struct SparseEntries {
  std::vector<int> rows, cols;
  std::vector<double> values;
  std::size_t count = 0;  // the entries held: the first `count` of each list
  /// Room for every entry of a rows_count x cols_count matrix; none held.
  void reserve(Eigen::Index rows_count, Eigen::Index cols_count);
  void clear() { count = 0; }
  /// Adds the nonzero entries of m, its columns shifted right by column_offset (so that blocks
  /// side by side, [A | B], are two calls). The entries held and all of m's must fit the room
  /// reserve() made.
  void gather(const MatX& m, int column_offset);
  /// y += a S x.
  void multiply_add(double a, const VecX& x, VecX& y) const;
};

/// A fixed-step integrator for one system's sizes.
class FixedStepIntegrator {
 public:
  FixedStepIntegrator(IntegratorKind kind, int nq, int nz);
  IntegratorKind kind() const { return kind_; }
  /// Advances `state` by dt (state.time_s included). Allocation-free.
  void step(System& system, SimState& state, double dt);
  /// The same step, and its estimated local error relative to the control's tolerances (a step
  /// is good when it is <= 1). Only rosenbrock2 estimates; the others return 0.
  double step_estimated(System& system, SimState& state, double dt, const ErrorControl& control);
  /// rosenbrock2: linearise afresh at the next step's state. Until the next call, later steps
  /// keep that linearisation while their mode (the contact set) is the same and their time is
  /// not before it: the run loop calls this at every grid step's start.
  void renew_linearisation() { linearisation_current_ = false; }
  /// The rates at the start of the last step taken (every kind evaluates them first; event
  /// location and retried substeps step again from that same start).
  void last_start_rates(StateRates& out) const {
    out.qdd = a1_;
    out.zdot = zd1_;
  }
  /// rosenbrock2: whether the last step taken began at start_s and was h long (its stages are
  /// then those dense_state reads).
  bool last_step_was(double start_s, double h) const {
    return last_start_s_ == start_s && last_length_s_ == h;
  }
  /// rosenbrock2, after step_estimated: the error estimate's coordinates part, the step's end
  /// less its embedded solution (the filtered estimate, as the error norm reads it).
  const VecX& error_q() const { return error_q_; }
  /// rosenbrock2: the state at time t within the last step taken, from `start` (its start state),
  /// on the step's own continuous extension x(θ) = x0 + h (b1(θ) k1 + b2(θ) k2), θ = (t - t0) / h,
  ///   b2(θ) = (θ²/2 - γθ) / (1 - 2γ),   b1(θ) = θ + b2(θ),
  /// the weights that match the Taylor series to θ²h² for an exact Jacobian (second order, as
  /// the step; first where the Jacobian is approximate) and give the step's end at θ = 1. For a
  /// stiff component it stays bounded (|R(θ)| <= 1, R(1) = 0) where a Hermite curve through
  /// f(x) does not. `out` takes start's mode and the time t.
  void dense_state(const SimState& start, double t, SimState& out) const;
  /// The steps, right-hand sides, linearisations and factorisations of this integrator so far
  /// (the run loop adds what its steps were for).
  const IntegratorWork& work() const { return work_; }

 private:
  void step_euler(System& system, SimState& state, double dt);
  void step_rk4(System& system, SimState& state, double dt);
  double step_rosenbrock(System& system, SimState& state, double dt, const ErrorControl* control);
  /// Fills jacobian_ at `state`: the system's analytic one, else by differencing derivatives().
  void linearise(System& system, const SimState& state);
  /// The max norm of the error estimate relative to atol + rtol |x| at the step's start.
  double error_norm(const ErrorControl& control, const SimState& start) const;
  /// The stage-1 rates f(state) into a1_, zd1_, unless they are those of the last call's state.
  void rates_at(System& system, const SimState& state);
  /// The g-independent parts of the reduced matrix for the current jacobian_.
  void prepare_reduction();
  /// Factorises the reduced matrix of W = I - g J (g = γ h) for the current jacobian_.
  void factorise(double g);
  /// Solves W (kq, kv, kz) = (rq, rv, rz) with the last factorisation.
  void solve_stage(double g, const VecX& rq, const VecX& rv, const VecX& rz, VecX& kq, VecX& kv,
                   VecX& kz);

  IntegratorKind kind_;
  // Scratch: accelerations and extra-state rates of each stage, and a stage state.
  VecX a1_, a2_, a3_, a4_;
  VecX v2_, v3_, v4_;  // qd at the stages 2..4 (q' of those stages)
  VecX zd1_, zd2_, zd3_, zd4_;
  SimState stage_;
  // rosenbrock2: the linearisation, the reduced matrix and its factorisation, the stage increments.
  StiffJacobian jacobian_;
  SimState linearised_at_;  // the state jacobian_ belongs to (empty: none yet)
  bool linearisation_current_ = false;  // jacobian_ may serve steps after linearised_at_
  std::uint64_t linearised_branch_ = 0;  // System::smooth_branch at linearised_at_
  SimState rates_at_;  // the state a1_, zd1_ hold the rates of (empty: none yet)
  MatX reduced_;  // M - g Kv - g² (Kq + Kz Zv) - g³ Kz Zq
  MatX stiffness2_, stiffness3_;  // Kq + Kz Zv and Kz Zq: reduced_ = M - g Kv - g² (these, g³)
  MatX mass_and_load_;  // [M | Kq + g Kz Zq]: the right-hand side's matrix on (rv, g rq)
  SparseEntries integral_forces_;  // Kz's nonzeros
  SparseEntries integral_rates_;   // [Zq | Zv]'s nonzeros: kz = rz + g [Zq | Zv] (kq, kv)
  bool symmetric_ = false;  // M, Kv and both of these are symmetric: Cholesky may apply
  small_dense::Kernels kernels_;  // the reduced system's kernels, compiled for nq when common
  MatX cholesky_factor_;  // L of reduced_ = L Lᵀ (its lower triangle), when use_cholesky_
  Eigen::PartialPivLU<MatX> lu_;
  bool use_cholesky_ = false;  // the last factorisation: cholesky_factor_ (else lu_)
  VecX k1q_, k1v_, k1z_, k2q_, k2v_, k2z_, rhs_;
  VecX stacked_;  // (rv, g rq), then (kq, kv): the stacked operands of solve_stage
  VecX error_q_, error_v_, error_z_;  // the filtered error estimate W⁻¹ h/2 (k1 + k2)
  double last_start_s_ = 0.0, last_length_s_ = -1.0;  // the last rosenbrock2 step's t0 and h
  IntegratorWork work_;
};

}  // namespace bipedsim
