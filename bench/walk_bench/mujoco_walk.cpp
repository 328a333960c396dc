#include "walk_bench/mujoco_walk.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "../tests/mujoco_util.hpp"
#include "core/input_error.hpp"
#include "model/mjcf.hpp"
#include "walk_bench/mujoco_forces.hpp"
#include "scenario/robot_system.hpp"
#include "scenario/walk.hpp"
#include "sim/simulate.hpp"

namespace bipedsim::walk_bench {

namespace {

/// The scenario's robot in MuJoCo with the paper's servos, ground and friction computed from
/// MuJoCo's kinematics in mjcb_control. The controller's state (servo and contact integrals,
/// anchors, contact flags and signals) is kept in a SimState laid out as RobotSystem lays it out,
/// so that bipedsim's WalkMonitor counts MuJoCo's steps by the same rule as ours.
class MujocoWalk {
 public:
  explicit MujocoWalk(const Scenario& scenario)
      : scenario_(scenario),
        system_(scenario.setup),
        layout_(system_.contact_layout()),
        cs_(system_.contact_state()),
        servos_(system_.setup().servos),
        contact_(system_.setup().contact),
        mj_(testing::load_mjcf_string(export_mjcf(*scenario.model))),
        d_(testing::make_data(mj_.get())),
        nv_(mj_->nv),
        jacobian_(3 * static_cast<std::size_t>(mj_->nv)),
        trajectory_samples_(scenario.setup.servos.size()) {
    const Model& model = *scenario.model;
    if (mj_->nq != model.nq() || mj_->nv != model.nq())
      throw InputError("the exported MuJoCo model has other coordinates than ours");
    if (!scenario.setup.pushes.empty() || contact_.coulomb_mu || contact_.plane.slope_rad != 0.0 ||
        !scenario.setup.ground || scenario.setup.controller)
      throw InputError("the MuJoCo twin knows the paper's flat ground without pushes or "
                       "Coulomb limits, with the trajectory controller, only");
    // Why: the export promises no armature, damping or MuJoCo contact; the twin relies on it.
    if (!(mj_->opt.disableflags & mjDSBL_CONTACT))
      throw InputError("the exported MJCF leaves MuJoCo's contacts on");
    for (int k = 0; k < nv_; ++k)
      if (mj_->dof_armature[k] != 0.0 || mj_->dof_damping[k] != 0.0 ||
          mj_->dof_frictionloss[k] != 0.0)
        throw InputError("the exported MJCF has armature, damping or friction loss");
    const std::vector<int> order = mjcf_dof_order(model);
    mj_of_coordinate_.assign(static_cast<std::size_t>(nv_), -1);
    for (int k = 0; k < nv_; ++k) mj_of_coordinate_[static_cast<std::size_t>(order[k])] = k;
    for (const auto& point : layout_.points) {
      const std::string& name = model.spec().points[point.point].name;
      const int site = mj_name2id(mj_.get(), mjOBJ_SITE, name.c_str());
      if (site < 0) throw InputError("the exported MJCF has no site '" + name + "'");
      sites_.push_back(site);
    }
    signals_ = system_.setup().signals;  // sorted by RobotSystem
    height_m_.assign(layout_.points.size(), 0.0);
    zdot_ = VecX::Zero(system_.nz());
    q_ = VecX::Zero(model.nq());
    qd_ = VecX::Zero(model.nq());
    prev_q_ = VecX::Zero(model.nq());
    prev_qd_ = VecX::Zero(model.nq());
  }

  const mjModel* mj() const { return mj_.get(); }

