#include "sim/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "core/input_error.hpp"

namespace bipedsim {

std::string_view to_string(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::semi_implicit_euler:
      return "semi_implicit_euler";
    case IntegratorKind::rk4:
      return "rk4";
    case IntegratorKind::rosenbrock2:
      return "rosenbrock2";
    case IntegratorKind::cvode:
      return "cvode";
  }
  return "unknown";
}

IntegratorKind parse_integrator_kind(std::string_view name) {
  if (name == "semi_implicit_euler") return IntegratorKind::semi_implicit_euler;
  if (name == "rk4") return IntegratorKind::rk4;
  if (name == "rosenbrock2") return IntegratorKind::rosenbrock2;
  if (name == "cvode") return IntegratorKind::cvode;
  throw InputError("unknown integrator '" + std::string(name) +
                   "'; expected semi_implicit_euler, rk4, rosenbrock2 or cvode");
}

void SparseEntries::reserve(Eigen::Index rows_count, Eigen::Index cols_count) {
  const auto n = static_cast<std::size_t>(rows_count * cols_count);
  rows.assign(n, 0);
  cols.assign(n, 0);
  values.assign(n, 0.0);
  count = 0;
}

void SparseEntries::gather(const MatX& m, int column_offset) {
  const double* data = m.data();
  std::size_t k = count;
  // Every entry is written and only a nonzero one kept (k advances): no branch to mispredict on
  // the pattern. reserve() made room for all of them.
  for (int c = 0; c < static_cast<int>(m.cols()); ++c, data += m.rows())
    for (int r = 0; r < static_cast<int>(m.rows()); ++r) {
      rows[k] = r;
      cols[k] = c + column_offset;
      values[k] = data[r];
      k += data[r] != 0.0 ? 1 : 0;
    }
  count = k;
}

void SparseEntries::multiply_add(double a, const VecX& x, VecX& y) const {
  for (std::size_t k = 0; k < count; ++k) y[rows[k]] += a * values[k] * x[cols[k]];
}

FixedStepIntegrator::FixedStepIntegrator(IntegratorKind kind, int nq, int nz)
    : kind_(kind),
      a1_(VecX::Zero(nq)), a2_(VecX::Zero(nq)), a3_(VecX::Zero(nq)), a4_(VecX::Zero(nq)),
      v2_(VecX::Zero(nq)), v3_(VecX::Zero(nq)), v4_(VecX::Zero(nq)),
      zd1_(VecX::Zero(nz)), zd2_(VecX::Zero(nz)), zd3_(VecX::Zero(nz)), zd4_(VecX::Zero(nz)),
      stage_(nq, nz),
      kernels_(small_dense::kernels_for(nq)),
      lu_(kind == IntegratorKind::rosenbrock2 ? nq : 0) {
  if (kind != IntegratorKind::rosenbrock2) return;
  jacobian_ = StiffJacobian(nq, nz);
  reduced_ = stiffness2_ = stiffness3_ = cholesky_factor_ = MatX::Zero(nq, nq);
  mass_and_load_ = MatX::Zero(nq, 2 * nq);
  integral_forces_.reserve(nq, nz);
  integral_rates_.reserve(nz, 2 * nq);
  for (VecX* v : {&k1q_, &k1v_, &k2q_, &k2v_, &rhs_, &error_q_, &error_v_}) *v = VecX::Zero(nq);
  for (VecX* v : {&k1z_, &k2z_, &error_z_}) *v = VecX::Zero(nz);
  stacked_ = VecX::Zero(2 * nq);
}

void FixedStepIntegrator::step(System& system, SimState& state, double dt) {
  ++work_.steps;
  switch (kind_) {
    case IntegratorKind::semi_implicit_euler:
      step_euler(system, state, dt);
      return;
    case IntegratorKind::rk4:
      step_rk4(system, state, dt);
      return;
    case IntegratorKind::rosenbrock2:
      step_rosenbrock(system, state, dt, nullptr);
      return;
    case IntegratorKind::cvode:
      break;  // not a fixed-step method: simulate() runs CvodeIntegrator instead
  }
}

void FixedStepIntegrator::step_euler(System& system, SimState& state, double dt) {
  ++work_.rate_evaluations;
  system.derivatives(state.time_s, state, a1_, zd1_);
  state.qd += dt * a1_;
  state.q += dt * state.qd;  // the new velocity: this is what makes it symplectic
  state.z += dt * zd1_;
  state.time_s += dt;
}

