#include "walk_bench/passive_family.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "analysis/passive_walker.hpp"
#include "walk_bench/measure.hpp"
#include "walk_bench/mujoco_passive.hpp"

namespace bipedsim::walk_bench {

namespace {

const std::filesystem::path kModels = BIPEDSIM_SOURCE_DIR "/examples/models";

struct PassiveCase {
  std::string name;
  std::string model_file;
  double slope_rad = 0.0;
  HeelStrike heel_strike = HeelStrike::rigid;
  /// CVODE at rtol 1e-10 computes the compliant stride map to ~1e-9: Newton's 1e-10 stalls.
  double newton_tolerance = 1e-10;
};

std::vector<PassiveCase> passive_cases() {
  const std::string simplest = (kModels / "simplest_walker.yaml").string();
  const std::string compass = (kModels / "compass_gait.yaml").string();
  const double three_degrees = 0.0523599;
  return {{"passive simplest_walker rigid", simplest, 0.009, HeelStrike::rigid, 1e-10},
          {"passive simplest_walker compliant", simplest, 0.009, HeelStrike::compliant, 1e-8},
          {"passive compass_gait rigid", compass, three_degrees, HeelStrike::rigid, 1e-10},
          {"passive compass_gait compliant", compass, three_degrees, HeelStrike::compliant, 1e-8}};
}

/// CVODE at rtol 1e-10 computes the rigid stride map to ~1e-10 only: Newton's 1e-10 may stall
/// (the compass gait at 5.3e-10), 1e-9 does not.
constexpr double kCvodeNewtonTolerance = 1e-9;

/// What one run of the command and of the strides gave.
struct PassiveRun {
  std::string integrator;
  LimitCycle cycle;
  std::vector<Stride> strides;  ///< from the reference's fixed point
  Timing command, simulation;   ///< best of the timed runs (infinite: not timed)
  long long integrator_steps = 0;  ///< over the strides
  double strides_time_s() const {
    double t = 0.0;
    for (const Stride& s : strides) t += s.step_period_s;
    return t;
  }
};

/// The section error a MuJoCo run must reach to count as accurate (rad, rad/s): the compliant
/// ground's own effect on the fixed point is ~1e-3 (docs/passive_walking.md).
constexpr double kSectionErrorTarget = 1e-3;

/// One MuJoCo integrator down the dt list: its largest stable dt, and its largest dt whose
/// sections are within kSectionErrorTarget of the reference's.
struct MujocoPassiveRow {
  std::string integrator;
  double dt_s = kNaN, accurate_dt_s = kNaN;
  MujocoPassiveRun run, accurate;
  double error = kInf, accurate_error = kInf;  ///< max section error over the strides
  std::string tried;  ///< "dt: status" of the unstable ones above the stable one
};

struct PassiveRow {
  PassiveCase c;
  PassiveRun reference, ours;
  std::vector<MujocoPassiveRow> mujoco;  ///< compliant only
};

PassiveWalkOptions case_options(const PassiveCase& c) {
  PassiveWalkOptions o;
  o.slope_rad = c.slope_rad;
  o.heel_strike = c.heel_strike;
  o.newton_tolerance = c.newton_tolerance;
  return o;
}

// The command's work: the model loaded, the guess made, the cycle found (and its eigenvalues).
LimitCycle passive_command(const PassiveCase& c, const PassiveWalkOptions& o) {
  const Model model = load_model(c.model_file);
  const WalkerLegs legs = find_walker_legs(model);
  return find_limit_cycle(model, legs, initial_guess(model, legs, o), o);
}

std::vector<Stride> strides_from(const Model& model, const WalkerLegs& legs,
                                 const PassiveWalkOptions& o, SectionState x, int count) {
  std::vector<Stride> out;
  for (int i = 0; i < count; ++i) {
    out.push_back(simulate_stride(model, legs, x, o));
    if (!out.back().ok) break;
    x = out.back().end;
  }
  return out;
}

PassiveRun run_passive(const PassiveCase& c, const PassiveWalkOptions& o, const SectionState* start,
                       int strides, int repeats) {
  const Model model = load_model(c.model_file);
  const WalkerLegs legs = find_walker_legs(model);
  PassiveRun r;
  r.integrator = describe_integrator(stance_integrator(o, legs));
  for (int i = 0; i < repeats; ++i)
    r.command.keep_best(time_call([&] { r.cycle = passive_command(c, o); }));
  const SectionState x = start ? *start : r.cycle.fixed_point;
  for (int i = 0; i < repeats; ++i)
    r.simulation.keep_best(time_call([&] { r.strides = strides_from(model, legs, o, x, strides); }));
  for (const Stride& s : r.strides) r.integrator_steps += s.integrator_steps;
  return r;
}

double max_abs(const SectionState& v) { return v.cwiseAbs().maxCoeff(); }

/// The largest section difference over the strides both have, and whether `run` has them all.
double section_error(const std::vector<SectionState>& run, const std::vector<Stride>& reference) {
  if (run.size() < reference.size()) return kInf;
  double worst = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k)
    worst = std::max(worst, max_abs(run[k] - reference[k].end));
  return worst;
}

std::vector<SectionState> ends(const std::vector<Stride>& strides) {
  std::vector<SectionState> out;
  for (const Stride& s : strides) out.push_back(s.end);
  return out;
}

MujocoPassiveRow run_mujoco_integrator(const Model& model, const PassiveWalkOptions& o,
                                       const PassiveRun& reference, const std::string& integrator,
                                       const PassiveFamilyOptions& options) {
  const WalkerLegs legs = find_walker_legs(model);
  MujocoPassiveRow row;
  row.integrator = integrator;
  for (double units : options.mujoco_dt_units) {
    const double dt = units * legs.time_unit_s;
    MujocoPassiveRun run = run_mujoco_passive(model, o, reference.cycle.fixed_point,
                                              options.strides, integrator, dt, options.family.repeats);
    if (!run.stable) {
      if (std::isnan(row.dt_s))
        row.tried += fmt::format("{}{:.3g} s: {}", row.tried.empty() ? "" : "; ", dt, run.status);
      continue;
    }
    const double error = section_error(run.sections, reference.strides);
    std::printf("  mujoco %s dt %.3g s: section err %.2e, first section err %.2e\n",
                integrator.c_str(), dt, error,
                run.sections.empty() || reference.strides.empty()
                    ? kInf
                    : max_abs(run.sections.front() - reference.strides.front().end));
    std::fflush(stdout);
    if (std::isnan(row.dt_s)) {
      row.dt_s = dt;
      row.run = run;
      row.error = error;
    }
    if (error <= kSectionErrorTarget) {
      row.accurate_dt_s = dt;
      row.accurate = std::move(run);
      row.accurate_error = error;
      break;
    }
  }
  if (std::isnan(row.dt_s)) row.run.status = "none stable (" + row.tried + ")";
  return row;
}

std::vector<MujocoPassiveRow> run_mujoco(const PassiveCase& c, const PassiveWalkOptions& o,
                                         const PassiveRun& reference,
                                         const PassiveFamilyOptions& options) {
  const Model model = load_model(c.model_file);
  std::vector<MujocoPassiveRow> rows;
  for (const std::string& integrator : options.family.mujoco_integrators)
    rows.push_back(run_mujoco_integrator(model, o, reference, integrator, options));
  return rows;
}

PassiveRow run_case(const PassiveCase& c, const PassiveFamilyOptions& options) {
  std::printf("family: %s ...\n", c.name.c_str());
  std::fflush(stdout);
  PassiveRow row{c, {}, {}, {}};
  const PassiveWalkOptions o = case_options(c);
  PassiveWalkOptions ref = o;
  {
    const Model model = load_model(c.model_file);
    SimOptions cvode = stance_integrator(o, find_walker_legs(model));
    cvode.integrator = IntegratorKind::cvode;
    cvode.cvode.rtol = options.family.reference_rtol;
    cvode.cvode.atol = options.family.reference_atol;
    ref.integrator = cvode;
    ref.newton_tolerance = std::max(o.newton_tolerance, kCvodeNewtonTolerance);
  }
  row.reference = run_passive(c, ref, nullptr, options.strides, 1);
  if (!row.reference.cycle.converged) return row;
  row.ours = run_passive(c, o, &row.reference.cycle.fixed_point, options.strides, options.family.repeats);
  if (c.heel_strike == HeelStrike::compliant) row.mujoco = run_mujoco(c, o, row.reference, options);
  return row;
}

/// The fastest MuJoCo run: at the largest stable dt, or (`accurate`) within the target.
const MujocoPassiveRun* fastest_mujoco(const PassiveRow& r, bool accurate) {
  const MujocoPassiveRun* best = nullptr;
  for (const MujocoPassiveRow& m : r.mujoco) {
    const MujocoPassiveRun& run = accurate ? m.accurate : m.run;
    if (run.stable && (!best || run.best.wall_s < best->best.wall_s)) best = &run;
  }
  return best;
}

std::string mujoco_text(const PassiveRow& r) {
  if (r.c.heel_strike == HeelStrike::rigid)
    return "none: MuJoCo without its contacts has no plastic impact (see the compliant row)";
  std::string text;
  const std::size_t n = r.reference.strides.size();
  auto time_error = [&](const MujocoPassiveRun& run) {
    return run.section_times_s.size() >= n && n > 0
               ? std::abs(run.section_times_s[n - 1] - r.reference.strides_time_s())
               : kNaN;
  };
  for (const MujocoPassiveRow& m : r.mujoco) {
    text += "\n    " + m.integrator + ": ";
    if (!m.run.stable) {
      text += m.run.status;
      continue;
    }
    text += fmt::format("largest stable dt {:.3g} s: {:.3g} s wall, section err {:.2e}, time err "
                        "{:.2e} s",
                        m.dt_s, m.run.best.wall_s, m.error, time_error(m.run));
    if (m.accurate.stable)
      text += fmt::format("; within {:g}: dt {:.3g} s, {:.3g} s wall, section err {:.2e}",
                          kSectionErrorTarget, m.accurate_dt_s, m.accurate.best.wall_s,
                          m.accurate_error);
    else
      text += fmt::format("; none within {:g} down the dt list", kSectionErrorTarget);
  }
  return text;
}

void print_passive_table(const std::vector<PassiveRow>& rows, int strides) {
  const auto format = fmt::runtime("{:<34} {:<44} {:>9} {:>9} {:>9} {:>6} {:>9} {:>9} {:>9} {:>9} "
                                   "{:>8} {:>8} {:>8} {:>8}\n");
  fmt::print("\n");
  fmt::print(format, "passive walker", "default stance integrator", "command s", "ref cmd s",
             fmt::format("{} str s", strides), "RTF", "fixed err", "period e", "length e",
             fmt::format("x{} err", strides), "MuJoCo s", "MJ/str", "MJ/cmd", "MJacc/str");
  for (const PassiveRow& r : rows) {
    if (!r.reference.cycle.converged) {
      fmt::print("{:<34} the reference found no cycle: {}\n", r.c.name, r.reference.cycle.message);
      continue;
    }
    const PassiveRun& o = r.ours;
    const double fixed = o.cycle.converged
                             ? max_abs(o.cycle.fixed_point - r.reference.cycle.fixed_point)
                             : kNaN;
    const MujocoPassiveRun* mj = fastest_mujoco(r, false);
    const MujocoPassiveRun* mj_accurate = fastest_mujoco(r, true);
    const double simulated = r.reference.strides_time_s();
    fmt::print(format, r.c.name, o.integrator, format_seconds(o.command.wall_s),
               format_seconds(r.reference.command.wall_s), format_seconds(o.simulation.wall_s),
               fmt::format("{:.0f}", simulated / o.simulation.wall_s), format_error(fixed),
               format_error(std::abs(o.cycle.step_period_s - r.reference.cycle.step_period_s)),
               format_error(std::abs(o.cycle.step_length_m - r.reference.cycle.step_length_m)),
               format_error(section_error(ends(o.strides), r.reference.strides)),
               mj ? format_seconds(mj->best.wall_s) : "-",
               mj ? fmt::format("{:.1f}", mj->best.wall_s / o.simulation.wall_s) : "-",
               mj ? fmt::format("{:.1f}", mj->best.wall_s / o.command.wall_s) : "-",
               mj_accurate ? fmt::format("{:.1f}", mj_accurate->best.wall_s / o.simulation.wall_s)
                           : "-");
    fmt::print("  {} strides, {:.4g} s simulated, {} stance steps (reference {}); cpu s: command "
               "{:.3g}, strides {:.3g}{}; MuJoCo: {}\n",
               o.strides.size(), simulated, o.integrator_steps, r.reference.integrator_steps,
               o.command.cpu_s, o.simulation.cpu_s,
               mj ? fmt::format(", MuJoCo {:.3g} ({:.1f} x our strides)", mj->best.cpu_s,
                                mj->best.cpu_s / o.simulation.cpu_s)
                  : "",
               mujoco_text(r));
  }
  std::printf(
      "  command s = the `bipedsim passive` command's work in-process (model, guess, Newton, the\n"
      "  Jacobian's eigenvalues), best of the repeats; ref cmd s = the same with the reference;\n"
      "  str s = the strides from the reference's fixed point, simulate_stride chained; RTF =\n"
      "  their simulated time / str s; fixed err = max |x* - x*_ref| (rad, rad/s); period e (s),\n"
      "  length e (m) = the cycle's against the reference's; xN err = max over the strides of\n"
      "  |section - reference's|; MuJoCo s = the faster of Euler and RK4 at its largest stable\n"
      "  dt over the same strides; MJ/str, MJ/cmd = its wall / our strides, / our command;\n"
      "  MJacc/str = the faster MuJoCo at its largest dt within 1e-3 of the reference's sections\n"
      "  / our strides\n");
  std::fflush(stdout);
}

Json passive_row_json(const PassiveRow& r) {
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  auto run_json = [&](const PassiveRun& p) {
    Json j;
    j["integrator"] = p.integrator;
    j["converged"] = p.cycle.converged;
    Json x = Json::array();
    for (int i = 0; i < 4; ++i) x.push_back(p.cycle.fixed_point[i]);
    j["fixed_point"] = x;
    j["step_period"] = p.cycle.step_period_s;
    j["step_length"] = p.cycle.step_length_m;
    j["command_wall_s"] = number(p.command.wall_s);
    j["command_cpu_s"] = number(p.command.cpu_s);
    j["strides_wall_s"] = number(p.simulation.wall_s);
    j["strides_cpu_s"] = number(p.simulation.cpu_s);
    j["strides"] = p.strides.size();
    j["strides_time"] = p.strides_time_s();
    j["integrator_steps"] = p.integrator_steps;
    return j;
  };
  Json o;
  o["case"] = r.c.name;
  o["slope_rad"] = r.c.slope_rad;
  o["reference"] = run_json(r.reference);
  o["default"] = run_json(r.ours);
  if (r.reference.cycle.converged && r.ours.cycle.converged) {
    o["fixed_point_error"] = max_abs(r.ours.cycle.fixed_point - r.reference.cycle.fixed_point);
    o["step_period_error"] = std::abs(r.ours.cycle.step_period_s - r.reference.cycle.step_period_s);
    o["step_length_error"] = std::abs(r.ours.cycle.step_length_m - r.reference.cycle.step_length_m);
    o["strides_section_error"] = number(section_error(ends(r.ours.strides), r.reference.strides));
  }
  Json mujoco = Json::array();
  for (const MujocoPassiveRow& m : r.mujoco) {
    Json j;
    j["integrator"] = m.integrator;
    j["largest_stable_dt_s"] = number(m.dt_s);
    j["status"] = m.run.status;
    j["wall_s"] = number(m.run.best.wall_s);
    j["cpu_s"] = number(m.run.best.cpu_s);
    j["steps"] = m.run.mj_steps;
    j["section_error"] = number(m.error);
    j["accurate_dt_s"] = number(m.accurate_dt_s);
    j["accurate_wall_s"] = number(m.accurate.best.wall_s);
    j["accurate_section_error"] = number(m.accurate_error);
    j["unstable_above"] = m.tried;
    mujoco.push_back(j);
  }
  o["mujoco"] = mujoco;
  if (const MujocoPassiveRun* mj = fastest_mujoco(r, false)) {
    o["mujoco_wall_over_our_strides"] = mj->best.wall_s / r.ours.simulation.wall_s;
    o["mujoco_wall_over_our_command"] = mj->best.wall_s / r.ours.command.wall_s;
  }
  if (const MujocoPassiveRun* mj = fastest_mujoco(r, true))
    o["mujoco_accurate_wall_over_our_strides"] = mj->best.wall_s / r.ours.simulation.wall_s;
  return o;
}

}  // namespace

std::vector<std::string> passive_case_names() {
  std::vector<std::string> names;
  for (const PassiveCase& c : passive_cases()) names.push_back(c.name);
  return names;
}

Json run_passive_family(const PassiveFamilyOptions& options) {
  auto wanted = [&](const std::string& name) {
    return options.family.only.empty() ||
           std::find(options.family.only.begin(), options.family.only.end(), "passive") != options.family.only.end() ||
           std::find(options.family.only.begin(), options.family.only.end(), name) != options.family.only.end();
  };
  std::vector<PassiveRow> rows;
  for (const PassiveCase& c : passive_cases())
    if (wanted(c.name)) rows.push_back(run_case(c, options));
  Json out = Json::array();
  if (rows.empty()) return out;
  print_passive_table(rows, options.strides);
  for (const PassiveRow& r : rows) out.push_back(passive_row_json(r));
  return out;
}

}  // namespace bipedsim::walk_bench
