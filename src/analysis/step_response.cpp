#include "analysis/step_response.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "core/number_pair.hpp"

namespace bipedsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Time where the line through (t0, y0), (t1, y1) reaches `level` (y0 != y1).
double crossing(double t0, double y0, double t1, double y1, double level) {
  if (y1 == y0) return t1;
  const double s = std::clamp((level - y0) / (y1 - y0), 0.0, 1.0);
  return t0 + s * (t1 - t0);
}

}  // namespace

void validate(const StepInfoOptions& o) {
  // Located at rise_low when it is no fraction in [0, 1), else at rise_high.
  const bool low_ok = std::isfinite(o.rise_low) && o.rise_low >= 0.0 && o.rise_low < 1.0;
  if (!(low_ok && std::isfinite(o.rise_high) && o.rise_low < o.rise_high && o.rise_high <= 1.0))
    throw InputError(SourceLocation{low_ok ? "rise_high" : "rise_low", 0, 0},
                     fmt::format("rise-time limits {},{}: expected two fractions 0 <= low < high "
                                 "<= 1 (stepinfo's default 0.1,0.9)",
                                 o.rise_low, o.rise_high));
  if (!(std::isfinite(o.settling_threshold) && o.settling_threshold > 0.0 &&
        o.settling_threshold < 1.0))
    throw InputError(SourceLocation{"settling_threshold", 0, 0},
                     fmt::format("settling threshold {}: expected a fraction in (0, 1) "
                                 "(stepinfo's default 0.02)",
                                 o.settling_threshold));
  auto finite = [](const std::optional<double>& v, const char* field) {
    if (v && !std::isfinite(*v))
      throw InputError(SourceLocation{field, 0, 0}, "expected a finite number");
  };
  finite(o.step_time_s, "step_time_s");
  finite(o.initial, "initial");
  finite(o.final_value, "final_value");
  finite(o.reference, "reference");
}

StepInfo step_info(std::span<const double> t, std::span<const double> y,
                   const StepInfoOptions& options) {
  validate(options);
  if (t.size() != y.size()) throw std::invalid_argument("step_info: t and y differ in size");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("step_info: a value is not finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw std::invalid_argument("step_info: time is not strictly increasing");
  }
  StepInfo info;
  info.step_time_s = options.step_time_s.value_or(t.empty() ? 0.0 : t[0]);
  const std::size_t first =
      static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), info.step_time_s) - t.begin());
  if (t.size() < first + 2)
    throw std::invalid_argument("step_info: fewer than 2 samples at or after the step time");
  const std::size_t n = t.size();
  const double t0 = info.step_time_s;
  info.initial = options.initial.value_or(y[first]);
  info.final_value = options.final_value.value_or(y[n - 1]);
  info.end_value = y[n - 1];
  info.steady_state_error = options.reference ? *options.reference - info.end_value : kNaN;
  const double change = info.final_value - info.initial;

  if (change == 0.0) {
    // No step to measure: the peak is the largest excursion either way.
    std::size_t k = first;
    for (std::size_t i = first; i < n; ++i)
      if (std::abs(y[i] - info.initial) > std::abs(y[k] - info.initial)) k = i;
    info.peak = y[k];
    info.peak_time_s = t[k] - t0;
    info.rise_time_s = info.settling_time_s = info.overshoot_pct = info.undershoot_pct = kNaN;
    info.settled = false;
    info.note = "the response ends where it starts (y_final = y_init): rise time, settling time "
                "and overshoot are undefined";
    return info;
  }

  // Progress along the step: 0 at y_init, 1 at y_final, whatever the step's sign.
  auto progress = [&](std::size_t i) { return (y[i] - info.initial) / change; };

  // Rise: first crossing of the low limit, then the first crossing of the high limit after it.
  auto first_reach = [&](std::size_t from, double level) -> std::optional<double> {
    for (std::size_t i = from; i < n; ++i) {
      if (progress(i) >= level) {
        if (i == first) return t[i];
        return crossing(t[i - 1], progress(i - 1), t[i], progress(i), level);
      }
    }
    return std::nullopt;
  };
  // The high limit is reached after the low one: the interpolated response passes the low
  // level on its way (or both are at the first sample).
  const std::optional<double> low = first_reach(first, options.rise_low);
  const std::optional<double> high = first_reach(first, options.rise_high);
  info.rise_time_s = low && high ? *high - *low : kNaN;

  // Settling: the band |y - y_final| <= threshold |change|, from the last sample outside it.
  const double band = options.settling_threshold * std::abs(change);
  info.settling_band = band;
  std::optional<std::size_t> last_outside;
  for (std::size_t i = n; i-- > first;) {
    if (std::abs(y[i] - info.final_value) > band) {
      last_outside = i;
      break;
    }
  }
  if (!last_outside) {
    info.settling_time_s = 0.0;
  } else if (*last_outside == n - 1) {
    info.settling_time_s = kNaN;
    info.settled = false;
  } else {
    const std::size_t k = *last_outside;
    const double edge = y[k] > info.final_value ? info.final_value + band : info.final_value - band;
    info.settling_time_s = crossing(t[k], y[k], t[k + 1], y[k + 1], edge) - t0;
  }

  // Peak in the step's direction, and how far it first went the wrong way.
  std::size_t peak = first;
  double min_progress = 0.0;
  for (std::size_t i = first; i < n; ++i) {
    if (progress(i) > progress(peak)) peak = i;
    min_progress = std::min(min_progress, progress(i));
  }
  info.peak = y[peak];
  info.peak_time_s = t[peak] - t0;
  info.overshoot_pct = 100.0 * std::max(0.0, progress(peak) - 1.0);
  info.undershoot_pct = 100.0 * std::max(0.0, -min_progress);
  if (!low || !high)
    info.note = "the response never reaches the rise-time limits: rise time undefined";
  if (!info.settled)
    info.note += std::string(info.note.empty() ? "" : "; ") +
                 "still outside the settling band at the last sample: not settled";
  return info;
}