// Classic RK4 on x = (q, qd, z) with x' = (qd, qdd(t, q, qd, z), zdot(t, q, qd, z)).
void FixedStepIntegrator::step_rk4(System& system, SimState& state, double dt) {
  const double t = state.time_s;
  const double h2 = 0.5 * dt;
  work_.rate_evaluations += 4;

  // Stage 1 at x.
  system.derivatives(t, state, a1_, zd1_);
  stage_.mode = state.mode;  // the discrete state holds through the step (same size: no allocation)

  // Stage 2 at x + h/2 k1.
  stage_.time_s = t + h2;
  stage_.q = state.q + h2 * state.qd;
  stage_.qd = state.qd + h2 * a1_;
  stage_.z = state.z + h2 * zd1_;
  v2_ = stage_.qd;
  system.derivatives(stage_.time_s, stage_, a2_, zd2_);

  // Stage 3 at x + h/2 k2.
  stage_.q = state.q + h2 * v2_;
  stage_.qd = state.qd + h2 * a2_;
  stage_.z = state.z + h2 * zd2_;
  v3_ = stage_.qd;
  system.derivatives(stage_.time_s, stage_, a3_, zd3_);

  // Stage 4 at x + h k3.
  stage_.time_s = step_end_time(t, dt);
  stage_.q = state.q + dt * v3_;
  stage_.qd = state.qd + dt * a3_;
  stage_.z = state.z + dt * zd3_;
  v4_ = stage_.qd;
  system.derivatives(stage_.time_s, stage_, a4_, zd4_);

  const double h6 = dt / 6.0;
  state.q += h6 * (state.qd + 2.0 * v2_ + 2.0 * v3_ + v4_);
  state.qd += h6 * (a1_ + 2.0 * a2_ + 2.0 * a3_ + a4_);
  state.z += h6 * (zd1_ + 2.0 * zd2_ + 2.0 * zd3_ + zd4_);
  state.time_s = t + dt;
}

double FixedStepIntegrator::step_estimated(System& system, SimState& state, double dt,
                                           const ErrorControl& control) {
  if (kind_ != IntegratorKind::rosenbrock2) {
    step(system, state, dt);
    return 0.0;
  }
  ++work_.steps;
  return step_rosenbrock(system, state, dt, &control);
}

namespace {
// ROS2's γ (see the header): 1 - 1/√2.
constexpr double kRos2Gamma = 0.29289321881345247560;
}  // namespace

void FixedStepIntegrator::linearise(System& system, const SimState& state) {
  // Locating an event and retrying a rejected substep step again from the same state: its
  // linearisation is the one already made. A later substep of the same grid step keeps it too
  // (a W-method's order holds for any matrix), unless an event changed the contact set, whose
  // forces are the stiff ones, or a force law switched branch (System::smooth_branch): a ground
  // point held at zero has no stiffness, and a matrix that keeps its 1.8e6 N/m, or misses it,
  // is no longer L-stable for that mode: the step then rings (a period-two oscillation).
  if (same_state(state, linearised_at_)) return;
  const std::uint64_t branch = system.smooth_branch(state.time_s, state);
  if (linearisation_current_ && state.mode == linearised_at_.mode &&
      state.time_s >= linearised_at_.time_s && branch == linearised_branch_)
    return;
  copy_state(state, linearised_at_);
  linearised_branch_ = branch;
  linearisation_current_ = true;
  ++work_.linearisations;
  if (system.stiff_jacobian(state.time_s, state, jacobian_)) {
    prepare_reduction();
    return;
  }
  // No analytic Jacobian: difference derivatives(), with M = I so that "τ" is qdd itself.
  // The ż columns of z are left out as the contract of StiffJacobian says.
  const int nq = static_cast<int>(state.q.size()), nz = static_cast<int>(state.z.size());
  jacobian_.mass.setIdentity();
  work_.rate_evaluations += 1 + 2 * nq + nz;
  system.derivatives(state.time_s, state, a1_, zd1_);
  copy_state(state, stage_);
  auto column = [&](double& x, MatX& dtau, MatX* dzdot, int col) {
    const double saved = x;
    const double delta = 1e-7 * std::max(1.0, std::abs(saved));
    x = saved + delta;
    system.derivatives(stage_.time_s, stage_, a2_, zd2_);
    x = saved;
    dtau.col(col) = (a2_ - a1_) / delta;
    if (dzdot) dzdot->col(col) = (zd2_ - zd1_) / delta;
  };
  for (int j = 0; j < nq; ++j) column(stage_.q[j], jacobian_.tau_q, &jacobian_.zdot_q, j);
  for (int j = 0; j < nq; ++j) column(stage_.qd[j], jacobian_.tau_v, &jacobian_.zdot_v, j);
  for (int j = 0; j < nz; ++j) column(stage_.z[j], jacobian_.tau_z, nullptr, j);
  copy_state(state, rates_at_);  // a1_, zd1_ hold f(state)
  prepare_reduction();
}

