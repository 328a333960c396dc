// Walk bench: bipedsim's integrators and MuJoCo side by side in one process, on one walk and on a
// family of gaits, with the accuracy of each against one reference (docs/walk_bench.md).
//
//   reference  bipedsim, the same scenario with CVODE at rtol 1e-10, atol 1e-12 (flags); its
//              joint angles at the 1 kHz output samples are what every other run is compared to.
//   bipedsim   each integrator of --integrator (default: the list in default_integrators()).
//   MuJoCo     the same robot (export_mjcf), its own contacts disabled; the paper's servos, PID
//              ground and latched-anchor friction computed in mjcb_control from MuJoCo's
//              kinematics (walk_bench/mujoco_walk.cpp). For each integrator (Euler, its default,
//              and RK4) and each dt of a decreasing list: stable (finite, no point deeper than
//              10 cm, no fall, walked as many steps as the reference) or not, and its error.
//   family     for each gait of the family (walk_bench/family.cpp): the default integrator
//              against the reference, and MuJoCo at its largest stable dt.
//
// Every row: wall time (best of --repeats runs, thread CPU time beside it), real-time factor
// (simulated s / wall s), the largest joint-angle error against the reference over all samples
// and the six actuated joints (and over the drop and stand alone), the floating-base pitch error,
// the steps walked. Then the ratios MuJoCo wall / ours wall for each of ours within 1e-3 rad.
// One thread (Eigen told so; MuJoCo's mj_step is single-threaded). Run by hand, never by ctest:
//   build/bench/walk_bench [--repeats 3] [--json walk_bench.json] [--family | --no-family]
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "io/json.hpp"
#include "sim/integrator.hpp"
#include "walk_bench/bipedsim_runs.hpp"
#include "walk_bench/family.hpp"
#include "walk_bench/measure.hpp"
#include "walk_bench/mujoco_walk.hpp"
#include "walk_bench/passive_family.hpp"

