#include "analysis/tuning_json.hpp"

#include <cmath>
#include <string>

#include "scenario/runner.hpp"

namespace bipedsim {

Json to_json(const PidGains& g) {
  Json j;
  j["kp"] = g.kp;
  j["kd"] = g.kd;
  j["ki"] = g.ki;
  return j;
}

Json to_json(const std::vector<RequirementCheck>& checks) {
  Json a = Json::array();
  for (const auto& c : checks) {
    Json j;
    j["name"] = c.name;
    j["limit"] = number_or_null(c.limit);
    j["value"] = number_or_null(c.value);
    j["pass"] = c.pass;
    a.push_back(j);
  }
  return a;
}

Json to_json(const Margins& m) {
  Json j;
  j["gain_margin"] = number_or_null(m.gain_margin);
  j["gain_margin_db"] = number_or_null(m.gain_margin_db);
  j["phase_crossover_rad_s"] = number_or_null(m.phase_crossover_rad_s);
  j["phase_margin_deg"] = number_or_null(m.phase_margin_deg);
  j["gain_crossover_rad_s"] = number_or_null(m.gain_crossover_rad_s);
  if (!std::isfinite(m.gain_margin)) j["gain_margin_note"] = "no phase crossover: infinite";
  if (!std::isfinite(m.phase_margin_deg)) j["phase_margin_note"] = "no gain crossover: infinite";
  return j;
}

Json to_json(const FrequencyResponse& f) {
  Json j;
  Json plant;
  plant["inertia_kgm2"] = f.plant.inertia_kgm2;
  plant["damping_Nms_per_rad"] = f.plant.damping_Nms;
  plant["stiffness_Nm_per_rad"] = f.plant.stiffness_Nm_per_rad;
  plant["transfer"] = "1 / (inertia s^2 + damping s + stiffness), by finite differences of the engine";
  j["plant"] = plant;
  j["margins"] = to_json(f.margins);
  j["bandwidth_rad_s"] = number_or_null(f.bandwidth_rad_s);
  j["reference_bandwidth_rad_s"] = number_or_null(f.reference_bandwidth_rad_s);
  j["closed_loop_stable"] = f.closed_loop_stable;
  Json poles = Json::array();
  for (const auto& p : f.closed_loop_poles) poles.push_back(Json::array({p.real(), p.imag()}));
  j["closed_loop_poles"] = poles;
  j["omega_range_rad_s"] = Json::array({f.omega_min, f.omega_max});
  return j;
}

Json to_json(const MarginReport& m) {
  Json j;
  j["fraction"] = m.fraction;
  j["set"] = m.set;
  j["runs"] = m.runs;
  j["pass"] = m.pass;
  Json checks = Json::array();
  for (const auto& c : m.checks) {
    Json k;
    k["name"] = c.name;
    k["limit"] = number_or_null(c.limit);
    k["worst_value"] = number_or_null(c.worst_value);
    k["slack"] = number_or_null(c.slack);
    k["where"] = c.where;
    k["pass"] = c.pass;
    checks.push_back(k);
  }
  j["requirements"] = checks;
  j["cost"] = number_or_null(m.cost);
  j["worst_cost"] = number_or_null(m.worst_cost);
  j["worst_cost_where"] = m.worst_cost_where;
  return j;
}

Json to_json(const AutoTuneReport& r) {
  Json j;
  j["found"] = r.found;
  j["start_gains"] = to_json(r.start);
  j["gains"] = to_json(r.gains);
  j["cost"] = number_or_null(r.cost);
  j["evaluations"] = r.evaluations;
  j["margin_evaluations"] = r.margin_evaluations;
  j["verification_runs"] = r.verification_runs;
  j["algorithm"] = r.algorithm;
  j["verification"] = r.verification;
  j["message"] = r.message;
  j["margin"] = r.margin ? to_json(*r.margin) : Json(nullptr);
  return j;
}

namespace {

Json integration_json(const RigIntegration& s, const SimResult& sim) {
  Json j;
  j["name"] = std::string(to_string(s.integrator));
  j["dt_s"] = s.dt_s;
  j["duration_s"] = s.duration_s;
  if (s.integrator == IntegratorKind::cvode) {
    j["rtol"] = s.cvode.rtol;
    j["atol"] = s.cvode.atol;
  }
  j["steps"] = sim.steps;
  j["wall_time_s"] = sim.wall_time_s;
  return j;
}

void add_outcome(Json& j, const SimResult& sim, const std::vector<RequirementCheck>& checks) {
  j["requirements"] = to_json(checks);
  j["pass"] = sim.completed && all_pass(checks);
  j["completed"] = sim.completed;
  if (!sim.completed) j["message"] = sim.message;
}

}  // namespace

Json servo_json(const ServoRig& rig, const ServoRigResult& r, const ServoRequirements& q) {
  Json j;
  j["rig"] = "servo";
  j["gains"] = to_json(rig.gains);
  Json p;
  p["mass_kg"] = rig.mass_kg;
  p["length_m"] = rig.length_m;
  p["step_rad"] = rig.step_rad;
  p["torque_limit_Nm"] = rig.torque_limit_Nm ? Json(*rig.torque_limit_Nm) : Json(nullptr);
  p["rise_limits"] = Json::array({rig.stepinfo.rise_low, rig.stepinfo.rise_high});
  p["settling_threshold"] = rig.stepinfo.settling_threshold;
  j["parameters"] = p;
  j["integrator"] = integration_json(rig.sim, r.sim);
  const Json info = to_json(r.info);
  for (const char* key : {"rise_time_s", "settling_time_s", "overshoot_pct", "peak", "peak_time_s",
                          "steady_state_error", "undershoot_pct", "final_value", "end_value", "settled"})
    j[key] = info.at(key);
  j["peak_torque_Nm"] = r.peak_torque_Nm;
  add_outcome(j, r.sim, check(r, q));
  return j;
}

Json ground_json(const GroundRig& rig, const GroundRigResult& r, const GroundRequirements& q) {
  Json j;
  j["rig"] = "ground";
  j["gains"] = to_json(rig.gains);
  Json p;
  p["mass_kg"] = rig.mass_kg;
  p["drop_m"] = rig.drop_m;
  p["ground_mode"] = to_string(rig.mode);
  p["settling_threshold"] = rig.settling_threshold;
  p["bounce_height_m"] = kBounceHeight_m;
  j["parameters"] = p;
  j["integrator"] = integration_json(rig.sim, r.sim);
  j["max_sink_m"] = r.max_sink_m;
  j["bounces"] = r.bounces;
  j["settling_time_s"] = number_or_null(r.settling_time_s);
  j["chatter"] = r.chatter;
  j["touchdowns"] = r.touchdowns;
  j["liftoffs"] = r.liftoffs;
  j["max_rise_after_touchdown_m"] = r.max_rise_after_touchdown_m;
  j["touchdown_time_s"] = number_or_null(r.touchdown_time_s);
  j["final_height_m"] = number_or_null(r.final_height_m);
  j["peak_force_N"] = r.peak_force_N;
  add_outcome(j, r.sim, check(r, q));
  return j;
}

Json friction_json(const FrictionRig& rig, const FrictionRigResult& r,
                   const FrictionRequirements& q) {
  Json j;
  j["rig"] = "friction";
  j["gains"] = to_json(rig.gains);
  Json p;
  p["mass_kg"] = rig.mass_kg;
  p["force_N"] = rig.force_N;
  p["push_start_s"] = rig.push_start_s;
  p["ground_gains"] = to_json(rig.ground);
  p["coulomb_mu"] = rig.coulomb_mu ? Json(*rig.coulomb_mu) : Json(nullptr);
  p["settling_threshold"] = rig.settling_threshold;
  j["parameters"] = p;
  j["integrator"] = integration_json(rig.sim, r.sim);
  j["max_slide_m"] = r.max_slide_m;
  j["final_slide_m"] = number_or_null(r.final_slide_m);
  j["settling_time_s"] = number_or_null(r.settling_time_s);
  j["peak_friction_N"] = r.peak_friction_N;
  add_outcome(j, r.sim, check(r, q));
  return j;
}

Json tune_json(const RigRun<ServoRig, ServoRigResult>& run, const ServoRequirements& q,
               const FrequencyResponse& f) {
  Json j = servo_json(run.rig, run.result, q);
  j["frequency_response"] = to_json(f);
  if (run.report) j["auto"] = to_json(*run.report);
  return j;
}

Json tune_json(const RigRun<GroundRig, GroundRigResult>& run, const GroundRequirements& q) {
  Json j = ground_json(run.rig, run.result, q);
  if (run.report) j["auto"] = to_json(*run.report);
  return j;
}

Json tune_json(const RigRun<FrictionRig, FrictionRigResult>& run, const FrictionRequirements& q) {
  Json j = friction_json(run.rig, run.result, q);
  if (run.report) j["auto"] = to_json(*run.report);
  return j;
}

}  // namespace bipedsim
