#include "analysis/tuning_rigs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "scenario/robot_system.hpp"
#include "scenario/runner.hpp"

namespace bipedsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void require_positive(double v, const std::string& field, const char* what) {
  if (!(std::isfinite(v) && v > 0.0))
    throw InputError(SourceLocation{field, 0, 0},
                     fmt::format("{} is {}; expected a positive finite number", what, v));
}

void require_fraction(double v, const std::string& field) {
  if (!(v > 0.0 && v < 1.0))
    throw InputError(SourceLocation{field, 0, 0}, "expected a fraction in (0, 1)");
}

void require_integration(const RigIntegration& s) {
  require_positive(s.dt_s, "sim.dt_s", "the time step");
  require_positive(s.duration_s, "sim.duration_s", "the duration");
  require_positive(s.output_rate_hz, "sim.output_rate_hz", "the output rate");
  if (s.integrator == IntegratorKind::cvode) {
    require_positive(s.cvode.rtol, "sim.cvode.rtol", "CVODE's relative tolerance");
    require_positive(s.cvode.atol, "sim.cvode.atol", "CVODE's absolute tolerance");
  }
}

SimOptions sim_options(const RigIntegration& s) {
  SimOptions o;
  o.integrator = s.integrator;
  o.dt_s = s.dt_s;
  o.duration_s = s.duration_s;
  // Every output sample lies on the step grid: at most one sample a step.
  o.output_rate_hz = std::min(s.output_rate_hz, 1.0 / s.dt_s);
  o.cvode = s.cvode;
  return o;
}

}  // namespace

void validate_gains(const PidGains& gains, const std::string& field, const std::string& what) {
  const double values[3] = {gains.kp, gains.kd, gains.ki};
  const char* names[3] = {"kp", "kd", "ki"};
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(values[i]) && values[i] >= 0.0))
      throw InputError(SourceLocation{field + "." + names[i], 0, 0},
                       fmt::format("{} gain {} is {}; expected a finite number >= 0", what,
                                   names[i], values[i]));
}

// ---------------------------------------------------------------------------------------------
// Servo rig

std::shared_ptr<const Model> servo_rig_model(const ServoRig& rig) {
  require_positive(rig.mass_kg, "mass_kg", "the pendulum's mass");
  require_positive(rig.length_m, "length_m", "the pendulum's length");
  return std::make_shared<const Model>(ModelBuilder("servo_rig")
                                           .body("bob", rig.mass_kg, {0.0, -rig.length_m}, 1e-9)
                                           .revolute("swing", "world", "bob")
                                           .build());
}

