#include "analysis/gait_checks.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "contact/ground_contact.hpp"
#include "core/input_error.hpp"
#include "dynamics/dynamics.hpp"

namespace bipedsim {

std::string keyframe_name(const std::vector<GaitStep>& steps,
                          const std::vector<std::string>& foot_names, double stand_end_s,
                          double time_s) {
  constexpr double eps = 1e-9;
  const std::string at = fmt::format("t = {:.4f} s", time_s);
  if (time_s < eps) return "A, the drop, " + at;
  if (time_s <= stand_end_s + eps) return "B, the stand, " + at;
  if (steps.empty() || time_s < steps.front().liftoff_s - eps)
    return "B, the crouch and lean before the first step, " + at;
  for (size_t i = 0; i < steps.size(); ++i) {
    const bool last = i + 1 == steps.size();
    if (!last && time_s >= steps[i + 1].liftoff_s - eps) continue;
    const GaitStep& s = steps[i];
    const char* letters = i % 2 == 0 ? "CDE" : "FGH";  // the paper's left step, then mirrored
    const std::string step = fmt::format("step {} ({})", i + 1, foot_names.at(s.swing_foot));
    if (std::abs(time_s - s.liftoff_s) < eps)
      return fmt::format("{}, the liftoff of {}, {}", letters[0], step, at);
    if (time_s < s.touchdown_s - eps)
      return fmt::format("{}, the swing of {}, {}", letters[0], step, at);
    if (std::abs(time_s - s.touchdown_s) < eps)
      return fmt::format("{}, the touchdown of {}, {}", letters[1], step, at);
    if (last) return fmt::format("the stop after {}, {}", step, at);
    return fmt::format("{}, the double support after {}, {}", letters[2], step, at);
  }
  return at;
}

// ---------------------------------------------------------------------------------------------
// Reach.

namespace {

std::string located(const char* field, double value) { return fmt::format("{} {}", field, value); }

}  // namespace

void refuse_reach(const Model& model, const GaitParameters& p, const ReachShortfall& s) {
  const std::string what = fmt::format(
      "at {}, the ankle of {} would be {:.3f} m {} its hip joint ({}) along x, beyond the leg's "
      "reach of {:.3f} m (hip to ankle with the knee at min_knee_rad): no hip height reaches it",
      s.keyframe, s.foot, std::abs(s.distance_m), s.distance_m > 0 ? "ahead of" : "behind",
      s.hip, s.reach_m);
  auto reaches = [&](double step_length_m) {
    GaitParameters q = p;
    q.step_length_m = step_length_m;
    return !reach_shortfall(model, q);
  };
  constexpr double shortest_m = 1e-3;
  if (reaches(shortest_m)) {
    // The distances grow with the step: bisect for the longest that reaches.
    double lo = shortest_m, hi = p.step_length_m;
    while (hi - lo > 1e-5) {
      const double mid = 0.5 * (lo + hi);
      (reaches(mid) ? lo : hi) = mid;
    }
    throw InputError(SourceLocation{located("step_length_m", p.step_length_m)},
                     what + fmt::format("\n  step_length_m {} reaches",
                                        std::floor(lo * 1e3) / 1e3));
  }
  // No step reaches: the hip is held too far from the stance ankle.
  const GaitParameterField* worst = nullptr;
  for (const char* name : {"first_hip_start_m", "hip_start_m", "hip_end_m"}) {
    const GaitParameterField* f = find_gait_parameter(name);
    if (!worst || std::abs(gait_parameter(p, *f)) > std::abs(gait_parameter(p, *worst))) worst = f;
  }
  throw InputError(SourceLocation{located(worst->name, gait_parameter(p, *worst))},
                   what + fmt::format("\n  no step length reaches with the hip {} m from the "
                                      "stance ankle ({})",
                                      gait_parameter(p, *worst), worst->name));
}

// ---------------------------------------------------------------------------------------------
// Joint limits and the ground.

namespace {

// A planned angle outside its joint's limits_rad.
struct LimitViolation {
  size_t keyframe = 0;
  size_t column = 0;
  const Joint* joint = nullptr;
};

// The trajectory columns' joints (nullptr: a joint without limits_rad).
std::vector<const Joint*> limited_joints(const Model& model, const Gait& gait) {
  std::vector<const Joint*> joints;
  for (const std::string& name : gait.joints) {
    const Joint* limited = nullptr;
    for (const Joint& j : model.spec().joints)
      if (j.name == name && j.limits) limited = &j;
    joints.push_back(limited);
  }
  return joints;
}

// How far an angle is outside the joint's range (> 0 outside), past its upper or lower limit.
double limit_excess(const Joint& joint, double angle_rad, bool above) {
  return above ? angle_rad - joint.limits->upper_rad : joint.limits->lower_rad - angle_rad;
}

// The angle farthest outside its limits (the earliest within 1e-6 rad), of every joint at every
// keyframe, or none. The
// trajectory is linear between keyframes, so no sample of it lies outside where its keyframes
// do not.
std::optional<LimitViolation> worst_limit_violation(const Model& model, const Gait& gait) {
  const std::vector<const Joint*> joints = limited_joints(model, gait);
  std::optional<LimitViolation> worst;
  double worst_excess = 0.0;
  for (size_t k = 0; k < gait.rows.size(); ++k)
    for (size_t c = 0; c < joints.size(); ++c) {
      if (!joints[c]) continue;
      const double a = gait.rows[k][c];
      const double excess = std::max(limit_excess(*joints[c], a, true),
                                     limit_excess(*joints[c], a, false));
      if (excess > worst_excess + (worst ? 1e-6 : 0.0)) {  // the earliest of equals
        worst_excess = excess;
        worst = LimitViolation{k, c, joints[c]};
      }
    }
  return worst;
}

// A foot planned below the ground: at keyframe `keyframe`, `sample` of kGroundSamples + 1 steps
// toward the next one.
struct GroundViolation {
  size_t keyframe = 0;
  int sample = 0;
  double time_s = 0.0;
  int foot = -1;
  double depth_m = 0.0;  ///< of its lowest contact point below z = 0
};

// The depth a planned foot may reach: the planted soles' (they are commanded into the ground on
// purpose) and the tolerance.
double deepest_allowed_m(const GaitParameters& p) {
  return std::max(p.stance_compression_m, 0.0) + kGroundTolerance_m;
}

// The depth below the ground of each foot's lowest contact point at q.
std::vector<double> foot_depths_m(const Model& model, const ContactLayout& layout, const VecX& q,
                                  DynamicsData& data) {
  forward_kinematics(model, q, VecX(), data);
  std::vector<double> depth;
  for (const auto& foot : layout.feet) {
    double lowest = 1e300;
    for (int p : foot.points) {
      const auto& at = layout.points[p].at;
      lowest = std::min(lowest, point_position(data, at.link, at.position_m).y());
    }
    depth.push_back(-lowest);
  }
  return depth;
}

// The planned q between keyframes k and k + 1, `sample` of kGroundSamples + 1 steps along.
VecX sample_q(const Gait& gait, size_t k, int sample, double& time_s) {
  const double s = static_cast<double>(sample) / (kGroundSamples + 1);
  if (sample == 0 || k + 1 >= gait.planned_q.size()) {
    time_s = gait.time_s[k];
    return gait.planned_q[k];
  }
  time_s = gait.time_s[k] + s * (gait.time_s[k + 1] - gait.time_s[k]);
  return (1.0 - s) * gait.planned_q[k] + s * gait.planned_q[k + 1];
}

// Whether foot f swings at time_s: after its liftoff, before its planned touchdown.
bool swinging(const Gait& gait, int f, double time_s) {
  for (const GaitStep& s : gait.steps)
    if (s.swing_foot == f && time_s > s.liftoff_s + 1e-9 && time_s < s.touchdown_s - 1e-9)
      return true;
  return false;
}

// The swing foot deepest below what deepest_allowed_m allows (the earliest within 1 µm), of
// every sample, or none. Planted
// feet are left out: they are commanded into the ground on purpose, and between keyframes the
// linear interpolation of their joints takes them up to about 1 mm deeper in a long step's
// double support (0.7 mm in the paper's walk), a property of the piecewise-linear trajectory.
std::optional<GroundViolation> worst_ground_violation(const Model& model, const Gait& gait) {
  const ContactLayout layout = make_contact_layout(model);
  DynamicsData data(model);
  const double allowed_m = deepest_allowed_m(gait.parameters);
  std::optional<GroundViolation> worst;
  for (size_t k = 0; k < gait.planned_q.size(); ++k)
    for (int sample = 0; sample <= (k + 1 < gait.planned_q.size() ? kGroundSamples : 0);
         ++sample) {
      double time_s = 0.0;
      const std::vector<double> depth =
          foot_depths_m(model, layout, sample_q(gait, k, sample, time_s), data);
      for (int f = 0; f < static_cast<int>(depth.size()); ++f)
        if (swinging(gait, f, time_s) && depth[f] > (worst ? worst->depth_m + 1e-6 : allowed_m))
          worst = GroundViolation{k, sample, time_s, f, depth[f]};
    }
  return worst;
}

// A parameter that moves a violation, and which way eases it.
struct Driver {
  const GaitParameterField* field = nullptr;
  double effect = 0.0;  ///< |change of the excess| for a typical change of the parameter
  double share = 0.0;   ///< the excess its departure from the default makes (slope x departure)
  bool smaller_eases = false;
};

// The gait's geometric parameters and a typical change of each.
// The gait's geometric parameters, a typical change of each, and the least value make_gait
// takes (-inf: any).
struct Candidate {
  const char* name;
  double change;
  double least = -HUGE_VAL;
};
constexpr Candidate kCandidates[] = {
    {"step_length_m", 0.01, 1e-3},   {"clearance_m", 0.005, 1e-3}, {"hip_lowering_m", 0.005, 0.0},
    {"torso_lean_rad", 0.01},        {"hip_start_m", 0.005},       {"hip_end_m", 0.005},
    {"first_hip_start_m", 0.005},    {"landing_height_m", 0.002},  {"stance_compression_m", 0.002},
    {"toe_roll_rad", 0.01, 0.0},     {"min_knee_rad", 0.01, 1e-3},
};

const Candidate& candidate(const GaitParameterField& field) {
  for (const Candidate& c : kCandidates)
    if (field.name == std::string_view(c.name)) return c;
  throw std::logic_error(std::string("no candidate ") + field.name);
}

// The plan of p with one parameter changed, or none when it is not a valid plan.
std::optional<Gait> replanned(const Model& model, GaitParameters p,
                              const GaitParameterField& field, double value) {
  set_gait_parameter(p, field, value);
  try {
    return plan_gait(model, p);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

// The parameters that move `excess` (of a plan, at the violation; > 0 outside), the strongest
// first, and those within a third of it. Strongest: the largest share of the excess made by a
// departure from the defaults (to first order); when no departure adds to it (a model the
// defaults do not fit), the largest effect of a typical change. The timing parameters are left
// alone, so a replanned gait has the same keyframe times. `except`: a parameter not to suggest.
std::vector<Driver> drivers_of(const Model& model, const GaitParameters& p,
                               const std::function<double(const Gait&)>& excess, double now,
                               std::string_view except = {}) {
  std::vector<Driver> found;
  for (const Candidate& c : kCandidates) {
    if (c.name == except) continue;
    const GaitParameterField* field = find_gait_parameter(c.name);
    const double value = gait_parameter(p, *field);
    for (const double delta : {-c.change, c.change}) {
      const std::optional<Gait> g = replanned(model, p, *field, value + delta);
      if (!g) continue;
      const double slope = (excess(*g) - now) / delta;
      const double share = slope * (value - gait_parameter(GaitParameters{}, *field));
      if (std::abs(slope) * c.change > 1e-9)
        found.push_back(Driver{field, std::abs(slope) * c.change, share, slope > 0});
      break;
    }
  }
  const bool by_share = std::any_of(found.begin(), found.end(),
                                    [](const Driver& d) { return d.share > 1e-9; });
  auto weight = [by_share](const Driver& d) { return by_share ? d.share : d.effect; };
  std::sort(found.begin(), found.end(),
            [&](const Driver& a, const Driver& b) { return weight(a) > weight(b); });
  const double strongest = found.empty() ? 0.0 : weight(found.front());
  std::erase_if(found, [&](const Driver& d) { return weight(d) < strongest / 3.0; });
  return found;
}

// The value of the driver's parameter nearest to p's, the way that eases, at which the whole
// plan is feasible, rounded to 3 decimals that way; none when there is none within 1 (m or rad)
// or above the least value it takes.
std::optional<double> fitting_value(const Model& model, const GaitParameters& p,
                                    const Driver& d) {
  const Candidate& c = candidate(*d.field);
  auto fits = [&](double v) {
    const std::optional<Gait> g = replanned(model, p, *d.field, v);
    return g && !worst_limit_violation(model, *g) && !worst_ground_violation(model, *g);
  };
  const double value = gait_parameter(p, *d.field), sign = d.smaller_eases ? -1.0 : 1.0;
  // clearance_m must stay above landing_height_m.
  const double least =
      d.field->name == std::string_view("clearance_m") ? p.landing_height_m + 1e-3 : c.least;
  double bad = value, good = value;
  for (double step = c.change; step <= 1.0 && bad > least; step *= 2.0) {
    const double v = std::max(value + sign * step, least);
    if (fits(v)) {
      good = v;
      break;
    }
    bad = v;
  }
  if (good == value) return std::nullopt;
  while (std::abs(good - bad) > 1e-3) {
    const double mid = 0.5 * (good + bad);
    (fits(mid) ? good : bad) = mid;
  }
  const double rounded = (d.smaller_eases ? std::floor(good * 1e3) : std::ceil(good * 1e3)) / 1e3;
  return fits(rounded) ? rounded : good;
}

// "\n  a smaller step_length_m or a larger hip_end_m would ease it; step_length_m 0.52 fits"
// and the SourceLocation of the strongest driver.
std::pair<SourceLocation, std::string> drivers_text(const Model& model, const GaitParameters& p,
                                                    const std::vector<Driver>& drivers) {
  if (drivers.empty())
    return {SourceLocation{}, "\n  no parameter of the gait's geometry moves it"};
  std::string text = "\n  ";
  for (size_t i = 0; i < drivers.size() && i < 3; ++i)
    text += fmt::format("{}a {} {}", i == 0 ? "" : " or ",
                        drivers[i].smaller_eases ? "smaller" : "larger", drivers[i].field->name);
  text += " would ease it";
  const Driver& top = drivers.front();
  if (const std::optional<double> v = fitting_value(model, p, top))
    text += fmt::format("; {} {} fits", top.field->name, *v);
  return {SourceLocation{located(top.field->name, gait_parameter(p, *top.field))}, text};
}

// "\n  also outside their limits_rad: knee_l at 2.761 rad, knee_r at 2.760 rad": the other
// joints' farthest angles outside their ranges, or "".
std::string others_outside(const Model& model, const Gait& gait, const Joint& worst) {
  const std::vector<const Joint*> joints = limited_joints(model, gait);
  std::string text;
  for (size_t c = 0; c < joints.size(); ++c) {
    if (!joints[c] || joints[c] == &worst) continue;
    double excess = 0.0, angle = 0.0;
    for (const auto& row : gait.rows) {
      const double e = std::max(limit_excess(*joints[c], row[c], true),
                                limit_excess(*joints[c], row[c], false));
      if (e > excess) {
        excess = e;
        angle = row[c];
      }
    }
    if (excess > 0.0)
      text += fmt::format("{}{} at {:.3f} rad", text.empty() ? "" : ", ", joints[c]->name, angle);
  }
  return text.empty() ? "" : "\n  also outside their limits_rad: " + text;
}

std::string model_place(const Joint& joint) {
  if (joint.where.file.empty()) return "";
  return fmt::format(" ({}:{})", joint.where.file, joint.where.line);
}

[[noreturn]] void refuse_limit(const Model& model, const Gait& gait, const LimitViolation& v) {
  const Joint& joint = *v.joint;
  const double angle = gait.rows[v.keyframe][v.column];
  const bool above = angle > joint.limits->upper_rad;
  auto excess = [&](const Gait& g) {
    return limit_excess(joint, g.rows[v.keyframe][v.column], above);
  };
  const auto [where, drivers] = drivers_text(
      model, gait.parameters, drivers_of(model, gait.parameters, excess, excess(gait)));
  throw InputError(
      where, fmt::format("{} would turn to {:.3f} rad at {}, {} its limits_rad [{}, {}]{}{}{}",
                         joint.name, angle,
                         keyframe_name(gait.steps, gait.foot_names, gait.stand_end_s,
                                       gait.time_s[v.keyframe]),
                         above ? "above" : "below", joint.limits->lower_rad,
                         joint.limits->upper_rad, model_place(joint),
                         others_outside(model, gait, joint), drivers));
}

[[noreturn]] void refuse_ground(const Model& model, const Gait& gait, const GroundViolation& v) {
  const ContactLayout layout = make_contact_layout(model);
  auto excess = [&](const Gait& g) {
    DynamicsData data(model);
    double t = 0.0;
    return foot_depths_m(model, layout, sample_q(g, v.keyframe, v.sample, t), data)[v.foot] -
           deepest_allowed_m(g.parameters);
  };
  // A deeper stance would allow a deeper foot, not lift it: not a remedy.
  const auto [where, drivers] = drivers_text(
      model, gait.parameters,
      drivers_of(model, gait.parameters, excess, excess(gait), "stance_compression_m"));
  throw InputError(
      where,
      fmt::format("the lowest contact point of {} would be {:.1f} mm below the ground at {}, "
                  "more than the {:g} mm a planted sole may be (stance_compression_m and {:g} "
                  "mm){}",
                  gait.foot_names.at(v.foot), v.depth_m * 1e3,
                  keyframe_name(gait.steps, gait.foot_names, gait.stand_end_s, v.time_s),
                  deepest_allowed_m(gait.parameters) * 1e3, kGroundTolerance_m * 1e3, drivers));
}

}  // namespace

void refuse_infeasible(const Model& model, const Gait& gait) {
  if (const auto v = worst_limit_violation(model, gait)) refuse_limit(model, gait, *v);
  if (const auto v = worst_ground_violation(model, gait)) refuse_ground(model, gait, *v);
}

}  // namespace bipedsim
