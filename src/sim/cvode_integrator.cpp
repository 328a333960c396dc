#include "sim/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include <fmt/format.h>

namespace bipedsim {

struct CvodeIntegrator::Impl {
  System& system;
  CvodeOptions options;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  void* mem = nullptr;
  int nq, nz, ng;
  SimState work;  // (q, qd, z) unpacked from y; its mode is the one of the last reset
  VecX qdd, zdot;
  std::vector<double> guard_values;
  std::vector<int> directions, roots;
  // The analytic Jacobian: the system's linearisation, M⁻¹ [∂τ/∂q ∂τ/∂qd ∂τ/∂z], M's Cholesky.
  StiffJacobian stiff;
  MatX accel_jacobian;
  Eigen::LLT<MatX> mass_llt;

  Impl(System& s, const CvodeOptions& o, const SimState& initial)
      : system(s), options(o), nq(s.nq()), nz(s.nz()), ng(s.num_guards()), work(initial),
        qdd(VecX::Zero(nq)), zdot(VecX::Zero(nz)), guard_values(ng), directions(ng), roots(ng),
        stiff(nq, nz), accel_jacobian(MatX::Zero(nq, 2 * nq + nz)), mass_llt(nq) {}

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (solver) SUNLinSolFree(solver);
    if (matrix) SUNMatDestroy(matrix);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }

  int size() const { return 2 * nq + nz; }

  void unpack(realtype t, N_Vector v) {
    const double* d = N_VGetArrayPointer(v);
    work.time_s = t;
    work.q = Eigen::Map<const VecX>(d, nq);
    work.qd = Eigen::Map<const VecX>(d + nq, nq);
    work.z = Eigen::Map<const VecX>(d + 2 * nq, nz);
  }

  void pack(const SimState& s) {
    double* d = N_VGetArrayPointer(y);
    Eigen::Map<VecX>(d, nq) = s.q;
    Eigen::Map<VecX>(d + nq, nq) = s.qd;
    Eigen::Map<VecX>(d + 2 * nq, nz) = s.z;
  }

  static int rhs(realtype t, N_Vector yv, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->unpack(t, yv);
    self->system.derivatives(t, self->work, self->qdd, self->zdot);
    double* d = N_VGetArrayPointer(ydot);
    Eigen::Map<VecX>(d, self->nq) = self->work.qd;
    Eigen::Map<VecX>(d + self->nq, self->nq) = self->qdd;
    Eigen::Map<VecX>(d + 2 * self->nq, self->nz) = self->zdot;
    for (int i = 0; i < self->size(); ++i)
      if (!std::isfinite(d[i])) return 1;  // recoverable: CVODE retries with a smaller step
    return 0;
  }

  static int jacobian(realtype t, N_Vector yv, N_Vector /*fy*/, SUNMatrix jac, void* user,
                      N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user);
    self->unpack(t, yv);
    if (!self->system.stiff_jacobian(t, self->work, self->stiff)) return -1;
    const int nq = self->nq, nz = self->nz, n = self->size();
    MatX& a = self->accel_jacobian;
    a.leftCols(nq) = self->stiff.tau_q;
    a.middleCols(nq, nq) = self->stiff.tau_v;
    a.rightCols(nz) = self->stiff.tau_z;
    self->mass_llt.compute(self->stiff.mass);
    if (self->mass_llt.info() != Eigen::Success) return 1;  // recoverable: a smaller step
    self->mass_llt.solveInPlace(a);
    Eigen::Map<MatX> j(SUNDenseMatrix_Data(jac), n, n);  // column-major, like MatX
    j.setZero();
    j.block(0, nq, nq, nq).setIdentity();
    j.middleRows(nq, nq) = a;
    j.block(2 * nq, 0, nz, nq) = self->stiff.zdot_q;
    j.block(2 * nq, nq, nz, nq) = self->stiff.zdot_v;
    return 0;
  }

  static int guards(realtype t, N_Vector yv, realtype* g, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->unpack(t, yv);
    self->system.guards(self->work, self->guard_values);
    for (int i = 0; i < self->ng; ++i)
      g[i] = self->directions[i] == 0 ? 1.0 : self->guard_values[i];  // inactive: never crosses
    return 0;
  }

  void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(fmt::format("CVODE {} failed (flag {})", what, flag));
  }

  void start(const SimState& s) {
    check(SUNContext_Create(nullptr, &context), "context");
    y = N_VNew_Serial(size(), context);
    pack(s);
    mem = CVodeCreate(CV_BDF, context);
    if (!mem) throw std::runtime_error("CVodeCreate failed");
    check(CVodeInit(mem, rhs, s.time_s, y), "init");
    check(CVodeSetUserData(mem, this), "user data");
    check(CVodeSStolerances(mem, options.rtol, options.atol), "tolerances");
    matrix = SUNDenseMatrix(size(), size(), context);
    solver = SUNLinSol_Dense(y, matrix, context);
    check(CVodeSetLinearSolver(mem, solver, matrix), "linear solver");
    // A system without an analytic Jacobian says so at once; CVODE then differences.
    if (options.analytic_jacobian && system.stiff_jacobian(s.time_s, s, stiff))
      check(CVodeSetJacFn(mem, jacobian), "Jacobian");
    check(CVodeSetMaxNumSteps(mem, options.max_steps), "max steps");
    if (options.max_step_s > 0) check(CVodeSetMaxStep(mem, options.max_step_s), "max step");
    if (ng > 0) {
      check(CVodeRootInit(mem, ng, guards), "root init");
      CVodeSetNoInactiveRootWarn(mem);
    }
    set_directions(s);
  }

  void set_directions(const SimState& s) {
    if (ng == 0) return;
    for (int i = 0; i < ng; ++i) directions[i] = system.guard_direction(i, s);
    check(CVodeSetRootDirection(mem, directions.data()), "root direction");
  }
};

