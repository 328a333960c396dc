#include "studio/scene_json.hpp"

#include <algorithm>
#include <cmath>

namespace bipedsim::studio {
namespace {

constexpr int kLengthDecimals = 4;  // 1e-4 m
constexpr int kForceDecimals = 1;   // 0.1 N

const char* kind_name(BodyGeometry::Kind kind) {
  switch (kind) {
    case BodyGeometry::Kind::segment: return "segment";
    case BodyGeometry::Kind::polygon: return "polygon";
    case BodyGeometry::Kind::circle: return "circle";
    case BodyGeometry::Kind::skeleton: return "skeleton";
  }
  return "skeleton";
}

const char* side_name(BodySide side) {
  switch (side) {
    case BodySide::left: return "left";
    case BodySide::right: return "right";
    case BodySide::centre: return "centre";
  }
  return "centre";
}

void append_xz(Json& to, const Vec2& v) {
  to.push_back(rounded(v.x(), kLengthDecimals));
  to.push_back(rounded(v.y(), kLengthDecimals));
}

// The q index of the z coordinate of the first planar joint on the world; -1 for none.
int base_z_coordinate(const Model& model) {
  for (const Joint& j : model.spec().joints) {
    if (j.type != JointType::planar || j.parent != "world") continue;
    return model.coordinate_index(j.coordinates.size() == 3 ? j.coordinates[1] : j.name + "_z");
  }
  return -1;
}

}  // namespace

Json standing_scene_json(const Model& model) {
  const std::size_t n_points = model.spec().points.size();
  RobotPose pose{0.0, VecX::Zero(model.nq()), std::vector<Vec2>(n_points, Vec2::Zero()),
                 std::vector<bool>(n_points, false)};
  DynamicsData data(model);
  const int base_z = base_z_coordinate(model);
  SceneGeometry g = scene_geometry(model, data, pose, force_scale_for(model));
  if (base_z >= 0 && n_points > 0) {
    double lowest_m = g.points.front().at_m.y();
    for (const PointGeometry& p : g.points) lowest_m = std::min(lowest_m, p.at_m.y());
    pose.q[base_z] = -lowest_m;
    // On the ground to within a rounding of the frame's 1e-4 m.
    for (std::size_t i = 0; i < n_points; ++i)
      pose.point_in_contact[i] = g.points[i].at_m.y() - lowest_m < 1e-6;
    g = scene_geometry(model, data, pose, force_scale_for(model));
  }
  return Json{{"layout", scene_layout_json(model, g)}, {"frame", scene_frame_json(g)},
              {"ground", Json{{"z_m", 0.0}}}, {"base_z_m", rounded(base_z >= 0 ? pose.q[base_z] : 0.0, kLengthDecimals)}};
}

double rounded(double value, int decimals) {
  if (!std::isfinite(value)) return 0.0;  // JSON has no nan; a missing force draws nothing
  // Divided by the power of ten (exact up to 1e22) rather than times its inverse: the nearest
  // double to the decimal, which JSON prints as its few digits.
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(value * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

Json scene_layout_json(const Model& model, const SceneGeometry& any_frame) {
  Json bodies = Json::array();
  const ModelSpec& spec = model.spec();
  for (std::size_t b = 0; b < any_frame.bodies.size(); ++b) {
    const BodyGeometry& g = any_frame.bodies[b];
    bodies.push_back(Json{{"name", spec.bodies[b].name}, {"kind", kind_name(g.kind)},
                          {"side", side_name(g.side)}, {"radius_m", rounded(g.radius_m, kLengthDecimals)}});
  }
  Json points = Json::array();
  for (const Point& p : spec.points) points.push_back(Json{{"name", p.name}, {"body", p.body}});
  return Json{{"bodies", bodies}, {"points", points}};
}

Json scene_frame_json(const SceneGeometry& g) {
  Json bodies = Json::array(), coms = Json::array();
  for (const BodyGeometry& b : g.bodies) {
    Json xz = Json::array();
    for (const Vec2& v : b.points_m) append_xz(xz, v);
    bodies.push_back(xz);
    Json com = Json::array();
    append_xz(com, b.com_m);
    coms.push_back(com);
  }
  Json joints = Json::array();
  for (const Vec2& v : g.joints_m) append_xz(joints, v);
  Json points = Json::array();
  for (const PointGeometry& p : g.points) {
    Json row = Json::array();
    append_xz(row, p.at_m);
    row.push_back(rounded(p.force_N.x(), kForceDecimals));
    row.push_back(rounded(p.force_N.y(), kForceDecimals));
    append_xz(row, p.arrow_m);
    row.push_back(p.in_contact ? 1 : 0);
    points.push_back(row);
  }
  Json com = Json::array();
  append_xz(com, g.com_m);
  return Json{{"bodies", bodies}, {"body_com", coms}, {"joints", joints}, {"points", points},
              {"com", com}};
}

}  // namespace bipedsim::studio