  /// The largest distance between a contact point as MuJoCo places it (a site) and as we do, at
  /// the scenario's initial state: the twin's geometry check.
  double initial_point_mismatch_m() {
    load_initial_state();
    mj_kinematics(mj_.get(), d_.get());
    DynamicsData data(*scenario_.model);
    forward_kinematics(*scenario_.model, scenario_.initial.q, scenario_.initial.qd, data);
    double worst = 0.0;
    for (std::size_t p = 0; p < sites_.size(); ++p) {
      const auto& at = layout_.points[p].at;
      const Vec2 ours = point_position(data, at.link, at.position_m);
      const double* xyz = d_->site_xpos + 3 * sites_[p];
      worst = std::max({worst, std::abs(ours.x() - xyz[0]), std::abs(ours.y() - xyz[2])});
    }
    return worst;
  }

  /// What one run did.
  struct Outcome {
    bool completed = false, fell = false;
    int steps = 0;
    long long mj_steps = 0;
    std::string status;
  };

  /// Runs the scenario with MuJoCo's `integrator` at `dt_s`, storing q at every output sample.
  /// `observe`: also count the walk's steps (bipedsim's WalkMonitor on the mirrored state).
  /// The run stops at the first sign of failure: a non-finite state (or MuJoCo's own bad-qacc
  /// reset), a point deeper than 10 cm, a fall.
  Outcome run(double dt_s, mjtIntegrator integrator, bool observe, AngleSamples& samples) {
    mj_->opt.timestep = dt_s;
    mj_->opt.integrator = integrator;
    load_initial_state();
    state_ = scenario_.initial;
    if (state_.z.size() != system_.nz() || static_cast<int>(state_.mode.size()) != system_.nmode())
      state_ = system_.initial_state(scenario_.initial.time_s, scenario_.initial.q,
                                     scenario_.initial.qd);
    next_signal_ = 0;
    failure_.clear();
    std::optional<WalkMonitor> walk;
    std::optional<RobotOutputs> outputs;
    if (observe) {
      if (const auto schedule = walk_schedule(system_.setup())) walk.emplace(system_, *schedule);
      outputs = system_.make_outputs();
    }
    walk_ = walk ? &*walk : nullptr;

    const double t0 = scenario_.initial.time_s;
    const double duration = scenario_.options.duration_s;
    const auto steps = static_cast<long long>(std::ceil(duration / dt_s - 1e-9));
    const FallCriteria& fall = scenario_.fall;
    std::size_t next_sample = 0;
    Outcome outcome;
    // At a sample: record it, check the fall criteria, let the walk monitor see it.
    auto sample = [&](std::size_t k, const VecX& q, const VecX& qd) {
      samples.store(k, q.data());
      if ((fall.base_z >= 0 && fall.min_hip_height_m && q[fall.base_z] < *fall.min_hip_height_m) ||
          (fall.base_pitch >= 0 && fall.max_pitch_rad &&
           std::abs(q[fall.base_pitch]) > *fall.max_pitch_rad)) {
        outcome.fell = true;
        failure_ = fmt::format("fell at {:.3f} s", samples.time_s(k));
      }
      if (walk) {
        state_.time_s = samples.time_s(k);
        state_.q = q;
        state_.qd = qd;
        system_.evaluate(state_.time_s, state_, *outputs);
        walk->on_sample(state_, *outputs);
      }
    };
    read_state(q_, qd_);
    sample(next_sample++, q_, qd_);

    active_ = this;
    mjcb_control = &MujocoWalk::control_callback;
    long long i = 0;
    for (; i < steps && failure_.empty(); ++i) {
      step_start_s_ = t0 + static_cast<double>(i) * dt_s;
      at_step_start_ = true;
      prev_q_ = q_;
      prev_qd_ = qd_;
      mj_step(mj_.get(), d_.get());
      if (d_->warning[mjWARN_BADQPOS].number || d_->warning[mjWARN_BADQVEL].number ||
          d_->warning[mjWARN_BADQACC].number) {
        // MuJoCo resets the data on a bad number: the state is gone, not merely wrong.
        failure_ = fmt::format("diverged at {:.4f} s (MuJoCo reset a non-finite state)",
                               step_start_s_);
        break;
      }
      state_.z += dt_s * zdot_;  // the integrals: explicit Euler from the step's start
      read_state(q_, qd_);
      const double t = t0 + static_cast<double>(i + 1) * dt_s;
      // Output samples inside this step, linearly interpolated between its ends.
      while (next_sample < samples.count() && samples.time_s(next_sample) <= t + 1e-9) {
        const double w = std::clamp((samples.time_s(next_sample) - (t - dt_s)) / dt_s, 0.0, 1.0);
        sample_q_ = prev_q_ + w * (q_ - prev_q_);
        sample_qd_ = prev_qd_ + w * (qd_ - prev_qd_);
        if (!sample_q_.allFinite() || !sample_qd_.allFinite()) {
          failure_ = fmt::format("diverged at {:.4f} s (non-finite state)", t);
          break;
        }
        sample(next_sample++, sample_q_, sample_qd_);
      }
    }
    mjcb_control = nullptr;
    active_ = nullptr;
    walk_ = nullptr;
    outcome.mj_steps = i;
    outcome.completed = failure_.empty() && i == steps;
    outcome.status = failure_.empty() ? (outcome.completed ? "ok" : "stopped") : failure_;
    if (walk)
      if (const std::optional<WalkFigures> figures = walk->finish()) outcome.steps = figures->steps;
    return outcome;
  }