namespace bipedsim::walk_bench {
namespace {

// ---------------------------------------------------------------------------------------------
// Command line

struct BenchOptions {
  std::string scenario = BIPEDSIM_SOURCE_DIR "/examples/scenarios/paper_walk.yaml";
  int repeats = 3;
  std::string json_path;
  std::string samples_dir;  ///< when set: every row's q samples as CSV, for looking at differences
  std::vector<std::string> integrators;  ///< specs; empty: default_integrators()
  double reference_rtol = 1e-10;
  double reference_atol = 1e-12;
  std::vector<double> mujoco_dt_s = {2e-4, 1e-4, 7e-5, 5e-5, 3e-5, 2e-5, 1e-5};
  std::vector<std::string> mujoco_integrators = {"euler", "rk4"};
  bool integrator_table = true;  ///< the integrators on --scenario
  bool family = true;            ///< the family of gaits
  std::vector<double> family_mujoco_dt_s;  ///< empty: mujoco_dt_s
  std::vector<std::string> family_gaits;   ///< empty: all
};

std::vector<std::string> default_integrators() {
  return {"default", "cvode:rtol=1e-6", "cvode:rtol=1e-8", "rk4:dt=2e-5", "semi_implicit_euler:dt=1e-5",
          "rosenbrock2:dt=1e-3,2e-3", "rosenbrock2:dt=2e-3:rtol=3e-2:atol=3e-3",
          "rosenbrock2:dt=2e-3,3e-3:rtol=1e-1:atol=1e-2", "rosenbrock2:dt=3e-3:rtol=3e-1,5e-1:atol=1e-2"};
}

void print_usage() {
  std::string gaits;
  for (const WalkCase& c : family_cases(std::filesystem::temp_directory_path() /
                                        "bipedsim_walk_bench_family"))
    gaits += "\n                             " + c.name;
  for (const std::string& name : passive_case_names())
    gaits += "\n                             " + name;
  gaits += "\n                             passive (all the passive walkers, no gaits)";
  std::printf(
      "usage: walk_bench [options]\n"
      "By default it prints two parts, about 15 minutes on a 2-core machine with --repeats 3: the\n"
      "integrators on --scenario (about 3 minutes), then the family of gaits (about 12: per gait\n"
      "the reference, the default integrator, and MuJoCo Euler and RK4 down the --mujoco-dt list\n"
      "to the first stable dt, which alone is timed; the slow gaits' 19.6 s take the longest).\n"
      "  --family                 the family alone;  --no-family  the integrator table alone\n"
      "  --family-gaits L         the family's gaits to run, comma separated, of:%s\n"
      "  --family-mujoco-dt LIST  MuJoCo time steps for the family (default: --mujoco-dt); a\n"
      "                           shorter list (e.g. 5e-5,2e-5,1e-5) makes the family faster\n"
      "  --scenario FILE          the integrator table's walk (default examples/scenarios/paper_walk.yaml)\n"
      "  --repeats N              timed runs per row, the best is kept (default 3)\n"
      "  --json FILE              also write the results as JSON\n"
      "  --samples-dir DIR        also write each row's coordinates at the output samples as CSV\n"
      "  --integrator SPEC        one of ours, repeatable: KIND[:KEY=V[,V...]]..., KEY one of\n"
      "                           dt, rtol, atol, max_step; a list of values gives one row each,\n"
      "                           e.g. rk4:dt=2e-5,1e-5  cvode:rtol=1e-8:atol=1e-10; none: MuJoCo only;\n"
      "                           default: the scenario as it is (its own integrator)\n"
      "                           (default: %s)\n"
      "  --reference-rtol X       CVODE rtol of the reference (default 1e-10)\n"
      "  --reference-atol X       CVODE atol of the reference (default 1e-12)\n"
      "  --mujoco-dt LIST         MuJoCo time steps, comma separated, largest first\n"
      "                           (default 2e-4,1e-4,7e-5,5e-5,3e-5,2e-5,1e-5)\n"
      "  --mujoco-integrators L   euler, rk4 or both, comma separated (default euler,rk4)\n",
      gaits.c_str(), [] {
        std::string list;
        for (const std::string& spec : default_integrators()) list += (list.empty() ? "" : " ") + spec;
        return list;
      }().c_str());
}

std::vector<double> parse_dt_list(const std::string& value, const std::string& flag) {
  std::vector<double> dts;
  for (const std::string& v : split(value, ',')) dts.push_back(parse_number(v, flag));
  std::sort(dts.begin(), dts.end(), std::greater<>());
  return dts;
}

BenchOptions parse_options(int argc, char** argv) {
  BenchOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "-h" || flag == "--help") {
      print_usage();
      std::exit(0);
    }
    if (flag == "--family" || flag == "--no-family") {
      (flag == "--family" ? o.integrator_table : o.family) = false;
      continue;
    }
    if (i + 1 >= argc) throw InputError("option " + flag + " needs a value (see --help)");
    const std::string value = argv[++i];
    if (flag == "--scenario") {
      o.scenario = value;
    } else if (flag == "--repeats") {
      o.repeats = static_cast<int>(parse_number(value, flag));
    } else if (flag == "--json") {
      o.json_path = value;
    } else if (flag == "--samples-dir") {
      o.samples_dir = value;
    } else if (flag == "--integrator") {
      o.integrators.push_back(value);
    } else if (flag == "--reference-rtol") {
      o.reference_rtol = parse_number(value, flag);
    } else if (flag == "--reference-atol") {
      o.reference_atol = parse_number(value, flag);
    } else if (flag == "--mujoco-dt") {
      o.mujoco_dt_s = parse_dt_list(value, flag);
    } else if (flag == "--family-mujoco-dt") {
      o.family_mujoco_dt_s = parse_dt_list(value, flag);
    } else if (flag == "--family-gaits") {
      o.family_gaits = split(value, ',');
    } else if (flag == "--mujoco-integrators") {
      o.mujoco_integrators = split(value, ',');
      for (const std::string& name : o.mujoco_integrators)
        if (name != "euler" && name != "rk4")
          throw InputError("--mujoco-integrators: '" + name + "' is neither euler nor rk4");
    } else {
      throw InputError("unknown option " + flag + " (see --help)");
    }
  }
  if (o.repeats < 1) throw InputError("--repeats must be at least 1");
  if (o.integrators.empty()) o.integrators = default_integrators();
  if (o.family_mujoco_dt_s.empty()) o.family_mujoco_dt_s = o.mujoco_dt_s;
  return o;
}

// ---------------------------------------------------------------------------------------------
// The integrator table: every integrator of --integrator and MuJoCo's dt list on one walk.

struct IntegratorTable {
  std::vector<Row> rows;
  std::vector<std::string> notes;
  double mismatch_m = 0.0;
};

// Our rows: every setting of every --integrator spec; a kind this build does not know is a
// skipped row with a note.
void run_our_integrators(const BenchOptions& options, const CaseReference& reference,
                         const std::function<void(const Row&, const AngleSamples&)>& save,
                         IntegratorTable& table) {
  for (const std::string& spec : options.integrators) {
    if (spec == "none") continue;
    for (const IntegratorSetting& setting : expand_spec(spec)) {
      try {
        parse_integrator_kind(setting.kind);
      } catch (const InputError&) {
        table.notes.push_back(fmt::format("integrator '{}' is unknown to this build "
                                          "(parse_integrator_kind): {} skipped",
                                          setting.kind, spec));
        Row skipped;
        skipped.engine = "bipedsim";
        skipped.integrator = setting.label;
        skipped.dt_s = setting.dt_s;
        skipped.status = "skipped: unknown integrator";
        table.rows.push_back(skipped);
        break;
      }
      AngleSamples samples = reference.make_samples();
      table.rows.push_back(run_ours(reference, setting, options.repeats, samples));
      save(table.rows.back(), samples);
      std::fflush(stdout);
    }
  }
}

