#include "cli/flag_names.hpp"

#include <cctype>
#include <map>

namespace bipedsim {
namespace {

// Field of the options the commands fill (tuning rigs, AutoTuneOptions, StepInfoOptions,
// OptimizeOptions, the sweep's ranges) -> the flag that sets it.
const std::map<std::string, std::string>& flag_of_field() {
  static const std::map<std::string, std::string> table = {
      // tune servo|ground|friction
      {"gains", "--auto"},  // every starting gain 0: nothing for --auto to tune
      {"gains.kp", "--kp"},
      {"gains.kd", "--kd"},
      {"gains.ki", "--ki"},
      {"ground.kp", "--ground-kp"},
      {"ground.kd", "--ground-kd"},
      {"ground.ki", "--ground-ki"},
      {"sim.dt_s", "--dt"},
      {"sim.duration_s", "--duration"},
      {"sim.output_rate_hz", "--rate"},
      {"sim.cvode.rtol", "--rtol"},
      {"sim.cvode.atol", "--atol"},
      {"mass_kg", "--mass"},
      {"length_m", "--length"},
      {"step_rad", "--step"},
      {"torque_limit_Nm", "--torque-limit"},
      {"drop_m", "--drop"},
      {"force_N", "--force"},
      {"push_start_s", "--push-at"},
      {"coulomb_mu", "--mu"},
      {"settling_threshold", "--settling-threshold"},
      {"stepinfo.settling_threshold", "--settling-threshold"},
      {"stepinfo.rise_low", "--rise-limits"},
      {"stepinfo.rise_high", "--rise-limits"},
      {"max_evaluations", "--max-evals"},  // tune --auto and optimize
      {"decades", "--decades"},
      {"effort_weight", "--effort-weight"},
      {"gain_margin", "--margin"},
      // stepinfo
      {"rise_low", "--rise-limits"},
      {"rise_high", "--rise-limits"},
      {"step_time_s", "--step-time"},
      {"initial", "--initial"},
      {"final_value", "--final"},
      {"reference", "--reference"},
      // sweep and optimize
      {"ranges", "--vary"},
      {"variants", "--vary"},
      {"variants.keys", "--vary"},
      {"count", "--random"},
      {"minimize", "--minimize"},
      {"requirements", "--require"},
      {"local_searches", "--searches"},
      {"algorithm", "--algorithm"},
      // gait (GaitParameters; step_time_s is above)
      {"step_length_m", "--step-length"},
      {"clearance_m", "--clearance"},
      {"steps", "--steps"},
      {"double_support_s", "--double-support"},
      {"hip_lowering_m", "--hip-lowering"},
      {"torso_lean_rad", "--lean"},
      {"drop_height_m", "--drop"},
      {"stand_time_s", "--stand-time"},
      {"landing_height_m", "--landing-height"},
      {"stance_compression_m", "--compression"},
      {"signal_lead_s", "--signal-lead"},
      {"signal_off_delay_s", "--signal-off-delay"},
      {"hip_start_m", "--hip-start"},
      {"hip_end_m", "--hip-end"},
      {"toe_roll_rad", "--toe-roll"},
      {"first_swing_foot", "--first-foot"},
  };
  return table;
}

// Whether c can be part of a field's name.
bool in_name(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }

// `text` with every field name of the table that holds an underscore (so no plain word is
// taken for one) said as its flag.
std::string flags_in(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (!in_name(text[i]) || (i > 0 && in_name(text[i - 1]))) {
      out += text[i++];
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && in_name(text[end])) ++end;
    std::string word = text.substr(i, end - i);
    while (!word.empty() && word.back() == '.') word.pop_back();  // a sentence's full stop
    if (word.empty()) {
      out += text[i++];
      continue;
    }
    const auto it = flag_of_field().find(word);
    const bool field = it != flag_of_field().end() && word.find('_') != std::string::npos;
    out += field ? it->second : word;
    i += word.size();
  }
  return out;
}

}  // namespace

InputError with_flag_name(const InputError& e) {
  const std::string& where = e.where().file;
  if (e.where().line != 0) return e;  // a place in a file, not a field
  const std::size_t space = where.find(' ');
  const auto it = flag_of_field().find(where.substr(0, space));
  if (it == flag_of_field().end()) return e;
  const std::string rest = space == std::string::npos ? "" : where.substr(space);
  return InputError(SourceLocation{it->second + rest, e.where().line, e.where().column},
                    e.message());
}

InputError with_flag_names(const InputError& e) {
  const InputError located = with_flag_name(e);
  if (located.where().line != 0) return located;
  return InputError(located.where(), flags_in(located.message()));
}

std::function<int()> speaking_flags(std::function<int()> action, bool in_messages) {
  return [action = std::move(action), in_messages] {
    try {
      return action();
    } catch (const InputError& e) {
      throw in_messages ? with_flag_names(e) : with_flag_name(e);
    }
  };
}

}  // namespace bipedsim