 private:
  static void control_callback(const mjModel* m, mjData* d) {
    if (active_) active_->control(m, d);
  }

  void load_initial_state() {
    mj_resetData(mj_.get(), d_.get());
    d_->time = scenario_.initial.time_s;
    for (int c = 0; c < nv_; ++c) {
      d_->qpos[mj_of_coordinate_[c]] = scenario_.initial.q[c];
      d_->qvel[mj_of_coordinate_[c]] = scenario_.initial.qd[c];
    }
  }

  void read_state(VecX& q, VecX& qd) const {
    for (int c = 0; c < nv_; ++c) {
      q[c] = d_->qpos[mj_of_coordinate_[c]];
      qd[c] = d_->qvel[mj_of_coordinate_[c]];
    }
  }

  double site_x(const mjData* d, int p) const { return d->site_xpos[3 * sites_[p]]; }

  bool foot_down(int foot) const { return system_.contact().foot_in_contact(state_, foot); }

  // A foot touching down latches its anchor where its friction point is (as GroundContact does);
  // lifting off releases it.
  void latch(const mjData* d, int foot) {
    const int fp = layout_.feet[foot].friction_point;
    state_.z[cs_.anchor(foot)] = fp >= 0 ? site_x(d, fp) : 0.0;
    state_.z[cs_.friction_integral(foot)] = 0.0;
  }
  void release(int foot) {
    state_.z[cs_.anchor(foot)] = 0.0;
    state_.z[cs_.friction_integral(foot)] = 0.0;
  }

  // The discrete part, at the start of a step: the signals due by now, then the points whose
  // height has changed sign since the last step (bipedsim locates both in time; MuJoCo cannot).
  void discrete_updates(const mjData* d) {
    bool changed = false;
    for (; next_signal_ < signals_.size() &&
           signals_[next_signal_].time_s <= step_start_s_ + kEventSnap_s;
         ++next_signal_) {
      const ContactSignalEvent& e = signals_[next_signal_];
      auto& signal = state_.mode[cs_.signal(e.foot)];
      if (static_cast<bool>(signal) == e.on) continue;
      signal = e.on ? 1 : 0;
      bool any = false;
      for (int p : layout_.feet[e.foot].points) {
        const bool down = e.on && height_m_[p] <= 0.0;
        state_.mode[cs_.in_contact(p)] = down ? 1 : 0;
        state_.z[cs_.ground_integral(p)] = 0.0;
        any = any || down;
      }
      if (any) latch(d, e.foot);
      else release(e.foot);
      changed = true;
    }
    for (std::size_t p = 0; p < layout_.points.size(); ++p) {
      const int foot = layout_.points[p].foot;
      if (!state_.mode[cs_.signal(foot)]) continue;
      auto& flag = state_.mode[cs_.in_contact(static_cast<int>(p))];
      const bool below = height_m_[p] <= 0.0;
      if (static_cast<bool>(flag) == below) continue;
      const bool foot_was_down = foot_down(foot);
      flag = below ? 1 : 0;
      state_.z[cs_.ground_integral(static_cast<int>(p))] = 0.0;
      const bool foot_is_down = foot_down(foot);
      if (!foot_was_down && foot_is_down) latch(d, foot);
      if (foot_was_down && !foot_is_down) release(foot);
      changed = true;
    }
    if (changed && walk_) {
      state_.time_s = step_start_s_;
      read_state(state_.q, state_.qd);
      walk_->on_contact_change(state_);
    }
  }

