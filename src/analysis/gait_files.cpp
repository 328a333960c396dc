#include "analysis/gait.hpp"

// The files of a gait: its parameters by name, the trajectory CSV (with the parameter block that
// read_gait_parameters reads back) and the scenario YAML that runs it.
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace bipedsim {

namespace {
using P = GaitParameters;
// The order and the line breaks of the CSV's parameter block (paper_walk.csv has these bytes).
constexpr std::array kGaitParameterFields{
    GaitParameterField{"step_length_m", &P::step_length_m},
    GaitParameterField{"step_time_s", &P::step_time_s},
    GaitParameterField{"clearance_m", &P::clearance_m},
    GaitParameterField{"steps", nullptr, &P::steps},
    GaitParameterField{"stand_time_s", &P::stand_time_s},
    GaitParameterField{"drop_height_m", &P::drop_height_m, nullptr, true},
    GaitParameterField{"shift_time_s", &P::shift_time_s},
    GaitParameterField{"first_hip_start_m", &P::first_hip_start_m},
    GaitParameterField{"double_support_s", &P::double_support_s},
    GaitParameterField{"hip_lowering_m", &P::hip_lowering_m, nullptr, true},
    GaitParameterField{"torso_lean_rad", &P::torso_lean_rad},
    GaitParameterField{"stance_compression_m", &P::stance_compression_m},
    GaitParameterField{"landing_height_m", &P::landing_height_m},
    GaitParameterField{"hip_start_m", &P::hip_start_m, nullptr, true},
    GaitParameterField{"hip_end_m", &P::hip_end_m},
    GaitParameterField{"hip_speed_ratio", &P::hip_speed_ratio},
    GaitParameterField{"signal_lead_s", &P::signal_lead_s},
    GaitParameterField{"signal_off_delay_s", &P::signal_off_delay_s},
    GaitParameterField{"stop_time_s", &P::stop_time_s, nullptr, true},
    GaitParameterField{"settle_time_s", &P::settle_time_s},
    GaitParameterField{"keyframe_interval_s", &P::keyframe_interval_s},
    GaitParameterField{"min_knee_rad", &P::min_knee_rad},
    GaitParameterField{"toe_roll_rad", &P::toe_roll_rad, nullptr, true, true},
};
}  // namespace

std::span<const GaitParameterField> gait_parameter_fields() { return kGaitParameterFields; }

const GaitParameterField* find_gait_parameter(std::string_view name) {
  for (const GaitParameterField& field : kGaitParameterFields)
    if (name == field.name) return &field;
  return nullptr;
}

std::string gait_parameter_names() {
  std::string names;
  for (const GaitParameterField& field : kGaitParameterFields)
    names += (names.empty() ? "" : ", ") + std::string(field.name);
  return names;
}

double gait_parameter(const GaitParameters& p, const GaitParameterField& field) {
  return field.whole ? static_cast<double>(p.*field.whole) : p.*field.real;
}

void set_gait_parameter(GaitParameters& p, const GaitParameterField& field, double value) {
  if (!field.whole) {
    p.*field.real = value;
    return;
  }
  // make_gait checks the range; out of int's range is already too many (or too few) steps.
  const double rounded = std::round(value);
  p.*field.whole = std::isfinite(rounded) && std::abs(rounded) < 1e9 ? static_cast<int>(rounded)
                                                                     : -1;
}

std::optional<GaitParameters> read_gait_parameters(const std::filesystem::path& trajectory_csv) {
  std::ifstream in(trajectory_csv);
  if (!in)
    throw InputError(fmt::format("cannot read the trajectory file '{}'", trajectory_csv.string()));
  const std::string where = trajectory_csv.string();
  // The block: "# parameters: name value ..." and the comment lines after it that go on with
  // "#   name value ...", up to the first line that does not.
  std::string line, words;
  bool in_block = false;
  while (std::getline(in, line)) {
    const std::string head = "# parameters:";
    if (!in_block && line.rfind(head, 0) == 0) {
      in_block = true;
      words = line.substr(head.size());
    } else if (in_block && line.rfind("#   ", 0) == 0 && line.size() > 4 && line[4] != ' ') {
      words.append(" ").append(line, 1);  // (not " " + ...: GCC 12 warns -Wrestrict)
    } else if (in_block || line.empty() || line[0] != '#') {
      break;  // the block ended, or the comments did without one
    }
  }
  if (!in_block) return std::nullopt;
  GaitParameters p;
  std::vector<bool> seen(kGaitParameterFields.size(), false);
  std::istringstream tokens(words);
  std::string name, value;
  while (tokens >> name) {
    const GaitParameterField* field = find_gait_parameter(name);
    if (!field)
      throw InputError(fmt::format("{}: '# parameters:' names '{}', expected one of {}", where,
                                   name, gait_parameter_names()));
    if (!(tokens >> value))
      throw InputError(fmt::format("{}: '# parameters:' gives no value for {}", where, name));
    std::size_t used = 0;
    double number = 0.0;
    try {
      number = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || !std::isfinite(number))
      throw InputError(fmt::format("{}: '# parameters:' gives {} = '{}', expected a number",
                                   where, name, value));
    set_gait_parameter(p, *field, number);
    seen[static_cast<std::size_t>(field - kGaitParameterFields.data())] = true;
  }
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i] && !kGaitParameterFields[i].optional)
      throw InputError(fmt::format("{}: '# parameters:' has no {} (bipedsim gait writes them all)",
                                   where, kGaitParameterFields[i].name));
  return p;
}

