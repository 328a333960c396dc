#pragma once
// The walk as summary.json reports it (the paper's figure 5): steps taken,
// distance, mean speed, and the paper's two first-step torque figures — the stance (right)
// ankle's peak torque and the swing (left) hip's torque range from B to E.
//
// A run is a walk when its model is a biped (a planar floating base, two feet, each hanging from
// it by a hip, a knee and an ankle) and its scenario switches a foot's contact signal off: that
// switch is the paper's C, the first liftoff. Everything else is measured from the run itself:
//   step        a touchdown of the foot other than the last stepping foot, its friction point
//               ahead of where that foot touched down before (by > 1 cm) and of the other foot
//   distance_m  floating-base x at the end minus at the first liftoff
//   airborne_s  time with neither foot down after the first liftoff (a walk has none)
//   mean speed  distance_m over the same interval's time, so the two agree in sign
//   ankle peak  over the whole walk, from the first motion (B) to the end, the larger of the two
//               ankles' peak |torque| averaged over 5 ms: the figure a lower-torque gait lowers
//   first step  from the first motion of the trajectory (B) to the next liftoff of the other
//               foot (the end of E); torques raw at the log samples and averaged over 5 ms (the
//               paper's figures are read off plots where the touchdown spikes of a 1.8e6 N/m
//               ground do not show)
#include <optional>
#include <string>
#include <vector>

#include "contact/ground_contact.hpp"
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

/// When the walk happens, from the scenario's contact-signal schedule and trajectory.
struct WalkSchedule {
  int first_swing_foot = -1;   ///< the foot whose signal goes off first
  double first_liftoff_s = 0;  ///< its signal goes off (C)
  double first_motion_s = 0;   ///< the trajectory starts to move (B); <= first_liftoff_s
  double first_step_end_s = 0; ///< the other foot's signal goes off next (after E), or infinity
};

/// The schedule of a setup; none when no signal ever goes off (a stand, not a walk).
std::optional<WalkSchedule> walk_schedule(const RobotSetup& setup);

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
  WalkFigures finish() const;

 private:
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
  int ankle_servo_ = -1, hip_servo_ = -1;
  std::vector<int> leg_ankle_servos_;  ///< the servo of each leg's ankle (the walk's ankle peak)
  bool hip_seen_ = false;
  // Moving average of the two first-step torques over filter_s: (time, torque) ring per servo.
  struct Window {
    std::vector<std::pair<double, double>> samples;
    std::size_t head = 0;
    double sum = 0.0;
    double push(double t, double value, double span_s);
  };
  Window ankle_window_, hip_window_;
  std::vector<Window> leg_ankle_windows_;  ///< per leg_ankle_servos_, from B to the end
};

}  // namespace bipedsim