ServoRigResult run_servo_rig(const ServoRig& rig) {
  validate_gains(rig.gains, "gains", "servo");
  require_integration(rig.sim);
  if (!std::isfinite(rig.step_rad) || rig.step_rad == 0.0)
    throw InputError(SourceLocation{"step_rad", 0, 0},
                     fmt::format("the step is {} rad; expected a finite non-zero angle",
                                 rig.step_rad));
  if (rig.torque_limit_Nm) require_positive(*rig.torque_limit_Nm, "torque_limit_Nm", "the torque limit");
  try {
    validate(rig.stepinfo);
  } catch (const InputError& e) {  // located at the rig's field
    throw InputError(SourceLocation{"stepinfo." + e.where().file, 0, 0}, e.message());
  }

  RobotSetup setup;
  setup.model = servo_rig_model(rig);
  setup.ground = false;
  JointServo servo;
  servo.joint = "swing";
  servo.coordinate = 0;
  servo.trajectory_column = -1;     // a held desired angle: the step, its rate 0
  servo.hold_angle_rad = rig.step_rad;
  servo.gains = rig.gains;
  servo.torque_limit_Nm = rig.torque_limit_Nm;
  setup.servos.push_back(servo);
  RobotSystem system(setup);
  SimState state = system.initial_state(0.0, VecX::Zero(1), VecX::Zero(1));  // hanging at rest

  ServoRigResult r;
  r.response = ResponseTable({"time_s", "angle_rad", "desired_rad", "error_rad", "torque_Nm"});
  // Every output sample and the end (at most 1e7 rows reserved: a plot's worth and more).
  r.response.reserve(static_cast<std::size_t>(
      std::min(1e7, rig.sim.duration_s * rig.sim.output_rate_hz + 2.0)));
  RobotOutputs out = system.make_outputs();
  r.sim = simulate(system, state, sim_options(rig.sim), [&](const SimState& s) {
    system.evaluate(s.time_s, s, out);
    const double angle = s.q[0], desired = out.desired_rad[0], torque = out.torque_Nm[0];
    r.response.add_row({s.time_s, angle, desired, desired - angle, torque});
    r.peak_torque_Nm = std::max(r.peak_torque_Nm, std::abs(torque));
  });

  StepInfoOptions o = rig.stepinfo;
  o.step_time_s = 0.0;
  o.initial = 0.0;  // hanging at rest
  // The rig knows where the response must end: at the commanded angle (stepinfo's yfinal). A
  // loop that stops short of it (no integral action, a torque limit) does not settle.
  o.final_value = rig.step_rad;
  o.reference = rig.step_rad;
  const auto& t = r.response.values[0];
  if (t.size() >= 2) {
    r.info = step_info(t, r.response.values[1], o);
  } else {
    r.info.rise_time_s = r.info.settling_time_s = r.info.overshoot_pct = kNaN;
    r.info.peak = r.info.peak_time_s = r.info.steady_state_error = kNaN;
    r.info.settled = false;
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// Ground and friction rigs: a block free in the plane with one contact point at its centre of
// mass (contact forces make no moment), marked as its foot's friction point.

std::shared_ptr<const Model> block_rig_model(double mass_kg) {
  require_positive(mass_kg, "mass_kg", "the body's mass");
  return std::make_shared<const Model>(ModelBuilder("block_rig")
                                           .body("block", mass_kg, {0.0, 0.0}, mass_kg * 0.02 / 6.0)
                                           .planar("base", "world", "block", {"x", "z", "pitch"})
                                           .point("sole", "block", {0.0, 0.0}, true)
                                           .build());
}

GroundRigResult run_ground_rig(const GroundRig& rig) {
  validate_gains(rig.gains, "gains", "ground");
  require_integration(rig.sim);
  require_positive(rig.drop_m, "drop_m", "the drop height");
  require_fraction(rig.settling_threshold, "settling_threshold");

  RobotSetup setup;
  setup.model = block_rig_model(rig.mass_kg);
  setup.contact.ground = rig.gains;
  setup.contact.mode = rig.mode;
  RobotSystem system(setup);
  VecX q = VecX::Zero(3);
  q[1] = rig.drop_m;
  SimState state = system.initial_state(0.0, q, VecX::Zero(3));
  const ContactStateLayout& cs = system.contact_state();

  GroundRigResult r;
  r.touchdown_time_s = kNaN;
  r.response = ResponseTable({"time_s", "height_m", "normal_force_N", "in_contact"});
  RobotOutputs out = system.make_outputs();
  bool airborne = false, counted = false;  // lifted off after a touchdown; counted as a bounce
  auto rise = [&](double height) {
    if (!airborne) return;
    r.max_rise_after_touchdown_m = std::max(r.max_rise_after_touchdown_m, height);
    if (!counted && height > kBounceHeight_m) {
      ++r.bounces;
      counted = true;
    }
  };
  auto settle = [&] {
    if (airborne && !counted) ++r.chatter;
    airborne = counted = false;
  };
  // The contact point sits at the body's origin: its height is z.
  r.sim = simulate(
      system, state, sim_options(rig.sim),
      [&](const SimState& s) {
        system.evaluate(s.time_s, s, out);
        const double height = s.q[1];
        r.response.add_row({s.time_s, height, out.contact.normal_N[0],
                             static_cast<double>(s.mode[cs.in_contact(0)])});
        r.max_sink_m = std::max(r.max_sink_m, -height);
        r.peak_force_N = std::max(r.peak_force_N, out.contact.normal_N[0]);
        rise(height);
      },
      [&](const GuardEvent& e, const SimState& s) {
        if (e.direction < 0) {
          ++r.touchdowns;
          if (!std::isfinite(r.touchdown_time_s)) r.touchdown_time_s = e.time_s;
          settle();
        } else if (e.direction > 0) {
          ++r.liftoffs;
          airborne = true;
          counted = false;
          rise(s.q[1]);
        }
      });
  settle();
  const auto& t = r.response.values[0];
  const auto& z = r.response.values[1];
  r.final_height_m = z.empty() ? kNaN : z.back();
  if (t.size() >= 2) {
    StepInfoOptions o;
    o.settling_threshold = rig.settling_threshold;
    o.step_time_s = 0.0;
    o.initial = rig.drop_m;
    r.settling_time_s = step_info(t, z, o).settling_time_s;
  } else {
    r.settling_time_s = kNaN;
  }
  if (!r.sim.completed) r.settling_time_s = kNaN;
  return r;
}

FrictionRigResult run_friction_rig(const FrictionRig& rig) {
  validate_gains(rig.gains, "gains", "friction");
  validate_gains(rig.ground, "ground", "ground");
  require_integration(rig.sim);
  if (!(std::isfinite(rig.force_N) && rig.force_N != 0.0))
    throw InputError(SourceLocation{"force_N", 0, 0},
                     fmt::format("the push is {} N; expected a finite non-zero force", rig.force_N));
  if (!(std::isfinite(rig.push_start_s) && rig.push_start_s >= 0.0 &&
        rig.push_start_s < rig.sim.duration_s))
    throw InputError(SourceLocation{"push_start_s", 0, 0},
                     fmt::format("the push starts at {} s; expected 0 <= start < duration ({} s)",
                                 rig.push_start_s, rig.sim.duration_s));
  if (rig.coulomb_mu) require_positive(*rig.coulomb_mu, "coulomb_mu", "the friction coefficient");
  require_fraction(rig.settling_threshold, "settling_threshold");

  RobotSetup setup;
  setup.model = block_rig_model(rig.mass_kg);
  setup.contact.ground = rig.ground;
  setup.contact.friction = rig.gains;
  setup.contact.coulomb_mu = rig.coulomb_mu;
  const Model::LinkPoint at = setup.model->body_point(setup.model->body_index("block"), Vec2::Zero());
  setup.pushes.push_back({at.link, at.position_m, Vec2(rig.force_N, 0.0), rig.push_start_s, kInf});
  RobotSystem system(setup);
  SimState state = system.initial_state(0.0, VecX::Zero(3), VecX::Zero(3));  // standing, z = 0

  FrictionRigResult r;
  r.response = ResponseTable({"time_s", "slide_m", "anchor_offset_m", "friction_force_N", "push_N"});
  RobotOutputs out = system.make_outputs();
  // The slide: how far the body has moved along x since the push began (its contact point sits at
  // the body's origin, so that is x - x(push)). Without a Coulomb limit it equals the friction
  // PID's error x - anchor (anchor latched at touchdown, where the body stands); with one the
  // anchor is re-latched while it slips, so the PID's error (anchor_offset_m) no longer is.
  double x_push = state.q[0];
  bool pushed = false;
  r.sim = simulate(system, state, sim_options(rig.sim), [&](const SimState& s) {
    system.evaluate(s.time_s, s, out);
    if (!pushed && s.time_s >= rig.push_start_s) {
      pushed = true;
      x_push = s.q[0];
    }
    const double slide = pushed ? s.q[0] - x_push : 0.0, friction = out.contact.friction_N[0];
    r.response.add_row({s.time_s, slide, out.contact.slide_m[0], friction,
                         pushed ? rig.force_N : 0.0});
    r.max_slide_m = std::max(r.max_slide_m, std::abs(slide));
    r.peak_friction_N = std::max(r.peak_friction_N, std::abs(friction));
  });
  const auto& t = r.response.values[0];
  const auto& slide = r.response.values[1];
  r.final_slide_m = slide.empty() ? kNaN : slide.back();
  // Settling: from the push, |slide - final| stays within the threshold of the largest slide.
  r.settling_time_s = kNaN;
  if (r.sim.completed && !t.empty()) {
    const double band = rig.settling_threshold * r.max_slide_m;
    std::size_t k = t.size();
    for (std::size_t i = t.size(); i-- > 0;) {
      if (t[i] < rig.push_start_s) break;
      if (std::abs(slide[i] - r.final_slide_m) > band) {
        k = i;
        break;
      }
    }
    if (k == t.size()) {
      r.settling_time_s = 0.0;
    } else if (k + 1 < t.size()) {
      const double edge = slide[k] > r.final_slide_m ? r.final_slide_m + band : r.final_slide_m - band;
      const double s = slide[k + 1] == slide[k]
                           ? 1.0
                           : std::clamp((edge - slide[k]) / (slide[k + 1] - slide[k]), 0.0, 1.0);
      r.settling_time_s = t[k] + s * (t[k + 1] - t[k]) - rig.push_start_s;
    }
  }
  return r;
}

}  // namespace bipedsim