std::string trajectory_csv(const Gait& gait) {
  const GaitParameters& p = gait.parameters;
  std::ostringstream os;
  os << "# The paper's walk (its figure 5, A-H), made by bipedsim's gait generator (make_gait,\n"
        "# src/analysis/gait.hpp). Piecewise-linear joint keyframes, tracked open loop by the\n"
        "# paper's PID servos; see docs/walking.md.\n";
  os << "# parameters:";
  for (const GaitParameterField& field : gait_parameter_fields())
    if (!field.optional || gait_parameter(p, field) != 0.0)
      os << (field.starts_line ? "\n#  " : "") << " " << field.name << " "
         << (field.whole ? fmt::format("{}", p.*field.whole) : fmt::format("{}", p.*field.real));
  os << "\n";
  os << "# The scenario that runs it:\n";
  os << fmt::format("#   initial q: z_hip = {} m (drop {} m), everything else 0\n",
                    gait.initial_q[gait.base_z], p.drop_height_m);
  os << fmt::format("#   duration_s: {}\n", gait.duration_s);
  os << "#   contact-signal events (time_s, foot, on):\n";
  for (const auto& e : gait.events)
    os << fmt::format("#     {:.4f}, {}, {}\n", e.time_s, gait.foot_names.at(e.foot),
                      e.on ? "on" : "off");
  os << "# units: rad\n# interpolation: linear\ntime";
  for (const auto& j : gait.joints) os << "," << j;
  os << "\n";
  for (size_t k = 0; k < gait.time_s.size(); ++k) {
    os << fmt::format("{:.4f}", gait.time_s[k]);
    for (double v : gait.rows[k]) os << fmt::format(",{:.6f}", v);
    os << "\n";
  }
  return os.str();
}

void write_trajectory_csv(const Gait& gait, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(fmt::format("cannot write the trajectory file '{}'", path));
  out << trajectory_csv(gait);
  if (!out) throw InputError(fmt::format("writing the trajectory file '{}' failed", path));
}

