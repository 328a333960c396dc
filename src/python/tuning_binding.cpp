// The paper's PID tuning rigs (`bipedsim tune servo|ground|friction`) and stepinfo. The keywords
// are the command's options with '-' written '_' (--max-overshoot: max_overshoot); a bad value's
// message names its keyword ("step=: ...", python/keyword_names). The dict returned is the
// command's --json output plus the response as NumPy arrays.
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "analysis/auto_tune.hpp"
#include "analysis/frequency_response.hpp"
#include "analysis/step_response.hpp"
#include "analysis/tuning_json.hpp"
#include "python/bindings.hpp"
#include "python/convert.hpp"
#include "python/keyword_names.hpp"

namespace bipedsim::python {
namespace {

void take_gains(Keywords& k, PidGains& gains, const char* kp = "kp", const char* kd = "kd",
                const char* ki = "ki") {
  k.number(kp, gains.kp);
  k.number(kd, gains.kd);
  k.number(ki, gains.ki);
}

void take_integration(Keywords& k, RigIntegration& sim) {
  std::string integrator(to_string(sim.integrator));
  k.text("integrator", integrator);
  sim.integrator = parse_integrator_kind(integrator);
  k.number("dt", sim.dt_s);
  k.number("duration", sim.duration_s);
  k.number("rate", sim.output_rate_hz);
  k.number("rtol", sim.cvode.rtol);
  k.number("atol", sim.cvode.atol);
}

struct AutoKeywords {
  bool enabled = false;
  AutoTuneOptions tune;
  std::optional<AutoTuneOptions> requested() const {
    return enabled ? std::optional(tune) : std::nullopt;
  }
};

AutoKeywords take_auto(Keywords& k) {
  AutoKeywords a;
  k.flag("auto", a.enabled);
  k.integer("max_evals", a.tune.max_evaluations);
  k.number("effort_weight", a.tune.effort_weight);
  k.number("decades", a.tune.decades);
  k.number("margin", a.tune.gain_margin);
  return a;
}

py::dict as_dict(const Json& j) { return to_python(j); }

py::dict table_dict(const ResponseTable& t) { return columns_to_dict(t.columns, t.values); }

py::dict tune_servo(const py::kwargs& kwargs) {
  Keywords k(kwargs, "tune_servo");
  ServoRig rig;
  take_gains(k, rig.gains);
  k.number("mass", rig.mass_kg);
  k.number("length", rig.length_m);
  k.number("step", rig.step_rad);
  k.number("torque_limit", rig.torque_limit_Nm);
  std::string rise_limits = "0.1,0.9";
  k.pair_text("rise_limits", rise_limits);
  k.number("settling_threshold", rig.stepinfo.settling_threshold);
  take_integration(k, rig.sim);
  ServoRequirements req;
  k.number("max_overshoot", req.max_overshoot_pct);
  k.number("max_settling", req.max_settling_s);
  k.number("max_rise", req.max_rise_s);
  k.number("max_sse", req.max_steady_state_error_rad);
  k.number("max_torque", req.max_torque_Nm);
  const AutoKeywords automatic = take_auto(k);
  k.finish();
  const auto [low, high] = parse_rise_limits(rise_limits, "rise_limits=");
  rig.stepinfo.rise_low = low;
  rig.stepinfo.rise_high = high;

  RigRun<ServoRig, ServoRigResult> run;
  {
    py::gil_scoped_release release;
    run = run_or_tune(rig, req, automatic.requested());
  }
  const FrequencyResponse freq = servo_frequency_response(run.rig);
  py::dict d = as_dict(tune_json(run, req, freq));
  d["response"] = table_dict(run.result.response);
  d["bode"] = table_dict(bode_table(freq));
  return d;
}

py::dict tune_ground(const py::kwargs& kwargs) {
  Keywords k(kwargs, "tune_ground");
  GroundRig rig;
  take_gains(k, rig.gains);
  k.number("mass", rig.mass_kg);
  k.number("drop", rig.drop_m);
  std::string mode(to_string(rig.mode));
  k.text("ground_mode", mode);
  rig.mode = parse_ground_mode(mode);
  k.number("settling_threshold", rig.settling_threshold);
  take_integration(k, rig.sim);
  // The paper's requirements unless any is given; then exactly those (as the CLI).
  GroundRequirements req = GroundRequirements::paper();
  if (k.has("max_sink") || k.has("no_bounce") || k.has("max_settling")) req = GroundRequirements{};
  k.number("max_sink", req.max_sink_m);
  k.flag("no_bounce", req.no_bounce);
  k.number("max_settling", req.max_settling_s);
  const AutoKeywords automatic = take_auto(k);
  k.finish();

  RigRun<GroundRig, GroundRigResult> run;
  {
    py::gil_scoped_release release;
    run = run_or_tune(rig, req, automatic.requested());
  }
  py::dict d = as_dict(tune_json(run, req));
  d["response"] = table_dict(run.result.response);
  return d;
}

py::dict tune_friction(const py::kwargs& kwargs) {
  Keywords k(kwargs, "tune_friction");
  FrictionRig rig;
  take_gains(k, rig.gains);
  take_gains(k, rig.ground, "ground_kp", "ground_kd", "ground_ki");
  k.number("mass", rig.mass_kg);
  k.number("force", rig.force_N);
  k.number("push_at", rig.push_start_s);
  k.number("mu", rig.coulomb_mu);
  k.number("settling_threshold", rig.settling_threshold);
  take_integration(k, rig.sim);
  FrictionRequirements req = FrictionRequirements::paper();
  if (k.has("max_slide") || k.has("max_final_slide") || k.has("max_settling"))
    req = FrictionRequirements{};
  k.number("max_slide", req.max_slide_m);
  k.number("max_final_slide", req.max_final_slide_m);
  k.number("max_settling", req.max_settling_s);
  const AutoKeywords automatic = take_auto(k);
  k.finish();

  RigRun<FrictionRig, FrictionRigResult> run;
  {
    py::gil_scoped_release release;
    run = run_or_tune(rig, req, automatic.requested());
  }
  py::dict d = as_dict(tune_json(run, req));
  d["response"] = table_dict(run.result.response);
  return d;
}

py::dict stepinfo(const py::handle& t_in, const py::handle& y_in, const py::kwargs& kwargs) {
  const VecX t = to_vector(t_in, "t", py::len(t_in), "the sample times");
  const VecX y = to_vector(y_in, "y", t.size(), "one response value per sample time");
  Keywords k(kwargs, "stepinfo");
  StepInfoOptions o;
  std::string rise_limits = "0.1,0.9";
  k.pair_text("rise_limits", rise_limits);
  k.number("settling_threshold", o.settling_threshold);
  k.number("reference", o.reference);
  k.number("step_time", o.step_time_s);
  k.number("initial", o.initial);
  k.number("final", o.final_value);
  k.finish();
  const auto [low, high] = parse_rise_limits(rise_limits, "rise_limits=");
  o.rise_low = low;
  o.rise_high = high;
  validate(o);
  return as_dict(to_json(step_info({t.data(), static_cast<std::size_t>(t.size())},
                                   {y.data(), static_cast<std::size_t>(y.size())}, o)));
}

}  // namespace

void bind_tuning(py::module_& m) {
  m.def("tune_servo",
        [](const py::kwargs& k) { return speaking_keywords([&] { return tune_servo(k); }); },
        "The servo rig (`bipedsim tune servo`): a pendulum's joint servo stepped by `step` rad. "
        "Keywords: the command's options with '_' for '-': kp, kd, ki, mass, length, step, "
        "torque_limit, rise_limits=(0.1, 0.9), settling_threshold, integrator, dt, duration, "
        "rate, rtol, atol; requirements max_overshoot, max_settling, max_rise, max_sse, "
        "max_torque; auto=True with max_evals, effort_weight, decades. Returns the command's "
        "--json dict (rise_time_s, settling_time_s, overshoot_pct, ..., pass, "
        "frequency_response, auto) plus 'response' and 'bode': dicts of NumPy arrays.");
  m.def("tune_ground",
        [](const py::kwargs& k) { return speaking_keywords([&] { return tune_ground(k); }); },
        "The ground rig (`bipedsim tune ground`): a body dropped on the PID ground. Keywords: "
        "kp, kd, ki, mass, drop, ground_mode ('paper', 'no_pull'), settling_threshold, "
        "integrator, dt, duration, rate, rtol, atol; requirements max_sink, no_bounce, "
        "max_settling (the paper's when none is given); auto, max_evals, effort_weight, "
        "decades. Returns the command's --json dict plus 'response' (NumPy arrays).");
  m.def("tune_friction",
        [](const py::kwargs& k) { return speaking_keywords([&] { return tune_friction(k); }); },
        "The friction rig (`bipedsim tune friction`): a standing body pushed sideways. "
        "Keywords: kp, kd, ki, ground_kp, ground_kd, ground_ki, mass, force, push_at, mu, "
        "settling_threshold, integrator, dt, duration, rate, rtol, atol; requirements "
        "max_slide, max_final_slide, max_settling (the paper's when none is given); auto, "
        "max_evals, effort_weight, decades. Returns the command's --json dict plus 'response'.");
  m.def("stepinfo",
        [](const py::handle& t, const py::handle& y, const py::kwargs& k) {
          return speaking_keywords([&] { return stepinfo(t, y, k); });
        },
        py::arg("t"), py::arg("y"),
        "Step-response metrics of y(t) (MATLAB stepinfo, `bipedsim stepinfo`). Keywords: "
        "rise_limits=(0.1, 0.9), settling_threshold=0.02, reference, step_time, initial, "
        "final. Returns a dict: rise_time_s, settling_time_s, overshoot_pct, peak, "
        "peak_time_s, steady_state_error, undershoot_pct, ... (None where undefined).");
}

}  // namespace bipedsim::python
