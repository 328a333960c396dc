// Trajectory files: CSV text -> columns of knots (SI units, radians) -> Trajectory (interpolation
// precomputed). The format is described in docs/trajectory_format.md.
//
// Every file error is an InputError "file:line:column: what is wrong; expected what".
#include "control/trajectory.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "core/input_file.hpp"
#include "model/model.hpp"

namespace bipedsim {

// ---------------------------------------------------------------------------------------------
// Interpolation names

Interpolation parse_interpolation(const std::string& text) {
  if (text == "linear") return Interpolation::linear;
  if (text == "spline" || text == "cubic_spline") return Interpolation::cubic_spline;
  throw InputError("interpolation '" + text + "'; expected 'linear', 'spline' or 'cubic_spline'");
}

const char* to_string(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::linear:
      return "linear";
    case Interpolation::cubic_spline:
      return "cubic_spline";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// Trajectory

namespace {

// Second derivatives M of the clamped cubic spline through (t, y) with zero slope at both ends:
// the standard tridiagonal system (e.g. Burden & Faires, "clamped spline"), solved by the Thomas
// algorithm. The matrix is strictly diagonally dominant, so no pivoting is needed.
std::vector<double> clamped_spline_second_derivatives(const std::vector<double>& t,
                                                      const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> m(n, 0.0);
  if (n < 2) return m;
  constexpr double start_slope = 0.0;
  constexpr double end_slope = 0.0;
  std::vector<double> c_prime(n, 0.0);  // the upper diagonal after elimination
  std::vector<double>& d_prime = m;     // the right-hand side after elimination, then M

  auto slope = [&](std::size_t i) { return (y[i + 1] - y[i]) / (t[i + 1] - t[i]); };
  // Row 0: 2 h0 M0 + h0 M1 = 6 (s0 - f'(t0)).
  {
    const double h0 = t[1] - t[0];
    const double b = 2.0 * h0;
    c_prime[0] = h0 / b;
    d_prime[0] = 6.0 * (slope(0) - start_slope) / b;
  }
  // Rows 1..n-2: h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (s_i - s_{i-1}).
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h_prev = t[i] - t[i - 1];
    const double h = t[i + 1] - t[i];
    const double denom = 2.0 * (h_prev + h) - h_prev * c_prime[i - 1];
    c_prime[i] = h / denom;
    d_prime[i] = (6.0 * (slope(i) - slope(i - 1)) - h_prev * d_prime[i - 1]) / denom;
  }
  // Row n-1: h_{n-2} M_{n-2} + 2 h_{n-2} M_{n-1} = 6 (f'(t_end) - s_{n-2}).
  {
    const double h_prev = t[n - 1] - t[n - 2];
    const double denom = 2.0 * h_prev - h_prev * c_prime[n - 2];
    d_prime[n - 1] = (6.0 * (end_slope - slope(n - 2)) - h_prev * d_prime[n - 2]) / denom;
  }
  for (std::size_t i = n - 1; i-- > 0;) m[i] = d_prime[i] - c_prime[i] * m[i + 1];
  return m;
}

std::string number_text(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace

Trajectory Trajectory::from_columns(std::vector<std::string> joints, std::vector<double> time_s,
                                    std::vector<std::vector<double>> angles_rad,
                                    Interpolation interpolation) {
  if (joints.empty()) throw InputError("trajectory has no joint columns; expected at least one");
  for (std::size_t c = 0; c < joints.size(); ++c) {
    if (joints[c].empty()) {
      throw InputError("trajectory joint name " + std::to_string(c + 1) +
                       " is empty; expected a joint name");
    }
    for (std::size_t d = 0; d < c; ++d) {
      if (joints[d] == joints[c]) {
        throw InputError("trajectory joint '" + joints[c] + "' appears twice (columns " +
                         std::to_string(d + 1) + " and " + std::to_string(c + 1) +
                         "); expected each joint once");
      }
    }
  }
  if (time_s.empty()) throw InputError("trajectory has no rows; expected at least one");
  if (angles_rad.size() != joints.size()) {
    throw InputError("trajectory has " + std::to_string(joints.size()) + " joints but " +
                     std::to_string(angles_rad.size()) + " angle columns; expected one per joint");
  }
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i])) {
      throw InputError("trajectory time at row " + std::to_string(i + 1) + " is " +
                       number_text(time_s[i]) + "; expected a finite time");
    }
    if (i > 0 && !(time_s[i] > time_s[i - 1])) {
      throw InputError("trajectory time " + number_text(time_s[i]) + " s at row " +
                       std::to_string(i + 1) + " is not after the previous row's time " +
                       number_text(time_s[i - 1]) + " s; expected strictly increasing times");
    }
  }
  for (std::size_t c = 0; c < joints.size(); ++c) {
    if (angles_rad[c].size() != time_s.size()) {
      throw InputError("trajectory column '" + joints[c] + "' has " +
                       std::to_string(angles_rad[c].size()) + " values; expected " +
                       std::to_string(time_s.size()) + " (one per time)");
    }
    for (std::size_t i = 0; i < time_s.size(); ++i) {
      if (!std::isfinite(angles_rad[c][i])) {
        throw InputError("trajectory column '" + joints[c] + "' at row " + std::to_string(i + 1) +
                         " is " + number_text(angles_rad[c][i]) + "; expected a finite angle");
      }
    }
  }

  Trajectory trajectory;
  trajectory.joints_ = std::move(joints);
  trajectory.time_s_ = std::move(time_s);
  trajectory.angles_rad_ = std::move(angles_rad);
  trajectory.interpolation_ = interpolation;
  trajectory.secant_.reserve(trajectory.angles_rad_.size());
  for (const auto& y : trajectory.angles_rad_) {
    std::vector<double>& secant = trajectory.secant_.emplace_back(y.size() - 1);
    for (std::size_t i = 0; i + 1 < y.size(); ++i)
      secant[i] = (y[i + 1] - y[i]) / (trajectory.time_s_[i + 1] - trajectory.time_s_[i]);
  }
  if (interpolation == Interpolation::cubic_spline) {
    trajectory.second_derivative_.reserve(trajectory.angles_rad_.size());
    for (const auto& column : trajectory.angles_rad_) {
      trajectory.second_derivative_.push_back(
          clamped_spline_second_derivatives(trajectory.time_s_, column));
    }
  }
  return trajectory;
}

