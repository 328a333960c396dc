#pragma once
// Trajectory: the paper's "angle trajectory file" — desired joint angles over time, which the
// joint servos track. A Trajectory is an immutable value: columns of knots (time, angle) plus,
// for the spline, its precomputed second derivatives. Sampling is const, allocation-free,
// O(log n) (binary search over the knot times) and safe to call from any number of threads.
// The file format is described in docs/trajectory_format.md.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/input_error.hpp"

namespace bipedsim {

class Model;

/// How a trajectory goes from one knot to the next.
enum class Interpolation {
  linear,        ///< piecewise linear (the paper's): continuous angle, rate jumps at knots
  cubic_spline,  ///< clamped cubic spline with zero end slopes: continuous angle, rate and
                 ///< acceleration
};

/// "linear" -> linear; "spline" or "cubic_spline" -> cubic_spline; throws InputError otherwise.
Interpolation parse_interpolation(const std::string& text);
/// The canonical name: "linear" or "cubic_spline".
const char* to_string(Interpolation interpolation);

/// The desired angle of one joint at one time and its time derivative.
struct TrajectorySample {
  double angle_rad;
  double rate_radps;
};

/// Desired joint angles over time, one column per joint, sharing one strictly increasing time
/// axis. Outside [start_time_s, end_time_s] the end values are held with zero rate.
class Trajectory {
 public:
  /// Builds from columns already in memory: `angles_rad[c]` is joint c's angle at each of
  /// `time_s` (same length, >= 1 row, time strictly increasing, every value finite, joint names
  /// non-empty and unique, at least one joint). Throws InputError naming what is wrong.
  static Trajectory from_columns(std::vector<std::string> joints, std::vector<double> time_s,
                                 std::vector<std::vector<double>> angles_rad,
                                 Interpolation interpolation);

  /// Joint names, one per column, in file order.
  const std::vector<std::string>& joints() const { return joints_; }
  /// Number of joint columns.
  int columns() const { return static_cast<int>(joints_.size()); }
  /// Column index of a joint; -1 if absent.
  int column(const std::string& joint) const;
  /// Number of rows (knots).
  std::size_t rows() const { return time_s_.size(); }
  /// The knot times (s), strictly increasing.
  const std::vector<double>& time_s() const { return time_s_; }
  /// The knot angles (rad) of one column.
  const std::vector<double>& angles_rad(int column) const;
  double start_time_s() const { return time_s_.front(); }
  double end_time_s() const { return time_s_.back(); }
  Interpolation interpolation() const { return interpolation_; }

  /// Desired angle and its time derivative for one column at time t.
  /// Before the first row and after the last the end values are held (rate 0).
  /// Linear: the slope of the segment; at a knot, the slope of the segment that starts there
  /// (so at the last knot, where the hold starts, the rate is 0).
  /// Spline: a clamped cubic spline with zero slope at the first and last knot, C2 inside.
  /// Zero end slopes make the spline join the held end values smoothly (angle, rate, and a
  /// rate of 0 on both sides), so a servo's Kd term sees no kick where the trajectory starts
  /// or ends. Note a spline can overshoot the knot values between knots.
  /// A NaN time gives NaN angle and rate (so a diverged run is not hidden).
  /// Throws std::out_of_range for a bad column index.
  TrajectorySample sample(int column, double t) const;
  /// Second time derivative of the desired angle (rad/s^2), e.g. for a feedforward term.
  /// Linear: 0 (the rate is piecewise constant). Spline: the spline's (continuous) second
  /// derivative; 0 while holding outside the knots.
  double acceleration(int column, double t) const;
  /// All columns at time t with a single search: out[c] = sample(c, t).
  /// `out` must hold columns() entries (std::invalid_argument otherwise).
  void sample_all(double t, std::span<TrajectorySample> out) const;
  /// The given columns at time t with a single search: out[k] = sample(columns[k], t), left as
  /// it is where columns[k] < 0. Sizes must agree (std::invalid_argument); a bad column throws
  /// std::out_of_range. Allocation-free.
  void sample_columns(double t, std::span<const int> columns,
                      std::span<TrajectorySample> out) const;

 private:
  Trajectory() = default;
  /// Index i of the segment [t_i, t_{i+1}) holding t, for start <= t < end.
  std::size_t segment(double t) const;
  TrajectorySample sample_segment(std::size_t column, std::size_t i, double t) const;
  /// out[k] = sample(column_of(k), t) for k < count where column_of(k) >= 0, one search.
  template <class ColumnOf>
  void sample_into(double t, std::size_t count, ColumnOf column_of,
                   std::span<TrajectorySample> out) const;
  void check_column(int column) const;

  std::vector<std::string> joints_;
  std::vector<double> time_s_;
  std::vector<std::vector<double>> angles_rad_;
  /// Per column, each segment's slope (y_{i+1} - y_i) / (t_{i+1} - t_i).
  std::vector<std::vector<double>> secant_;
  /// Spline only: second derivative at each knot, per column (empty for linear).
  std::vector<std::vector<double>> second_derivative_;
  Interpolation interpolation_ = Interpolation::linear;
};

/// Most data rows a trajectory file may have (docs/trajectory_format.md, "Limits"); the file
/// itself may be at most kMaxCsvFileBytes (64 MiB). A trajectory is knots to interpolate: a
/// million is 1000 s at 1 kHz.
inline constexpr std::size_t kMaxTrajectoryRows = 1'000'000;

/// Parses trajectory text (the CSV format of docs/trajectory_format.md); `file_name` is used in
/// messages. `interpolation` overrides the file's `# interpolation:` comment (default linear).
/// If `model` is given, every joint column must name an actuated joint of the model, and when
/// `warnings` is given too it receives a "file:line: ..." line for each column with an angle
/// outside its joint's limits_rad or beyond a full turn (2 pi: degrees without `# units: deg`?),
/// at the first such row.
/// Throws InputError "file:line:column: what is wrong, what was expected".
Trajectory parse_trajectory(const std::string& text, const std::string& file_name,
                            std::optional<Interpolation> interpolation = std::nullopt,
                            const Model* model = nullptr,
                            std::vector<std::string>* warnings = nullptr);

/// Reads a trajectory file; see parse_trajectory. Throws InputError if it cannot be read.
Trajectory load_trajectory(const std::string& path,
                           std::optional<Interpolation> interpolation = std::nullopt,
                           const Model* model = nullptr,
                           std::vector<std::string>* warnings = nullptr);

}  // namespace bipedsim