std::string gait_scenario_yaml(const Model& model, const Gait& gait, const std::string& name,
                               const std::string& model_file,
                               const std::string& trajectory_file) {
  const GaitParameters& p = gait.parameters;
  const auto& coords = model.coordinate_names();
  std::ostringstream os;
  os << fmt::format(
      "# The paper's walk (its figure 5, A-H), made by `bipedsim gait` (src/analysis/gait.hpp):\n"
      "# A the robot drops {} m, B stands, C the {} foot's contact signal goes off and its leg\n"
      "# swings while the stance ankle tips the robot forward, D it lands (the signal back on\n"
      "# {} s before), E it is the pivot, F-H the same mirrored; {} steps of {} m in {} s each.\n"
      "# Only the paper's control acts: PID servos tracking {} (piecewise linear,\n"
      "# planned offline on the model's kinematics), the PID ground and friction, the signals.\n"
      "#   bipedsim run {}.yaml     (summary.json has the walk: steps, distance, first-step torques)\n",
      p.drop_height_m, gait.foot_names.at(gait.steps.front().swing_foot), p.signal_lead_s,
      p.steps, p.step_length_m, p.step_time_s, trajectory_file, name);
  os << "name: " << name << "\n";
  os << fmt::format("description: The paper's walk, {} steps of {} m every {} s (bipedsim gait).\n",
                    p.steps, p.step_length_m, p.step_time_s);
  os << "model: " << model_file << "\n";
  os << fmt::format("duration_s: {}\n", gait.duration_s);
  os << "# No integrator named: the default, rosenbrock2 with error control (docs/scenario_format.md);\n"
        "# the reference is --set 'integrator={type: cvode, rtol: 1.0e-10, atol: 1.0e-12}'.\n"
        "output: {rate_hz: 1000}\n";
  os << "initial:\n  q:\n";
  for (int i = 0; i < gait.initial_q.size(); ++i)
    if (gait.initial_q[i] != 0.0)
      os << fmt::format("    {}: {:.9g}\n", coords[static_cast<std::size_t>(i)], gait.initial_q[i]);
  os << "trajectory: {file: " << trajectory_file << ", interpolation: linear}\n";
  os << "servos:\n  gains: {kp: 241, kd: 110, ki: 55}   # the paper's (the default, written out)\n";
  os << "ground:\n  mode: paper\n";
  os << "# The contact signals: off at each liftoff (C, F), on again shortly before the planned\n"
        "# touchdown (D, G) so the ground catches the foot where it lands.\n";
  os << "events:\n";
  for (const auto& e : gait.events)
    os << fmt::format("  - {{time_s: {:.4f}, foot: {}, contact: {}}}\n", e.time_s,
                      gait.foot_names.at(e.foot), e.on ? "on" : "off");
  os << "fall: {min_hip_height_m: 0.6, max_pitch_rad: 0.5}\n";
  return os.str();
}

GaitFiles write_gait_files(const Model& model, const Gait& gait,
                           const std::filesystem::path& model_file,
                           const std::filesystem::path& dir, const std::string& name) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(fmt::format("cannot make the folder '{}': {}", dir.string(), ec.message()));
  GaitFiles files;
  files.scenario = dir / (name + ".yaml");
  files.trajectory = dir / (name + ".csv");
  // The scenario names its model relative to its own folder when both sit in one tree (so the
  // tree can move: examples/scenarios -> ../models), else by its absolute path.
  const std::filesystem::path model_abs = std::filesystem::weakly_canonical(model_file);
  const std::filesystem::path dir_abs = std::filesystem::weakly_canonical(dir);
  std::filesystem::path model_ref = model_abs;
  const auto top = [](const std::filesystem::path& p) {
    auto it = p.begin();
    return std::distance(p.begin(), p.end()) > 1 ? *++it : std::filesystem::path();
  };
  if (top(model_abs) == top(dir_abs)) {
    const std::filesystem::path rel = std::filesystem::relative(model_abs, dir_abs, ec);
    if (!ec && !rel.empty()) model_ref = rel;
  }
  write_trajectory_csv(gait, files.trajectory.string());
  const std::string yaml = gait_scenario_yaml(model, gait, name, model_ref.generic_string(),
                                              files.trajectory.filename().string());
  std::ofstream out(files.scenario);
  out << yaml;
  out.close();
  if (!out)
    throw InputError(fmt::format("writing the scenario file '{}' failed", files.scenario.string()));
  return files;
}

}  // namespace bipedsim
