#include "walk_bench/mujoco_passive.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "../tests/mujoco_util.hpp"
#include "contact/ground_contact.hpp"
#include "control/pid.hpp"
#include "core/input_error.hpp"
#include "model/mjcf.hpp"
#include "walk_bench/mujoco_forces.hpp"

namespace bipedsim::walk_bench {

namespace {

/// MuJoCo refuses moving bodies without rotational inertia (the walkers' point masses): the
/// compiler's boundinertia gives each 1e-12 kg m² (against the compass gait's legs' 1.25 and the
/// simplest walker's feet's 1e-6 about the hip).
std::string with_inertia_bound(std::string mjcf) {
  const std::string compiler = "<compiler ";
  const std::size_t at = mjcf.find(compiler);
  if (at == std::string::npos) throw InputError("the exported MJCF has no <compiler> element");
  mjcf.insert(at + compiler.size(), "boundinertia=\"1e-12\" ");
  return mjcf;
}

/// The walker in MuJoCo with the compliant ground's law in mjcb_control, stride by stride as the
/// stride map runs: each from the last section state. Per foot: a contact signal (the swing foot's is off until it is ahead of the stance foot and above the ground:
/// its scuffing is ignored), a contact flag (flips at the first step that starts with the foot's
/// height on the other side of zero, as the biped's twin does), an anchor along the slope
/// (latched at touchdown; re-latched at the Coulomb limit while slipping, as
/// GroundContact::relatch_slipping_anchors does). The stride's section is taken as
/// simulate_stride takes it: the swing foot has struck, the trailing foot has left the ground,
/// and the new stance foot sinks slower than kSettledRateFraction sqrt(g l); the step that
/// detects it is wasted (its state is replaced by the next stride's start).
class MujocoPassive {
 public:
  MujocoPassive(const Model& model, const PassiveWalkOptions& options)
      : model_(model),
        legs_(find_walker_legs(model)),
        plane_(GroundPlane::inclined(options.slope_rad)),
        contact_(compliant_settings(model, legs_, options.compliant, plane_)),
        options_(options),
        mj_(testing::load_mjcf_string(with_inertia_bound(export_mjcf(model)))),
        d_(testing::make_data(mj_.get())),
        nv_(mj_->nv),
        jacobian_(3 * static_cast<std::size_t>(mj_->nv)) {
    if (mj_->nv != model.nq() || !(mj_->opt.disableflags & mjDSBL_CONTACT))
      throw InputError("the exported walker has other coordinates, or MuJoCo's contacts on");
    const std::vector<int> order = mjcf_dof_order(model);
    mj_of_.assign(static_cast<std::size_t>(nv_), -1);
    for (int k = 0; k < nv_; ++k) mj_of_[static_cast<std::size_t>(order[k])] = k;
    const auto& points = model.spec().points;
    for (int f : {legs_.foot_a_point, legs_.foot_b_point}) {
      site_[f] = mj_name2id(mj_.get(), mjOBJ_SITE, points[f].name.c_str());
      if (site_[f] < 0) throw InputError("the exported MJCF has no site '" + points[f].name + "'");
    }
    settled_rate_ = kSettledRateFraction * legs_.leg_length_m / legs_.time_unit_s;
  }

  MujocoPassiveRun run(const SectionState& start, int strides, mjtIntegrator integrator,
                       double dt_s) {
    mj_->opt.timestep = dt_s;
    mj_->opt.integrator = integrator;
    start_stride(start, 0.0);
    MujocoPassiveRun out;
    const double stride_limit_s = options_.max_stride_time_units * legs_.time_unit_s;
    double last_section_s = 0.0;
    active_ = this;
    mjcb_control = &MujocoPassive::control_callback;
    while (static_cast<int>(out.sections.size()) < strides && failure_.empty()) {
      at_step_start_ = true;
      mj_step(mj_.get(), d_.get());
      ++out.mj_steps;
      if (d_->warning[mjWARN_BADQACC].number || d_->warning[mjWARN_BADQVEL].number)
        failure_ = fmt::format("diverged at {:.4f} s (MuJoCo reset a non-finite state)", d_->time);
      else if (section_reached_)
        take_section(out, last_section_s);  // and the next stride starts from the section
      else if (d_->time - last_section_s > stride_limit_s)
        failure_ = fmt::format("no section within {:.3g} s of the last (fell or stopped)",
                               stride_limit_s);
    }
    mjcb_control = nullptr;
    active_ = nullptr;
    out.stable = failure_.empty();
    out.status = out.stable ? "ok" : failure_;
    return out;
  }

