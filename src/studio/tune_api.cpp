#include "studio/tune_api.hpp"

#include <set>
#include <string>

#include <fmt/format.h>

#include "analysis/frequency_response.hpp"
#include "analysis/tuning_json.hpp"
#include "core/input_error.hpp"
#include "report/figure_data.hpp"
#include "studio/request_checks.hpp"

namespace bipedsim::studio {
namespace {

// The fields of a request's object, each taken once; finish() refuses what nothing took.
class Fields {
 public:
  explicit Fields(const Json& body) : body_(body) {}

  const Json* take(const std::string& key) {
    taken_.insert(key);
    const auto it = body_.find(key);
    return it == body_.end() || it->is_null() ? nullptr : &*it;
  }
  void number(const std::string& key, double& out) {
    if (const Json* v = take(key)) out = as_number(key, *v);
  }
  void number(const std::string& key, std::optional<double>& out) {
    if (const Json* v = take(key)) out = as_number(key, *v);
  }
  void integer(const std::string& key, int& out) {
    if (const Json* v = take(key)) {
      if (!v->is_number_integer()) throw Refusal(400, fmt::format("{}: expected an integer", key));
      out = v->get<int>();
    }
  }
  void text(const std::string& key, std::string& out) {
    if (const Json* v = take(key)) {
      if (!v->is_string()) throw Refusal(400, fmt::format("{}: expected a string", key));
      out = v->get<std::string>();
    }
  }
  void flag(const std::string& key, bool& out) {
    if (const Json* v = take(key)) {
      if (!v->is_boolean()) throw Refusal(400, fmt::format("{}: expected true or false", key));
      out = v->get<bool>();
    }
  }
  /// Whether `key` was given (and taken now).
  bool given(const std::string& key) { return take(key) != nullptr; }
  void finish() const {
    for (auto it = body_.begin(); it != body_.end(); ++it)
      if (!taken_.count(it.key())) {
        std::string known;
        for (const auto& k : taken_) known += (known.empty() ? "" : ", ") + k;
        throw Refusal(400, fmt::format("unknown field '{}'; expected one of: {}", it.key(), known));
      }
  }

