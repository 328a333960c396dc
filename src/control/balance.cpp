#include "control/balance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "control/biped_kinematics.hpp"
#include "control/zmp_preview.hpp"

namespace bipedsim {
namespace {

// After a touchdown, another step only after this many T_c: the touchdown's impact rings through
// the CoM's rate for about that long (measured: its filtered ξ overshoots for ~0.1 s).
constexpr double kRestepDwell = 0.4;
// How far below the stance sole's level a swing sole may go with its contact signal off.
constexpr double kSunkDepth_m = 0.01;
// In a step's second half a swing sole down to the stance sole's level is a touchdown.
constexpr double kDownHeight_m = 0.0;
// The largest sag compensation of a servo's target (a fall must not wind it up without bound).
constexpr double kMaxSag_rad = 0.5;

enum class Phase { stand = 0, step = 1, settle = 2, close = 3 };

// Every length and time a scenario does not give is derived from the model in make_balance.
struct Parameters {
  double com_height_m = 0.0, ankle_gain = 1.0, hip_gain_radpm = 0.0, max_pitch_rad = 0.3;
  double step_margin_m = 0.0, step_time_s = 0.0, close_time_s = 0.0, settle_s = 0.0,
         max_step_m = 0.0;
  double step_beyond_m = 0.0, foot_clearance_m = 0.0, blend_s = 0.05, start_s = 0.0;
  double signal_off_delay_s = 0.02, signal_lead_s = 0.03, cop_time_s = 0.0,
         rate_filter_s = 0.0;
  // −1: not given (0 is a value: no look-ahead, no compensation).
  double step_lookahead_s = -1.0, sag_time_s = -1.0;
};

// The controller's memory (SimState::z): these slots, then four blocks of one per servo.
enum Slot {
  kStart, kPhase, kPhaseStart, kStance, kAnkle0, kAnkle1, kStepZmp, kSwingFrom, kLanding,
  kBlendStart, kBlendTime, kStartCom, kCopShift, kComRate, kSunk, kHeightFrom, kCaptureLast,
  kCaptureRate, kSettleFrom, kSlots
};
enum Block { kFrom, kPrevious, kGuess, kSag, kBlocks };

// What a foot's sole sensors read: the sum of its points' normal forces.
double foot_load_N(const SensorReadings& r, int foot) {
  double load_N = 0.0;
  for (const double n : r.feet[foot].point_normal_N) load_N += n;
  return load_N;
}

// The quintic ramp 10u³ − 15u⁴ + 6u⁵ of u in [0, 1]: zero rate and acceleration at both ends.
double quintic(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

// What the sensors say, in the plan frame (x along the ground from where the run started).
struct Estimate {
  double com_m = 0.0, rate_mps = 0.0, height_m = 0.0, capture_m = 0.0;
  double capture_rate_mps = 0.0;  // ξ̇, low-passed
  double other_ankle_m = 0.0;  // the other foot's ankle relative to the stance one
  double other_sole_above_m = 0.0;  // the other sole's lowest point above the stance one's
  // From the soles' force sensors; NaN while they carry less than a tenth of the weight.
  double cop_m = std::numeric_limits<double>::quiet_NaN();
};

class Balance final : public Controller {
 public:
  Balance(const ControllerContext& c, Parameters p);
  std::string type() const override { return kBalanceType; }
  double control_period_s() const override { return period_s_; }
  int state_size() const override { return kSlots + kBlocks * biped_.servos; }
  std::string state_name(int i) const override;
  void start(const SensorReadings& readings, std::span<double> state) const override;
  void tick(const SensorReadings& readings, std::span<double> state,
            ControllerCommand& command) const override;

 private:
  Estimate estimate(const SensorReadings& r, std::span<const double> state) const;
  /// The same from the stance foot's CoM estimate `at` (estimate_com for state's stance foot).
  Estimate estimate(const BipedComEstimate& at, const SensorReadings& r,
                    std::span<const double> state) const;
  void update_phase(const SensorReadings& r, const Estimate& e, std::span<double> state) const;
  void begin_step(const SensorReadings& r, const Estimate& e, std::span<double> state) const;
  void enter(Phase phase, double t_s, std::span<double> state) const;
  void touch_down(double t_s, const Estimate& e, std::span<double> state) const;
  double landing_m(double t_s, const Estimate& e, std::span<const double> state) const;
  void begin_blend(double t_s, double blend_s, std::span<double> state) const;
  // The posture's goal now.
  BipedPoseGoal goal(double t_s, const Estimate& e, std::span<const double> state) const;
  // The CoP's usable range [back_m, front_m] and the CoM's reference, in the plan frame.
  struct Support {
    double reference_m = 0.0, back_m = 0.0, front_m = 0.0;
  };
  Support support(double t_s, std::span<const double> state) const;
  // One sole's: its middle, and its ends less the inset, for the foot's ankle at ankle_m.
  Support sole(double ankle_m) const;
  // The CoP shift's bound: half the sole.
  double half_sole_m() const { return 0.5 * (biped_.legs[0].toe_m - biped_.legs[0].heel_m); }
  // A tenth of the robot's weight: a sole carrying more is on the ground.
  double loaded_N() const {
    return 0.1 * biped_.model->total_mass_kg() * biped_.model->gravity_mps2();
  }
  // The CoP the capture-point law wants, and held to the support.
  struct CopGoal {
    double reference_m = 0.0, wanted_m = 0.0, cop_m = 0.0;
  };
  bool outside(const Estimate& e, const Support& support, double lookahead_s) const;
  CopGoal cop_goal(double t_s, const Estimate& e, std::span<const double> state) const;
  void posture(const SensorReadings& r, const BipedPoseGoal& g, std::span<const double> state,
               std::vector<double>& angles) const;
  void lowered_pose(const BipedPoseGoal& g, std::vector<double>& angles) const;
  void command_targets(const SensorReadings& r, const Estimate& e, std::span<double> state,
                       ControllerCommand& command) const;
  bool reaches(double step_m) const;
  // How long the swing of a step or of the close lasts.
  double swing_time_s(Phase phase) const {
    return phase == Phase::close ? p_.close_time_s : p_.step_time_s;
  }
  double height_m(double t_s, std::span<const double> state) const;
  void set_max_step();
  double block(std::span<const double> state, Block b, int servo) const {
    return state[kSlots + b * biped_.servos + servo];
  }
  double& block(std::span<double> state, Block b, int servo) const {
    return state[kSlots + b * biped_.servos + servo];
  }

  BipedKinematics biped_;
  Parameters p_;
  double period_s_;
  double time_constant_s_;  // the LIPM's √(z_c / g) at the controller's CoM height
  double inset_m_;          // how far inside a sole's ends the CoP is counted on
};

Balance::Balance(const ControllerContext& c, Parameters p)
    : biped_(biped_kinematics(c.model, c.joints, kBalanceType)), p_(p),
      period_s_(c.control_period_s) {
  p_.com_height_m = checked_com_height_m(biped_, p_.com_height_m);
  time_constant_s_ = lipm_time_constant_s(p_.com_height_m, biped_.model->gravity_mps2());
  const LegKinematics& leg = biped_.legs[0];
  const double sole_m = leg.toe_m - leg.heel_m;
  inset_m_ = 0.1 * sole_m;
  if (p_.step_time_s == 0.0) p_.step_time_s = 0.8 * time_constant_s_;
  if (p_.close_time_s == 0.0) p_.close_time_s = 1.5 * time_constant_s_;
  if (p_.settle_s == 0.0) p_.settle_s = 3.0 * time_constant_s_;
  if (p_.start_s == 0.0) p_.start_s = 4.0 * time_constant_s_;
  if (p_.cop_time_s == 0.0) p_.cop_time_s = 0.2 * time_constant_s_;
  if (p_.rate_filter_s == 0.0) p_.rate_filter_s = 0.05 * time_constant_s_;
  if (p_.step_lookahead_s < 0.0) p_.step_lookahead_s = 0.4 * time_constant_s_;
  if (p_.sag_time_s < 0.0) p_.sag_time_s = 0.4 * time_constant_s_;
  if (p_.foot_clearance_m == 0.0) p_.foot_clearance_m = leg.ankle_height_m;
  if (p_.hip_gain_radpm == 0.0) p_.hip_gain_radpm = 1.0 / (0.5 * sole_m);
  if (!(p_.step_margin_m > -0.5 * sole_m))
    throw ControllerParameterError(
        "step_margin_m", fmt::format("{:g} m must be > -{:g} m (half the sole: a step "
                                     "before the capture point leaves the sole's middle)",
                                     p_.step_margin_m, 0.5 * sole_m));
  for (const auto& [key, swing_s] : {std::pair{"step_time_s", p_.step_time_s},
                                     std::pair{"close_time_s", p_.close_time_s}})
    if (!(p_.signal_off_delay_s + p_.signal_lead_s < swing_s))
      throw ControllerParameterError(
          key, fmt::format("{:g} s must be longer than the foot's {:g} s off the ground's "
                           "signal margins",
                           swing_s, p_.signal_off_delay_s + p_.signal_lead_s));
  set_max_step();
}

std::string Balance::state_name(int i) const {
  static const char* names[] = {"start time",     "phase",          "phase start",
                                "stance foot",    "ankle x foot 0", "ankle x foot 1",
                                "step ZMP",       "swing start x",  "landing x",
                                "blend start",    "blend time",     "start CoM",
                                "CoP shift",      "CoM rate",       "swing foot sunk",
                                "CoM height from", "capture point last tick",
                                "capture point rate", "settle from"};
  static_assert(sizeof(names) / sizeof(names[0]) == kSlots);
  if (i < kSlots) return names[i];
  static const char* blocks[] = {"blend from", "previous target", "leg solution",
                                 "sag compensation"};
  return fmt::format("{} {}", blocks[(i - kSlots) / biped_.servos], (i - kSlots) % biped_.servos);
}

// The widest stances of a step of `step_m`: forward and backward, both feet down with the CoM
// over either, and the swing foot at its clearance mid-step.
bool Balance::reaches(double step_m) const {
  std::vector<double> angles = crouched_angles(biped_);
  const double centre = biped_.legs[0].sole_centre_m;
  for (const double step : {step_m, -step_m})
    for (const Vec2& other : {Vec2(step, 0.0), Vec2(0.5 * step, p_.foot_clearance_m)})
      for (const double com : {centre, other.x() + centre}) {
        BipedPoseGoal g;
        g.other_ankle_m = other;
        g.com_m = Vec2(com, p_.com_height_m);
        if (!biped_pose(biped_, g, angles)) return false;
      }
  return true;
}

// max_step_m when not given: 90 % of the longest step the legs reach (bisection to 1 mm).
void Balance::set_max_step() {
  if (p_.max_step_m == 0.0) {
    double reached = 0.0, missed = biped_.leg_length_m;
    while (missed - reached > 1e-3) {
      const double mid = 0.5 * (reached + missed);
      (reaches(mid) ? reached : missed) = mid;
    }
    p_.max_step_m = 0.9 * reached;
  }
  if (!reaches(p_.max_step_m))
    throw ControllerParameterError(
        "max_step_m", fmt::format("{:g} m: the legs cannot reach a step that long with the CoM "
                                  "at com_height_m = {:.4f} m",
                                  p_.max_step_m, p_.com_height_m));
}

void Balance::start(const SensorReadings& r, std::span<double> state) const {
  state[kStart] = r.time_s;
  state[kPhase] = static_cast<double>(Phase::stand);
  state[kPhaseStart] = r.time_s;
  state[kStance] = 0;
  const BipedComEstimate at = estimate_com(biped_, r, 0);
  state[kAnkle0] = 0.0;
  state[kAnkle1] = at.other_ankle_m.x();
  state[kStartCom] = at.com_m.x();
  state[kComRate] = at.com_velocity_mps.x();
  for (int s = 0; s < biped_.servos; ++s) block(state, kPrevious, s) = r.joint_angle_rad[s];
  begin_blend(r.time_s, p_.start_s, state);
  const std::vector<double> guess = crouched_angles(biped_);
  for (int s = 0; s < biped_.servos; ++s) block(state, kGuess, s) = guess[s];
  state[kCaptureLast] = estimate(r, state).capture_m;
}

Estimate Balance::estimate(const SensorReadings& r, std::span<const double> state) const {
  return estimate(estimate_com(biped_, r, static_cast<int>(state[kStance])), r, state);
}

Estimate Balance::estimate(const BipedComEstimate& at, const SensorReadings& r,
                           std::span<const double> state) const {
  const int s = static_cast<int>(state[kStance]);
  Estimate e;
  e.com_m = state[kAnkle0 + s] + at.com_m.x();
  e.rate_mps = state[kComRate];
  e.height_m = at.com_m.y() + biped_.legs[s].ankle_height_m;
  e.capture_m = capture_point_m({e.com_m, e.rate_mps},
                                lipm_time_constant_s(e.height_m, biped_.model->gravity_mps2()));
  e.capture_rate_mps = state[kCaptureRate];
  e.other_ankle_m = at.other_ankle_m.x();
  e.other_sole_above_m = at.other_sole_above_m;
  // Σ N_i x_i / Σ N_i over the points of both soles, each at its place on its flat foot.
  double sum_N = 0.0, moment_Nm = 0.0;
  for (int f = 0; f < 2; ++f) {
    const LegKinematics& leg = biped_.legs[f];
    const auto& normal_N = r.feet[f].point_normal_N;
    for (size_t i = 0; i < normal_N.size() && i < leg.point_x_m.size(); ++i) {
      sum_N += normal_N[i];
      moment_Nm += normal_N[i] * (state[kAnkle0 + f] + leg.point_x_m[i]);
    }
  }
  if (sum_N > loaded_N()) e.cop_m = moment_Nm / sum_N;
  return e;
}

void Balance::begin_blend(double t_s, double blend_s, std::span<double> state) const {
  state[kBlendStart] = t_s;
  state[kBlendTime] = blend_s;
  for (int s = 0; s < biped_.servos; ++s) block(state, kFrom, s) = block(state, kPrevious, s);
}

// Where the swing foot's ankle lands: the sole's middle `step_beyond_m` past the capture point
// predicted at touchdown, ξ(T) = p + (ξ − p) e^{(T − τ)/T_c} under the stance foot's ZMP p
// (Pratt et al. 2006), no farther than max_step_m from the stance ankle.
double Balance::landing_m(double t_s, const Estimate& e, std::span<const double> state) const {
  const double left_s = std::max(p_.step_time_s - (t_s - state[kPhaseStart]), 0.0);
  const double p = state[kStepZmp];
  const double capture_m = p + (e.capture_m - p) * std::exp(left_s / time_constant_s_);
  const double toward = capture_m >= p ? 1.0 : -1.0;
  const double ankle_m = capture_m + toward * p_.step_beyond_m - biped_.legs[0].sole_centre_m;
  const double stance_m = state[kAnkle0 + static_cast<int>(state[kStance])];
  return std::clamp(ankle_m, stance_m - p_.max_step_m, stance_m + p_.max_step_m);
}

// The capture point out of the support's CoP range by more than step_margin_m: a step with the
// less loaded foot, the ZMP assumed at the stance sole's end toward the push.
void Balance::begin_step(const SensorReadings& r, const Estimate& e,
                         std::span<double> state) const {
  // The less loaded foot; within a tenth of the weight of each other (the feet side by side,
  // equally loaded), foot 1, so that the choice does not flip on round-off.
  int swing = foot_load_N(r, 0) < foot_load_N(r, 1) - loaded_N() ? 0 : 1;
  // In a split stance the foot on the far side from the push steps past the other.
  const double a0 = state[kAnkle0], a1 = state[kAnkle1];
  if (std::abs(a1 - a0) > inset_m_) {
    const bool ahead = e.capture_m > 0.5 * (a0 + a1);
    swing = (a0 < a1) == ahead ? 0 : 1;
  }
  const int stance = 1 - swing;
  state[kHeightFrom] = height_m(r.time_s, state);
  state[kPhase] = static_cast<double>(Phase::step);
  state[kPhaseStart] = r.time_s;
  state[kSunk] = 0;
  state[kStance] = stance;
  const Support foot = support(r.time_s, state);
  state[kStepZmp] = std::clamp(e.capture_m, foot.back_m, foot.front_m);
  state[kSwingFrom] = state[kAnkle0 + swing];
  state[kLanding] = landing_m(r.time_s, e, state);
  begin_blend(r.time_s, p_.blend_s, state);
}

// ξ, or ξ extrapolated over lookahead_s at its rate, ξ + ξ̇ τ, beyond the support's usable CoP
// range by more than step_margin_m: a push is stepped for while its ξ is still on the sole.
bool Balance::outside(const Estimate& e, const Support& support, double lookahead_s) const {
  const double predicted_m = e.capture_m + e.capture_rate_mps * lookahead_s;
  for (const double xi : {e.capture_m, predicted_m})
    if (xi > support.front_m + p_.step_margin_m || xi < support.back_m - p_.step_margin_m)
      return true;
  return false;
}

void Balance::enter(Phase phase, double t_s, std::span<double> state) const {
  state[kPhase] = static_cast<double>(phase);
  state[kPhaseStart] = t_s;
  state[kSunk] = 0;
  begin_blend(t_s, p_.blend_s, state);
}

// Touchdown: the foot is where it came down, the CoM as low as the step left it. The CoM's
// reference starts at ξ (held to both soles' range), and the CoP shift is set so that the
// posture's CoM goal stays where it was (x_ref + u continuous).
void Balance::touch_down(double t_s, const Estimate& e, std::span<double> state) const {
  const int stance = static_cast<int>(state[kStance]), other = 1 - stance;
  const double goal_m = support(t_s, state).reference_m + state[kCopShift];
  state[kAnkle0 + other] = state[kAnkle0 + stance] + e.other_ankle_m;
  state[kHeightFrom] = e.height_m;
  enter(Phase::settle, t_s, state);
  const Support both = support(t_s, state);
  state[kSettleFrom] = std::clamp(e.capture_m, both.back_m, both.front_m);
  state[kCopShift] = goal_m - state[kSettleFrom];
}

void Balance::update_phase(const SensorReadings& r, const Estimate& e,
                           std::span<double> state) const {
  const double t = r.time_s, in_phase = t - state[kPhaseStart];
  const int stance = static_cast<int>(state[kStance]), other = 1 - stance;
  const auto next = [&](Phase phase) { enter(phase, t, state); };
  const auto phase = static_cast<Phase>(state[kPhase]);
  // Both feet meant to be down: the other ankle is where the joints put it whenever its sole
  // is on the ground. A swing foot may bounce after its touchdown and come down elsewhere; the
  // support, the CoP estimate and the choice of the foot that closes read these records.
  if ((phase == Phase::stand || phase == Phase::settle) && foot_load_N(r, other) > loaded_N())
    state[kAnkle0 + other] = state[kAnkle0 + stance] + e.other_ankle_m;
  switch (phase) {
    case Phase::stand: {
      // After a close, as after a touchdown, ξ extrapolated at its rate only once its landing's
      // ring has passed (kRestepDwell).
      const double lookahead_s =
          in_phase >= kRestepDwell * time_constant_s_ ? p_.step_lookahead_s : 0.0;
      if (t - state[kStart] >= p_.start_s && outside(e, support(t, state), lookahead_s))
        begin_step(r, e, state);
      return;
    }
    case Phase::step:
      if (in_phase < 0.6 * p_.step_time_s) state[kLanding] = landing_m(t, e, state);
      if (in_phase < p_.step_time_s && !(in_phase > 0.5 * p_.step_time_s &&
                                         e.other_sole_above_m < kDownHeight_m))
        return;
      return touch_down(t, e, state);
    case Phase::settle: {
      // Another step when ξ has left both soles' range; else, after settle_s, the foot farther
      // from ξ closes beside the other once lifting it changes nothing: ξ, ξ extrapolated over
      // the close (ξ + ξ̇ close_time_s) and the sensed CoP all within the staying sole's usable
      // range.
      if (in_phase >= kRestepDwell * time_constant_s_ && outside(e, support(t, state), 0.0))
        return begin_step(r, e, state);
      if (in_phase < p_.settle_s) return;
      const double a0 = state[kAnkle0], a1 = state[kAnkle1];
      const int stay = std::abs(e.capture_m - sole(a1).reference_m) <
                               std::abs(e.capture_m - sole(a0).reference_m) ? 1 : 0;
      const Support on = sole(state[kAnkle0 + stay]);
      const auto within = [&](double x_m) { return x_m >= on.back_m && x_m <= on.front_m; };
      if (!within(e.capture_m) || !within(e.capture_m + e.capture_rate_mps * p_.close_time_s) ||
          !within(e.cop_m))
        return;
      state[kStance] = stay;
      state[kSwingFrom] = state[kAnkle0 + 1 - stay];
      state[kLanding] = state[kAnkle0 + stay];
      return next(Phase::close);
    }
    case Phase::close:
      if (in_phase < p_.close_time_s) return;
      state[kAnkle0 + other] = state[kAnkle0 + stance] + e.other_ankle_m;
      next(Phase::stand);
      // Standing again, the posture's CoM goal starts where the CoM is: the CoP shift the single
      // support of the close wound up is not carried into the stance on both feet.
      state[kCopShift] = std::clamp(e.com_m - support(t, state).reference_m, -half_sole_m(),
                                    half_sole_m());
      return;
  }
}

// The CoP's usable range (the soles down, less the inset at their ends) and the CoM's reference
// in it: standing, the soles' middle (from the start, moved there by the quintic from where the
// CoM stood); in a step, the stance sole's middle; settling after one, from the rear sole's
// middle to the front one's by the quintic over settle_s.
Balance::Support Balance::support(double t_s, std::span<const double> state) const {
  const auto phase = static_cast<Phase>(state[kPhase]);
  const int stance = static_cast<int>(state[kStance]), other = 1 - stance;
  const LegKinematics& leg = biped_.legs[0];
  const double a_stance = state[kAnkle0 + stance], a_other = state[kAnkle0 + other];
  if (phase == Phase::step || phase == Phase::close) return sole(a_stance);
  Support both{0.0, std::min(a_stance, a_other) + leg.heel_m + inset_m_,
               std::max(a_stance, a_other) + leg.toe_m - inset_m_};
  if (phase == Phase::settle) {
    const double u = quintic((t_s - state[kPhaseStart]) / p_.settle_s);
    both.reference_m = state[kSettleFrom] + u * (a_other + leg.sole_centre_m - state[kSettleFrom]);
    return both;
  }
  const double start = state[kStartCom], middle = 0.5 * (a_stance + a_other) + leg.sole_centre_m;
  both.reference_m = start + (middle - start) * quintic((t_s - state[kStart]) / p_.start_s);
  return both;
}

Balance::Support Balance::sole(double ankle_m) const {
  const LegKinematics& leg = biped_.legs[0];
  return {ankle_m + leg.sole_centre_m, ankle_m + leg.heel_m + inset_m_,
          ankle_m + leg.toe_m - inset_m_};
}

// The capture-point law (Pratt et al. 2006; the form of Englsberger et al. 2011): the CoP wanted
// is p = ξ + k_a (ξ − x_ref), which makes ξ̇ = ω (ξ − p) = −ω k_a (ξ − x_ref); the CoP put is p
// held to the support's usable range.
Balance::CopGoal Balance::cop_goal(double t_s, const Estimate& e,
                                   std::span<const double> state) const {
  const Support sp = support(t_s, state);
  CopGoal goal;
  goal.reference_m = sp.reference_m;
  goal.wanted_m = e.capture_m + p_.ankle_gain * (e.capture_m - sp.reference_m);
  goal.cop_m = std::clamp(goal.wanted_m, sp.back_m, sp.front_m);
  return goal;
}

// The posture's CoM height: z_c standing; after a touchdown, and in a step that follows one,
// from the height the phase started at back to z_c by the quintic over the phase.
double Balance::height_m(double t_s, std::span<const double> state) const {
  const auto phase = static_cast<Phase>(state[kPhase]);
  if (phase != Phase::settle && phase != Phase::step) return p_.com_height_m;
  const double over_s = phase == Phase::settle ? p_.settle_s : p_.step_time_s;
  return state[kHeightFrom] + (p_.com_height_m - state[kHeightFrom]) *
                                  quintic((t_s - state[kPhaseStart]) / over_s);
}

// Ankle strategy: the posture's CoM at x_ref + u, u the CoP shift that the tick moves until the
// soles' sensed CoP is the one wanted; hip strategy: what the support cannot take,
// k_h (p_wanted − p), bends the torso toward the push (a positive pitch is forward). In a step
// the swing foot goes from its start to its landing along x by (1 − cos πσ)/2 and up by
// clearance · sin² πσ, σ the fraction of the step.
BipedPoseGoal Balance::goal(double t_s, const Estimate& e, std::span<const double> state) const {
  const auto phase = static_cast<Phase>(state[kPhase]);
  const int stance = static_cast<int>(state[kStance]), other = 1 - stance;
  const double stance_m = state[kAnkle0 + stance];
  const CopGoal cop = cop_goal(t_s, e, state);
  BipedPoseGoal g;
  g.stance = stance;
  if (phase == Phase::stand)
    g.pitch_rad = std::clamp(p_.hip_gain_radpm * (cop.wanted_m - cop.cop_m), -p_.max_pitch_rad,
                             p_.max_pitch_rad);
  g.com_m = Vec2(cop.reference_m + state[kCopShift] - stance_m, height_m(t_s, state));
  g.other_ankle_m = Vec2(state[kAnkle0 + other] - stance_m, 0.0);
  if (phase != Phase::step && phase != Phase::close) return g;
  const double sigma = std::clamp((t_s - state[kPhaseStart]) / swing_time_s(phase), 0.0, 1.0);
  const double from = state[kSwingFrom], to = state[kLanding];
  g.other_ankle_m = Vec2(from + (to - from) * 0.5 * (1 - std::cos(M_PI * sigma)) - stance_m,
                         p_.foot_clearance_m * std::pow(std::sin(M_PI * sigma), 2));
  return g;
}

// The pose of the goal at the highest CoM the legs reach, when it is below the goal's and not
// more than a quarter of the leg's length lower (bisection to 0.1 mm; from the crouch when the
// guess does not converge); `angles` unchanged when even that is out of reach.
void Balance::lowered_pose(const BipedPoseGoal& g, std::vector<double>& angles) const {
  BipedPoseGoal lower = g;
  double reached_m = g.com_m.y() - 0.25 * biped_.leg_length_m, missed_m = g.com_m.y();
  lower.com_m.y() = reached_m;
  std::vector<double> reached = angles;
  if (!biped_pose(biped_, lower, reached)) {
    reached = crouched_angles(biped_);
    if (!biped_pose(biped_, lower, reached)) return;
  }
  while (missed_m - reached_m > 1e-4) {
    lower.com_m.y() = 0.5 * (reached_m + missed_m);
    std::vector<double> trial = reached;
    if (biped_pose(biped_, lower, trial)) {
      reached_m = lower.com_m.y();
      reached = trial;
    } else {
      missed_m = lower.com_m.y();
    }
  }
  angles = reached;
}

// The whole body's pose for the goal; in a step, the swing leg's then solved again from the
// robot as sensed (stance leg, pitch, the ground under the stance sole), so its foot follows its
// path over the ground even when the body has tilted on the stance foot's edge.
void Balance::posture(const SensorReadings& r, const BipedPoseGoal& g,
                      std::span<const double> state, std::vector<double>& angles) const {
  const auto phase = static_cast<Phase>(state[kPhase]);
  if (!biped_pose(biped_, g, angles) && (phase == Phase::settle || phase == Phase::close))
    lowered_pose(g, angles);
  if (phase == Phase::step || phase == Phase::close)
    biped_swing_leg(biped_, r, g.stance, g.other_ankle_m, angles);
}

// The targets: from those held at the last change of posture into the posture's angles by the
// quintic ramp. Their rates are those of the plan: the difference over one tick of the targets
// at t and t − Δt with the sensors' feedback (ξ, the landing) the same in both, so that the
// servos' Kd damps the joints' motion about the plan's and does not feed back, through the
// rate of ξ, the joints' accelerations. The swing leg's target at t − Δt is solved from the
// robot at t moved back by its sensed joint and pitch rates (first order, no accelerations), so
// that its rate carries the body's motion over the stance foot: without it the servos' Kd held
// the swing leg's angles while the hip moved on, and the foot came down up to 8 cm past its
// landing.
void Balance::command_targets(const SensorReadings& r, const Estimate& e, std::span<double> state,
                              ControllerCommand& command) const {
  const int servos = biped_.servos;
  const double t = r.time_s, before = t - period_s_;
  std::vector<double> angles(static_cast<size_t>(servos)), earlier;
  for (int s = 0; s < servos; ++s) angles[s] = block(state, kGuess, s);
  posture(r, goal(t, e, state), state, angles);
  earlier = angles;
  // The robot a tick ago at its sensed rates.
  std::vector<double> angles_before(static_cast<size_t>(servos));
  for (int s = 0; s < servos; ++s)
    angles_before[s] = r.joint_angle_rad[s] - period_s_ * r.joint_rate_radps[s];
  SensorReadings r_before = r;
  r_before.joint_angle_rad = angles_before;
  r_before.pelvis_pitch_rad -= period_s_ * r.pelvis_rate_radps;
  posture(r_before, goal(before, e, state), state, earlier);
  const auto weight = [&](double at_s) {
    return quintic((at_s - state[kBlendStart]) / state[kBlendTime]);
  };
  const double w = weight(t), w_before = weight(before);
  const bool first = t == state[kStart];
  for (int s = 0; s < servos; ++s) {
    block(state, kGuess, s) = angles[s];
    const double from = block(state, kFrom, s);
    const double target = from + w * (angles[s] - from);
    const double target_before = from + w_before * (earlier[s] - from);
    // The servo's sag compensation c: ċ = (target − θ_sensed) / sag_time_s, held to ±kMaxSag_rad;
    // the servo is sent target + c at the rate of the plan plus ċ.
    double& sag = block(state, kSag, s);
    const double sag_rate =
        p_.sag_time_s > 0 ? (target - r.joint_angle_rad[s]) / p_.sag_time_s : 0.0;
    const double next_sag = std::clamp(sag + period_s_ * sag_rate, -kMaxSag_rad, kMaxSag_rad);
    command.value[s] = target + sag;
    command.target_rate_radps[s] =
        (first ? 0.0 : (target - target_before) / period_s_) + (next_sag - sag) / period_s_;
    sag = next_sag;
    block(state, kPrevious, s) = target;
  }
}

void Balance::tick(const SensorReadings& r, std::span<double> state,
                   ControllerCommand& command) const {
  // The CoM's rate through a first-order low-pass of time constant rate_filter_s: the joints'
  // rates ring for a few ms at every touchdown of the stiff ground.
  const BipedComEstimate at = estimate_com(biped_, r, static_cast<int>(state[kStance]));
  const double gain = period_s_ / (p_.rate_filter_s + period_s_);
  state[kComRate] += gain * (at.com_velocity_mps.x() - state[kComRate]);
  // ξ̇: ξ's difference over the tick through the same low-pass (in the plan frame, continuous
  // across a change of stance foot).
  Estimate before = estimate(at, r, state);
  if (r.time_s > state[kStart])
    state[kCaptureRate] +=
        gain * ((before.capture_m - state[kCaptureLast]) / period_s_ - state[kCaptureRate]);
  state[kCaptureLast] = before.capture_m;
  before.capture_rate_mps = state[kCaptureRate];
  update_phase(r, before, state);
  const Estimate e = estimate(r, state);  // in the frame of the phase's stance foot
  // The CoP shift integrates the sensed CoP's error: u̇ = (p_sensed − p) / cop_time_s.
  if (!std::isnan(e.cop_m)) {
    const double error_m = e.cop_m - cop_goal(r.time_s, e, state).cop_m;
    state[kCopShift] = std::clamp(state[kCopShift] + period_s_ * error_m / p_.cop_time_s,
                                  -half_sole_m(), half_sole_m());
  }
  command_targets(r, e, state, command);
  // The swing foot's signal: off from just after it starts to just before it lands.
  for (int f = 0; f < 2; ++f) command.foot_signal[f] = 1;
  const auto phase = static_cast<Phase>(state[kPhase]);
  const double in_phase = r.time_s - state[kPhaseStart];
  if (phase != Phase::step && phase != Phase::close) return;
  // A swing sole sunk below the stance sole's level (the body tilted on the stance foot's edge
  // and lowered the planned path into the ground) gets its signal on at once, and keeps it.
  if (e.other_sole_above_m < -kSunkDepth_m) state[kSunk] = 1;
  if (in_phase >= p_.signal_off_delay_s && in_phase < swing_time_s(phase) - p_.signal_lead_s &&
      state[kSunk] == 0)
    command.foot_signal[1 - static_cast<int>(state[kStance])] = 0;
}

std::shared_ptr<const Controller> make_balance(const ControllerContext& c) {
  Parameters p;
  auto read = [&](const char* key, double& into, bool may_be_zero) {
    if (!c.has(key)) return;
    into = c.parameter(key, into);
    if (!(into > 0 || (may_be_zero && into == 0)))
      throw ControllerParameterError(key, fmt::format("{:g} must be {}", into,
                                                      may_be_zero ? ">= 0" : "> 0"));
  };
  read("com_height_m", p.com_height_m, false);
  read("ankle_gain", p.ankle_gain, true);
  read("hip_gain_radpm", p.hip_gain_radpm, false);
  read("max_pitch_rad", p.max_pitch_rad, true);
  read("step_time_s", p.step_time_s, false);
  read("close_time_s", p.close_time_s, false);
  read("settle_s", p.settle_s, false);
  read("max_step_m", p.max_step_m, false);
  read("step_beyond_m", p.step_beyond_m, true);
  read("foot_clearance_m", p.foot_clearance_m, false);
  read("blend_s", p.blend_s, false);
  read("start_s", p.start_s, false);
  read("cop_time_s", p.cop_time_s, false);
  read("rate_filter_s", p.rate_filter_s, false);
  read("step_lookahead_s", p.step_lookahead_s, true);
  read("sag_time_s", p.sag_time_s, true);
  if (c.has("step_margin_m")) p.step_margin_m = c.parameter("step_margin_m", 0.0);
  if (!(p.max_pitch_rad < 1.0))
    throw ControllerParameterError("max_pitch_rad",
                                   fmt::format("{:g} must be < 1 rad", p.max_pitch_rad));
  return std::make_shared<Balance>(c, p);
}

}  // namespace

ControllerType balance_type() {
  return {{"com_height_m", "ankle_gain", "hip_gain_radpm", "max_pitch_rad", "step_margin_m",
           "step_time_s", "close_time_s", "settle_s", "max_step_m", "step_beyond_m",
           "foot_clearance_m", "blend_s", "start_s", "cop_time_s", "rate_filter_s",
           "step_lookahead_s", "sag_time_s"},
          make_balance};
}

}  // namespace bipedsim