IntegratorTable run_integrator_table(const BenchOptions& options, const CaseReference& reference) {
  const Model& model = *reference.scenario.model;
  auto save = [&](const Row& row, const AngleSamples& samples) {
    if (options.samples_dir.empty()) return;
    std::filesystem::create_directories(options.samples_dir);
    std::string name = describe(row);
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
    write_samples_csv(std::filesystem::path(options.samples_dir) / (name + ".csv"), samples,
                      model.coordinate_names());
  };
  IntegratorTable table;
  table.rows.push_back(reference.row);
  save(reference.row, reference.samples);
  // How good the reference is: the same run ten times looser.
  IntegratorSetting looser;
  looser.label = fmt::format("cvode rtol={:g} atol={:g} (check)", 10.0 * options.reference_rtol,
                             options.reference_atol);
  looser.overrides = {{"integrator.type", "cvode"},
                      {"integrator.rtol", fmt::format("{:g}", 10.0 * options.reference_rtol)},
                      {"integrator.atol", fmt::format("{:g}", options.reference_atol)}};
  AngleSamples samples = reference.make_samples();
  table.rows.push_back(run_ours(reference, looser, 1, samples, "reference"));
  save(table.rows.back(), samples);

  run_our_integrators(options, reference, save, table);
  MujocoRows mujoco = run_mujoco_rows(reference, options.mujoco_integrators, options.mujoco_dt_s,
                                      options.repeats, false, save);
  table.rows.insert(table.rows.end(), mujoco.rows.begin(), mujoco.rows.end());
  table.mismatch_m = mujoco.initial_point_mismatch_m;
  return table;
}

// MuJoCo's largest stable dts and the ratios MuJoCo wall / ours wall, printed and as JSON.
void print_ratios(const BenchOptions& options, const IntegratorTable& table, double duration_s,
                  Json& out) {
  const std::vector<Row>& rows = table.rows;
  Json mujoco_json = Json::object();
  std::printf("\n");
  for (const std::string& integrator : options.mujoco_integrators) {
    const Row* stable = largest_mujoco_dt(rows, integrator, false);
    const Row* accurate = largest_mujoco_dt(rows, integrator, true);
    std::printf("MuJoCo %-5s largest stable dt: %s (joint err %s rad); largest dt with joint err "
                "<= 1e-3 rad: %s\n",
                integrator.c_str(), stable ? fmt::format("{:g} s", stable->dt_s).c_str() : "none",
                stable ? format_error(stable->errors.joint_max_rad).c_str() : "-",
                accurate ? fmt::format("{:g} s", accurate->dt_s).c_str() : "none in the list");
    mujoco_json[integrator] = {
        {"largest_stable_dt_s", stable ? Json(stable->dt_s) : Json(nullptr)},
        {"largest_stable_joint_error_rad",
         stable && std::isfinite(stable->errors.joint_max_rad) ? Json(stable->errors.joint_max_rad)
                                                               : Json(nullptr)},
        {"largest_accurate_dt_s", accurate ? Json(accurate->dt_s) : Json(nullptr)}};
  }
  // MuJoCo at its largest stable step (Euler, its default, when measured), and MuJoCo's fastest
  // row within 1e-3 rad (any integrator).
  const Row* mj_stable = largest_mujoco_dt(rows, options.mujoco_integrators.front(), false);
  const Row* mj_accurate =
      fastest(rows, [](const Row& r) { return r.engine == "mujoco" && r.accurate(); });
  std::printf("\nratios MuJoCo wall / ours wall, for each of ours within 1e-3 rad that walked:\n");
  std::printf("  MuJoCo at its largest stable dt: %s\n",
              mj_stable ? describe(*mj_stable).c_str() : "none stable");
  std::printf("  MuJoCo within 1e-3 rad, fastest: %s\n",
              mj_accurate ? describe(*mj_accurate).c_str() : "none within 1e-3 rad");
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json ratios = Json::array();
  for (const Row& r : rows) {
    if (r.engine != "bipedsim" || !r.accurate()) continue;
    const double vs_stable = mj_stable ? mj_stable->best.wall_s / r.best.wall_s : kNaN;
    const double vs_accurate = mj_accurate ? mj_accurate->best.wall_s / r.best.wall_s : kNaN;
    std::printf("  %-34s vs stable MuJoCo %7s x   vs MuJoCo within 1e-3 rad %7s x   (RTF %.0f)\n",
                describe(r).c_str(),
                std::isfinite(vs_stable) ? fmt::format("{:.1f}", vs_stable).c_str() : "-",
                std::isfinite(vs_accurate) ? fmt::format("{:.1f}", vs_accurate).c_str() : "-",
                duration_s / r.best.wall_s);
    ratios.push_back({{"ours", describe(r)},
                      {"mujoco_largest_stable_over_ours", number(vs_stable)},
                      {"mujoco_within_1e-3_over_ours", number(vs_accurate)}});
  }
  out["mujoco"] = mujoco_json;
  out["mujoco_ratio_rows"] = {
      {"largest_stable", mj_stable ? Json(describe(*mj_stable)) : Json(nullptr)},
      {"within_1e-3_fastest", mj_accurate ? Json(describe(*mj_accurate)) : Json(nullptr)}};
  out["ratios"] = ratios;
}