 private:
  static double as_number(const std::string& key, const Json& v) {
    if (!v.is_number()) throw Refusal(400, fmt::format("{}: expected a number", key));
    return v.get<double>();
  }
  const Json& body_;
  std::set<std::string> taken_;
};

void take_gains(Fields& f, PidGains& g) {
  f.number("kp", g.kp);
  f.number("kd", g.kd);
  f.number("ki", g.ki);
}

void take_integration(Fields& f, RigIntegration& sim) {
  std::string integrator(to_string(sim.integrator));
  f.text("integrator", integrator);
  sim.integrator = parse_integrator_kind(integrator);
  f.number("dt", sim.dt_s);
  f.number("duration", sim.duration_s);
  f.number("rate", sim.output_rate_hz);
  f.number("rtol", sim.cvode.rtol);
  f.number("atol", sim.cvode.atol);
  const double steps = sim.duration_s / sim.dt_s;
  if (sim.dt_s > 0.0 && steps > kMaxTuneSteps)
    throw Refusal(400, fmt::format("duration / dt is {:.4g} steps; the studio runs at most {:.4g} "
                                   "a tune request", steps, kMaxTuneSteps));
}

template <class R>
void take_common(Fields& f, R& request) {
  take_integration(f, request.rig.sim);
  bool automatic = false;
  AutoTuneOptions tune;
  f.flag("auto", automatic);
  f.integer("max_evals", tune.max_evaluations);
  f.number("effort_weight", tune.effort_weight);
  f.number("decades", tune.decades);
  f.number("margin", tune.gain_margin);
  if (tune.max_evaluations > kMaxTuneEvaluations)
    throw Refusal(400, fmt::format("max_evals is {}; the studio allows at most {}",
                                   tune.max_evaluations, kMaxTuneEvaluations));
  if (automatic) request.automatic = tune;
  f.integer("max_points", request.max_points);
  if (request.max_points < 4 || request.max_points > kMaxLogPoints)
    throw Refusal(400, fmt::format("max_points: expected an integer from 4 to {}", kMaxLogPoints));
  f.finish();
}

TuneRequest servo_request(Fields& f) {
  RigRequest<ServoRig, ServoRequirements> r;
  take_gains(f, r.rig.gains);
  f.number("mass", r.rig.mass_kg);
  f.number("length", r.rig.length_m);
  f.number("step", r.rig.step_rad);
  f.number("torque_limit", r.rig.torque_limit_Nm);
  std::string rise_limits = "0.1,0.9";
  f.text("rise_limits", rise_limits);
  const auto [low, high] = parse_rise_limits(rise_limits, "rise_limits");
  r.rig.stepinfo.rise_low = low;
  r.rig.stepinfo.rise_high = high;
  f.number("settling_threshold", r.rig.stepinfo.settling_threshold);
  f.number("max_overshoot", r.requirements.max_overshoot_pct);
  f.number("max_settling", r.requirements.max_settling_s);
  f.number("max_rise", r.requirements.max_rise_s);
  f.number("max_sse", r.requirements.max_steady_state_error_rad);
  f.number("max_torque", r.requirements.max_torque_Nm);
  take_common(f, r);
  return r;
}

// The paper's requirements unless any requirement field is given (as the command's).
TuneRequest ground_request(Fields& f, const Json& body) {
  RigRequest<GroundRig, GroundRequirements> r;
  take_gains(f, r.rig.gains);
  f.number("mass", r.rig.mass_kg);
  f.number("drop", r.rig.drop_m);
  std::string mode = "paper";
  f.text("ground_mode", mode);
  r.rig.mode = parse_ground_mode(mode);
  f.number("settling_threshold", r.rig.settling_threshold);
  if (body.contains("max_sink") || body.contains("no_bounce") || body.contains("max_settling")) {
    f.number("max_sink", r.requirements.max_sink_m);
    f.flag("no_bounce", r.requirements.no_bounce);
    f.number("max_settling", r.requirements.max_settling_s);
  } else {
    r.requirements = GroundRequirements::paper();
  }
  take_common(f, r);
  return r;
}

TuneRequest friction_request(Fields& f, const Json& body) {
  RigRequest<FrictionRig, FrictionRequirements> r;
  take_gains(f, r.rig.gains);
  f.number("ground_kp", r.rig.ground.kp);
  f.number("ground_kd", r.rig.ground.kd);
  f.number("ground_ki", r.rig.ground.ki);
  f.number("mass", r.rig.mass_kg);
  f.number("force", r.rig.force_N);
  f.number("push_at", r.rig.push_start_s);
  f.number("mu", r.rig.coulomb_mu);
  f.number("settling_threshold", r.rig.settling_threshold);
  if (body.contains("max_slide") || body.contains("max_final_slide") || body.contains("max_settling")) {
    f.number("max_slide", r.requirements.max_slide_m);
    f.number("max_final_slide", r.requirements.max_final_slide_m);
    f.number("max_settling", r.requirements.max_settling_s);
  } else {
    r.requirements = FrictionRequirements::paper();
  }
  take_common(f, r);
  return r;
}

// One column's values at `rows` (all rows when empty).
Json column_json(const std::vector<double>& v, const std::vector<std::size_t>& rows) {
  Json values = Json::array();
  auto& array = values.get_ref<Json::array_t&>();
  array.reserve(rows.empty() ? v.size() : rows.size());
  if (rows.empty()) {
    for (const double x : v) array.push_back(number_or_null(x));
  } else {
    for (const std::size_t r : rows) array.push_back(number_or_null(v[r]));
  }
  return values;
}

Json response_json(const ResponseTable& response, const std::string& value_column, int max_points) {
  const std::vector<double>& time = response.column("time_s");
  const std::vector<std::vector<double>> series(response.values.begin() + 1, response.values.end());
  // rows_to_draw keeps at most 2 + 2 S rows a bin (S series): at most max_points rows.
  const int bins = std::max(1, max_points / static_cast<int>(2 + 2 * series.size()));
  const std::vector<std::size_t> rows = rows_to_draw(time, series, bins);
  Json j;
  j["value_column"] = value_column;
  j["time_s"] = column_json(time, rows);
  j["value"] = column_json(response.column(value_column), rows);
  for (std::size_t c = 1; c < response.columns.size(); ++c)
    j[response.columns[c]] = column_json(response.values[c], rows);
  return j;
}

}  // namespace

TuneRequest parse_tune_request(std::string_view rig, const Json& body) {
  Fields fields(body);
  try {
    if (rig == "servo") return servo_request(fields);
    if (rig == "ground") return ground_request(fields, body);
    if (rig == "friction") return friction_request(fields, body);
  } catch (const InputError& e) {  // parse_rise_limits, parse_ground_mode, the integrator's name
    throw Refusal(400, e.what());
  }
  throw Refusal(404, fmt::format("no rig '{}'; expected servo, ground or friction", rig));
}

Json columns_json(const CsvTable& table, const std::vector<std::size_t>& rows) {
  Json j = Json::object();
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    j[table.columns[c]] = column_json(table.values[c], rows);
  return j;
}

Json run_tune_request(const TuneRequest& request, const AutoTuneControl& control) {
  if (const auto* servo = std::get_if<0>(&request)) {
    const auto run = run_or_tune(servo->rig, servo->requirements, servo->automatic, control);
    const FrequencyResponse freq = servo_frequency_response(run.rig);
    Json j = tune_json(run, servo->requirements, freq);
    j["response"] = response_json(run.result.response, "angle_rad", servo->max_points);
    j["bode"] = columns_json(bode_table(freq));
    return j;
  }
  if (const auto* ground = std::get_if<1>(&request)) {
    const auto run = run_or_tune(ground->rig, ground->requirements, ground->automatic, control);
    Json j = tune_json(run, ground->requirements);
    j["response"] = response_json(run.result.response, "height_m", ground->max_points);
    return j;
  }
  const auto& friction = std::get<2>(request);
  const auto run = run_or_tune(friction.rig, friction.requirements, friction.automatic, control);
  Json j = tune_json(run, friction.requirements);
  j["response"] = response_json(run.result.response, "slide_m", friction.max_points);
  return j;
}

}  // namespace bipedsim::studio
