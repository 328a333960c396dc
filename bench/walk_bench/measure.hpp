#pragma once
// The walk bench's measurements: clocks, the joint angles at the output samples and their
// differences from the reference, one row of a table, and how rows are printed and written.
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/planar.hpp"
#include "io/json.hpp"

namespace bipedsim::walk_bench {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The accuracy a run must reach for its speed to count: the largest joint-angle error against
/// the reference.
constexpr double kJointErrorTarget_rad = 1e-3;
/// A contact point deeper than this has gone through the ground (bipedsim's divergence limit).
constexpr double kMaxPenetration_m = 0.10;

/// Wall and thread CPU time of one call, s.
struct Timing {
  double wall_s = kInf;
  double cpu_s = kInf;
  void keep_best(const Timing& t) {
    wall_s = std::min(wall_s, t.wall_s);
    cpu_s = std::min(cpu_s, t.cpu_s);
  }
};

/// Wall and thread CPU time of one call.
Timing time_call(const std::function<void()>& call);

/// Wall time of a program run as a shell would start it (posix_spawn, no shell), from the spawn
/// to its exit, and its CPU time (user + system, from wait4); its output discarded. Throws
/// InputError when it cannot be started or exits non-zero.
Timing time_process(const std::vector<std::string>& argv);

/// The coordinates q at every output sample (time = start + k interval), in our q order.
struct AngleSamples {
  double start_s = 0.0;
  double interval_s = 1e-3;
  int nq = 0;
  std::vector<double> q;     ///< sample k at [k nq, (k + 1) nq)
  std::vector<char> filled;  ///< whether sample k was recorded

  AngleSamples(double start, double interval, double duration_s, int coordinates)
      : start_s(start), interval_s(interval), nq(coordinates) {
    const auto count = static_cast<std::size_t>(std::llround(duration_s / interval)) + 1;
    q.assign(count * static_cast<std::size_t>(nq), kNaN);
    filled.assign(count, 0);
  }
  std::size_t count() const { return filled.size(); }
  double time_s(std::size_t k) const { return start_s + static_cast<double>(k) * interval_s; }
  /// Stores q at time t if t is (within 1 ns) a sample time of the grid.
  void record_at(double t, const VecX& q_now) {
    const double k_real = (t - start_s) / interval_s;
    const long long k = std::llround(k_real);
    if (k < 0 || static_cast<std::size_t>(k) >= count() || std::abs(t - time_s(k)) > 1e-9) return;
    store(static_cast<std::size_t>(k), q_now.data());
  }
  void store(std::size_t k, const double* values) {
    std::copy(values, values + nq, q.begin() + static_cast<std::ptrdiff_t>(k * nq));
    filled[k] = 1;
  }
  double at(std::size_t k, int coordinate) const { return q[k * nq + coordinate]; }
};

/// A run's largest differences from the reference over the samples both have.
struct AngleErrors {
  double joint_max_rad = kInf;        ///< all samples, the actuated joints
  double joint_stand_max_rad = kInf;  ///< samples before the first liftoff (the drop and stand)
  double pitch_max_rad = kInf;        ///< all samples, the floating-base pitch
  double joint_max_time_s = kNaN;     ///< where the joint error is largest
  double joint_rms_rad = kInf;        ///< rms over all samples and actuated joints
  bool complete = false;  ///< the run's samples cover the reference's span (gaps of <= 10 ms)
};

/// The largest differences of `run` from `reference` over the samples both have, for the
/// actuated `joints` and the `pitch` coordinate; the stand error before `stand_end_s`.
AngleErrors compare_angles(const AngleSamples& run, const AngleSamples& reference,
                           const std::vector<int>& joints, int pitch, double stand_end_s);

/// Writes the samples as CSV (time_s, then every coordinate by name; empty where not recorded).
void write_samples_csv(const std::filesystem::path& path, const AngleSamples& samples,
                       const std::vector<std::string>& coordinate_names);


// ---------------------------------------------------------------------------------------------
// One row of the table

struct Row {
  std::string engine;      ///< "reference", "bipedsim" or "mujoco"
  std::string integrator;  ///< label
  double dt_s = kNaN;      ///< NaN: variable step
  bool ran = false;        ///< false: skipped (see status)
  bool completed = false;  ///< reached the end
  bool fell = false;
  int steps = 0;
  bool stable = false;     ///< completed, did not fall, walked the reference's steps
  Timing best;             ///< simulate() alone, over the timed runs; infinite when not timed
  Timing command;          ///< the whole of `bipedsim run --no-report`: load, run, log.csv, summary
  Timing typed;            ///< the same typed: the bipedsim process from its start to its exit
  AngleErrors errors;
  long long integrator_steps = 0;
  long long contact_events = 0;  ///< located guard events (bipedsim's runs)
  // The walk's figures (bipedsim's runs, from the runner's summary; NaN otherwise):
  double distance_m = kNaN;
  double first_ankle_peak_Nm = kNaN;  ///< the first step's 5 ms averages
  double first_hip_min_Nm = kNaN, first_hip_max_Nm = kNaN;
  std::string status;      ///< "ok" or what went wrong

  bool accurate() const { return stable && errors.joint_max_rad <= kJointErrorTarget_rad; }
};

/// What the walk figures of a run are compared with: the reference's.
struct WalkTarget {
  int steps = 0;
  std::vector<int> joints;  ///< the servo coordinates
  int pitch = -1;
  double stand_end_s = kInf;  ///< the first liftoff
};

std::vector<std::string> split(const std::string& text, char separator);
/// A positive finite number, or InputError naming `what`.
double parse_number(const std::string& text, const std::string& what);

std::string format_seconds(double value);  ///< "-" when not finite
std::string format_error(double value);    ///< "-" when not finite
/// The integrator table: one line a row.
void print_table(const std::vector<Row>& rows, double duration_s);
Json row_json(const Row& r, double duration_s);
/// The fastest (by wall time) of the rows that pass `keep`, or none.
const Row* fastest(const std::vector<Row>& rows, const std::function<bool(const Row&)>& keep);
/// "engine integrator dt=..." in a few words.
std::string describe(const Row& r);

}  // namespace bipedsim::walk_bench