int Trajectory::column(const std::string& joint) const {
  const auto found = std::find(joints_.begin(), joints_.end(), joint);
  return found == joints_.end() ? -1 : static_cast<int>(found - joints_.begin());
}

const std::vector<double>& Trajectory::angles_rad(int column) const {
  check_column(column);
  return angles_rad_[static_cast<std::size_t>(column)];
}

void Trajectory::check_column(int column) const {
  if (column < 0 || column >= columns()) {
    throw std::out_of_range("trajectory column " + std::to_string(column) + " out of range [0, " +
                            std::to_string(columns()) + ")");
  }
}

std::size_t Trajectory::segment(double t) const {
  // The last knot at or before t (t >= start and t < end: neither past the last segment): a
  // binary search whose step is a conditional move, not a branch the predictor keeps missing.
  const double* base = time_s_.data();
  std::size_t length = time_s_.size();
  while (length > 1) {
    const std::size_t half = length / 2;
    base = base[half] <= t ? base + half : base;
    length -= half;
  }
  return static_cast<std::size_t>(base - time_s_.data());
}

TrajectorySample Trajectory::sample_segment(std::size_t c, std::size_t i, double t) const {
  const std::vector<double>& y = angles_rad_[c];
  const double t0 = time_s_[i];
  const double t1 = time_s_[i + 1];
  const double h = t1 - t0;
  const double secant = secant_[c][i];
  if (interpolation_ == Interpolation::linear) {
    return {y[i] + secant * (t - t0), secant};
  }
  // Cubic on [t0, t1] in terms of its end values and end second derivatives m0, m1 (written as
  // y0 + b (y1 - y0) + ... so that constant data give exactly that constant).
  const std::vector<double>& m = second_derivative_[c];
  const double a = (t1 - t) / h;  // 1 at t0, 0 at t1
  const double b = (t - t0) / h;  // 0 at t0, 1 at t1
  const double angle = y[i] + b * (y[i + 1] - y[i]) +
                       ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * (h * h / 6.0);
  const double rate =
      secant + (-(3.0 * a * a - 1.0) * m[i] + (3.0 * b * b - 1.0) * m[i + 1]) * (h / 6.0);
  return {angle, rate};
}

