#pragma once
// The walk as summary.json reports it (the paper's figure 5): steps taken,
// distance, mean speed, and the paper's two first-step torque figures — the stance (right)
// ankle's peak torque and the swing (left) hip's torque range from B to E — and the measures of
// a walk's cost and balance (cost of transport, centre-of-pressure and capture-point margins).
//
// A run is a walk when its model is a biped (a planar floating base, two feet, each hanging from
// it by a hip, a knee and an ankle) and a foot's contact signal goes off: that switch is the
// paper's C, the first liftoff. The scenario's schedule gives it when the scenario switches the
// signals (a replayed trajectory); a ticked controller switches them itself (zmp_walk), and then
// C is the first log sample or contact event that sees a foot's signal off, and the other foot's
// next signal off ends the first step. Everything else is measured from the run itself:
//   step        a touchdown of the foot other than the last stepping foot, its friction point
//               ahead of where that foot touched down before (by > 1 cm) and of the other foot
//   distance_m  floating-base x at the end minus at the first liftoff
//   airborne_s  time with neither foot down after the first liftoff (a walk has none)
//   mean speed  distance_m over the same interval's time, so the two agree in sign
//   ankle peak  over the whole walk, from the first motion (B) to the end, the larger of the two
//               ankles' peak |torque| averaged over 5 ms: the figure a lower-torque gait lowers
//   first step  from the first motion of the trajectory (B; a controller's walk: the run's
//               start) to the next liftoff of the other foot (the end of E); torques raw at the
//               log samples and averaged over 5 ms (the paper's figures are read off plots where
//               the touchdown spikes of a 1.8e6 N/m ground do not show)
// Over the walk, from the first liftoff to the end, at the log samples unless said otherwise:
//   joint work  W_j = ∫|τ_j ω_j| dt per servo joint (τ its torque, ω its joint's rate), by the
//               trapezoid rule on the integrator's steps from the first step's end at or after C
//               (their error control resolves a touchdown's 30 µs torque spike, which the log's
//               samples alias); W = Σ_j W_j, the actuators' mechanical work with negative work
//               counted as a cost too (Collins et al. 2005, Science 307)
//   cost of transport  W / (m g d): m the model's total mass, g its gravity, d = distance_m;
//               none (NaN, null in summary.json) when no step was counted or d <= 0
//   CoP margin  the support interval [x_min, x_max] spans the contact points in contact (of the
//               feet that are down), x along the ground; the margin of x is min(x − x_min,
//               x_max − x): positive inside, negative outside. cop_margin_min_m is its minimum for
//               the centre of pressure over the samples with a foot down and a CoP (NaN: none)
//   capture-point margin  the same margin of the capture point ξ = x_c + ẋ_c / ω0, ω0 =
//               √(g / z_c), the centre of mass (x_c, z_c) and its velocity from the model's
//               kinematics (Pratt et al. 2006; capture_point_m): negative while the robot could
//               not stop without a step, as in single support of a walk
//   CoP at edge  cop_at_edge_s, the time (log samples) with a CoP margin below 1 mm
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "contact/ground_contact.hpp"
#include "dynamics/dynamics.hpp"
#include "model/model.hpp"
#include "scenario/robot_system.hpp"
#include "sim/state.hpp"

