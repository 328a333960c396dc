#pragma once
// A biped of the paper's topology read from its model, for the ticked controllers (zmp_walk,
// balance): a planar floating base, and per foot a hip, a knee and an ankle below it, all
// servoed. Its legs' inverse kinematics on the model's own forward kinematics, its whole-body
// poses (both feet flat, the pelvis at a pitch, the CoM at a point), and its centre of mass as
// the sensors estimate it.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "core/planar.hpp"
#include "dynamics/dynamics.hpp"
#include "model/model.hpp"

namespace bipedsim {

/// One leg found on the model: foot body <- ankle <- knee <- hip <- the floating base's body.
struct LegKinematics {
  int servo[3] = {-1, -1, -1};  ///< hip, knee, ankle: index among the controller's joints
  int q[3] = {-1, -1, -1};      ///< their coordinates (= links)
  double ankle_height_m = 0.0;  ///< ankle above the sole, foot flat
  double sole_centre_m = 0.0;   ///< the sole's middle ahead of the ankle: the ZMP's foothold
  double heel_m = 0.0, toe_m = 0.0;  ///< the sole's back and front ends, ahead of the ankle
  double flat_angle_rad = 0.0;  ///< the foot link's world angle standing flat
  /// The knee's smallest angle a solution may have: the model's lower limit, else 0 (straight);
  /// below it the knee would bend the other way (the other branch of the leg's kinematics).
  double knee_min_rad = 0.0;
  /// Each contact point's x ahead of the ankle, foot flat, in the order of the model's points
  /// (that of FootReading::point_normal_N).
  std::vector<double> point_x_m;
  std::vector<int> points;  ///< the model's indices of those points
};

/// The biped: its base coordinates, its two legs, its standing figures.
struct BipedKinematics {
  std::shared_ptr<const Model> model;
  int servos = 0;
  int base_x = -1, base_z = -1, base_pitch = -1;
  LegKinematics legs[2];
  /// The CoM's height above the ground standing straight (zero pose, soles on the ground).
  double standing_com_height_m = 0.0;
  /// The hip point's height above the soles standing straight: the leg's length.
  double leg_length_m = 0.0;
};

/// A controller's CoM height: `given_m`, or when it is 0 the default 5 cm below the standing
/// one (the knees bent away from the straight leg's singularity). Throws
/// ControllerParameterError at "com_height_m" when it is not below the standing one.
double checked_com_height_m(const BipedKinematics& biped, double given_m);

/// A first guess for the legs' inverse kinematics, per servo: hip flexed −0.3, knee bent 0.6,
/// ankle −0.3 rad (the branch of a knee that bends forward).
std::vector<double> crouched_angles(const BipedKinematics& biped);

/// Reads the biped from the model and the controller's joints. Throws ControllerParameterError
/// at key "type" naming `controller` when the robot is not of the paper's topology.
BipedKinematics biped_kinematics(const std::shared_ptr<const Model>& model,
                                 const ControllerJoints& joints, const std::string& controller);

/// Newton on the model's forward kinematics: the leg's three coordinates in `q` moved so its
/// ankle is at `ankle_target` (world) with its foot flat. False when it does not converge or
/// converges with the knee below `knee_min_rad` (bent the other way).
bool solve_leg(const BipedKinematics& biped, const LegKinematics& leg, VecX& q, Vec2 ankle_target,
               DynamicsData& data);

/// A whole-body pose: the stance foot flat with its ankle at (0, its ankle height), the other
/// foot flat with its ankle `other_ankle_m` = (x, height of the sole) from there, the pelvis at
/// `pitch_rad`, placed (by a fixed point on the CoM) so the model's CoM is at `com_m`.
struct BipedPoseGoal {
  int stance = 0;
  Vec2 other_ankle_m = Vec2::Zero();
  double pitch_rad = 0.0;
  Vec2 com_m = Vec2::Zero();
};

/// The servos' angles of the pose (`angles` holds the guess, one per servo, and is set only when
/// both legs reach). False when a leg cannot reach its foot's target.
bool biped_pose(const BipedKinematics& biped, const BipedPoseGoal& goal,
                std::vector<double>& angles);

/// The swing leg's angles (in `angles`, which holds the guess) that put its foot flat with its
/// ankle `other_ankle_m` = (x, height of the sole) from the stance ankle along the ground, the
/// robot as the sensors have it: the stance leg at its sensed angles, the pelvis at its sensed
/// pitch, the ground at the stance sole's lowest point. False when the leg cannot reach.
bool biped_swing_leg(const BipedKinematics& biped, const SensorReadings& readings, int stance,
                     Vec2 other_ankle_m, std::vector<double>& angles);

/// The CoM and its velocity relative to a foot's ankle as the sensors give them (joint angles
/// and rates, the pelvis pitch and rate; the base's position and velocity, which no sensor
/// measures, cancel out of a difference of two points of the robot).
struct BipedComEstimate {
  Vec2 com_m = Vec2::Zero();
  Vec2 com_velocity_mps = Vec2::Zero();
  /// The other foot's ankle relative to this one.
  Vec2 other_ankle_m = Vec2::Zero();
  /// The other foot's lowest contact point above this foot's lowest one (this one on the
  /// ground: the other's height above it).
  double other_sole_above_m = 0.0;
};
BipedComEstimate estimate_com(const BipedKinematics& biped, const SensorReadings& readings,
                              int foot);

}  // namespace bipedsim