Json to_json(const StepInfo& info) {
  Json j;
  j["rise_time_s"] = number_or_null(info.rise_time_s);
  j["settling_time_s"] = number_or_null(info.settling_time_s);
  j["overshoot_pct"] = number_or_null(info.overshoot_pct);
  j["peak"] = number_or_null(info.peak);
  j["peak_time_s"] = number_or_null(info.peak_time_s);
  j["steady_state_error"] = number_or_null(info.steady_state_error);
  j["undershoot_pct"] = number_or_null(info.undershoot_pct);
  j["initial"] = number_or_null(info.initial);
  j["final_value"] = number_or_null(info.final_value);
  j["end_value"] = number_or_null(info.end_value);
  j["step_time_s"] = number_or_null(info.step_time_s);
  j["settled"] = info.settled;
  if (!info.note.empty()) j["note"] = info.note;
  return j;
}

// ---------------------------------------------------------------------------------------------
// CSV

namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

struct Field {
  std::string_view text;  // trimmed
  int column = 1;         // 1-based character column of the field's start in the line
};

std::vector<Field> split(std::string_view line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    const std::string_view raw = line.substr(start, end - start);
    const std::size_t lead = raw.find_first_not_of(" \t");
    fields.push_back({trim(raw), static_cast<int>(start + (lead == std::string_view::npos ? 0 : lead)) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "'" : ", '") + n + "'";
  return text;
}

// Which columns of the header are read: the time and the response.
struct UsedColumns {
  std::size_t time = 0, value = 0;
};

// The header line: every column name into r.columns, r.time_column and r.value_column chosen.
UsedColumns read_header(const std::vector<Field>& fields, const SourceLocation& line,
                        const std::optional<std::string>& time_column,
                        const std::optional<std::string>& value_column, ResponseColumns& r) {
  for (const Field& f : fields) {
    if (f.text.empty())
      throw InputError({line.file, line.line, f.column},
                       "empty column name in the header; expected a name for every column");
    r.columns.emplace_back(f.text);
  }
  auto find = [&](const std::string& name) -> std::optional<std::size_t> {
    const auto it = std::find(r.columns.begin(), r.columns.end(), name);
    if (it == r.columns.end()) return std::nullopt;
    return static_cast<std::size_t>(it - r.columns.begin());
  };
  UsedColumns used;
  if (time_column) {
    const auto i = find(*time_column);
    if (!i)
      throw InputError(line, fmt::format("no time column '{}'; the header has {}", *time_column,
                                         join(r.columns)));
    used.time = *i;
  } else {
    used.time = find("time_s").value_or(find("time").value_or(find("t").value_or(0)));
  }
  if (value_column) {
    const auto i = find(*value_column);
    if (!i)
      throw InputError(line, fmt::format("no column '{}'; the header has {}", *value_column,
                                         join(r.columns)));
    used.value = *i;
  } else {
    if (r.columns.size() < 2)
      throw InputError(line, fmt::format("the header has only {}; expected a time column and a "
                                         "response column",
                                         join(r.columns)));
    used.value = used.time == 0 ? 1 : 0;
  }
  if (used.value == used.time)
    throw InputError(line, fmt::format("the response column '{}' is the time column; expected "
                                       "two different columns",
                                       r.columns[used.value]));
  r.time_column = r.columns[used.time];
  r.value_column = r.columns[used.value];
  return used;
}

// A data row: its time and response appended to r (finite numbers, time increasing).
void read_row(const std::vector<Field>& fields, const SourceLocation& line, int header_line,
              const UsedColumns& used, ResponseColumns& r) {
  if (fields.size() != r.columns.size())
    throw InputError(line, fmt::format("{} fields; expected {} as in the header (line {})",
                                       fields.size(), r.columns.size(), header_line));
  double values[2] = {0.0, 0.0};
  const std::size_t which[2] = {used.time, used.value};
  for (int k = 0; k < 2; ++k) {
    const Field& f = fields[which[k]];
    const std::string item(f.text);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || errno == ERANGE)
      throw InputError({line.file, line.line, f.column},
                       fmt::format("column '{}' is '{}'; expected a number", r.columns[which[k]],
                                   item));
    if (!std::isfinite(v))
      throw InputError({line.file, line.line, f.column},
                       fmt::format("column '{}' is '{}'; expected a finite number",
                                   r.columns[which[k]], item));
    values[k] = v;
  }
  if (!r.time_s.empty() && !(values[0] > r.time_s.back()))
    throw InputError({line.file, line.line, fields[used.time].column},
                     fmt::format("time {} does not increase (previous row {}); expected "
                                 "strictly increasing time",
                                 values[0], r.time_s.back()));
  r.time_s.push_back(values[0]);
  r.value.push_back(values[1]);
}

}  // namespace

