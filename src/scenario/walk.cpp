#include "scenario/walk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "control/zmp_preview.hpp"

namespace bipedsim {

BipedLayout find_biped(const Model& model, const ContactLayout& layout) {
  BipedLayout biped;
  const auto& spec = model.spec();
  int planar = -1;
  for (std::size_t j = 0; j < spec.joints.size(); ++j)
    if (spec.joints[j].type == JointType::planar) {
      if (planar >= 0) throw InputError("not a biped: the model has more than one planar joint");
      planar = static_cast<int>(j);
    }
  if (planar < 0 || spec.joints[planar].parent != "world")
    throw InputError("not a biped: the model has no planar floating base on the world");
  biped.base_body = spec.joints[planar].child;
  const auto& links = model.links();
  biped.base_link = model.body_frames()[model.body_index(biped.base_body)].link;
  // Model::compile makes the planar joint slide x, slide z, then the pitch hinge carrying the body.
  biped.base_pitch = biped.base_link;
  biped.base_z = links[biped.base_pitch].parent;
  biped.base_x = biped.base_z >= 0 ? links[biped.base_z].parent : -1;
  if (links[biped.base_pitch].kind != DofKind::hinge || biped.base_z < 0 || biped.base_x < 0 ||
      links[biped.base_z].kind != DofKind::slide_z || links[biped.base_x].kind != DofKind::slide_x)
    throw InputError("not a biped: the planar base is not slide x, slide z, pitch");

  if (layout.feet.size() != 2)
    throw InputError(fmt::format(
        "not a biped: it needs exactly two bodies with contact points (feet), the model has {}",
        layout.feet.size()));
  for (std::size_t f = 0; f < layout.feet.size(); ++f) {
    const std::string& foot = spec.bodies[layout.feet[f].body].name;
    std::vector<int> revolute;  // joint indices, from the foot up
    std::string body = foot;
    while (model.body_frames()[model.body_index(body)].link != biped.base_link) {
      int found = -1;
      for (std::size_t j = 0; j < spec.joints.size(); ++j)
        if (spec.joints[j].child == body) found = static_cast<int>(j);
      if (found < 0 || spec.joints[found].type == JointType::planar)
        throw InputError(fmt::format("not a biped: foot '{}' does not hang from the base '{}'",
                                     foot, biped.base_body));
      if (spec.joints[found].type == JointType::revolute) revolute.push_back(found);
      body = spec.joints[found].parent;
    }
    if (revolute.size() != 3)
      throw InputError(fmt::format("not a biped: the leg of foot '{}' has {} revolute joints; a "
                                   "hip, a knee and an ankle expected",
                                   foot, revolute.size()));
    for (int j : revolute)
      if (!spec.joints[j].actuated)
        throw InputError(fmt::format("not a biped: joint '{}' of a leg is not actuated",
                                     spec.joints[j].name));
    BipedLeg leg;
    leg.foot = static_cast<int>(f);
    leg.ankle = spec.joints[revolute[0]].name;
    leg.knee = spec.joints[revolute[1]].name;
    leg.hip = spec.joints[revolute[2]].name;
    leg.ankle_q = model.joint_coordinate(leg.ankle);
    leg.knee_q = model.joint_coordinate(leg.knee);
    leg.hip_q = model.joint_coordinate(leg.hip);
    biped.legs.push_back(leg);
  }
  return biped;
}

std::optional<WalkSchedule> walk_schedule(const RobotSetup& setup) {
  if (!setup.ground) return std::nullopt;
  const auto& events = setup.signals;  // sorted by time
  const auto first = std::find_if(events.begin(), events.end(), [](auto& e) { return !e.on; });
  WalkSchedule s;
  if (first == events.end()) {
    if (!setup.controller || setup.controller->control_period_s() <= 0.0) return std::nullopt;
    s.watch_signals = true;  // B = 0: the run's start, or its first tick
    return s;
  }
  s.first_swing_foot = first->foot;
  s.first_liftoff_s = first->time_s;
  const auto next = std::find_if(first, events.end(),
                                 [&](auto& e) { return !e.on && e.foot != first->foot; });
  s.first_step_end_s =
      next == events.end() ? std::numeric_limits<double>::infinity() : next->time_s;
  // B: the last knot before the trajectory first differs from its first row.
  s.first_motion_s = 0.0;
  if (setup.trajectory) {
    const Trajectory& tr = *setup.trajectory;
    std::size_t moving = tr.rows();
    for (int c = 0; c < tr.columns(); ++c) {
      const auto& a = tr.angles_rad(c);
      for (std::size_t k = 1; k < a.size() && k < moving; ++k)
        if (a[k] != a[0]) moving = k;
    }
    if (moving < tr.rows()) s.first_motion_s = tr.time_s()[moving - 1];
  }
  s.first_motion_s = std::min(s.first_motion_s, s.first_liftoff_s);
  return s;
}

double interval_margin_m(double x, double lower, double upper) {
  return std::min(x - lower, upper - x);
}

double WalkMonitor::Window::push(double t, double value, double span_s) {
  samples.emplace_back(t, value);
  sum += value;
  while (head < samples.size() && samples[head].first <= t - span_s) sum -= samples[head++].second;
  if (head > 1024 && 2 * head > samples.size()) {  // drop what left the window: bounded memory
    samples.erase(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(head));
    head = 0;
  }
  return sum / static_cast<double>(samples.size() - head);
}

WalkMonitor::WalkMonitor(const RobotSystem& system, const WalkSchedule& schedule, double filter_s)
    : system_(system),
      biped_(find_biped(*system.setup().model, system.contact_layout())),
      schedule_(schedule),
      filter_s_(filter_s),
      in_contact_(system.contact_layout().feet.size(), false),
      last_touchdown_x_(system.contact_layout().feet.size(),
                        std::numeric_limits<double>::quiet_NaN()),
      last_sample_t_(-std::numeric_limits<double>::infinity()),
      legs_(biped_.legs.size()) {
  const auto& servos = system.setup().servos;
  for (std::size_t i = 0; i < servos.size(); ++i) {
    figures_.joints.push_back(servos[i].joint);
    for (std::size_t l = 0; l < biped_.legs.size(); ++l) {
      if (servos[i].coordinate == biped_.legs[l].ankle_q) legs_[l].ankle_servo = static_cast<int>(i);
      if (servos[i].coordinate == biped_.legs[l].hip_q) legs_[l].hip_servo = static_cast<int>(i);
    }
  }
  figures_.tracking_rms_rad.assign(servos.size(), 0.0);
  figures_.tracking_max_rad.assign(servos.size(), 0.0);
  figures_.joint_work_J.assign(servos.size(), 0.0);
  figures_.mass_kg = system.setup().model->total_mass_kg();
  sum_sq_.assign(servos.size(), 0.0);
  last_power_W_.assign(servos.size(), 0.0);
}

void WalkMonitor::watch_signals(const SimState& state) {
  if (!schedule_.watch_signals) return;
  const ContactStateLayout& cs = system_.contact_state();
  for (int f = 0; f < cs.feet; ++f) {
    if (state.mode[cs.signal(f)]) continue;
    if (schedule_.first_swing_foot < 0) {
      schedule_.first_swing_foot = f;
      schedule_.first_liftoff_s = state.time_s;
    } else if (f != schedule_.first_swing_foot &&
               schedule_.first_step_end_s == std::numeric_limits<double>::infinity()) {
      schedule_.first_step_end_s = state.time_s;
    }
  }
}

void WalkMonitor::on_contact_change(const SimState& state) {
  watch_signals(state);
  const ContactLayout& layout = system_.contact_layout();
  const ContactStateLayout& cs = system_.contact_state();
  for (std::size_t f = 0; f < layout.feet.size(); ++f) {
    const int foot = static_cast<int>(f);
    const bool now = system_.contact().foot_in_contact(state, foot);
    if (now && !in_contact_[f]) {
      const double x = state.z[cs.anchor(foot)];  // the friction point, latched at touchdown
      if (state.time_s >= schedule_.first_liftoff_s) {
        ++figures_.touchdowns;
        const std::size_t other = 1 - f;
        const bool alternate = foot != last_step_foot_;
        const bool forward =
            (std::isnan(last_touchdown_x_[f]) || x > last_touchdown_x_[f] + 0.01) &&
            (std::isnan(last_touchdown_x_[other]) || x > last_touchdown_x_[other]);
        if (alternate && forward) {
          ++figures_.steps;
          last_step_foot_ = foot;
          figures_.step_times_s.push_back(state.time_s);
          figures_.step_x_m.push_back(x);
        }
      }
      last_touchdown_x_[f] = x;
    }
    in_contact_[f] = now;
  }
}

void WalkMonitor::on_sample(const SimState& state, const RobotOutputs& out) {
  on_contact_change(state);
  const double t = state.time_s;
  if (t <= last_sample_t_) return;  // seen already
  const double previous_t = last_sample_t_;
  last_sample_t_ = t;
  const ContactLayout& layout = system_.contact_layout();
  for (std::size_t f = 0; f < layout.feet.size(); ++f)
    if (in_contact_[f])
      figures_.max_planted_slide_m =
          std::max(figures_.max_planted_slide_m, std::abs(out.contact.slide_m[f]));
  if (t >= schedule_.first_liftoff_s) {
    if (started_ && std::none_of(in_contact_.begin(), in_contact_.end(), [](bool c) { return c; }))
      figures_.airborne_s += t - previous_t;
    if (!started_) {
      start_x_ = state.q[biped_.base_x];
      start_t_ = t;
    }
    started_ = true;
    end_x_ = state.q[biped_.base_x];
    end_t_ = t;
    ++walk_samples_;
    const auto& servos = system_.setup().servos;
    for (std::size_t i = 0; i < servos.size(); ++i) {
      const double e = out.desired_rad[i] - state.q[servos[i].coordinate];
      sum_sq_[i] += e * e;
      figures_.tracking_max_rad[i] = std::max(figures_.tracking_max_rad[i], std::abs(e));
    }
    sample_margins(state, out, walk_samples_ > 1 ? t - previous_t : 0.0);
  }
  if (t >= schedule_.first_motion_s) sample_first_step(t, out);
}

// The ankles' 5 ms averages from B to the end; both legs' first-step figures from B to the
// first step's end.
void WalkMonitor::sample_first_step(double t, const RobotOutputs& out) {
  const bool first_step = t <= schedule_.first_step_end_s;
  for (LegWatch& leg : legs_) {
    if (leg.ankle_servo >= 0) {
      const double tau = out.torque_Nm[leg.ankle_servo];
      const double filtered = leg.ankle_window.push(t, tau, filter_s_);
      figures_.ankle_peak_filtered_Nm =
          std::max(figures_.ankle_peak_filtered_Nm, std::abs(filtered));
      if (first_step) {
        leg.ankle_peak_Nm = std::max(leg.ankle_peak_Nm, std::abs(tau));
        leg.ankle_peak_filtered_Nm = std::max(leg.ankle_peak_filtered_Nm, std::abs(filtered));
      }
    }
    if (leg.hip_servo < 0 || !first_step) continue;
    const double tau = out.torque_Nm[leg.hip_servo];
    const double filtered = leg.hip_window.push(t, tau, filter_s_);
    if (!leg.hip_seen) {
      leg.hip_min_Nm = leg.hip_max_Nm = tau;
      leg.hip_min_filtered_Nm = leg.hip_max_filtered_Nm = filtered;
      leg.hip_seen = true;
    }
    leg.hip_min_Nm = std::min(leg.hip_min_Nm, tau);
    leg.hip_max_Nm = std::max(leg.hip_max_Nm, tau);
    leg.hip_min_filtered_Nm = std::min(leg.hip_min_filtered_Nm, filtered);
    leg.hip_max_filtered_Nm = std::max(leg.hip_max_filtered_Nm, filtered);
  }
}

void WalkMonitor::on_step(const SimState& state, std::span<const double> torque_Nm) {
  watch_signals(state);
  const double t = state.time_s;
  if (t < schedule_.first_liftoff_s || (work_started_ && t <= last_step_t_)) return;
  const auto& servos = system_.setup().servos;
  for (std::size_t i = 0; i < servos.size(); ++i) {
    const double power_W = std::abs(torque_Nm[i] * state.qd[servos[i].coordinate]);
    if (work_started_)
      figures_.joint_work_J[i] += 0.5 * (last_power_W_[i] + power_W) * (t - last_step_t_);
    last_power_W_[i] = power_W;
  }
  last_step_t_ = t;
  work_started_ = true;
}

// The CoP's and the capture point's margins in the support interval of the points in contact.
void WalkMonitor::sample_margins(const SimState& state, const RobotOutputs& out,
                                 double interval_s) {
  const ContactLayout& layout = system_.contact_layout();
  const ContactStateLayout& cs = system_.contact_state();
  double lower = std::numeric_limits<double>::infinity(), upper = -lower;
  for (std::size_t p = 0; p < layout.points.size(); ++p) {
    if (!state.mode[cs.in_contact(static_cast<int>(p))]) continue;
    lower = std::min(lower, out.point_x_m[p]);
    upper = std::max(upper, out.point_x_m[p]);
  }
  if (lower > upper) return;  // no foot down
  auto keep_least = [](double& minimum, double value) {
    if (!(minimum <= value)) minimum = value;  // NaN: the first
  };
  if (std::isfinite(out.cop_x_m)) {
    const double margin = interval_margin_m(out.cop_x_m, lower, upper);
    keep_least(figures_.cop_margin_min_m, margin);
    if (margin < kCopEdge_m) figures_.cop_at_edge_s += interval_s;
  }
  const double gravity_mps2 = system_.setup().model->gravity_mps2();
  const double xi = capture_point_m({out.com_m.x(), out.com_rate_mps.x()},
                                    lipm_time_constant_s(out.com_m.y(), gravity_mps2));
  keep_least(figures_.capture_point_margin_min_m, interval_margin_m(xi, lower, upper));
}

std::optional<WalkFigures> WalkMonitor::finish() const {
  if (schedule_.first_swing_foot < 0) return std::nullopt;  // no signal went off
  WalkFigures f = figures_;
  for (std::size_t i = 0; i < sum_sq_.size(); ++i)
    f.tracking_rms_rad[i] =
        walk_samples_ > 0 ? std::sqrt(sum_sq_[i] / static_cast<double>(walk_samples_)) : 0.0;
  if (started_) f.distance_m = end_x_ - start_x_;
  if (started_ && end_t_ > start_t_) f.mean_speed_mps = f.distance_m / (end_t_ - start_t_);
  f.work_J = 0.0;
  for (double w : f.joint_work_J) f.work_J += w;
  const double gravity = system_.setup().model->gravity_mps2();
  if (f.steps > 0 && f.distance_m > 0.0)
    f.cost_of_transport = f.work_J / (f.mass_kg * gravity * f.distance_m);
  const LegWatch& stance = legs_.at(1 - schedule_.first_swing_foot);
  const LegWatch& swing = legs_.at(schedule_.first_swing_foot);
  f.first_ankle = biped_.legs[1 - schedule_.first_swing_foot].ankle;
  f.first_hip = biped_.legs[schedule_.first_swing_foot].hip;
  f.first_ankle_peak_Nm = stance.ankle_peak_Nm;
  f.first_ankle_peak_filtered_Nm = stance.ankle_peak_filtered_Nm;
  f.first_hip_min_Nm = swing.hip_min_Nm;
  f.first_hip_max_Nm = swing.hip_max_Nm;
  f.first_hip_min_filtered_Nm = swing.hip_min_filtered_Nm;
  f.first_hip_max_filtered_Nm = swing.hip_max_filtered_Nm;
  return f;
}

}  // namespace bipedsim
