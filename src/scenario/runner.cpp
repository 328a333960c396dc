#include "scenario/runner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "dynamics/dynamics.hpp"
#include "io/background_rows.hpp"
#include "io/csv.hpp"
#include "io/json.hpp"

namespace bipedsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::string& point_name(const RobotSystem& system, int contact_point) {
  const auto& layout = system.contact_layout();
  return system.setup().model->spec().points[layout.points[contact_point].point].name;
}

// `value` with 3 significant digits, or as many more (up to 9) as it takes not to read as `limit`.
std::string digits_apart(double value, double limit) {
  std::string text = fmt::format("{:.3g}", value);
  for (int digits = 4; digits <= 9 && std::stod(text) == limit; ++digits)
    text = fmt::format("{:.{}g}", value, digits);
  return text;
}

// A number for the summary, or null when it is not finite.
Json number_or_null(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

Json walk_json(const WalkFigures& w, bool fell) {
  Json o;
  o["steps"] = w.steps;
  o["distance_m"] = w.distance_m;
  o["mean_speed_mps"] = w.mean_speed_mps;
  o["fell"] = fell;
  o["touchdowns"] = w.touchdowns;
  o["max_planted_slide_m"] = w.max_planted_slide_m;
  o["airborne_s"] = w.airborne_s;
  o["ankle_peak_torque_Nm"] = w.ankle_peak_filtered_Nm;
  o["joint_work_J"] = w.work_J;
  o["mass_kg"] = w.mass_kg;
  o["cost_of_transport"] = number_or_null(w.cost_of_transport);
  o["cop_margin_min_m"] = number_or_null(w.cop_margin_min_m);
  o["capture_point_margin_min_m"] = number_or_null(w.capture_point_margin_min_m);
  o["cop_at_edge_s"] = w.cop_at_edge_s;
  Json first;
  first["ankle_joint"] = w.first_ankle;
  first["hip_joint"] = w.first_hip;
  first["ankle_r_peak_torque_Nm"] = w.first_ankle_peak_filtered_Nm;
  first["hip_l_torque_min_Nm"] = w.first_hip_min_filtered_Nm;
  first["hip_l_torque_max_Nm"] = w.first_hip_max_filtered_Nm;
  first["ankle_r_peak_torque_raw_Nm"] = w.first_ankle_peak_Nm;
  first["hip_l_torque_min_raw_Nm"] = w.first_hip_min_Nm;
  first["hip_l_torque_max_raw_Nm"] = w.first_hip_max_Nm;
  first["note"] =
      "B-E: from the trajectory's first motion to the other foot's next liftoff; the stance "
      "ankle and the swing hip (ankle_r and hip_l in the paper's walk, see ankle_joint and "
      "hip_joint); torques averaged over 5 ms, the _raw_ figures at the log samples";
  o["first_step"] = first;
  Json tracking = Json::object();
  for (std::size_t i = 0; i < w.joints.size(); ++i) {
    Json j;
    j["tracking_rms_rad"] = w.tracking_rms_rad[i];
    j["tracking_max_rad"] = w.tracking_max_rad[i];
    j["work_J"] = w.joint_work_J[i];
    tracking[w.joints[i]] = j;
  }
  o["joints"] = tracking;
  Json steps = Json::array();
  for (std::size_t i = 0; i < w.step_times_s.size(); ++i)
    steps.push_back(Json{{"time_s", w.step_times_s[i]}, {"x_m", w.step_x_m[i]}});
  o["step_list"] = steps;
  o["note"] =
      "from the first contact-signal switch off (C) to the end; a step is a touchdown of the "
      "other foot ahead of both feet's earlier touchdowns; joint_work_J = sum over the servos of "
      "the integral of |torque x joint rate| (trapezoid on the integrator's steps), cost_of_transport = "
      "joint_work_J / (mass_kg g distance_m), null without a step; margins: signed distance of "
      "the CoP and of the capture point to the nearest end of the contact points' span, "
      "negative outside (docs/walking.md)";
  return o;
}

// summary.json's fields of what ran: the scenario, its files, the overrides and notes.
void add_inputs(Json& summary, const Scenario& scenario, const std::vector<Override>& overrides) {
  summary["scenario"] = scenario.name;
  summary["scenario_file"] = scenario.file.string();
  summary["model"] = scenario.model->name();
  summary["model_file"] = scenario.model_path.string();
  summary["trajectory_file"] =
      scenario.trajectory_path.empty() ? Json(nullptr) : Json(scenario.trajectory_path.string());
  Json sets = Json::array();
  for (const Override& o : overrides) sets.push_back(o.key + "=" + o.value);
  summary["overrides"] = sets;
  Json notes = Json::array();
  for (const std::string& n : scenario.notes) notes.push_back(n);
  for (const std::string& w : scenario.warnings) notes.push_back("warning: " + w);
  summary["notes"] = notes;
}

// summary.json's fields of how the run went: its end, the integrator, steps, events and time.
void add_outcome(Json& summary, const Scenario& scenario, const RunResult& run) {
  const SimResult& sim = run.sim;
  const bool cvode = scenario.options.integrator == IntegratorKind::cvode;
  summary["completed"] = sim.completed;
  summary["diverged"] = sim.diverged;
  summary["interrupted"] = sim.interrupted;
  summary["fell"] = run.fell;
  summary["fall_time_s"] = number_or_null(run.fall_time_s);
  summary["fall_reason"] = run.fell ? Json(run.fall_reason) : Json(nullptr);
  summary["stopped_at_fall"] = run.stopped_at_fall;
  summary["message"] = sim.message;
  summary["integrator"] = std::string(to_string(scenario.options.integrator));
  summary["dt_s"] = cvode ? Json(nullptr) : Json(scenario.options.dt_s);
  if (cvode) {
    Json c;
    c["rtol"] = scenario.options.cvode.rtol;
    c["atol"] = scenario.options.cvode.atol;
    c["max_step_s"] = scenario.options.cvode.max_step_s;  // 0: no limit
    summary["cvode"] = c;
  } else {
    summary["cvode"] = nullptr;
  }
  const ErrorControl& control = scenario.options.error_control;
  summary["error_control"] =
      scenario.options.integrator == IntegratorKind::rosenbrock2 && control.enabled()
          ? Json{{"rtol", control.rtol}, {"atol", control.atol}}
          : Json(nullptr);
  summary["cvode_steps"] = cvode ? Json(sim.steps) : Json(nullptr);
  summary["duration_s"] = sim.plan.duration_s;
  summary["duration_requested_s"] = scenario.options.duration_s;
  summary["end_time_s"] = sim.end_time_s;
  summary["simulated_s"] = sim.end_time_s - scenario.initial.time_s;
  summary["steps"] = sim.steps;
  summary["steps_planned"] = sim.plan.steps;
  summary["events"] = sim.guard_events;
  summary["scheduled_events"] = sim.scheduled_events;
  const IntegratorWork& w = sim.work;
  summary["integrator_work"] = Json{{"steps", w.steps},
                                    {"rejected_steps", w.rejected_steps},
                                    {"locate_steps", w.locate_steps},
                                    {"sample_steps", w.sample_steps},
                                    {"scheduled_stops", w.scheduled_stops},
                                    {"rate_evaluations", w.rate_evaluations},
                                    {"linearisations", w.linearisations},
                                    {"factorisations", w.factorisations}};
  summary["output_rate_hz"] = sim.plan.output_rate_hz;
  summary["rows"] = run.rows;
  summary["wall_time_s"] = sim.wall_time_s;
  summary["realtime_factor"] =
      sim.wall_time_s > 0.0 ? (sim.end_time_s - scenario.initial.time_s) / sim.wall_time_s
                            : kNaN;
}

// summary.json's figures per joint, foot and contact point (RunStatistics').
void add_statistics(Json& summary, const RunResult& run) {
  Json joints = Json::object();
  for (const JointStats& j : run.joints) {
    Json o;
    o["torque_min_Nm"] = j.torque_min_Nm;
    o["torque_max_Nm"] = j.torque_max_Nm;
    o["torque_peak_abs_Nm"] = j.torque_peak_abs_Nm;
    o["tracking_rms_rad"] = j.tracking_rms_rad;
    o["tracking_max_rad"] = j.tracking_max_rad;
    joints[j.joint] = o;
  }
  summary["joints"] = joints;
  Json feet = Json::object();
  for (const FootStats& f : run.feet) {
    Json o;
    o["peak_normal_force_N"] = f.peak_normal_force_N;
    o["max_penetration_m"] = f.max_penetration_m;
    o["max_slide_m"] = f.max_slide_m;
    feet[f.foot] = o;
  }
  summary["feet"] = feet;
  Json contacts = Json::object();
  for (const ContactStats& c : run.contacts) {
    Json o;
    o["touchdowns"] = c.touchdowns;
    o["liftoffs"] = c.liftoffs;
    o["bounces"] = c.bounces;
    o["chatter"] = c.chatter;
    o["max_rise_after_touchdown_m"] = c.max_rise_after_touchdown_m;
    contacts[c.point] = o;
  }
  summary["contacts"] = contacts;
  summary["stats_note"] =
      "joints and feet: over the logged samples (output.rate_hz); contacts: touchdowns and "
      "liftoffs are guard events (signal switches not counted); a bounce is a liftoff after "
      "which the point rose more than 1 mm (log samples and events), else chatter";
}

// summary.json's energy figures and the log's name.
void add_energy_and_log(Json& summary, const RunResult& run) {
  summary["passive"] = run.passive;
  summary["energy_initial_J"] = run.energy_initial_J;
  summary["energy_final_J"] = run.energy_final_J;
  summary["energy_max_drift_J"] = run.energy_max_drift_J;
  summary["energy_scale_J"] = run.energy_scale_J;
  summary["energy_drift_rel"] = number_or_null(run.energy_drift_rel);
  summary["energy_note"] =
      run.passive
          ? "sampled at the output rate; drift = max |E - E0|, relative to max(|E0|, max kinetic)"
          : "not a conservation check: servos, ground or pushes add and remove energy, so "
            "energy_drift_rel is null";
  summary["log"] = run.log_path.empty() ? Json(nullptr) : Json("log.csv");
  summary["log_note"] = "cop_x_m is nan when no contact point pushes";
}

// summary.json of a finished run (docs/scenario_format.md lists every field).
Json summary_json(const Scenario& scenario, const RunResult& run,
                  const std::vector<Override>& overrides) {
  Json summary;
  add_inputs(summary, scenario, overrides);
  add_outcome(summary, scenario, run);
  add_statistics(summary, run);
  if (run.walk) summary["walk"] = walk_json(*run.walk, run.fell);
  add_energy_and_log(summary, run);
  return summary;
}

// The figures of a run, gathered sample by sample and event by event (constant memory): per servo
// joint, per foot, per contact point, the fall, the energy and the walk (WalkMonitor), written
// into a RunResult.
class RunStatistics {
 public:
  RunStatistics(const RobotSystem& system, const FallCriteria& fall, RunResult& run);
  /// At every logged sample, with the outputs evaluated there.
  void on_sample(const SimState& s, const RobotOutputs& out);
  /// At every guard event (touchdowns and liftoffs of contact points).
  void on_event(const GuardEvent& e, const SimState& s);
  /// At every step's end, each servo's torque there: the raw peaks and the walk's joint work
  /// see what falls between the samples (a touchdown's transient is some 30 µs long).
  void on_step(const SimState& s, std::span<const double> torque_Nm);
  /// The figures of the whole run: rows, rms tracking, the walk's figures, the energy drift.
  void finish();

 private:
  struct Airborne {
    bool active = false;   // lifted off (a guard event) and not yet touched down
    bool counted = false;  // already counted as a bounce
  };
  void sample_servos(const SimState& s, const RobotOutputs& out);
  void sample_feet(const SimState& s, const RobotOutputs& out);
  void sample_fall(const SimState& s);
  void sample_energy(const RobotOutputs& out);
  // A point in flight at this height: its highest rise, a bounce once above kBounceHeight_m.
  void rise(int p, double height);
  // Ends a liftoff: chatter if it never rose above the bounce height.
  void settle(int p);

  const RobotSystem& system_;
  const FallCriteria& fall_;
  RunResult& run_;
  std::vector<double> tracking_sq_;  // per servo: sum over samples of (desired - angle)²
  std::vector<Airborne> airborne_;   // per contact point
  std::optional<WalkMonitor> walk_;
  DynamicsData event_data_;
  double max_kinetic_ = 0.0;
  long long samples_ = 0;
};

RunStatistics::RunStatistics(const RobotSystem& system, const FallCriteria& fall, RunResult& run)
    : system_(system),
      fall_(fall),
      run_(run),
      tracking_sq_(system.setup().servos.size(), 0.0),
      airborne_(system.contact_layout().points.size()),
      event_data_(*system.setup().model) {
  for (const JointServo& s : system.setup().servos) {
    JointStats j;
    j.joint = s.joint;
    j.torque_min_Nm = std::numeric_limits<double>::infinity();
    j.torque_max_Nm = -std::numeric_limits<double>::infinity();
    run_.joints.push_back(j);
  }
  const ContactLayout& layout = system.contact_layout();
  for (const auto& f : layout.feet) run_.feet.push_back(FootStats{f.name});
  for (std::size_t p = 0; p < layout.points.size(); ++p)
    run_.contacts.push_back(ContactStats{point_name(system, static_cast<int>(p))});
  if (const auto schedule = walk_schedule(system.setup())) {
    try {
      walk_.emplace(system, *schedule);
    } catch (const InputError&) {
      // Not a biped (find_biped says why): a run with signals, but no walk to measure.
    }
  }
}

void RunStatistics::rise(int p, double height) {
  Airborne& a = airborne_[p];
  if (!a.active) return;
  ContactStats& c = run_.contacts[p];
  c.max_rise_after_touchdown_m = std::max(c.max_rise_after_touchdown_m, height);
  if (!a.counted && height > kBounceHeight_m) {
    ++c.bounces;
    a.counted = true;
  }
}

void RunStatistics::settle(int p) {
  Airborne& a = airborne_[p];
  if (a.active && !a.counted) ++run_.contacts[p].chatter;
  a = Airborne{};
}

void RunStatistics::sample_servos(const SimState& s, const RobotOutputs& out) {
  const std::vector<JointServo>& servos = system_.setup().servos;
  for (std::size_t i = 0; i < servos.size(); ++i) {
    JointStats& j = run_.joints[i];
    const double tau = out.torque_Nm[i];
    const double error = out.desired_rad[i] - s.q[servos[i].coordinate];
    j.torque_min_Nm = std::min(j.torque_min_Nm, tau);
    j.torque_max_Nm = std::max(j.torque_max_Nm, tau);
    j.torque_peak_abs_Nm = std::max(j.torque_peak_abs_Nm, std::abs(tau));
    j.tracking_max_rad = std::max(j.tracking_max_rad, std::abs(error));
    tracking_sq_[i] += error * error;
  }
}

void RunStatistics::sample_feet(const SimState& s, const RobotOutputs& out) {
  const ContactLayout& layout = system_.contact_layout();
  const ContactStateLayout& cs = system_.contact_state();
  for (std::size_t f = 0; f < layout.feet.size(); ++f) {
    FootStats& foot = run_.feet[f];
    foot.peak_normal_force_N = std::max(foot.peak_normal_force_N, out.contact.normal_total_N[f]);
    foot.max_slide_m = std::max(foot.max_slide_m, std::abs(out.contact.slide_m[f]));
    for (int p : layout.feet[f].points)
      if (s.mode[cs.in_contact(p)])
        foot.max_penetration_m = std::max(foot.max_penetration_m, -out.contact.height_m[p]);
  }
  for (std::size_t i = 0; i < layout.points.size(); ++i) {
    const int p = static_cast<int>(i);
    if (!airborne_[p].active) continue;
    if (!s.mode[cs.signal(layout.points[p].foot)])
      settle(p);  // the signal took the foot off the ground: no longer a liftoff to judge
    else
      rise(p, out.contact.height_m[p]);
  }
}

void RunStatistics::sample_fall(const SimState& s) {
  if (run_.fell) return;
  std::string reason = fall_reason(fall_, s);
  if (reason.empty()) return;
  run_.fell = true;
  run_.fall_time_s = s.time_s;
  run_.fall_reason = std::move(reason);
}

void RunStatistics::sample_energy(const RobotOutputs& out) {
  const double energy = out.kinetic_J + out.potential_J;
  if (samples_ == 0) run_.energy_initial_J = energy;
  ++samples_;
  run_.energy_final_J = energy;
  run_.energy_max_drift_J =
      std::max(run_.energy_max_drift_J, std::abs(energy - run_.energy_initial_J));
  max_kinetic_ = std::max(max_kinetic_, out.kinetic_J);
}

void RunStatistics::on_sample(const SimState& s, const RobotOutputs& out) {
  sample_servos(s, out);
  sample_feet(s, out);
  sample_fall(s);
  if (walk_) walk_->on_sample(s, out);
  sample_energy(out);
}

void RunStatistics::on_step(const SimState& s, std::span<const double> torque_Nm) {
  if (walk_) walk_->on_step(s, torque_Nm);
  for (std::size_t i = 0; i < torque_Nm.size(); ++i) {
    JointStats& j = run_.joints[i];
    j.torque_min_Nm = std::min(j.torque_min_Nm, torque_Nm[i]);
    j.torque_max_Nm = std::max(j.torque_max_Nm, torque_Nm[i]);
    j.torque_peak_abs_Nm = std::max(j.torque_peak_abs_Nm, std::abs(torque_Nm[i]));
  }
}

void RunStatistics::on_event(const GuardEvent& e, const SimState& s) {
  const ContactLayout& layout = system_.contact_layout();
  const int npoints = static_cast<int>(layout.points.size());
  if (e.guard < 0 || e.guard >= npoints) return;
  if (walk_) walk_->on_contact_change(s);
  forward_kinematics(*system_.setup().model, s.q, s.qd, event_data_);
  for (int p = 0; p < npoints; ++p) {
    if (!airborne_[p].active) continue;
    const auto& at = layout.points[p].at;
    rise(p, point_position(event_data_, at.link, at.position_m).y());
  }
  ContactStats& c = run_.contacts[e.guard];
  if (e.direction < 0) {
    ++c.touchdowns;
    settle(e.guard);
  } else if (e.direction > 0) {
    ++c.liftoffs;
    airborne_[e.guard] = Airborne{true, false};
  }
}

void RunStatistics::finish() {
  for (std::size_t p = 0; p < airborne_.size(); ++p) settle(static_cast<int>(p));
  run_.rows = samples_;
  for (std::size_t i = 0; i < tracking_sq_.size(); ++i)
    run_.joints[i].tracking_rms_rad =
        samples_ > 0 ? std::sqrt(tracking_sq_[i] / static_cast<double>(samples_)) : 0.0;
  if (walk_) run_.walk = walk_->finish();
  run_.energy_scale_J = std::max(std::abs(run_.energy_initial_J), max_kinetic_);
  run_.energy_drift_rel = run_.passive && run_.energy_scale_J > 0.0
                              ? run_.energy_max_drift_J / run_.energy_scale_J
                              : kNaN;
}

// One row of log.csv (log_columns' order) from a sample and the outputs evaluated there.
void log_row(const RobotSystem& system, const SimState& s, const RobotOutputs& out,
             std::vector<double>& row) {
  const int nq = system.nq();
  const ContactStateLayout& cs = system.contact_state();
  std::size_t k = 0;
  row[k++] = s.time_s;
  for (int i = 0; i < nq; ++i) row[k++] = s.q[i];
  for (int i = 0; i < nq; ++i) row[k++] = s.qd[i];
  for (std::size_t i = 0; i < system.setup().servos.size(); ++i) {
    row[k++] = out.desired_rad[i];
    row[k++] = out.torque_Nm[i];
  }
  for (int p = 0; p < cs.points; ++p) {
    row[k++] = out.contact.normal_N[p];
    row[k++] = out.contact.height_m[p];
    row[k++] = s.mode[cs.in_contact(p)] ? 1.0 : 0.0;
  }
  for (int f = 0; f < cs.feet; ++f) {
    row[k++] = out.contact.friction_N[f];
    row[k++] = out.contact.slide_m[f];
    row[k++] = system.contact().foot_in_contact(s, f) ? 1.0 : 0.0;
    row[k++] = s.mode[cs.signal(f)] ? 1.0 : 0.0;
  }
  row[k++] = out.com_m.x();
  row[k++] = out.com_m.y();
  row[k++] = out.cop_x_m;
  row[k++] = out.kinetic_J;
  row[k++] = out.potential_J;
  row[k++] = out.kinetic_J + out.potential_J;
}

// Makes the output folder and removes an earlier run's results from it; sets the run's paths.
void prepare_output_folder(const std::filesystem::path& output_dir, RunFiles files,
                           RunResult& run) {
  if (!files.log && !files.summary) return;
  std::error_code ec;
  std::filesystem::create_directories(output_dir, ec);
  if (ec)
    throw InputError(SourceLocation{output_dir.string(), 0, 0},
                     "cannot make the output folder: " + ec.message());
  // Results of an earlier run in this folder must not pass for this run's.
  std::filesystem::remove(output_dir / "log.csv", ec);
  std::filesystem::remove(output_dir / "summary.json", ec);
  if (files.log) run.log_path = output_dir / "log.csv";
  if (files.summary) run.summary_path = output_dir / "summary.json";
}

// What the simulation loop hands to the samples' thread, one row of numbers each, in order:
// [kind, time, q, qd, z, mode, guard, direction] (guard and direction for an event only). Every
// entry is a double: q, qd, z as they are, the modes' small integers exactly.
class SimRecords {
 public:
  enum Kind { kSample = 0, kEvent = 1, kStep = 2 };
  SimRecords(int nq, int nz, int nmode)
      : nq_(nq), nz_(nz), nmode_(nmode), row_(static_cast<std::size_t>(4 + 2 * nq + nz + nmode)) {}
  std::size_t size() const { return row_.size(); }

  std::span<const double> pack(Kind kind, const SimState& s, int guard = -1, int direction = 0) {
    std::size_t k = 0;
    row_[k++] = kind;
    row_[k++] = s.time_s;
    for (int i = 0; i < nq_; ++i) row_[k++] = s.q[i];
    for (int i = 0; i < nq_; ++i) row_[k++] = s.qd[i];
    for (int i = 0; i < nz_; ++i) row_[k++] = s.z[i];
    for (int i = 0; i < nmode_; ++i) row_[k++] = s.mode[static_cast<std::size_t>(i)];
    row_[k++] = guard;
    row_[k] = direction;
    return row_;
  }

  /// The kind of row r; s (sized as the system's states) becomes its state; guard, direction.
  Kind unpack(std::span<const double> r, SimState& s, int& guard, int& direction) const {
    std::size_t k = 0;
    const auto kind = static_cast<Kind>(static_cast<int>(r[k++]));
    s.time_s = r[k++];
    for (int i = 0; i < nq_; ++i) s.q[i] = r[k++];
    for (int i = 0; i < nq_; ++i) s.qd[i] = r[k++];
    for (int i = 0; i < nz_; ++i) s.z[i] = r[k++];
    for (int i = 0; i < nmode_; ++i)
      s.mode[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(r[k++]);
    guard = static_cast<int>(r[k++]);
    direction = static_cast<int>(r[k]);
    return kind;
  }

 private:
  int nq_, nz_, nmode_;
  std::vector<double> row_;
};

}  // namespace

std::string fall_reason(const FallCriteria& fall, const SimState& s) {
  const bool low =
      fall.base_z >= 0 && fall.min_hip_height_m && s.q[fall.base_z] < *fall.min_hip_height_m;
  const bool tipped = fall.base_pitch >= 0 && fall.max_pitch_rad &&
                      std::abs(s.q[fall.base_pitch]) > *fall.max_pitch_rad;
  if (low)
    return fmt::format("hip height {} m < {:g} m",
                       digits_apart(s.q[fall.base_z], *fall.min_hip_height_m),
                       *fall.min_hip_height_m);
  if (tipped)
    return fmt::format("|pitch| {} rad > {:g} rad",
                       digits_apart(std::abs(s.q[fall.base_pitch]), *fall.max_pitch_rad),
                       *fall.max_pitch_rad);
  return {};
}

std::string fall_message(const RunResult& run) {
  if (!run.fell) return {};
  return fmt::format("FELL at t = {:.4g} s ({}){}", run.fall_time_s, run.fall_reason,
                     run.stopped_at_fall ? "; the run stops there (fall: {stop: false} goes on)"
                                         : "");
}

std::vector<std::string> log_columns(const RobotSystem& system) {

  const Model& model = *system.setup().model;
  const auto& layout = system.contact_layout();
  std::vector<std::string> names{"time_s"};
  for (const auto& n : model.coordinate_names()) names.push_back(n);
  for (const auto& n : model.coordinate_names()) names.push_back(n + "_rate");
  for (const JointServo& s : system.setup().servos) {
    names.push_back(s.joint + "_desired_rad");
    names.push_back(s.joint + "_torque_Nm");
  }
  for (std::size_t p = 0; p < layout.points.size(); ++p) {
    const std::string& n = point_name(system, static_cast<int>(p));
    names.push_back(n + "_fz_N");
    names.push_back(n + "_z_m");
    names.push_back(n + "_contact");
  }
  for (const auto& foot : layout.feet) {
    names.push_back(foot.name + "_fx_N");
    names.push_back(foot.name + "_slide_m");
    names.push_back(foot.name + "_contact");
    names.push_back(foot.name + "_signal");
  }
  for (const char* n :
       {"com_x_m", "com_z_m", "cop_x_m", "kinetic_J", "potential_J", "energy_J"})
    names.emplace_back(n);
  std::set<std::string> seen;
  for (const auto& n : names)
    if (!seen.insert(n).second)
      throw InputError(model.spec().where,
                       "the model's names give the log two columns named '" + n + "'");
  return names;
}

RunResult run_scenario(const Scenario& scenario, const std::filesystem::path& output_dir,
                       const std::vector<Override>& overrides, RunFiles files,
                       const std::atomic<bool>* interrupt) {
  RunResult run;
  run.passive = scenario.passive();
  run.fall_time_s = kNaN;
  prepare_output_folder(output_dir, files, run);

  RobotSystem system(scenario.setup);
  SimState state = scenario.initial;
  if (state.q.size() != system.nq() || state.z.size() != system.nz() ||
      static_cast<int>(state.mode.size()) != system.nmode())
    state = system.initial_state(scenario.initial.time_s, scenario.initial.q, scenario.initial.qd);

  // Each sample's outputs, the statistics and the log's rows are worked out on a thread of its
  // own (BackgroundRows), in the loop's order, on a system of their own: the loop hands over
  // the states of the samples, the events and the steps, and goes on.
  RobotSystem sampled(scenario.setup);
  const std::vector<std::string> columns = log_columns(sampled);
  std::optional<CsvWriter> csv;
  if (files.log) {
    csv.emplace(run.log_path);
    csv->header(columns);
  }
  std::vector<double> row(columns.size());
  RobotOutputs out = sampled.make_outputs();
  RunStatistics statistics(sampled, scenario.fall, run);
  std::vector<double> step_torques_Nm(scenario.setup.servos.size());
  SimRecords records(system.nq(), system.nz(), system.nmode());
  SimState unpacked = state;
  BackgroundRows sample_thread(records.size(), [&](std::span<const double> r) {
    int guard = -1, direction = 0;
    switch (records.unpack(r, unpacked, guard, direction)) {
      case SimRecords::kSample:
        sampled.evaluate(unpacked.time_s, unpacked, out);
        log_row(sampled, unpacked, out, row);
        if (csv) csv->row(row);
        statistics.on_sample(unpacked, out);
        return;
      case SimRecords::kEvent:
        statistics.on_event(GuardEvent{unpacked.time_s, guard, direction}, unpacked);
        return;
      case SimRecords::kStep:
        sampled.servo_torques_Nm(unpacked.time_s, unpacked, step_torques_Nm);
        statistics.on_step(unpacked, step_torques_Nm);
        return;
    }
  });
  bool stop_at_fall = false;  // set by the sample that met the fall criteria, when they stop
  auto sink = [&](const SimState& s) {
    sample_thread.row(records.pack(SimRecords::kSample, s));
    stop_at_fall = stop_at_fall || (scenario.fall.stop && !fall_reason(scenario.fall, s).empty());
  };
  auto on_event = [&](const GuardEvent& e, const SimState& s) {
    sample_thread.row(records.pack(SimRecords::kEvent, s, e.guard, e.direction));
  };
  auto on_step = [&](const SimState& s) {
    sample_thread.row(records.pack(SimRecords::kStep, s));
  };

  run.sim = simulate(system, state, scenario.options, sink, on_event,
                     StopRequest{interrupt, &stop_at_fall}, on_step);
  sample_thread.finish();
  if (run.sim.stopped) {
    run.stopped_at_fall = true;
    run.sim.message = fall_message(run);
  }
  statistics.finish();
  if (csv) csv->commit();
  if (files.summary) write_json_file(run.summary_path, summary_json(scenario, run, overrides));
  return run;
}

}  // namespace bipedsim