  // Called by mj_forward: once a step with Euler, at each of RK4's four stages. Only the first
  // call of a step (at its start state) changes contact flags and sets the integrals' rates; the
  // later RK4 stages see the flags and integrals of the step's start.
  void control(const mjModel* m, mjData* d) {
    const bool step_start = at_step_start_;
    at_step_start_ = false;
    for (std::size_t p = 0; p < sites_.size(); ++p) {
      height_m_[p] = d->site_xpos[3 * sites_[p] + 2];
      if (step_start && height_m_[p] < -kMaxPenetration_m && failure_.empty())
        failure_ = fmt::format("diverged at {:.4f} s (a contact point {:.3g} m below the ground)",
                               step_start_s_, -height_m_[p]);
    }
    if (step_start) discrete_updates(d);
    // The stage's time: RK4 moves d->time through its stages.
    const double t = step_start ? step_start_s_ : d->time;
    mju_zero(d->qfrc_applied, nv_);

    // Servos, as RobotSystem::servo_torques.
    system_.controller().reference(t, trajectory_samples_);
    for (std::size_t s = 0; s < servos_.size(); ++s) {
      const JointServo& servo = servos_[s];
      const int k = mj_of_coordinate_[servo.coordinate];
      const LimitedPid u =
          servo_command(servo, trajectory_samples_[s], d->qpos[k], d->qvel[k], state_.z[s]).pid;
      d->qfrc_applied[k] += u.output;
      if (step_start) zdot_[s] = u.integral_rate;
    }

    // The paper's ground at every point in contact (it may pull, in paper mode), as
    // GroundContact::forces does; the friction PID at each foot down, about its latched anchor.
    for (std::size_t p = 0; p < sites_.size(); ++p) {
      const int point = static_cast<int>(p);
      if (step_start) zdot_[cs_.ground_integral(point)] = 0.0;
      if (!state_.mode[cs_.in_contact(point)]) continue;
      const Vec2 velocity = site_velocity(m, d, sites_[p], jacobian_);
      const double fz =
          ground_force(contact_, height_m_[p], velocity.y(), state_.z[cs_.ground_integral(point)])
              .normal_N;
      apply_site_force(m, d, jacobian_, 0.0, fz);
      if (step_start) zdot_[cs_.ground_integral(point)] = -height_m_[p];
    }
    for (std::size_t f = 0; f < layout_.feet.size(); ++f) {
      const int foot = static_cast<int>(f);
      if (step_start) zdot_[cs_.friction_integral(foot)] = 0.0;
      const int fp = layout_.feet[f].friction_point;
      if (fp < 0 || !foot_down(foot)) continue;
      const Vec2 velocity = site_velocity(m, d, sites_[fp], jacobian_);
      const double slip = state_.z[cs_.anchor(foot)] - site_x(d, fp);
      const double fx =
          pid_output(contact_.friction, slip, -velocity.x(), state_.z[cs_.friction_integral(foot)]);
      apply_site_force(m, d, jacobian_, fx, 0.0);
      if (step_start) zdot_[cs_.friction_integral(foot)] = slip;
    }
  }

  static inline MujocoWalk* active_ = nullptr;  ///< the run mjcb_control serves (one at a time)

