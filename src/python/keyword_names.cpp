#include "python/keyword_names.hpp"

#include <map>
#include <string>

namespace bipedsim::python {
namespace {

// Field of the options tune_* and stepinfo fill (the rigs, AutoTuneOptions, StepInfoOptions)
// -> the keyword that sets it.
const std::map<std::string, std::string>& keyword_of_field() {
  static const std::map<std::string, std::string> table = {
      {"gains", "auto="},  // every starting gain 0: nothing for auto=True to tune
      {"gains.kp", "kp="},
      {"gains.kd", "kd="},
      {"gains.ki", "ki="},
      {"ground.kp", "ground_kp="},
      {"ground.kd", "ground_kd="},
      {"ground.ki", "ground_ki="},
      {"sim.dt_s", "dt="},
      {"sim.duration_s", "duration="},
      {"sim.output_rate_hz", "rate="},
      {"sim.cvode.rtol", "rtol="},
      {"sim.cvode.atol", "atol="},
      {"mass_kg", "mass="},
      {"length_m", "length="},
      {"step_rad", "step="},
      {"torque_limit_Nm", "torque_limit="},
      {"drop_m", "drop="},
      {"force_N", "force="},
      {"push_start_s", "push_at="},
      {"coulomb_mu", "mu="},
      {"settling_threshold", "settling_threshold="},
      {"stepinfo.settling_threshold", "settling_threshold="},
      {"stepinfo.rise_low", "rise_limits="},
      {"stepinfo.rise_high", "rise_limits="},
      {"max_evaluations", "max_evals="},
      {"decades", "decades="},
      {"gain_margin", "margin="},
      {"effort_weight", "effort_weight="},
      {"rise_low", "rise_limits="},
      {"rise_high", "rise_limits="},
      {"step_time_s", "step_time="},
      {"initial", "initial="},
      {"final_value", "final="},
      {"reference", "reference="},
  };
  return table;
}

}  // namespace

InputError with_keyword_name(const InputError& e) {
  if (e.where().line != 0) return e;  // a place in a file, not a field
  const auto it = keyword_of_field().find(e.where().file);
  if (it == keyword_of_field().end()) return e;
  return InputError(SourceLocation{it->second, 0, e.where().column}, e.message());
}

}  // namespace bipedsim::python