CvodeIntegrator::CvodeIntegrator(System& system, const SimState& initial,
                                 const CvodeOptions& options)
    : impl_(std::make_unique<Impl>(system, options, initial)) {
  impl_->start(initial);
  crossed_.reserve(system.num_guards());
}

CvodeIntegrator::~CvodeIntegrator() = default;

IntegratorWork CvodeIntegrator::since_reset() const {
  long steps = 0, fails = 0, rates = 0, rates_ls = 0, jacobians = 0, setups = 0;
  CVodeGetNumSteps(impl_->mem, &steps);
  CVodeGetNumErrTestFails(impl_->mem, &fails);
  CVodeGetNumRhsEvals(impl_->mem, &rates);
  CVodeGetNumLinRhsEvals(impl_->mem, &rates_ls);
  CVodeGetNumJacEvals(impl_->mem, &jacobians);
  CVodeGetNumLinSolvSetups(impl_->mem, &setups);
  IntegratorWork w;
  w.steps = steps;
  w.rejected_steps = fails;
  w.rate_evaluations = rates + rates_ls;
  w.linearisations = jacobians;
  w.factorisations = setups;
  return w;
}

IntegratorWork CvodeIntegrator::work() const {
  const IntegratorWork now = since_reset();
  IntegratorWork w = before_reset_;
  w.steps += now.steps;
  w.rejected_steps += now.rejected_steps;
  w.rate_evaluations += now.rate_evaluations;
  w.linearisations += now.linearisations;
  w.factorisations += now.factorisations;
  return w;
}

void CvodeIntegrator::reset(const SimState& state) {
  before_reset_ = work();
  ++before_reset_.scheduled_stops;
  impl_->work.mode = state.mode;
  impl_->pack(state);
  impl_->check(CVodeReInit(impl_->mem, state.time_s, impl_->y), "reinit");
  impl_->set_directions(state);
}

CvodeIntegrator::Advance CvodeIntegrator::advance(SimState& state, double t_stop,
                                                  const std::function<void(const SimState&)>& on_step) {
  Advance result;
  crossed_.clear();
  CVodeSetStopTime(impl_->mem, t_stop);
  realtype t_reached = state.time_s;
  int flag = 0;
  if (!on_step) {
    flag = CVode(impl_->mem, t_stop, impl_->y, &t_reached, CV_NORMAL);
  } else {
    do {
      flag = CVode(impl_->mem, t_stop, impl_->y, &t_reached, CV_ONE_STEP);
      if (flag < 0) break;
      impl_->unpack(t_reached, impl_->y);  // work's mode is the state's (set at each reset)
      on_step(impl_->work);
    } while (flag == CV_SUCCESS && t_reached < t_stop);
  }
  impl_->unpack(t_reached, impl_->y);
  state.time_s = flag == CV_TSTOP_RETURN || flag == CV_SUCCESS ? t_stop : t_reached;
  state.q = impl_->work.q;
  state.qd = impl_->work.qd;
  state.z = impl_->work.z;
  if (flag < 0) {
    result.ok = false;
    result.error = fmt::format("CVODE could not advance past t = {:.9g} s (flag {}: {})",
                               t_reached, flag, CVodeGetReturnFlagName(flag));
    return result;
  }
  if (flag == CV_ROOT_RETURN) {
    CVodeGetRootInfo(impl_->mem, impl_->roots.data());
    for (int i = 0; i < impl_->ng; ++i)
      if (impl_->roots[i] != 0) crossed_.push_back(i);
    result.guard_crossed = !crossed_.empty();
  }
  return result;
}

}  // namespace bipedsim
