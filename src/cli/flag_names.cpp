#include "cli/flag_names.hpp"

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
  };
  return table;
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

std::function<int()> speaking_flags(std::function<int()> action) {
  return [action = std::move(action)] {
    try {
      return action();
    } catch (const InputError& e) {
      throw with_flag_name(e);
    }
  };
}

}  // namespace bipedsim