  const Scenario& scenario_;
  RobotSystem system_;  ///< the layouts, and evaluate() for the walk monitor
  const ContactLayout& layout_;
  const ContactStateLayout& cs_;
  const std::vector<JointServo>& servos_;
  const ContactSettings& contact_;
  testing::MjModelPtr mj_;
  testing::MjDataPtr d_;
  int nv_;
  std::vector<int> mj_of_coordinate_;  ///< our coordinate -> MuJoCo dof (= qpos index)
  std::vector<int> sites_;             ///< per contact point
  std::vector<ContactSignalEvent> signals_;
  std::vector<double> jacobian_;       ///< 3 x nv, the point being worked on
  std::vector<TrajectorySample> trajectory_samples_;  ///< per servo: its trajectory target
  std::vector<double> height_m_;       ///< per contact point, at the last call
  // Per run:
  SimState state_;  ///< q, qd only for the walk monitor; z and mode are the controller's state
  VecX zdot_;       ///< rates of state_.z at the current step's start
  VecX q_, qd_, prev_q_, prev_qd_, sample_q_, sample_qd_;
  double step_start_s_ = 0.0;
  bool at_step_start_ = false;
  std::size_t next_signal_ = 0;
  std::string failure_;
  WalkMonitor* walk_ = nullptr;
};

/// One MuJoCo row: an observed run (stability, steps, error), then the timed runs if stable.
Row run_mujoco(MujocoWalk& twin, const std::string& integrator_name, double dt_s, int repeats,
               const AngleSamples& reference, const WalkTarget& target, AngleSamples& samples) {
  const mjtIntegrator integrator = integrator_name == "rk4" ? mjINT_RK4 : mjINT_EULER;
  Row row;
  row.engine = "mujoco";
  row.integrator = integrator_name;
  row.dt_s = dt_s;
  row.ran = true;
  const MujocoWalk::Outcome observed = twin.run(dt_s, integrator, true, samples);
  row.completed = observed.completed;
  row.fell = observed.fell;
  row.steps = observed.steps;
  row.integrator_steps = observed.mj_steps;
  row.stable = observed.completed && !observed.fell && observed.steps >= target.steps;
  row.status = observed.status;
  if (row.status == "ok" && !row.stable)
    row.status = fmt::format("walked {} of {} steps", observed.steps, target.steps);
  row.errors = compare_angles(samples, reference, target.joints, target.pitch, target.stand_end_s);
  if (!row.stable) return row;  // an unstable run stops early: its time means nothing
  for (int r = 0; r < repeats; ++r)
    row.best.keep_best(time_call([&] { twin.run(dt_s, integrator, false, samples); }));
  return row;
}

}  // namespace

MujocoRows run_mujoco_rows(const CaseReference& reference,
                           const std::vector<std::string>& integrators,
                           const std::vector<double>& dts_s, int repeats,
                           bool stop_at_first_stable,
                           const std::function<void(const Row&, const AngleSamples&)>& save) {
  MujocoWalk twin(reference.scenario);
  MujocoRows out;
  out.initial_point_mismatch_m = twin.initial_point_mismatch_m();
  for (const std::string& integrator : integrators)
    for (double dt : dts_s) {
      AngleSamples samples = reference.make_samples();
      out.rows.push_back(run_mujoco(twin, integrator, dt, repeats, reference.samples,
                                    reference.target, samples));
      if (save) save(out.rows.back(), samples);
      if (stop_at_first_stable && out.rows.back().stable) break;
    }
  return out;
}

const Row* largest_mujoco_dt(const std::vector<Row>& rows, const std::string& integrator,
                             bool accurate) {
  for (const Row& r : rows)  // the dt list is largest first
    if (r.engine == "mujoco" && r.integrator == integrator && (accurate ? r.accurate() : r.stable))
      return &r;
  return nullptr;
}

}  // namespace bipedsim::walk_bench
