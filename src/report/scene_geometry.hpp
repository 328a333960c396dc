#pragma once
// The robot at one instant in world coordinates, without any drawing library: RobotLogReader
// turns log rows into poses (coordinates, contact forces, contact flags), scene_geometry places
// every body's shape, every joint, contact point and force arrow, and the centre of mass for one
// pose. draw_scene (robot_drawing.hpp) paints this; the studio sends it to the page as JSON.
#include <string>
#include <vector>

#include "dynamics/dynamics.hpp"
#include "io/csv.hpp"
#include "model/model.hpp"

namespace bipedsim {

/// The robot at one instant, as its log tells it.
struct RobotPose {
  double time_s = 0.0;
  VecX q;
  std::vector<Vec2> point_force_N;     ///< per model point: (x, z) force on the robot, world axes
  std::vector<bool> point_in_contact;  ///< per model point
};

/// Reads poses out of a run's log (log.csv columns named as the runner names them).
class RobotLogReader {
 public:
  /// Throws InputError naming a coordinate the log has no column for, or an empty log.
  RobotLogReader(const Model& model, CsvTable log);
  /// The pose at time t, each column linearly interpolated between rows; t is clamped to the
  /// logged span.
  RobotPose pose_at(double t_s) const;
  double start_time_s() const { return time_.front(); }
  double end_time_s() const { return time_.back(); }
  const CsvTable& log() const { return log_; }
  /// The log's columns a RobotLogReader reads for `model` (time_s, the coordinates, each
  /// point's force and contact flag, each friction foot's force), those the log may lack too.
  static std::vector<std::string> columns_read(const Model& model);

 private:
  double value(int column, std::size_t row, double weight) const;

  CsvTable log_;
  std::vector<double> time_;
  std::vector<int> q_columns_;                        ///< per coordinate
  std::vector<int> fz_columns_, contact_columns_;     ///< per point, -1 when not logged
  std::vector<int> fx_columns_;  ///< per point: its foot's friction column when it is the friction point
};

/// Which leg a body belongs to: the left is drawn first (behind), the right last.
enum class BodySide { left, centre, right };

/// Each body's side (model order). By name when any body's name says it (_l, _left, _r,
/// _right); else from the tree: the first body from the root with two child chains that end in
/// contact points (the pelvis of a biped) gives its first chain the left side, its second the right.
std::vector<BodySide> body_sides(const ModelSpec& spec);

/// Placement of body `body`'s frame in the world for the last forward_kinematics into `data`.
Transform2 body_to_world(const Model& model, const DynamicsData& data, int body);

/// One body as drawn, world metres.
struct BodyGeometry {
  /// segment: points_m = {from, to}, radius_m its half width; polygon: its corners in order (a
  /// box); circle: points_m = {centre}, radius_m; skeleton (a body without a shape): pairs of
  /// points, each a line from the body's origin to a joint it carries or a contact point, then
  /// the sole from point to point.
  enum class Kind { segment, polygon, circle, skeleton };
  Kind kind = Kind::skeleton;
  BodySide side = BodySide::centre;
  std::vector<Vec2> points_m;
  double radius_m = 0.0;
  Vec2 com_m = Vec2::Zero();  ///< the body's centre of mass
};

/// A contact point as drawn.
struct PointGeometry {
  Vec2 at_m = Vec2::Zero();
  Vec2 force_N = Vec2::Zero();  ///< the ground's force on the robot there
  Vec2 arrow_m = Vec2::Zero();  ///< force_N times the force scale, at most 1 m long
  bool in_contact = false;
};

/// Everything draw_scene paints of the robot for one pose.
struct SceneGeometry {
  double time_s = 0.0;
  std::vector<BodyGeometry> bodies;  ///< model order
  std::vector<Vec2> joints_m;        ///< each revolute joint (the origin of the body it carries)
  std::vector<PointGeometry> points; ///< model order
  Vec2 com_m = Vec2::Zero();         ///< the whole robot's centre of mass
};

/// The geometry of `pose` (forward kinematics into `data`); force arrows are
/// `force_scale_m_per_N` metres a newton, capped at a metre so an impact's spike stays in view.
SceneGeometry scene_geometry(const Model& model, DynamicsData& data, const RobotPose& pose,
                             double force_scale_m_per_N);

/// The force scale that draws the robot's weight as an arrow of `length_m`.
double force_scale_for(const Model& model, double length_m = 0.3);

}  // namespace bipedsim