 private:
  struct Foot {
    bool signal = false, in_contact = false;
    double anchor_m = 0.0;
  };
  struct Section {
    SectionState state = SectionState::Zero();
    double time_s = 0.0, step_length_m = 0.0;
  };

  static void control_callback(const mjModel* m, mjData* d) {
    if (active_) active_->control(m, d);
  }

  // A stride starts as simulate_stride starts it: from the section state, leg A the stance leg
  // with its foot at the origin, on the slope, latched there.
  void start_stride(const SectionState& start, double time_s) {
    VecX q, qd;
    section_to_state(model_, legs_, options_.slope_rad, start, q, qd);
    mj_resetData(mj_.get(), d_.get());
    d_->time = time_s;
    for (int c = 0; c < nv_; ++c) {
      d_->qpos[mj_of_[c]] = q[c];
      d_->qvel[mj_of_[c]] = qd[c];
    }
    stance_ = legs_.foot_a_point;
    swing_ = legs_.foot_b_point;
    foot_[stance_] = {true, true, 0.0};
    foot_[swing_] = {false, false, 0.0};
    armed_ = struck_ = section_reached_ = false;
    failure_.clear();
  }

  // The walker's state in our coordinates, its section with `stance` as the stance leg.
  SectionState section_now(int stance) const {
    VecX q(nv_), qd(nv_);
    for (int c = 0; c < nv_; ++c) {
      q[c] = d_->qpos[mj_of_[c]];
      qd[c] = d_->qvel[mj_of_[c]];
    }
    return stance == legs_.foot_a_point ? state_to_section_stance_a(legs_, options_.slope_rad, q, qd)
                                        : state_to_section_after_strike(legs_, options_.slope_rad,
                                                                        q, qd);
  }

  // The section's record was taken at the step's start (section_); the next stride starts from
  // it, as the stride map does (the new stance foot's sink and the anchors are not carried).
  void take_section(MujocoPassiveRun& out, double& last_section_s) {
    section_reached_ = false;
    out.sections.push_back(section_.state);
    out.section_times_s.push_back(section_.time_s);
    out.step_lengths_m.push_back(section_.step_length_m);
    last_section_s = section_.time_s;
    start_stride(section_.state, section_.time_s);
  }

  // At the section (a step's start): its record; the forces of this step see no contact.
  void reach_section(const mjData* d) {
    section_reached_ = true;
    section_ = {section_now(swing_), d->time, along_m(swing_) - along_m(stance_)};
    foot_[stance_].in_contact = foot_[swing_].in_contact = false;
  }

  Vec2 position(int point) const {
    const double* xyz = d_->site_xpos + 3 * site_[point];
    return {xyz[0], xyz[2]};
  }
  double along_m(int point) const { return plane_.along_m(position(point)); }
  Vec2 velocity(const mjModel* m, const mjData* d, int point) {
    return site_velocity(m, d, site_[point], jacobian_);
  }

