#pragma once
// PID laws of the paper (figures 2-4). Each is a pure function of the error, its rate and its
// integral: the integral is a state of the simulation (SimState), never hidden in an object, so
// a run can be paused, copied, replayed and differentiated.
#include <algorithm>
#include <cmath>
#include <optional>

namespace bipedsim {

/// Proportional, derivative and integral gains, in the paper's order (Kp, Kd, Ki).
struct PidGains {
  double kp = 0.0;
  double kd = 0.0;
  double ki = 0.0;
};

/// The paper's gains (section "Tuning the coefficients of the PID controller"), the defaults.
inline constexpr PidGains paper_servo_gains{241.0, 110.0, 55.0};        ///< N·m/rad, N·m·s/rad, N·m/(rad·s)
inline constexpr PidGains paper_ground_gains{1.8e6, 3e4, 11e6};         ///< N/m, N·s/m, N/(m·s)
inline constexpr PidGains paper_friction_gains{8e4, 5e3, 1e5};          ///< N/m, N·s/m, N/(m·s)

/// u = Kp e + Kd de + Ki ∫e.
inline double pid_output(const PidGains& g, double error, double error_rate, double integral) {
  return g.kp * error + g.kd * error_rate + g.ki * integral;
}

/// A PID output after an optional symmetric limit, and the rate its integral should grow at.
struct LimitedPid {
  double output = 0.0;
  double integral_rate = 0.0;
  bool saturated = false;
};

/// Applies |u| <= limit with conditional-integration anti-windup: while saturated, the integral
/// stops growing in the direction that pushes further into the limit.
inline LimitedPid limited_pid(const PidGains& g, double error, double error_rate, double integral,
                              std::optional<double> limit) {
  LimitedPid r{pid_output(g, error, error_rate, integral), error, false};
  if (limit && std::abs(r.output) > *limit) {
    r.saturated = true;
    r.output = std::clamp(r.output, -*limit, *limit);
    if (r.output * error > 0) r.integral_rate = 0.0;
  }
  return r;
}

}  // namespace bipedsim