namespace bipedsim {

/// One leg of a biped: the joints from the floating base down to a foot.
struct BipedLeg {
  int foot = -1;                        ///< index in ContactLayout::feet
  std::string hip, knee, ankle;         ///< joint names
  int hip_q = -1, knee_q = -1, ankle_q = -1;  ///< coordinate indices in q
};

/// A biped's topology, found from its model.
struct BipedLayout {
  int base_x = -1, base_z = -1, base_pitch = -1;  ///< floating-base coordinates in q
  int base_link = -1;                              ///< the link of the base's body
  std::string base_body;
  std::vector<BipedLeg> legs;  ///< by foot index
};

/// Finds the floating base and the two legs (three actuated revolute joints each). Throws
/// InputError saying what does not fit.
BipedLayout find_biped(const Model& model, const ContactLayout& layout);

/// When the walk happens, from the scenario's contact-signal schedule and trajectory, or, when a
/// controller switches the signals, seen in the run (watch_signals).
struct WalkSchedule {
  int first_swing_foot = -1;   ///< the foot whose signal goes off first (-1: not yet seen)
  double first_liftoff_s = std::numeric_limits<double>::infinity();  ///< its signal goes off (C)
  double first_motion_s = 0;   ///< the trajectory starts to move (B); <= first_liftoff_s
  double first_step_end_s = std::numeric_limits<double>::infinity();  ///< the other foot's
                                                                      ///< signal goes off next
  /// The controller switches the signals: C and the first step's end are found in the run.
  bool watch_signals = false;
};

/// The schedule of a setup: from its signal events when one goes off; else, for a ticked
/// controller on the ground, one to watch for (B at the start: the controller acts from its
/// first tick). None otherwise (a stand, not a walk).
std::optional<WalkSchedule> walk_schedule(const RobotSetup& setup);

/// A CoP this close to the support interval's end is at its edge (cop_at_edge_s): on the paper's
/// foot, whose contact points are 12.5 cm apart, the points inside carry under 1 % of the load.
inline constexpr double kCopEdge_m = 1e-3;

/// Signed distance of x to the nearest end of [lower, upper]: positive inside, negative outside.
double interval_margin_m(double x, double lower, double upper);

/// What a walk did.
struct WalkFigures {
  int steps = 0;
  int touchdowns = 0;          ///< every foot touchdown after the first liftoff
  double distance_m = 0.0;
  double mean_speed_mps = 0.0;
  double max_planted_slide_m = 0.0;  ///< max |friction point x - anchor| while a foot is planted
  /// Time with neither foot on the ground after the first liftoff (log samples): a walk has none;
  /// a run lands late when the stance foot's signal goes off before the swing foot is down.
  double airborne_s = 0.0;
  std::vector<std::string> joints;           ///< per servo
  std::vector<double> tracking_rms_rad;      ///< per servo, from the first liftoff to the end
  std::vector<double> tracking_max_rad;
  std::vector<double> joint_work_J;          ///< per servo, ∫|τ ω| dt over the walk
  double work_J = 0.0;                       ///< Σ joint_work_J
  double mass_kg = 0.0;                      ///< the model's total mass
  /// work_J / (mass_kg g distance_m); NaN when no step was counted or distance_m <= 0.
  double cost_of_transport = std::numeric_limits<double>::quiet_NaN();
  /// Min over the walk's samples with a foot down of the CoP's and the capture point's signed
  /// distance to the support interval's nearest end (NaN: no such sample).
  double cop_margin_min_m = std::numeric_limits<double>::quiet_NaN();
  double capture_point_margin_min_m = std::numeric_limits<double>::quiet_NaN();
  /// Time (log samples) with the CoP within kCopEdge_m of the support's end: the feet turning
  /// about an edge point (the CoP margin's minimum is then 0).
  double cop_at_edge_s = 0.0;
  std::vector<double> step_times_s, step_x_m;  ///< counted steps: touchdown time, anchor x
  /// Max over both ankles, from the first motion (B) to the end, of |torque| averaged over
  /// filter_s: the whole walk's ankle peak (the first step's is only B-E of one ankle).
  double ankle_peak_filtered_Nm = 0.0;
  // The paper's figures, first step (B-E):
  std::string first_ankle, first_hip;        ///< stance ankle and swing hip joints
  double first_ankle_peak_Nm = 0.0, first_ankle_peak_filtered_Nm = 0.0;
  double first_hip_min_Nm = 0.0, first_hip_max_Nm = 0.0;
  double first_hip_min_filtered_Nm = 0.0, first_hip_max_filtered_Nm = 0.0;
};

/// Watches a run sample by sample (constant memory) and measures the walk.
class WalkMonitor {
 public:
  /// Throws InputError when the setup's model is not a biped with servos on its legs.
  WalkMonitor(const RobotSystem& system, const WalkSchedule& schedule, double filter_s = 0.005);
  /// At every logged sample, with the outputs evaluated there.
  void on_sample(const SimState& state, const RobotOutputs& out);
  /// At every contact event (touchdowns are counted where they happen, not at the next sample).
  void on_contact_change(const SimState& state);
  /// At every integrator step's end, with each servo's torque there: the joint work.
  void on_step(const SimState& state, std::span<const double> torque_Nm);
  /// The walk's figures; none when the signals were to be watched and none went off.
  std::optional<WalkFigures> finish() const;

 private:
  // Moving average over filter_s: (time, value) ring.
  struct Window {
    std::vector<std::pair<double, double>> samples;
    std::size_t head = 0;
    double sum = 0.0;
    double push(double t, double value, double span_s);
  };
  // One leg's servos and its first-step figures (B to the first step's end), kept for both legs
  // until the first liftoff says which stands and which swings.
  struct LegWatch {
    int ankle_servo = -1, hip_servo = -1;
    Window ankle_window, hip_window;
    double ankle_peak_Nm = 0.0, ankle_peak_filtered_Nm = 0.0;
    double hip_min_Nm = 0.0, hip_max_Nm = 0.0, hip_min_filtered_Nm = 0.0,
           hip_max_filtered_Nm = 0.0;
    bool hip_seen = false;
  };
  void watch_signals(const SimState& state);
  void sample_first_step(double t, const RobotOutputs& out);
  void sample_margins(const SimState& state, const RobotOutputs& out, double interval_s);

  const RobotSystem& system_;
  BipedLayout biped_;
  WalkSchedule schedule_;
  double filter_s_;
  WalkFigures figures_;
  std::vector<bool> in_contact_;
  std::vector<double> last_touchdown_x_;
  int last_step_foot_ = -1;
  double start_x_ = 0.0, end_x_ = 0.0;  // floating-base x at the first and last walk samples
  double start_t_ = 0.0, end_t_ = 0.0;
  bool started_ = false;
  double last_sample_t_;
  std::vector<double> sum_sq_;
  long long walk_samples_ = 0;
  std::vector<LegWatch> legs_;         ///< by foot
  std::vector<double> last_power_W_;   ///< per servo, |τ ω| at the last step's end in the walk
  double last_step_t_ = 0.0;
  bool work_started_ = false;
};

}  // namespace bipedsim
