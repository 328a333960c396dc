#include "report/scene_geometry.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace bipedsim {

RobotLogReader::RobotLogReader(const Model& model, CsvTable log) : log_(std::move(log)) {
  if (log_.rows() == 0) throw InputError("the log has no rows: nothing to draw");
  time_ = log_.column("time_s");
  for (const std::string& name : model.coordinate_names()) {
    const int c = log_.column_index(name);
    if (c < 0)
      throw InputError(fmt::format("the log has no column '{}' (a coordinate of model '{}'): is "
                                   "it the log of a run of this model?",
                                   name, model.name()));
    q_columns_.push_back(c);
  }
  for (const Point& p : model.spec().points) {
    fz_columns_.push_back(log_.column_index(p.name + "_fz_N"));
    contact_columns_.push_back(log_.column_index(p.name + "_contact"));
    fx_columns_.push_back(p.friction ? log_.column_index(p.body + "_fx_N") : -1);
  }
}

double RobotLogReader::value(int column, std::size_t row, double weight) const {
  const auto& v = log_.values[static_cast<std::size_t>(column)];
  if (weight <= 0.0 || row + 1 >= v.size()) return v[row];
  return v[row] + weight * (v[row + 1] - v[row]);
}

RobotPose RobotLogReader::pose_at(double t_s) const {
  t_s = std::clamp(t_s, time_.front(), time_.back());
  // The last row at or before t, and how far t is towards the next.
  const auto after = std::upper_bound(time_.begin(), time_.end(), t_s);
  const std::size_t row = after == time_.begin() ? 0 : static_cast<std::size_t>(after - time_.begin()) - 1;
  double weight = 0.0;
  if (row + 1 < time_.size() && time_[row + 1] > time_[row])
    weight = (t_s - time_[row]) / (time_[row + 1] - time_[row]);
  RobotPose pose;
  pose.time_s = t_s;
  pose.q.resize(static_cast<Eigen::Index>(q_columns_.size()));
  for (std::size_t i = 0; i < q_columns_.size(); ++i)
    pose.q[static_cast<Eigen::Index>(i)] = value(q_columns_[i], row, weight);
  for (std::size_t p = 0; p < fz_columns_.size(); ++p) {
    const double fz = fz_columns_[p] >= 0 ? value(fz_columns_[p], row, weight) : 0.0;
    const double fx = fx_columns_[p] >= 0 ? value(fx_columns_[p], row, weight) : 0.0;
    pose.point_force_N.emplace_back(std::isfinite(fx) ? fx : 0.0, std::isfinite(fz) ? fz : 0.0);
    // A flag is not interpolated: the nearer row says.
    const std::size_t nearest = weight < 0.5 ? row : std::min(row + 1, time_.size() - 1);
    pose.point_in_contact.push_back(contact_columns_[p] >= 0 &&
                                    value(contact_columns_[p], nearest, 0.0) > 0.5);
  }
  return pose;
}

std::vector<std::string> RobotLogReader::columns_read(const Model& model) {
  std::vector<std::string> names{"time_s"};
  for (const std::string& name : model.coordinate_names()) names.push_back(name);
  for (const Point& p : model.spec().points) {
    names.push_back(p.name + "_fz_N");
    names.push_back(p.name + "_contact");
    if (p.friction) names.push_back(p.body + "_fx_N");
  }
  return names;
}