void FixedStepIntegrator::rates_at(System& system, const SimState& state) {
  // Event location re-integrates from one state several times, a rejected substep retries from
  // it: the rates there are the ones already computed.
  if (same_state(state, rates_at_)) return;
  ++work_.rate_evaluations;
  system.derivatives(state.time_s, state, a1_, zd1_);
  copy_state(state, rates_at_);
}

// W = I - g J with J = [[0, I, 0], [M⁻¹Kq, M⁻¹Kv, M⁻¹Kz], [Zq, Zv, 0]]. Its three block rows,
//   kq = rq + g kv,   M kv - g (Kq kq + Kv kv + Kz kz) = M rv,   kz = rz + g (Zq kq + Zv kv),
// reduce to one nq x nq system in kv (substituting the first and the last into the middle):
//   (M - g Kv - g² (Kq + Kz Zv) - g³ Kz Zq) kv = M rv + g (Kq + g Kz Zq) rq + g Kz rz.
// The matrix is a polynomial in g: its coefficients are made once a linearisation
// (prepare_reduction), and each step's g only sums them. A solve is then three products:
// [M | Kq + g Kz Zq] by (rv, g rq), Kz by g rz, and [Zq | Zv] by (kq, kv) for kz; the last two
// over their nonzeros only (SparseEntries), which are a few percent of their entries.
namespace {

// Symmetric to round-off: |m_ij - m_ji| <= 1e-13 max |m|.
bool symmetric(const MatX& m) {
  const double tolerance = 1e-13 * m.cwiseAbs().maxCoeff();
  for (Eigen::Index c = 1; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < c; ++r)
      if (std::abs(m(r, c) - m(c, r)) > tolerance) return false;
  return true;
}

}  // namespace

void FixedStepIntegrator::prepare_reduction() {
  const StiffJacobian& j = jacobian_;
  const Eigen::Index nq = j.mass.rows();
  integral_forces_.clear();
  integral_forces_.gather(j.tau_z, 0);
  integral_rates_.clear();
  integral_rates_.gather(j.zdot_q, 0);
  integral_rates_.gather(j.zdot_v, static_cast<int>(nq));
  // Kz Zv and Kz Zq over Kz's nonzeros only: a servo's integral couples one joint, a contact
  // point's a few coordinates, so a dense product would spend most of its time on zeros.
  stiffness2_ = j.tau_q;
  stiffness3_.setZero();
  const int n = static_cast<int>(nq), rates = static_cast<int>(j.zdot_v.rows());
  double* s2 = stiffness2_.data();
  double* s3 = stiffness3_.data();
  for (std::size_t e = 0; e < integral_forces_.count; ++e) {
    const int row = integral_forces_.rows[e], k = integral_forces_.cols[e];
    const double gain = integral_forces_.values[e];
    for (int c = 0; c < n; ++c) {  // row `row` += gain * row k of Zv (of Zq), column-major
      s2[c * n + row] += gain * j.zdot_v.data()[c * rates + k];
      s3[c * n + row] += gain * j.zdot_q.data()[c * rates + k];
    }
  }
  // Cholesky reads one triangle: only for a matrix symmetric to round-off (the mass matrix plus
  // the servos' and the ground's gains are), and only where it succeeds (positive definite).
  symmetric_ = symmetric(j.mass) && symmetric(j.tau_v) && symmetric(stiffness2_) &&
               symmetric(stiffness3_);
  mass_and_load_.leftCols(nq) = j.mass;
}

void FixedStepIntegrator::factorise(double g) {
  const StiffJacobian& j = jacobian_;
  const Eigen::Index nq = j.mass.rows();
  ++work_.factorisations;
  mass_and_load_.rightCols(nq) = j.tau_q + g * stiffness3_;
  reduced_ = j.mass - g * j.tau_v - (g * g) * (stiffness2_ + g * stiffness3_);
  use_cholesky_ = false;
  if (symmetric_) {
    cholesky_factor_ = reduced_;
    use_cholesky_ =
        kernels_.cholesky_in_place(cholesky_factor_.data(), static_cast<int>(nq));
  }
  if (!use_cholesky_) lu_.compute(reduced_);
}

