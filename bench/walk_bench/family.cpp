#include "walk_bench/family.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "analysis/gait.hpp"
#include "model/model.hpp"
#include "walk_bench/mujoco_walk.hpp"

namespace bipedsim::walk_bench {

namespace {

const std::filesystem::path kExamples = BIPEDSIM_SOURCE_DIR "/examples";

/// The slow gait: 1.6 s steps, 1.1 s of them in double support, keyframes every 10 ms.
GaitParameters slow_gait(double toe_roll_rad) {
  GaitParameters p;
  p.step_time_s = 1.6;
  p.double_support_s = 1.1;
  p.keyframe_interval_s = 0.01;
  p.toe_roll_rad = toe_roll_rad;
  return p;
}

/// The toe roll of the family's push-off gait (docs/walking.md: what it does to the walk).
constexpr double kFamilyToeRoll_rad = 0.05;

/// What one gait of the family measured.
struct FamilyRow {
  std::string name;
  double duration_s = 0.0;
  Row reference, ours;
  std::vector<Row> mujoco;
  const Row* euler = nullptr;  ///< MuJoCo Euler at its largest stable dt
  const Row* rk4 = nullptr;
  /// The faster of the two at their largest stable dt: what the ratio is taken against.
  const Row* mujoco_best() const {
    if (!euler || !rk4) return euler ? euler : rk4;
    return euler->best.wall_s <= rk4->best.wall_s ? euler : rk4;
  }
  /// The largest relative difference of the first step's three 5 ms torques from the
  /// reference's, %.
  double torque_difference_percent() const {
    const double pairs[3][2] = {{ours.first_ankle_peak_Nm, reference.first_ankle_peak_Nm},
                                {ours.first_hip_min_Nm, reference.first_hip_min_Nm},
                                {ours.first_hip_max_Nm, reference.first_hip_max_Nm}};
    double worst = 0.0;
    for (const auto& [value, expected] : pairs)
      worst = std::max(worst, 100.0 * std::abs(value - expected) / std::abs(expected));
    return worst;
  }
  double distance_error_mm() const {
    return 1e3 * std::abs(ours.distance_m - reference.distance_m);
  }
  bool meets_targets() const {
    return ours.accurate() && distance_error_mm() <= 3.0 && torque_difference_percent() <= 3.0;
  }
};

FamilyRow run_family_gait(const WalkCase& walk, const FamilyOptions& options) {
  std::printf("family: %s ...\n", walk.name.c_str());
  std::fflush(stdout);
  const CaseReference reference =
      run_reference(walk, options.reference_rtol, options.reference_atol);
  FamilyRow row;
  row.name = walk.name;
  row.duration_s = reference.duration_s();
  row.reference = reference.row;
  AngleSamples samples = reference.make_samples();
  row.ours = run_ours(reference, expand_spec("default").front(), options.repeats, samples);
  row.mujoco = run_mujoco_rows(reference, options.mujoco_integrators, options.mujoco_dt_s,
                               options.repeats, true, nullptr)
                   .rows;
  return row;
}

std::string format_dt_wall(const Row* r) {
  return r ? fmt::format("{:g} {:.3g}", r->dt_s, r->best.wall_s) : "none stable";
}

void print_family_table(const std::vector<FamilyRow>& rows) {
  const auto format = fmt::runtime(
      "{:<30} {:>6} {:>8} {:>9} {:>8} {:>7} {:>8} {:>9} {:>7} {:>7} {:>9} {:>5} {:>16} {:>16} "
      "{:>8} {:>7} {:>8}  {}\n");
  fmt::print("\n");
  fmt::print(format, "gait (the default vs cvode)", "sim s", "typed s", "command s", "wall s",
             "RTF", "cmd RTF", "joint err", "dist mm", "torq %", "events", "steps",
             "MuJoCo Euler dt s", "MuJoCo RK4 dt s", "MuJoCo s", "MJ/cmd", "MJ/typed", "status");
  for (const FamilyRow& r : rows) {
    const Row* mj = r.mujoco_best();
    const double ratio = mj ? mj->best.wall_s / r.ours.command.wall_s : kNaN;
    const double typed_ratio = mj ? mj->best.wall_s / r.ours.typed.wall_s : kNaN;
    fmt::print(format, r.name, fmt::format("{:.2f}", r.duration_s),
               format_seconds(r.ours.typed.wall_s), format_seconds(r.ours.command.wall_s),
               format_seconds(r.ours.best.wall_s),
               fmt::format("{:.0f}", r.duration_s / r.ours.best.wall_s),
               fmt::format("{:.0f}", r.duration_s / r.ours.command.wall_s),
               format_error(r.ours.errors.joint_max_rad),
               fmt::format("{:.2f}", r.distance_error_mm()),
               fmt::format("{:.2f}", r.torque_difference_percent()),
               fmt::format("{}/{}", r.ours.contact_events, r.reference.contact_events),
               fmt::format("{}/{}", r.ours.steps, r.reference.steps), format_dt_wall(r.euler),
               format_dt_wall(r.rk4), mj ? format_seconds(mj->best.wall_s) : "-",
               std::isfinite(ratio) ? fmt::format("{:.1f}", ratio) : "-",
               std::isfinite(typed_ratio) ? fmt::format("{:.1f}", typed_ratio) : "-",
               r.meets_targets() ? "ok" : "misses a target (1e-3 rad, 3 mm, 3 %)");
  }
  std::printf(
      "  sim s = simulated; typed s = `bipedsim run GAIT --no-report` as typed (the program "
      "from its start to its exit); command s = the same in this process (load, run, log.csv, "
      "summary.json) and "
      "wall s = simulate() alone, the default integrator, best of the repeats; RTF = sim s / wall "
      "s, cmd RTF = sim s / command s; joint err = max |q - q_ref| over the 1 kHz samples and "
      "the actuated joints; dist mm = |distance - reference's|; torq %% = the largest difference "
      "of the first step's 5 ms torques (stance ankle peak, swing hip min and max); events = "
      "located contact events, ours/reference's; MuJoCo's dt and wall at its largest stable dt; "
      "MJ/cmd, MJ/typed = the faster MuJoCo's wall / our whole command, in this process and "
      "typed\n");
  std::fflush(stdout);
}

Json family_row_json(const FamilyRow& r) {
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json o;
  o["gait"] = r.name;
  o["duration_s"] = r.duration_s;
  o["reference"] = row_json(r.reference, r.duration_s);
  o["default"] = row_json(r.ours, r.duration_s);
  o["distance_error_mm"] = number(r.distance_error_mm());
  o["first_step_torque_difference_percent"] = number(r.torque_difference_percent());
  o["contact_events"] = r.ours.contact_events;
  o["reference_contact_events"] = r.reference.contact_events;
  Json mujoco = Json::array();
  for (const Row& m : r.mujoco) mujoco.push_back(row_json(m, r.duration_s));
  o["mujoco"] = mujoco;
  const Row* mj = r.mujoco_best();
  o["mujoco_largest_stable"] = mj ? Json(describe(*mj)) : Json(nullptr);
  o["mujoco_wall_over_our_typed_command"] =
      mj ? number(mj->best.wall_s / r.ours.typed.wall_s) : Json(nullptr);
  o["mujoco_wall_over_our_command"] = mj ? number(mj->best.wall_s / r.ours.command.wall_s)
                                         : Json(nullptr);
  o["mujoco_wall_over_our_simulation"] = mj ? number(mj->best.wall_s / r.ours.best.wall_s)
                                            : Json(nullptr);
  o["meets_targets"] = r.meets_targets();
  return o;
}

}  // namespace

std::vector<WalkCase> family_cases(const std::filesystem::path& dir) {
  const std::filesystem::path model_file = kExamples / "models" / "paper_biped.yaml";
  const Model model = load_model(model_file.string());
  auto planned = [&](const std::string& name, const GaitParameters& p) {
    const GaitFiles files = write_gait_files(model, make_gait(model, p), model_file, dir / name,
                                             "walk");
    return WalkCase{name, files.scenario.string(), {}};
  };
  GaitParameters short_steps;
  short_steps.step_length_m = 0.18;
  short_steps.step_time_s = 0.5;
  short_steps.steps = 20;
  const std::string paper_walk = (kExamples / "scenarios" / "paper_walk.yaml").string();
  return {{"paper_walk (the default walk)", paper_walk, {}},
          planned("slow_10ms", slow_gait(0.0)),
          planned(fmt::format("slow_10ms_toe_roll_{:g}", kFamilyToeRoll_rad),
                  slow_gait(kFamilyToeRoll_rad)),
          planned("steps20_0.18m", short_steps),
          {"paper_walk on no_pull ground", paper_walk, {{"ground.mode", "no_pull"}}}};
}

Json run_family(const FamilyOptions& options) {
  std::vector<FamilyRow> rows;
  for (const WalkCase& walk : family_cases(options.dir)) {
    if (!options.only.empty() &&
        std::find(options.only.begin(), options.only.end(), walk.name) == options.only.end())
      continue;
    rows.push_back(run_family_gait(walk, options));
    FamilyRow& r = rows.back();
    r.euler = largest_mujoco_dt(r.mujoco, "euler", false);
    r.rk4 = largest_mujoco_dt(r.mujoco, "rk4", false);
    std::vector<Row> table = {r.reference, r.ours};
    table.insert(table.end(), r.mujoco.begin(), r.mujoco.end());
    print_table(table, r.duration_s);
  }
  if (!rows.empty()) print_family_table(rows);
  Json out = Json::array();
  for (const FamilyRow& r : rows) out.push_back(family_row_json(r));
  return out;
}

}  // namespace bipedsim::walk_bench
