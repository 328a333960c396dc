#include "walk_bench/measure.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <time.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace bipedsim::walk_bench {

namespace {
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

Timing time_call(const std::function<void()>& call) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_s();
  call();
  Timing t;
  t.cpu_s = thread_cpu_s() - cpu0;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return t;
}

Timing time_process(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t quiet;
  posix_spawn_file_actions_init(&quiet);
  posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&quiet, 2, "/dev/null", O_WRONLY, 0);
  const auto wall0 = std::chrono::steady_clock::now();
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, args[0], &quiet, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&quiet);
  if (spawned != 0) throw InputError(fmt::format("cannot start {}", argv[0]));
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  Timing t;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  t.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError(fmt::format("{} {} failed (status {})", argv[0], argv[1], status));
  return t;
}

AngleErrors compare_angles(const AngleSamples& run, const AngleSamples& reference,
                           const std::vector<int>& joints, int pitch, double stand_end_s) {
  AngleErrors e;
  e.joint_max_rad = e.joint_stand_max_rad = e.pitch_max_rad = 0.0;
  e.complete = true;
  double sum_sq = 0.0;
  long long terms = 0;
  // A run on a coarser output grid (a fixed step above 1 ms) is compared at the samples it has,
  // which must cover the whole run: a gap of more than 10 ms (or a run that stopped) is not.
  constexpr double kMaxGap_s = 0.010;
  double last_compared_s = 0.0, last_reference_s = 0.0;
  for (std::size_t k = 0; k < reference.count(); ++k) {
    if (!reference.filled[k]) continue;
    last_reference_s = reference.time_s(k);
    if (k >= run.count() || !run.filled[k]) {
      if (reference.time_s(k) - last_compared_s > kMaxGap_s) e.complete = false;
      continue;
    }
    last_compared_s = reference.time_s(k);
    for (int c : joints) {
      const double d = std::abs(run.at(k, c) - reference.at(k, c));
      const double diff = std::isnan(d) ? kInf : d;
      if (diff > e.joint_max_rad) e.joint_max_time_s = reference.time_s(k);
      sum_sq += diff * diff;
      ++terms;
      e.joint_max_rad = std::max(e.joint_max_rad, diff);
      if (reference.time_s(k) < stand_end_s)
        e.joint_stand_max_rad = std::max(e.joint_stand_max_rad, diff);
    }
    if (pitch >= 0) {
      const double d = std::abs(run.at(k, pitch) - reference.at(k, pitch));
      e.pitch_max_rad = std::max(e.pitch_max_rad, std::isnan(d) ? kInf : d);
    }
  }
  if (last_reference_s - last_compared_s > kMaxGap_s) e.complete = false;
  e.joint_rms_rad = terms > 0 ? std::sqrt(sum_sq / static_cast<double>(terms)) : kInf;
  if (!e.complete) e.joint_max_rad = e.pitch_max_rad = e.joint_rms_rad = kInf;
  return e;
}

void write_samples_csv(const std::filesystem::path& path, const AngleSamples& samples,
                       const std::vector<std::string>& coordinate_names) {
  std::ofstream out(path);
  out << "time_s";
  for (const std::string& name : coordinate_names) out << ',' << name;
  out << '\n';
  for (std::size_t k = 0; k < samples.count(); ++k) {
    out << fmt::format("{:.6f}", samples.time_s(k));
    for (int c = 0; c < samples.nq; ++c)
      out << ',' << (samples.filled[k] ? fmt::format("{}", samples.at(k, c)) : "");
    out << '\n';
  }
  if (!out) throw InputError("cannot write " + path.string());
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

double parse_number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double value = kNaN;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value) || value <= 0.0)
    throw InputError(fmt::format("{}: '{}' is not a positive number", what, text));
  return value;
}


std::string format_seconds(double value) {
  return std::isfinite(value) ? fmt::format("{:.4g}", value) : "-";
}
std::string format_error(double value) {
  return std::isfinite(value) ? fmt::format("{:.2e}", value) : "-";
}

void print_table(const std::vector<Row>& rows, double duration_s) {
  const auto format = fmt::runtime("{:<9} {:<30} {:>7} {:>7} {:>7} {:>7} {:>9} {:>9} {:>6} {:>9} {:>9} {:>9} {:>5}  {}\n");
  fmt::print(format, "engine", "integrator", "dt s", "wall s", "cpu s", "RTF", "command s",
             "joint err", "at s", "joint rms", "stand err", "pitch err", "steps", "status");
  for (const Row& r : rows) {
    const double rtf = duration_s / r.best.wall_s;
    const double at_s = r.errors.joint_max_time_s;
    fmt::print(format, r.engine, r.integrator,
               std::isfinite(r.dt_s) ? fmt::format("{:g}", r.dt_s) : "var",
               format_seconds(r.best.wall_s), format_seconds(r.best.cpu_s),
               std::isfinite(rtf) ? fmt::format("{:.1f}", rtf) : "-",
               format_seconds(r.command.wall_s), format_error(r.errors.joint_max_rad),
               std::isfinite(at_s) ? fmt::format("{:.3f}", at_s) : "-",
               format_error(r.errors.joint_rms_rad),
               format_error(r.errors.joint_stand_max_rad), format_error(r.errors.pitch_max_rad),
               r.ran ? fmt::format("{}", r.steps) : "-", r.status);
  }
  std::fflush(stdout);
}

Json row_json(const Row& r, double duration_s) {
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json o;
  o["engine"] = r.engine;
  o["integrator"] = r.integrator;
  o["dt_s"] = number(r.dt_s);
  o["ran"] = r.ran;
  o["completed"] = r.completed;
  o["fell"] = r.fell;
  o["stable"] = r.stable;
  o["steps_walked"] = r.steps;
  o["integrator_steps"] = r.integrator_steps;
  o["wall_s"] = number(r.best.wall_s);
  o["cpu_s"] = number(r.best.cpu_s);
  o["realtime_factor"] = number(duration_s / r.best.wall_s);
  o["command_wall_s"] = number(r.command.wall_s);  // load, run, log.csv and summary.json
  o["command_realtime_factor"] = number(duration_s / r.command.wall_s);
  o["typed_wall_s"] = number(r.typed.wall_s);  // the bipedsim program, start to exit
  o["typed_cpu_s"] = number(r.typed.cpu_s);
  o["typed_realtime_factor"] = number(duration_s / r.typed.wall_s);
  o["joint_error_max_rad"] = number(r.errors.joint_max_rad);
  o["joint_error_drop_stand_max_rad"] = number(r.errors.joint_stand_max_rad);
  o["pitch_error_max_rad"] = number(r.errors.pitch_max_rad);
  o["joint_error_max_time_s"] = number(r.errors.joint_max_time_s);
  o["joint_error_rms_rad"] = number(r.errors.joint_rms_rad);
  o["within_1e-3_rad"] = r.accurate();
  o["status"] = r.status;
  return o;
}

const Row* fastest(const std::vector<Row>& rows, const std::function<bool(const Row&)>& keep) {
  const Row* best = nullptr;
  for (const Row& r : rows)
    if (keep(r) && std::isfinite(r.best.wall_s) && (!best || r.best.wall_s < best->best.wall_s))
      best = &r;
  return best;
}

std::string describe(const Row& r) {
  return std::isfinite(r.dt_s) ? fmt::format("{} {} dt={:g}", r.engine, r.integrator, r.dt_s)
                               : fmt::format("{} {}", r.engine, r.integrator);
}

}  // namespace bipedsim::walk_bench