namespace {

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::char_traits<char>::length(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

BodySide side_of(const std::string& body) {
  if (ends_with(body, "_l") || ends_with(body, "_left")) return BodySide::left;
  if (ends_with(body, "_r") || ends_with(body, "_right")) return BodySide::right;
  return BodySide::centre;
}

}  // namespace

std::vector<BodySide> body_sides(const ModelSpec& spec) {
  const std::size_t n = spec.bodies.size();
  std::vector<BodySide> sides(n, BodySide::centre);
  bool named = false;
  for (std::size_t b = 0; b < n; ++b) {
    sides[b] = side_of(spec.bodies[b].name);
    named = named || sides[b] != BodySide::centre;
  }
  if (named) return sides;
  auto index = [&](const std::string& name) {
    for (std::size_t b = 0; b < n; ++b)
      if (spec.bodies[b].name == name) return static_cast<int>(b);
    return -1;
  };
  std::vector<std::vector<int>> children(n);
  std::vector<int> roots, parent(n, -1);
  for (const Joint& j : spec.joints) {
    const int child = index(j.child), up = index(j.parent);
    if (child < 0) continue;
    parent[static_cast<std::size_t>(child)] = up;
    if (up < 0) roots.push_back(child);
    else children[static_cast<std::size_t>(up)].push_back(child);
  }
  std::vector<char> has_points(n, 0);  // the body or one below it carries a contact point
  for (const Point& point : spec.points)
    for (int b = index(point.body); b >= 0; b = parent[static_cast<std::size_t>(b)])
      has_points[static_cast<std::size_t>(b)] = 1;
  auto mark = [&](int top, BodySide side, auto&& self) -> void {
    sides[static_cast<std::size_t>(top)] = side;
    for (int c : children[static_cast<std::size_t>(top)]) self(c, side, self);
  };
  for (std::vector<int> level = roots; !level.empty();) {
    std::vector<int> next;
    for (int b : level) {
      std::vector<int> legs;
      for (int c : children[static_cast<std::size_t>(b)])
        if (has_points[static_cast<std::size_t>(c)]) legs.push_back(c);
      if (legs.size() >= 2) {
        mark(legs[0], BodySide::left, mark);
        mark(legs[1], BodySide::right, mark);
        return sides;
      }
      next.insert(next.end(), children[static_cast<std::size_t>(b)].begin(),
                  children[static_cast<std::size_t>(b)].end());
    }
    level = std::move(next);
  }
  return sides;
}
Transform2 body_to_world(const Model& model, const DynamicsData& data, int body) {
  const BodyFrame& frame = model.body_frames()[static_cast<std::size_t>(body)];
  return frame.link < 0 ? frame.in_link : data.to_world[static_cast<std::size_t>(frame.link)] * frame.in_link;
}

double force_scale_for(const Model& model, double length_m) {
  const double weight_N = model.total_mass_kg() * model.gravity_mps2();
  return weight_N > 0 ? length_m / weight_N : 1e-3;
}

namespace {

// A body's shape placed by `t`; a body without one is its skeleton: lines from its origin to the
// joints it carries and to its points (the sole of a foot), and the sole from point to point.
BodyGeometry body_geometry(const Model& model, const Transform2& t, const Body& body) {
  BodyGeometry g;
  const Shape& s = body.shape;
  g.com_m = t.apply(body.com_m);
  switch (s.kind) {
    case Shape::Kind::segment:
      g.kind = BodyGeometry::Kind::segment;
      g.points_m = {t.apply(s.from_m), t.apply(s.to_m)};
      g.radius_m = s.radius_m;
      break;
    case Shape::Kind::box: {
      g.kind = BodyGeometry::Kind::polygon;
      const Vec2 h = s.size_m / 2;
      const Vec2 c = s.center_m;
      g.points_m = {t.apply(c + Vec2(-h.x(), -h.y())), t.apply(c + Vec2(h.x(), -h.y())),
                    t.apply(c + Vec2(h.x(), h.y())), t.apply(c + Vec2(-h.x(), h.y()))};
      break;
    }
    case Shape::Kind::circle:
      g.kind = BodyGeometry::Kind::circle;
      g.points_m = {t.apply(s.center_m)};
      g.radius_m = s.radius_m;
      break;
    case Shape::Kind::none: {
      g.kind = BodyGeometry::Kind::skeleton;
      const Vec2 origin = t.origin;
      for (const Joint& j : model.spec().joints)
        if (j.parent == body.name) g.points_m.insert(g.points_m.end(), {origin, t.apply(j.origin_m)});
      std::vector<Vec2> sole;
      for (const Point& pt : model.spec().points)
        if (pt.body == body.name) sole.push_back(t.apply(pt.position_m));
      for (const Vec2& q : sole) g.points_m.insert(g.points_m.end(), {origin, q});
      for (std::size_t i = 1; i < sole.size(); ++i)
        g.points_m.insert(g.points_m.end(), {sole[i - 1], sole[i]});
      break;
    }
  }
  return g;
}

}  // namespace

SceneGeometry scene_geometry(const Model& model, DynamicsData& data, const RobotPose& pose,
                             double force_scale_m_per_N) {
  forward_kinematics(model, pose.q, VecX(), data);
  const ModelSpec& spec = model.spec();
  const std::vector<BodySide> sides = body_sides(spec);
  SceneGeometry g;
  g.time_s = pose.time_s;
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    g.bodies.push_back(body_geometry(model, body_to_world(model, data, static_cast<int>(b)), spec.bodies[b]));
    g.bodies.back().side = sides[b];
  }
  for (const Joint& j : spec.joints)
    if (j.type == JointType::revolute)
      g.joints_m.push_back(body_to_world(model, data, model.body_index(j.child)).origin);
  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    const Point& pt = spec.points[i];
    PointGeometry p;
    p.at_m = body_to_world(model, data, model.body_index(pt.body)).apply(pt.position_m);
    p.force_N = pose.point_force_N[i];
    p.arrow_m = p.force_N * force_scale_m_per_N;
    if (p.arrow_m.norm() > 1.0) p.arrow_m *= 1.0 / p.arrow_m.norm();
    p.in_contact = pose.point_in_contact[i];
    g.points.push_back(p);
  }
  g.com_m = center_of_mass(model, data);
  return g;
}

}  // namespace bipedsim
