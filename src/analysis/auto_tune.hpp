#pragma once
// Requirements on the tuning rigs' results, the cost of a run, and automatic tuning: a search
// of PID gains (a start design, then NLopt's derivative-free Subplex on log10 gains) for the
// lowest cost that meets the requirements, then a search on with every gain perturbed by a
// margin, verified by re-simulation. docs/tuning.md describes the requirements and the cost.
#include <atomic>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/tuning_rigs.hpp"

namespace bipedsim {

// ---------------------------------------------------------------------------------------------
// Requirements

/// One requirement checked on a result: value <= limit.
struct RequirementCheck {
  std::string name;    ///< e.g. "max_overshoot_pct"
  double limit = 0.0;
  double value = 0.0;
  bool pass = false;
  double violation = 0.0;  ///< how far it misses, normalized (>= 0; 0 when it passes)
};

struct ServoRequirements {
  std::optional<double> max_overshoot_pct, max_settling_s, max_rise_s;
  std::optional<double> max_steady_state_error_rad;  ///< |reference - final|
  std::optional<double> max_torque_Nm;               ///< peak |torque|
  bool any() const;
};
struct GroundRequirements {
  std::optional<double> max_sink_m;
  bool no_bounce = false;
  std::optional<double> max_settling_s;
  bool any() const;
  static GroundRequirements paper() { return {0.01, true, std::nullopt}; }
};
struct FrictionRequirements {
  std::optional<double> max_slide_m, max_final_slide_m, max_settling_s;
  bool any() const;
  static FrictionRequirements paper() { return {0.01, std::nullopt, std::nullopt}; }
};

/// Checks with every limit scaled by `tighten` (1: as given; the search tightens them: < 1).
/// A run that did not complete fails every requirement.
std::vector<RequirementCheck> check(const ServoRigResult& r, const ServoRequirements& q,
                                    double tighten = 1.0);
std::vector<RequirementCheck> check(const GroundRigResult& r, const GroundRequirements& q,
                                    double tighten = 1.0);
std::vector<RequirementCheck> check(const FrictionRigResult& r, const FrictionRequirements& q,
                                    double tighten = 1.0);
bool all_pass(const std::vector<RequirementCheck>& checks);

// ---------------------------------------------------------------------------------------------
// Automatic tuning

/// The cost the automatic tuning minimizes among gains that meet the requirements:
///   cost = settling_time_s + effort_weight * peak_effort / effort_scale
/// servo: peak |torque| / (m g l); ground: peak normal force / (m g); friction: peak |friction
/// force| / push force. (Settling time: the rig's, in seconds.)
double servo_cost(const ServoRig& rig, const ServoRigResult& r, double effort_weight);
double ground_cost(const GroundRig& rig, const GroundRigResult& r, double effort_weight);
double friction_cost(const FrictionRig& rig, const FrictionRigResult& r, double effort_weight);

/// Significant digits of the gains automatic tuning reports. The search simulates only gains
/// with this many digits, so the numbers printed are the gains that were simulated.
inline constexpr int kGainDigits = 4;
/// A gain as automatic tuning prints it: kGainDigits significant digits ("1220", "78.86").
std::string gain_text(double gain);
/// Each gain replaced by the number gain_text prints (the nearest double to that decimal).
PidGains printed_gains(const PidGains& gains);

struct AutoTuneOptions {
  int max_evaluations = 150;   ///< simulations of each search phase (verification not counted)
  double effort_weight = 0.1;  ///< s per unit of normalized peak effort
  double decades = 2.0;        ///< search box: each starting gain times 10^(+-decades)
  double limit_tightening = 0.02;  ///< the search asks for limits 2 % tighter than given
  /// Each tuned gain may be off by this fraction: the answer must meet the requirements at
  /// every corner of gains x (1 +- gain_margin), and its cost is the worst there. 0: no margin.
  double gain_margin = 0.05;
  int verify_candidates = 3;   ///< best feasible gains re-simulated, in order of cost
};

/// What a caller may watch and stop of a search, passed in (both optional). `progress(done,
/// most)` is called after each simulation of the search (verification included), from any of
/// its threads, several at once with a margin: done counts up to at most `most` =
/// max_evaluations (twice with a gain margin: two phases) + verify_candidates. When `cancel`
/// becomes true the search stops before its next point and throws AutoTuneCancelled.
struct AutoTuneControl {
  std::function<void(int done, int most)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

/// Thrown by a search whose AutoTuneControl::cancel was set.
class AutoTuneCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One requirement over the margin set (the answer's gains and the corners around them).
struct MarginCheck {
  std::string name;
  double limit = 0.0;
  double worst_value = 0.0;  ///< the value farthest past the limit (NaN: not settled, diverged)
  double slack = 0.0;        ///< limit - worst_value (< 0 or NaN: missed somewhere)
  std::string where;         ///< "the gains" or the corner, e.g. "kp +5 %, kd -5 %, ki +5 %"
  bool pass = false;
};

/// The requirements and the cost over the margin set of the reported gains.
struct MarginReport {
  double fraction = 0.0;  ///< gain_margin
  std::string set;        ///< which gains were simulated, in words
  int runs = 0;           ///< corners simulated for this report (the gains' own run not counted)
  std::vector<MarginCheck> checks;
  double cost = 0.0;        ///< at the gains
  double worst_cost = 0.0;  ///< the highest over the margin set
  std::string worst_cost_where;
  bool pass = false;  ///< every requirement met at the gains and every corner
};

struct AutoTuneReport {
  bool found = false;         ///< gains found and verified
  PidGains start, gains;      ///< gains (printed_gains): the verified ones, else the best attempt
  double cost = 0.0;          ///< of `gains` (NaN when the run failed)
  int evaluations = 0;        ///< simulations of the search (margin corners included)
  int margin_evaluations = 0; ///< of those, the search on with the margin
  int verification_runs = 0;
  std::string algorithm;      ///< e.g. "15-point start design + NLopt LN_SBPLX on log10 gains"
  std::string verification;   ///< what re-simulating showed
  std::string message;        ///< one line for a person
  std::vector<RequirementCheck> checks;  ///< of `gains`, re-simulated, limits as given
  std::optional<MarginReport> margin;    ///< over the margin set of `gains` (gain_margin > 0)
};

struct ServoAutoResult { AutoTuneReport report; ServoRig rig; ServoRigResult result; };
struct GroundAutoResult { AutoTuneReport report; GroundRig rig; GroundRigResult result; };
struct FrictionAutoResult { AutoTuneReport report; FrictionRig rig; FrictionRigResult result; };

/// Searches log10 gains in the box around rig.gains (gains that start at 0 stay 0) for the
/// lowest cost that meets the requirements; then, with a gain margin, searches on from there
/// for the lowest worst cost over the margin set among gains whose whole margin set meets them.
/// The best candidates are re-simulated with half the step (CVODE: tolerances / 10); the first
/// that passes is the answer. `result` is the run of the answer (or of the best attempt when
/// nothing was found).
ServoAutoResult auto_tune_servo(const ServoRig& rig, const ServoRequirements& req,
                                const AutoTuneOptions& options = {},
                                const AutoTuneControl& control = {});
GroundAutoResult auto_tune_ground(const GroundRig& rig, const GroundRequirements& req,
                                  const AutoTuneOptions& options = {},
                                  const AutoTuneControl& control = {});
FrictionAutoResult auto_tune_friction(const FrictionRig& rig, const FrictionRequirements& req,
                                      const AutoTuneOptions& options = {},
                                      const AutoTuneControl& control = {});

/// A rig run as its user asked (`bipedsim tune RIG [--auto]`, Python's tune_*): with `tune`,
/// tuned to the requirements first (`rig` then holds the gains found, `report` says how);
/// without, run with the rig's own gains (`report` empty). `control` watches and stops the search.
template <class Rig, class Result>
struct RigRun {
  Rig rig;
  Result result;
  std::optional<AutoTuneReport> report;
};
RigRun<ServoRig, ServoRigResult> run_or_tune(const ServoRig& rig, const ServoRequirements& req,
                                             const std::optional<AutoTuneOptions>& tune,
                                             const AutoTuneControl& control = {});
RigRun<GroundRig, GroundRigResult> run_or_tune(const GroundRig& rig,
                                               const GroundRequirements& req,
                                               const std::optional<AutoTuneOptions>& tune,
                                               const AutoTuneControl& control = {});
RigRun<FrictionRig, FrictionRigResult> run_or_tune(const FrictionRig& rig,
                                                   const FrictionRequirements& req,
                                                   const std::optional<AutoTuneOptions>& tune,
                                               const AutoTuneControl& control = {});

}  // namespace bipedsim