  // The discrete part, at a step's start: arming and the swing foot's signal, the contact
  // flags, the strike, the section, the anchors re-latched at the Coulomb limit.
  void discrete_updates(const mjModel* m, const mjData* d) {
    if (!armed_ && along_m(swing_) - along_m(stance_) > 0.0) armed_ = true;
    if (armed_ && !foot_[swing_].signal && plane_.height_m(position(swing_)) > 0.0)
      foot_[swing_].signal = true;
    for (int p : {stance_, swing_}) {
      Foot& foot = foot_[p];
      const double height = plane_.height_m(position(p));
      if (height < -0.1 * legs_.leg_length_m && failure_.empty())
        failure_ = fmt::format("diverged at {:.4f} s (a foot {:.3g} m below the slope)", d->time,
                               -height);
      if (!foot.signal || foot.in_contact == (height <= 0.0)) continue;
      foot.in_contact = height <= 0.0;
      foot.anchor_m = foot.in_contact ? along_m(p) : 0.0;
      if (p == swing_ && foot.in_contact) struck_ = true;
    }
    if (struck_ && !foot_[stance_].in_contact) {
      const Vec2 v = velocity(m, d, swing_);
      if (plane_.height_m(v) + settled_rate_ > 0.0) reach_section(d);
    }
  }

  // The compliant ground at a foot in contact: normal PID (no pull), friction PID about the
  // anchor within the Coulomb limit; at a step's start a slipping foot's anchor is re-latched.
  void foot_force(const mjModel* m, mjData* d, int p, bool step_start) {
    Foot& foot = foot_[p];
    if (!foot.in_contact) return;
    const Vec2 v = velocity(m, d, p);
    const double normal =
        ground_force(contact_, plane_.height_m(position(p)), plane_.height_m(v), 0.0).normal_N;
    const double along = along_m(p), along_rate = plane_.along_m(v);
    const double pid = pid_output(contact_.friction, foot.anchor_m - along, -along_rate, 0.0);
    const double limit = contact_.coulomb_mu.value_or(kInfinity) * std::max(normal, 0.0);
    const double tangential = std::clamp(pid, -limit, limit);
    if (step_start && std::abs(pid) > limit && contact_.friction.kp > 0.0)
      foot.anchor_m = along + (std::copysign(limit, pid) + contact_.friction.kd * along_rate) /
                                  contact_.friction.kp;
    const Vec2 f = plane_.force_N(normal, tangential);
    apply_site_force(m, d, jacobian_, f.x(), f.y());
  }

  // Called by mj_forward: once a step with Euler, at each of RK4's four stages; only the first
  // call of a step changes flags and anchors.
  void control(const mjModel* m, mjData* d) {
    const bool step_start = at_step_start_;
    at_step_start_ = false;
    if (step_start) discrete_updates(m, d);
    mju_zero(d->qfrc_applied, nv_);
    for (int p : {stance_, swing_}) foot_force(m, d, p, step_start);
  }

  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  static inline MujocoPassive* active_ = nullptr;

  const Model& model_;
  WalkerLegs legs_;
  GroundPlane plane_;
  ContactSettings contact_;
  PassiveWalkOptions options_;
  testing::MjModelPtr mj_;
  testing::MjDataPtr d_;
  int nv_;
  std::vector<int> mj_of_;  ///< our coordinate -> MuJoCo dof
  std::array<int, 2> site_{-1, -1};
  std::array<Foot, 2> foot_{};  ///< by point index (the walker's two points)
  std::vector<double> jacobian_;
  double settled_rate_ = 0.0;
  int stance_ = 0, swing_ = 1;
  Section section_;
  bool armed_ = false, struck_ = false, section_reached_ = false, at_step_start_ = false;
  std::string failure_;
};

}  // namespace

MujocoPassiveRun run_mujoco_passive(const Model& model, const PassiveWalkOptions& options,
                                    const SectionState& start, int strides,
                                    const std::string& integrator, double dt_s, int repeats) {
  MujocoPassive twin(model, options);
  const mjtIntegrator kind = integrator == "rk4" ? mjINT_RK4 : mjINT_EULER;
  MujocoPassiveRun out = twin.run(start, strides, kind, dt_s);
  if (!out.stable) return out;  // an unstable run stops early: its time means nothing
  for (int r = 0; r < repeats; ++r)
    out.best.keep_best(time_call([&] { twin.run(start, strides, kind, dt_s); }));
  return out;
}

}  // namespace bipedsim::walk_bench