ResponseColumns parse_response_csv(const std::string& text, const std::string& file_name,
                                   const std::optional<std::string>& time_column,
                                   const std::optional<std::string>& value_column) {
  ResponseColumns r;
  std::string_view rest = text;
  int line_number = 0, header_line = 0;
  UsedColumns used;
  while (!rest.empty()) {
    const std::size_t newline = rest.find('\n');
    std::string_view line = rest.substr(0, newline);
    rest = newline == std::string_view::npos ? std::string_view{} : rest.substr(newline + 1);
    if (line.ends_with('\r')) line.remove_suffix(1);
    ++line_number;
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    const SourceLocation where{file_name, line_number, 0};
    if (header_line == 0) {
      header_line = line_number;
      used = read_header(split(line), where, time_column, value_column, r);
    } else {
      read_row(split(line), where, header_line, used, r);
    }
  }
  if (header_line == 0)
    throw InputError({file_name, std::max(line_number, 1), 0},
                     "no header line; expected column names, then rows of numbers");
  if (r.time_s.size() < 2)
    throw InputError({file_name, line_number, 0},
                     fmt::format("{} data rows; expected at least 2", r.time_s.size()));
  return r;
}

ResponseColumns read_response_csv(const std::filesystem::path& path,
                                  const std::optional<std::string>& time_column,
                                  const std::optional<std::string>& value_column) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path.string(), 0, 0}, "cannot open the file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_response_csv(ss.str(), path.string(), time_column, value_column);
}

std::pair<double, double> parse_rise_limits(const std::string& text, const std::string& where) {
  const auto [low, high] = parse_number_pair(text, where, "0.1,0.9");
  if (!(low >= 0.0 && low < high && high <= 1.0))
    throw InputError(SourceLocation{where, 0, 0},
                     fmt::format("{},{}: expected fractions 0 <= LOW < HIGH <= 1", low, high));
  return {low, high};
}

}  // namespace bipedsim
