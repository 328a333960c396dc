#include "control/biped_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace bipedsim {
namespace {

const Joint* joint_with_child(const ModelSpec& spec, const std::string& body) {
  for (const Joint& j : spec.joints)
    if (j.child == body) return &j;
  return nullptr;
}

// The leg above `foot`: its three revolute joints, their servos, and the sole's extent.
LegKinematics find_leg(const BipedKinematics& biped, const ControllerJoints& joints,
                  const std::string& foot, const std::string& controller, DynamicsData& data) {
  const Model& model = *biped.model;
  const ModelSpec& spec = model.spec();
  LegKinematics leg;
  std::string body = foot;
  for (int k = 2; k >= 0; --k) {
    const Joint* j = joint_with_child(spec, body);
    if (!j || j->type != JointType::revolute)
      throw ControllerParameterError(
          "type", fmt::format("{} needs the paper's topology: foot '{}' is not three revolute "
                              "joints (hip, knee, ankle) below the base",
                              controller, foot));
    for (int s = 0; s < biped.servos; ++s)
      if (joints.joints[s] == j->name) leg.servo[k] = s;
    if (leg.servo[k] < 0)
      throw ControllerParameterError("type", fmt::format("joint '{}' has no servo", j->name));
    leg.q[k] = model.joint_coordinate(j->name);
    if (k == 1 && j->limits && std::isfinite(j->limits->lower_rad))
      leg.knee_min_rad = j->limits->lower_rad;
    body = j->parent;
  }
  const Vec2 ankle = point_position(data, leg.q[2], Vec2::Zero());
  leg.flat_angle_rad = link_angle(data, leg.q[2]);
  double lowest = 0.0, front = -1e9, back = 1e9;
  for (int i = 0; i < static_cast<int>(spec.points.size()); ++i) {
    if (spec.points[i].body != foot) continue;
    const auto at = model.link_point(i);
    const Vec2 offset = point_position(data, at.link, at.position_m) - ankle;
    leg.point_x_m.push_back(offset.x());
    leg.points.push_back(i);
    lowest = std::min(lowest, offset.y());
    front = std::max(front, offset.x());
    back = std::min(back, offset.x());
  }
  leg.ankle_height_m = -lowest;
  leg.sole_centre_m = 0.5 * (front + back);
  leg.heel_m = back;
  leg.toe_m = front;
  return leg;
}

// The lowest of a foot's contact points (world z) at the last forward kinematics.
double lowest_point_m(const Model& model, const LegKinematics& leg, const DynamicsData& data) {
  double z = 1e9;
  for (const int i : leg.points) {
    const auto p = model.link_point(i);
    z = std::min(z, point_position(data, p.link, p.position_m).y());
  }
  return z;
}

}  // namespace

BipedKinematics biped_kinematics(const std::shared_ptr<const Model>& model,
                                 const ControllerJoints& joints, const std::string& controller) {
  BipedKinematics biped;
  biped.model = model;
  biped.servos = static_cast<int>(joints.joints.size());
  const ModelSpec& spec = model->spec();
  if (joints.feet.size() != 2)
    throw ControllerParameterError("type", fmt::format("{} needs a biped with two feet on the "
                                                       "ground; the model has {}",
                                                       controller, joints.feet.size()));
  for (const Joint& j : spec.joints)
    if (j.type == JointType::planar && j.coordinates.size() == 3) {
      biped.base_x = model->coordinate_index(j.coordinates[0]);
      biped.base_z = model->coordinate_index(j.coordinates[1]);
      biped.base_pitch = model->coordinate_index(j.coordinates[2]);
      break;
    }
  if (biped.base_x < 0)
    throw ControllerParameterError("type", controller + " needs a floating base");
  const VecX q = VecX::Zero(model->nq());
  DynamicsData data(*model);
  forward_kinematics(*model, q, VecX(), data);
  for (int f = 0; f < 2; ++f)
    biped.legs[f] = find_leg(biped, joints, joints.feet[f], controller, data);
  const double ankle_z_m = point_position(data, biped.legs[0].q[2], Vec2::Zero()).y();
  biped.standing_com_height_m =
      center_of_mass(*model, data).y() + biped.legs[0].ankle_height_m - ankle_z_m;
  biped.leg_length_m = biped.legs[0].ankle_height_m - ankle_z_m;
  return biped;
}

double checked_com_height_m(const BipedKinematics& biped, double given_m) {
  const double standing_m = biped.standing_com_height_m;
  const double height_m = given_m == 0.0 ? standing_m - 0.05 : given_m;
  if (!(height_m < standing_m - 0.005))
    throw ControllerParameterError(
        "com_height_m", fmt::format("{:g} m: the legs cannot reach it bent; the standing CoM "
                                    "height is {:.4f} m",
                                    height_m, standing_m));
  return height_m;
}

std::vector<double> crouched_angles(const BipedKinematics& biped) {
  std::vector<double> angles(static_cast<size_t>(biped.servos), 0.0);
  const double crouch[3] = {-0.3, 0.6, -0.3};
  for (const LegKinematics& leg : biped.legs)
    for (int k = 0; k < 3; ++k) angles[leg.servo[k]] = crouch[k];
  return angles;
}

