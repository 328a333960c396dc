#include "sim/integrator.hpp"

#include "model/input_error.hpp"

namespace bipedsim {

std::string_view to_string(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::semi_implicit_euler:
      return "semi_implicit_euler";
    case IntegratorKind::rk4:
      return "rk4";
    case IntegratorKind::cvode:
      return "cvode";
  }
  return "unknown";
}

IntegratorKind parse_integrator_kind(std::string_view name) {
  if (name == "semi_implicit_euler") return IntegratorKind::semi_implicit_euler;
  if (name == "rk4") return IntegratorKind::rk4;
  if (name == "cvode") return IntegratorKind::cvode;
  throw InputError("unknown integrator '" + std::string(name) +
                   "'; expected semi_implicit_euler, rk4 or cvode");
}

FixedStepIntegrator::FixedStepIntegrator(IntegratorKind kind, int nq, int nz)
    : kind_(kind),
      a1_(VecX::Zero(nq)), a2_(VecX::Zero(nq)), a3_(VecX::Zero(nq)), a4_(VecX::Zero(nq)),
      v2_(VecX::Zero(nq)), v3_(VecX::Zero(nq)), v4_(VecX::Zero(nq)),
      zd1_(VecX::Zero(nz)), zd2_(VecX::Zero(nz)), zd3_(VecX::Zero(nz)), zd4_(VecX::Zero(nz)),
      stage_(nq, nz) {}

void FixedStepIntegrator::step(System& system, SimState& state, double dt) {
  switch (kind_) {
    case IntegratorKind::semi_implicit_euler:
      step_euler(system, state, dt);
      return;
    case IntegratorKind::rk4:
      step_rk4(system, state, dt);
      return;
    case IntegratorKind::cvode:
      break;  // not a fixed-step method: simulate() runs CvodeIntegrator instead
  }
}

void FixedStepIntegrator::step_euler(System& system, SimState& state, double dt) {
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
  stage_.time_s = t + dt;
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

}  // namespace bipedsim