TrajectorySample Trajectory::sample(int column, double t) const {
  check_column(column);
  const auto c = static_cast<std::size_t>(column);
  if (std::isnan(t)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  if (t < time_s_.front()) return {angles_rad_[c].front(), 0.0};
  if (t >= time_s_.back()) return {angles_rad_[c].back(), 0.0};
  return sample_segment(c, segment(t), t);
}

double Trajectory::acceleration(int column, double t) const {
  check_column(column);
  if (std::isnan(t)) return std::numeric_limits<double>::quiet_NaN();
  if (interpolation_ == Interpolation::linear) return 0.0;
  if (t < time_s_.front() || t >= time_s_.back()) return 0.0;
  const std::size_t i = segment(t);
  const std::vector<double>& m = second_derivative_[static_cast<std::size_t>(column)];
  const double h = time_s_[i + 1] - time_s_[i];
  const double a = (time_s_[i + 1] - t) / h;
  const double b = (t - time_s_[i]) / h;
  return a * m[i] + b * m[i + 1];
}

template <class ColumnOf>
void Trajectory::sample_into(double t, std::size_t count, ColumnOf column_of,
                             std::span<TrajectorySample> out) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool before = t < time_s_.front(), after = t >= time_s_.back();
  const std::size_t i = std::isnan(t) || before || after ? 0 : segment(t);
  for (std::size_t k = 0; k < count; ++k) {
    const int column = column_of(k);
    if (column < 0) continue;
    const auto c = static_cast<std::size_t>(column);
    if (std::isnan(t))
      out[k] = {nan, nan};
    else if (before)
      out[k] = {angles_rad_[c].front(), 0.0};
    else if (after)
      out[k] = {angles_rad_[c].back(), 0.0};
    else
      out[k] = sample_segment(c, i, t);
  }
}

void Trajectory::sample_all(double t, std::span<TrajectorySample> out) const {
  if (out.size() != joints_.size()) {
    throw std::invalid_argument("Trajectory::sample_all: output holds " +
                                std::to_string(out.size()) + " samples, expected " +
                                std::to_string(joints_.size()));
  }
  sample_into(t, out.size(), [](std::size_t k) { return static_cast<int>(k); }, out);
}

void Trajectory::sample_columns(double t, std::span<const int> columns,
                                std::span<TrajectorySample> out) const {
  if (out.size() != columns.size())
    throw std::invalid_argument("Trajectory::sample_columns: output holds " +
                                std::to_string(out.size()) + " samples for " +
                                std::to_string(columns.size()) + " columns");
  for (int column : columns)
    if (column >= 0) check_column(column);
  sample_into(t, columns.size(), [&](std::size_t k) { return columns[k]; }, out);
}

// ---------------------------------------------------------------------------------------------
// The file reader

namespace {

constexpr std::string_view kWhitespace = " \t";

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(kWhitespace);
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(kWhitespace);
  return text.substr(first, last - first + 1);
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& ch : out) {
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  }
  return out;
}

// One comma-separated field: its trimmed text and the 1-based column where that text starts.
struct Field {
  std::string_view text;
  int column = 0;
};

