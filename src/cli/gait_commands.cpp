#include "cli/gait_commands.hpp"

#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "analysis/gait.hpp"
#include "cli/examples_folder.hpp"
#include "cli/flag_names.hpp"
#include "cli/model_warnings.hpp"
#include "core/input_error.hpp"
#include "model/model.hpp"
#include "report/results_folder.hpp"

namespace bipedsim {
namespace {

struct GaitArgs {
  std::string model;  // empty: the paper's biped
  std::string out;
  std::string name;  // empty: the output folder's name
  bool force = false;
  GaitParameters p;
};

// The paper's biped: examples/models/paper_biped.yaml of a checkout, an installed copy or the
// source tree (examples_file).
std::filesystem::path paper_model_file() { return examples_file("models/paper_biped.yaml"); }

// The plan's name (its files', its scenario's, and so its results folder's): --name, else the
// output folder's own name ("walk" for a folder such as "." that has none).
std::string plan_name(const GaitArgs& args) {
  if (!args.name.empty()) return args.name;
  std::filesystem::path out = std::filesystem::path(args.out).lexically_normal();
  if (!out.has_filename()) out = out.parent_path();  // "mywalk/" is the folder mywalk
  const std::string folder = out.filename().string();
  return folder.empty() || folder == "." || folder == ".." ? "walk" : folder;
}

int cmd_gait(const GaitArgs& args) {
  const std::filesystem::path model_file =
      args.model.empty() ? paper_model_file() : std::filesystem::path(args.model);
  const Model model = load_model_saying_warnings(model_file.string());
  const std::string name = plan_name(args);
  check_results_folder(args.out, {name + ".yaml", name + ".csv"}, args.force,
                       "the files of an earlier plan");
  const Gait gait = make_gait(model, args.p);
  const GaitFiles files = write_gait_files(model, gait, model_file, args.out, name);
  const GaitStep& last = gait.steps.back();
  fmt::print("{}: {} steps of {} m every {} s, {} keyframes, {} contact-signal events, "
             "{:.4g} s to run\n  wrote {} and {}\n  planned: first liftoff at {:.4g} s, last "
             "touchdown at {:.4g} s, the feet end at x = {:.4g} m\n  run it: bipedsim run {}\n",
             name, args.p.steps, args.p.step_length_m, args.p.step_time_s,
             gait.time_s.size(), gait.events.size(), gait.duration_s, files.scenario.string(),
             files.trajectory.string(), gait.walk_start_s, last.touchdown_s, last.to_x_m,
             files.scenario.string());
  return 0;
}

}  // namespace

void register_gait_command(CLI::App& app, std::function<void(std::function<int()>)> set_action) {
  auto args = std::make_shared<GaitArgs>();
  GaitParameters& p = args->p;
  auto* cmd = app.add_subcommand(
      "gait",
      "Plan a walk on a biped's kinematics: write DIR/NAME.csv (piecewise-linear joint angles)\n"
      "and DIR/NAME.yaml (the scenario: drop, stand, then the steps, with contact-signal events)");
  cmd->add_option("--model,-m", args->model,
                  "Biped model file (YAML); default: the paper's, examples/models/paper_biped.yaml")
      ->type_name("FILE");
  cmd->add_option("-o,--out", args->out, "Output folder")->type_name("DIR")->required();
  cmd->add_option("--name", args->name,
                  "The plan's name: its files NAME.yaml and NAME.csv, the scenario's name (and so\n"
                  "its results folder, results/NAME); default: the output folder's name");
  cmd->add_flag("--force", args->force,
                "Overwrite NAME.yaml and NAME.csv of an earlier plan in the output folder");
  cmd->add_option("--step-length", p.step_length_m, "Step length, m")->capture_default_str();
  cmd->add_option("--step-time", p.step_time_s, "Time of one step (single + double support), s")
      ->capture_default_str();
  cmd->add_option("--clearance", p.clearance_m, "Swing sole height at mid-swing, m")
      ->capture_default_str();
  cmd->add_option("--steps", p.steps, "Number of steps")->capture_default_str();
  cmd->add_option("--double-support", p.double_support_s, "Double support per step, s")
      ->capture_default_str();
  cmd->add_option("--hip-lowering", p.hip_lowering_m,
                  "Walking hip height below the standing height, m")
      ->capture_default_str();
  cmd->add_option("--lean", p.torso_lean_rad, "Forward lean of pelvis and torso, rad")
      ->capture_default_str();
  cmd->add_option("--drop", p.drop_height_m, "Initial sole height above the ground, m")
      ->capture_default_str();
  cmd->add_option("--stand-time", p.stand_time_s, "Time from the drop to the first motion, s")
      ->capture_default_str();
  cmd->add_option("--landing-height", p.landing_height_m,
                  "Swing sole height aimed at the planned touchdown, m")
      ->capture_default_str();
  cmd->add_option("--compression", p.stance_compression_m,
                  "Planted soles commanded this far into the ground, m")
      ->capture_default_str();
  cmd->add_option("--signal-lead", p.signal_lead_s,
                  "Swing foot's contact signal on this long before the planned touchdown, s")
      ->capture_default_str();
  cmd->add_option("--signal-off-delay", p.signal_off_delay_s,
                  "Stance foot's signal off this long after single support starts, s")
      ->capture_default_str();
  cmd->add_option("--hip-start", p.hip_start_m,
                  "Hip x over the stance ankle when single support starts, m")
      ->capture_default_str();
  cmd->add_option("--hip-end", p.hip_end_m, "... and when it ends, m")->capture_default_str();
  cmd->add_option("--toe-roll", p.toe_roll_rad,
                  "Ankle push-off: the trailing foot rolls onto its toe by this angle (heel up,\n"
                  "about its front contact point), from a quarter of single support before the\n"
                  "other foot lands to its own liftoff, unloaded at the end; flat again by\n"
                  "mid-swing. 0: the feet stay flat; the slow gait walks with 0.05, rad")
      ->capture_default_str();
  cmd->add_option("--first-foot", p.first_swing_foot,
                  "Foot that steps first: 0 the model's first foot (foot_l), 1 the other")
      ->capture_default_str();
  cmd->footer(
      "Every other parameter (GaitParameters in src/analysis/gait.hpp) keeps its default; the\n"
      "CSV's comment block lists them all. Edit the CSV freely: the scenario only names it.\n"
      "docs/walking.md explains the plan and how the defaults were found.");
  // The planner's messages name its parameters (step_length_m): said as their flags.
  cmd->callback([args, set_action] {
    set_action(speaking_flags([args] { return cmd_gait(*args); }, true));
  });
}

}  // namespace bipedsim