bool solve_leg(const BipedKinematics& biped, const LegKinematics& leg, VecX& q, Vec2 target,
               DynamicsData& data) {
  auto residual = [&]() {
    forward_kinematics(*biped.model, q, VecX(), data);
    const Vec2 at = point_position(data, leg.q[2], Vec2::Zero());
    return Eigen::Vector3d(at.x() - target.x(), at.y() - target.y(),
                           std::remainder(link_angle(data, leg.q[2]) - leg.flat_angle_rad,
                                          2 * M_PI));
  };
  for (int iter = 0; iter < 20; ++iter) {
    const Eigen::Vector3d r = residual();
    if (r.norm() < 1e-10) return q[leg.q[1]] >= leg.knee_min_rad;
    Eigen::Matrix3d jac;
    for (int k = 0; k < 3; ++k) {
      const double keep = q[leg.q[k]];
      q[leg.q[k]] = keep + 1e-7;
      jac.col(k) = (residual() - r) / 1e-7;
      q[leg.q[k]] = keep;
    }
    Eigen::Vector3d step = jac.fullPivLu().solve(-r);
    if (!step.allFinite()) return false;
    if (step.norm() > 0.3) step *= 0.3 / step.norm();
    for (int k = 0; k < 3; ++k) q[leg.q[k]] += step[k];
  }
  return residual().norm() < 1e-8 && q[leg.q[1]] >= leg.knee_min_rad;
}

bool biped_pose(const BipedKinematics& biped, const BipedPoseGoal& goal,
                std::vector<double>& angles) {
  const Model& model = *biped.model;
  const LegKinematics& stance = biped.legs[goal.stance];
  const LegKinematics& other = biped.legs[1 - goal.stance];
  VecX q = VecX::Zero(model.nq());
  for (const LegKinematics& leg : biped.legs)
    for (int k = 0; k < 3; ++k) q[leg.q[k]] = angles[leg.servo[k]];
  q[biped.base_pitch] = goal.pitch_rad;
  DynamicsData data(model);
  double px = goal.com_m.x(), pz = goal.com_m.y();
  forward_kinematics(model, q, VecX(), data);
  const Vec2 com0 = center_of_mass(model, data);
  px -= com0.x();
  pz -= com0.y();
  bool reached = true;
  for (int iter = 0; iter < 6; ++iter) {
    q[biped.base_x] = px;
    q[biped.base_z] = pz;
    q[biped.base_pitch] = goal.pitch_rad;
    reached = solve_leg(biped, stance, q, Vec2(0.0, stance.ankle_height_m), data) &&
              solve_leg(biped, other, q,
                        Vec2(goal.other_ankle_m.x(), other.ankle_height_m + goal.other_ankle_m.y()),
                        data);
    forward_kinematics(model, q, VecX(), data);
    const Vec2 com = center_of_mass(model, data);
    px += goal.com_m.x() - com.x();
    pz += goal.com_m.y() - com.y();
  }
  if (!reached) return false;
  for (const LegKinematics& leg : biped.legs)
    for (int k = 0; k < 3; ++k) angles[leg.servo[k]] = q[leg.q[k]];
  return true;
}

bool biped_swing_leg(const BipedKinematics& biped, const SensorReadings& readings, int stance,
                     Vec2 other_ankle_m, std::vector<double>& angles) {
  const Model& model = *biped.model;
  const LegKinematics& on = biped.legs[stance];
  const LegKinematics& swing = biped.legs[1 - stance];
  VecX q = VecX::Zero(model.nq());
  q[biped.base_pitch] = readings.pelvis_pitch_rad;
  for (int k = 0; k < 3; ++k) {
    q[on.q[k]] = readings.joint_angle_rad[on.servo[k]];
    q[swing.q[k]] = angles[swing.servo[k]];
  }
  DynamicsData data(model);
  forward_kinematics(model, q, VecX(), data);
  const double ground_m = lowest_point_m(model, on, data);
  const Vec2 target(point_position(data, on.q[2], Vec2::Zero()).x() + other_ankle_m.x(),
                    ground_m + swing.ankle_height_m + other_ankle_m.y());
  if (!solve_leg(biped, swing, q, target, data)) return false;
  for (int k = 0; k < 3; ++k) angles[swing.servo[k]] = q[swing.q[k]];
  return true;
}

BipedComEstimate estimate_com(const BipedKinematics& biped, const SensorReadings& readings,
                              int foot) {
  const Model& model = *biped.model;
  VecX q = VecX::Zero(model.nq()), qd = VecX::Zero(model.nq());
  q[biped.base_pitch] = readings.pelvis_pitch_rad;
  qd[biped.base_pitch] = readings.pelvis_rate_radps;
  for (const LegKinematics& leg : biped.legs)
    for (int k = 0; k < 3; ++k) {
      q[leg.q[k]] = readings.joint_angle_rad[leg.servo[k]];
      qd[leg.q[k]] = readings.joint_rate_radps[leg.servo[k]];
    }
  DynamicsData data(model);
  forward_kinematics(model, q, qd, data);
  const int ankle = biped.legs[foot].q[2], other = biped.legs[1 - foot].q[2];
  const Vec2 at = point_position(data, ankle, Vec2::Zero());
  BipedComEstimate e;
  e.com_m = center_of_mass(model, data) - at;
  e.com_velocity_mps =
      center_of_mass_velocity(model, data) - point_velocity(data, ankle, Vec2::Zero());
  e.other_ankle_m = point_position(data, other, Vec2::Zero()) - at;
  e.other_sole_above_m = lowest_point_m(model, biped.legs[1 - foot], data) -
                         lowest_point_m(model, biped.legs[foot], data);
  return e;
}

}  // namespace bipedsim