void split_fields(std::string_view line, std::vector<Field>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    const std::string_view raw = line.substr(start, end - start);
    const auto lead = raw.find_first_not_of(kWhitespace);
    const std::size_t offset = lead == std::string_view::npos ? raw.size() : lead;
    fields.push_back({trim(raw), static_cast<int>(start + offset) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

enum class NumberStatus { ok, empty, not_a_number, not_finite, out_of_range };

// Locale-independent, whole-field number parsing (std::from_chars; a leading '+' is allowed).
NumberStatus parse_number(std::string_view text, double& value) {
  if (text.empty()) return NumberStatus::empty;
  std::string_view digits = text;
  if (digits.front() == '+') {
    digits.remove_prefix(1);
    if (digits.empty() || digits.front() == '-' || digits.front() == '+') {
      return NumberStatus::not_a_number;
    }
  }
  const char* const end = digits.data() + digits.size();
  const auto result = std::from_chars(digits.data(), end, value);
  if (result.ptr != end) return NumberStatus::not_a_number;
  if (result.ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (result.ec != std::errc()) return NumberStatus::not_a_number;
  if (!std::isfinite(value)) return NumberStatus::not_finite;
  return NumberStatus::ok;
}

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string text;
  for (const auto& item : items) {
    if (!text.empty()) text += separator;
    text += item;
  }
  return text;
}

class Parser {
 public:
  Parser(const std::string& file_name, const Model* model, std::vector<std::string>* warnings)
      : file_(file_name), model_(model), warnings_(warnings) {}

  Trajectory parse(const std::string& text, std::optional<Interpolation> interpolation) {
    std::string_view rest(text);
    if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);  // UTF-8 byte-order mark
    int line_number = 0;
    std::vector<Field> fields;
    while (!rest.empty()) {
      const std::size_t newline = rest.find('\n');
      std::string_view line = rest.substr(0, newline);
      rest = newline == std::string_view::npos ? std::string_view{} : rest.substr(newline + 1);
      if (line.ends_with('\r')) line.remove_suffix(1);
      ++line_number;
      const std::string_view content = trim(line);
      if (content.empty()) continue;
      if (content.front() == '#') {
        comment(line, line_number);
        continue;
      }
      split_fields(line, fields);
      if (header_line_ == 0) {
        header(fields, line_number);
      } else {
        row(fields, line, line_number);
      }
    }
    if (header_line_ == 0) {
      throw InputError({file_, std::max(line_number, 1), 0},
                       "no header row (the file is empty or holds only comments); expected a "
                       "header 'time,<joint>,<joint>,...'");
    }
    if (time_s_.empty()) {
      throw InputError({file_, header_line_, 0},
                       "no data rows after the header; expected at least one row of numbers '" +
                           header_text() + "'");
    }
    if (degrees_) {
      for (auto& column : angles_) {
        for (double& angle : column) angle = angle * std::numbers::pi / 180.0;
      }
    }
    if (model_ != nullptr && warnings_ != nullptr)
      for (std::size_t c = 0; c < joints_.size(); ++c) check_range(c);
    const Interpolation chosen =
        interpolation ? *interpolation : file_interpolation_.value_or(Interpolation::linear);
    return Trajectory::from_columns(joints_, std::move(time_s_), std::move(angles_), chosen);
  }

 private:
  // A comment line; "# units: deg|rad" and "# interpolation: linear|spline" are directives.
  void comment(std::string_view line, int line_number) {
    const std::size_t hash = line.find('#');
    const std::string_view body = line.substr(hash + 1);
    const std::size_t colon = body.find(':');
    if (colon == std::string_view::npos) return;
    const std::string key = lower(trim(body.substr(0, colon)));
    const bool is_units = key == "units" || key == "unit";
    const bool is_interpolation = key == "interpolation";
    if (!is_units && !is_interpolation) return;  // an ordinary comment

    const std::string_view raw_value = body.substr(colon + 1);
    const auto lead = raw_value.find_first_not_of(kWhitespace);
    const int value_column =
        static_cast<int>(hash + 1 + colon + 1 + (lead == std::string_view::npos ? 0 : lead)) + 1;
    const std::string value(trim(raw_value));
    const SourceLocation where{file_, line_number, value_column};
    const std::string name = is_units ? "units" : "interpolation";
    if (header_line_ != 0) {
      throw InputError(where, "'# " + name + ":' comment after the header (line " +
                                  std::to_string(header_line_) +
                                  "); expected it before the header row");
    }
    int& seen = is_units ? units_line_ : interpolation_line_;
    if (seen != 0) {
      throw InputError(where, "'# " + name + ":' given twice (first on line " +
                                  std::to_string(seen) + "); expected it once");
    }
    seen = line_number;
    if (is_units) {
      if (value == "deg") {
        degrees_ = true;
      } else if (value == "rad") {
        degrees_ = false;
      } else {
        throw InputError(where, "units '" + value + "'; expected 'deg' or 'rad'");
      }
    } else {
      try {
        file_interpolation_ = parse_interpolation(value);
      } catch (const InputError& error) {
        throw InputError(where, error.message());
      }
    }
  }

  void header(const std::vector<Field>& fields, int line_number) {
    header_line_ = line_number;
    const Field& first = fields.front();
    if (first.text != "time" && first.text != "time_s") {
      throw InputError({file_, line_number, first.column},
                       "first column of the header is '" + std::string(first.text) +
                           "'; expected 'time' or 'time_s' (then one column per joint)");
    }
    time_name_ = std::string(first.text);
    if (fields.size() < 2) {
      throw InputError({file_, line_number, first.column},
                       "the header has only a time column; expected at least one joint column: "
                       "'time,<joint>,<joint>,...'");
    }
    for (std::size_t c = 1; c < fields.size(); ++c) {
      const Field& field = fields[c];
      const SourceLocation where{file_, line_number, field.column};
      const std::string name(field.text);
      if (name.empty()) {
        throw InputError(where, "column " + std::to_string(c + 1) +
                                    " of the header is empty; expected a joint name");
      }
      for (std::size_t d = 0; d + 1 < c; ++d) {
        if (joints_[d] == name) {
          throw InputError(where, "column '" + name + "' appears twice in the header (columns " +
                                      std::to_string(d + 2) + " and " + std::to_string(c + 1) +
                                      "); expected each joint once");
        }
      }
      if (model_ != nullptr) {
        const auto& valid = model_->actuated_joint_names();
        if (std::find(valid.begin(), valid.end(), name) == valid.end()) {
          throw InputError(where, "column '" + name + "' is not an actuated joint of model '" +
                                      model_->name() + "'; expected one of: " + join(valid, ", "));
        }
      }
      joints_.push_back(name);
    }
    angles_.resize(joints_.size());
  }

  void row(const std::vector<Field>& fields, std::string_view line, int line_number) {
    const std::size_t expected = joints_.size() + 1;
    if (fields.size() < expected) {
      const std::string& missing = joints_[fields.size() - 1];
      throw InputError({file_, line_number, static_cast<int>(line.size()) + 1},
                       "row has " + std::to_string(fields.size()) + " fields but the header has " +
                           std::to_string(expected) + ": no value for column '" + missing +
                           "'; expected one value per column: '" + header_text() + "'");
    }
    if (fields.size() > expected) {
      const Field& extra = fields[expected];
      throw InputError({file_, line_number, extra.column},
                       "row has " + std::to_string(fields.size()) + " fields but the header has " +
                           std::to_string(expected) + ": extra field '" + std::string(extra.text) +
                           "' after column '" + joints_.back() +
                           "'; expected one value per column: '" + header_text() + "'");
    }
    if (time_s_.size() >= kMaxTrajectoryRows) {
      throw InputError({file_, line_number, 0},
                       "more than " + std::to_string(kMaxTrajectoryRows) +
                           " rows, the most a trajectory file may have (a limit against "
                           "runaway files); expected knots, not samples at the step rate");
    }
    const double time = number(fields[0], time_name_, "a time in seconds", line_number);
    if (!time_s_.empty() && !(time > time_s_.back())) {
      throw InputError({file_, line_number, fields[0].column},
                       "time " + std::string(fields[0].text) +
                           " s is not after the previous row's "
                           "time " +
                           previous_time_text_ + " s (line " + std::to_string(previous_time_line_) +
                           "); expected strictly increasing times");
    }
    const std::string angle_kind = degrees_ ? "an angle in degrees" : "an angle in radians";
    for (std::size_t c = 0; c < joints_.size(); ++c) {
      angles_[c].push_back(number(fields[c + 1], joints_[c], angle_kind, line_number));
    }
    time_s_.push_back(time);
    row_lines_.push_back(line_number);
    previous_time_text_ = std::string(fields[0].text);
    previous_time_line_ = line_number;
  }

  double number(const Field& field, const std::string& column_name, const std::string& expected,
                int line_number) const {
    double value = 0.0;
    const NumberStatus status = parse_number(field.text, value);
    if (status == NumberStatus::ok) return value;
    const SourceLocation where{file_, line_number, field.column};
    const std::string text(field.text);
    switch (status) {
      case NumberStatus::empty:
        throw InputError(where, "column '" + column_name + "' is empty; expected " + expected);
      case NumberStatus::not_finite:
        throw InputError(where, "column '" + column_name + "': '" + text +
                                    "' is not finite; expected " + expected + " (a finite number)");
      case NumberStatus::out_of_range:
        throw InputError(where, "column '" + column_name + "': '" + text +
                                    "' is out of the range of a double; expected " + expected);
      default:
        throw InputError(where, "column '" + column_name + "': '" + text +
                                    "' is not a number; expected " + expected);
    }
  }

  std::string header_text() const { return time_name_ + "," + join(joints_, ","); }

  // A warning for column c (angles in radians by now) when an angle is more than a full turn
  // (degrees without `# units: deg`?) or outside its joint's limits_rad, at the first such row.
  void check_range(std::size_t c) {
    const std::vector<double>& angles = angles_[c];
    const Joint& joint = model_->spec().joints[model_->joint_index(joints_[c])];
    const auto outside = [&](double a) {
      return joint.limits && (a < joint.limits->lower_rad || a > joint.limits->upper_rad);
    };
    std::size_t first = angles.size(), count = 0;
    bool beyond_turn = false, fits_as_degrees = true;
    for (std::size_t i = 0; i < angles.size(); ++i) {
      const bool turn = std::abs(angles[i]) > 2.0 * std::numbers::pi;
      if (outside(angles[i] * std::numbers::pi / 180.0)) fits_as_degrees = false;
      if (!turn && !outside(angles[i])) continue;
      beyond_turn = beyond_turn || turn;
      if (first == angles.size()) first = i;
      ++count;
    }
    if (count == 0) return;
    const double angle = angles[first];
    std::string what =
        joint.limits ? fmt::format("outside joint '{}''s range [{:g}, {:g}] rad (limits_rad, {}:{})",
                                   joint.name, joint.limits->lower_rad, joint.limits->upper_rad,
                                   joint.where.file, joint.where.line)
                     : "more than a full turn (2 pi rad)";
    if (!degrees_ && (beyond_turn || fits_as_degrees))
      what += ": looks like degrees: add `# units: deg`";
    warnings_->push_back(located_message(
        SourceLocation{file_, row_lines_[first], 0},
        fmt::format("column '{}': {:.4g} rad is {} ({} of {} rows)", joints_[c], angle, what,
                    count, angles.size())));
  }

  std::string file_;
  const Model* model_;
  std::vector<std::string>* warnings_;
  int header_line_ = 0;
  int units_line_ = 0;
  int interpolation_line_ = 0;
  bool degrees_ = false;
  std::optional<Interpolation> file_interpolation_;
  std::string time_name_;
  std::vector<std::string> joints_;
  std::vector<double> time_s_;
  std::vector<int> row_lines_;  // the file's line of each row
  std::vector<std::vector<double>> angles_;
  std::string previous_time_text_;
  int previous_time_line_ = 0;
};

}  // namespace

Trajectory parse_trajectory(const std::string& text, const std::string& file_name,
                            std::optional<Interpolation> interpolation, const Model* model,
                            std::vector<std::string>* warnings) {
  return Parser(file_name, model, warnings).parse(text, interpolation);
}

Trajectory load_trajectory(const std::string& path, std::optional<Interpolation> interpolation,
                           const Model* model, std::vector<std::string>* warnings) {
  return parse_trajectory(read_input_file(path, "trajectory file",
                                          "a readable CSV file 'time,<joint>,<joint>,...'",
                                          kMaxCsvFileBytes),
                          path, interpolation, model, warnings);
}

}  // namespace bipedsim