// The integrator table on --scenario: printed, and its JSON's fields put into `out`.
void integrator_table(const BenchOptions& options, Json& out) {
  const CaseReference reference = run_reference({"scenario", options.scenario, {}},
                                                options.reference_rtol, options.reference_atol);
  const IntegratorTable table = run_integrator_table(options, reference);
  const double duration_s = reference.duration_s();
  std::printf("contact points, MuJoCo sites vs ours at the initial state: %.2g m apart at most\n",
              table.mismatch_m);
  std::printf("reference: %s, %lld CVODE steps, walked %d steps; joint err = max over the %zu "
              "samples and %zu actuated joints of |q - q_reference|, stand err = the same before "
              "the first liftoff (%.2f s)\n\n",
              reference.label.c_str(), reference.row.integrator_steps, reference.row.steps,
              reference.samples.count(), reference.target.joints.size(),
              reference.target.stand_end_s);
  print_table(table.rows, duration_s);
  for (const std::string& n : table.notes) std::printf("note: %s\n", n.c_str());
  print_ratios(options, table, duration_s, out);

  out["scenario"] = options.scenario;
  out["duration_s"] = duration_s;
  out["output_interval_s"] = reference.samples.interval_s;
  out["reference"] = reference.label;
  out["reference_steps"] = reference.target.steps;
  out["initial_point_mismatch_m"] = table.mismatch_m;
  Json list = Json::array();
  for (const Row& r : table.rows) list.push_back(row_json(r, duration_s));
  out["rows"] = list;
  Json note_list = Json::array();
  for (const std::string& n : table.notes) note_list.push_back(n);
  out["notes"] = note_list;
}

int run_bench(int argc, char** argv) {
  const BenchOptions options = parse_options(argc, argv);
  Eigen::setNbThreads(1);  // one core: the measurement is per thread
  // MuJoCo prints a warning when it resets an unstable run; the rows say so instead.
  mju_user_warning = [](const char*) {};

  std::string command;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) command += ' ';
    command += argv[i];
  }
  std::printf("walk_bench: walks end to end, bipedsim and MuJoCo in one process\n");
  std::printf("command:    %s\n", command.c_str());
  if (options.integrator_table) std::printf("scenario:   %s\n", options.scenario.c_str());
  std::printf("MuJoCo %d (header %d); one thread; wall = best of %d runs (cpu = that thread's CPU "
              "time, best of the same runs)\n",
              mj_version(), mjVERSION_HEADER, options.repeats);

  Json out;
  out["command"] = command;
  out["mujoco_version"] = mj_version();
  out["repeats"] = options.repeats;
  out["joint_error_target_rad"] = kJointErrorTarget_rad;
  if (options.integrator_table) integrator_table(options, out);
  if (options.family) {
    FamilyOptions family;
    family.repeats = options.repeats;
    family.reference_rtol = options.reference_rtol;
    family.reference_atol = options.reference_atol;
    family.mujoco_integrators = options.mujoco_integrators;
    family.mujoco_dt_s = options.family_mujoco_dt_s;
    family.only = options.family_gaits;
    family.dir = std::filesystem::temp_directory_path() / "bipedsim_walk_bench_family";
    std::printf("\nthe family of gaits (planned into %s)\n", family.dir.string().c_str());
    out["family"] = run_family(family);
    PassiveFamilyOptions passive;
    passive.family = family;
    out["family_passive"] = run_passive_family(passive);
  }
  if (!options.json_path.empty()) {
    write_json_file(options.json_path, out);
    std::printf("\nwrote %s\n", options.json_path.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace bipedsim::walk_bench

int main(int argc, char** argv) {
  try {
    return bipedsim::walk_bench::run_bench(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk_bench: %s\n", e.what());
    return 2;
  }
}