void FixedStepIntegrator::solve_stage(double g, const VecX& rq, const VecX& rv, const VecX& rz,
                                      VecX& kq, VecX& kv, VecX& kz) {
  const Eigen::Index nq = rq.size();
  stacked_.head(nq) = rv;
  stacked_.tail(nq) = g * rq;
  kernels_.multiply(mass_and_load_.data(), 2, stacked_.data(), rhs_.data(), static_cast<int>(nq));
  integral_forces_.multiply_add(g, rz, rhs_);
  if (use_cholesky_) {
    kv = rhs_;
    kernels_.cholesky_solve(cholesky_factor_.data(), kv.data(), static_cast<int>(nq));
  } else {
    kv = lu_.solve(rhs_);
  }
  kq = rq + g * kv;
  stacked_.head(nq) = kq;
  stacked_.tail(nq) = kv;
  kz = rz;
  integral_rates_.multiply_add(g, stacked_, kz);
}

// ROS2: W k1 = f(t, x);  W k2 = f(t + h, x + h k1) - 2 k1;  x+ = x + 3/2 h k1 + 1/2 h k2.
// Its embedded first-order solution x + h k1 gives the error estimate h/2 (k1 + k2).
double FixedStepIntegrator::step_rosenbrock(System& system, SimState& state, double dt,
                                            const ErrorControl* control) {
  const double t = state.time_s;
  const double g = kRos2Gamma * dt;
  linearise(system, state);
  factorise(g);

  rates_at(system, state);
  solve_stage(g, state.qd, a1_, zd1_, k1q_, k1v_, k1z_);

  stage_.time_s = step_end_time(t, dt);
  stage_.mode = state.mode;
  stage_.q = state.q + dt * k1q_;
  stage_.qd = state.qd + dt * k1v_;
  stage_.z = state.z + dt * k1z_;
  ++work_.rate_evaluations;
  system.derivatives(stage_.time_s, stage_, a2_, zd2_);
  v2_ = stage_.qd - 2.0 * k1q_;
  a2_ -= 2.0 * k1v_;
  zd2_ -= 2.0 * k1z_;
  solve_stage(g, v2_, a2_, zd2_, k2q_, k2v_, k2z_);

  double error = 0.0;
  if (control) {
    // The estimate h/2 (k1 + k2) filtered by W⁻¹ (Shampine's filter, Hairer & Wanner IV.8): the
    // embedded solution x + h k1 is not L-stable (its stability function tends to 1 - 1/γ), so
    // the raw difference stays O(1) on a stiff component out of equilibrium (as after a
    // trajectory knot) whatever h; W⁻¹ leaves the non-stiff components as they are and damps the
    // stiff ones as the step itself does. Costs one more solve with the factorisation made, no
    // evaluation of the system. Max norm over q and qd of that / (atol + rtol |x|).
    const double half = 0.5 * dt;
    v2_ = half * (k1q_ + k2q_);  // the second stage's scratch, free again
    a2_ = half * (k1v_ + k2v_);
    zd2_ = half * (k1z_ + k2z_);
    solve_stage(g, v2_, a2_, zd2_, error_q_, error_v_, error_z_);
    error = error_norm(*control, state);
  }
  state.q += (1.5 * dt) * k1q_ + (0.5 * dt) * k2q_;
  state.qd += (1.5 * dt) * k1v_ + (0.5 * dt) * k2v_;
  state.z += (1.5 * dt) * k1z_ + (0.5 * dt) * k2z_;
  state.time_s = t + dt;
  last_start_s_ = t;
  last_length_s_ = dt;
  return error;
}

double FixedStepIntegrator::error_norm(const ErrorControl& control, const SimState& start) const {
  double error = 0.0;
  for (Eigen::Index i = 0; i < start.q.size(); ++i) {
    const double eq = std::abs(error_q_[i]);
    const double ev = std::abs(error_v_[i]);
    error = std::max({error, eq / (control.atol + control.rtol * std::abs(start.q[i])),
                      ev / (control.atol + control.rtol * std::abs(start.qd[i]))});
  }
  return error;
}

void FixedStepIntegrator::dense_state(const SimState& start, double t, SimState& out) const {
  const double h = last_length_s_;
  const double theta = h > 0.0 ? (t - last_start_s_) / h : 0.0;
  const double b2 = (0.5 * theta * theta - kRos2Gamma * theta) / (1.0 - 2.0 * kRos2Gamma);
  const double w1 = h * (theta + b2), w2 = h * b2;
  out.q = start.q + w1 * k1q_ + w2 * k2q_;
  out.qd = start.qd + w1 * k1v_ + w2 * k2v_;
  out.z = start.z + w1 * k1z_ + w2 * k2z_;
  out.mode = start.mode;
  out.time_s = t;
}

}  // namespace bipedsim
