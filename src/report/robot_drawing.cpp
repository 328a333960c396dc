#include "report/robot_drawing.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace bipedsim {

// ---------------------------------------------------------------------------------------------
// Poses from the log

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

// ---------------------------------------------------------------------------------------------
// Views

View fit_view(double center_x_m, int width_px, int height_px, double robot_height_m) {
  (void)width_px;
  View v;
  v.center_x_m = center_x_m;
  // Why these fractions: the ground strip keeps its metre scale readable below the feet, and
  // a quarter of the robot's height above its head leaves room for the text.
  v.ground_y_px = 0.82 * height_px;
  v.pixels_per_m = 0.82 * height_px / (1.3 * robot_height_m);
  return v;
}

namespace {

// Placement of a body's frame in the world for the last forward_kinematics call.
Transform2 body_to_world(const Model& model, const DynamicsData& data, int body) {
  const BodyFrame& frame = model.body_frames()[static_cast<std::size_t>(body)];
  return frame.link < 0 ? frame.in_link : data.to_world[static_cast<std::size_t>(frame.link)] * frame.in_link;
}

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::char_traits<char>::length(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace

double model_height_m(const Model& model) {
  DynamicsData data(model);
  forward_kinematics(model, VecX::Zero(model.nq()), VecX(), data);
  double top = -1e9, bottom = 1e9;
  const auto& spec = model.spec();
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    const Transform2 t = body_to_world(model, data, static_cast<int>(b));
    const Shape& s = spec.bodies[b].shape;
    std::vector<Vec2> corners = {t.origin};
    if (s.kind == Shape::Kind::segment) corners = {t.apply(s.from_m), t.apply(s.to_m)};
    if (s.kind == Shape::Kind::box || s.kind == Shape::Kind::circle) {
      const Vec2 half = s.kind == Shape::Kind::box ? Vec2(s.size_m / 2) : Vec2(s.radius_m, s.radius_m);
      corners = {t.apply(s.center_m + half), t.apply(s.center_m - half)};
    }
    for (const Vec2& c : corners) top = std::max(top, c.y()), bottom = std::min(bottom, c.y());
  }
  for (const Point& p : spec.points) {
    const Transform2 t = body_to_world(model, data, model.body_index(p.body));
    bottom = std::min(bottom, t.apply(p.position_m).y());
  }
  return std::max(0.5, top - bottom);
}

double force_scale_for(const Model& model, double length_m) {
  const double weight_N = model.total_mass_kg() * model.gravity_mps2();
  return weight_N > 0 ? length_m / weight_N : 1e-3;
}

namespace {

struct Rgb {
  double r, g, b;
};

// Left limbs light and drawn first (behind), right limbs dark and last: the two legs overlap
// in the plane, and this is how a viewer on the robot's right sees them.
enum class Side { left, centre, right };
Side side_of(const std::string& body) {
  if (ends_with(body, "_l") || ends_with(body, "_left")) return Side::left;
  if (ends_with(body, "_r") || ends_with(body, "_right")) return Side::right;
  return Side::centre;
}

// Each body's side. By name when any body's name says it (_l, _left, _r, _right); else from the
// tree: the first body from the root with two child chains that end in contact points (the
// pelvis of a biped) gives its first such chain the left side and its second the right.
std::vector<Side> body_sides(const ModelSpec& spec) {
  const std::size_t n = spec.bodies.size();
  std::vector<Side> sides(n, Side::centre);
  bool named = false;
  for (std::size_t b = 0; b < n; ++b) {
    sides[b] = side_of(spec.bodies[b].name);
    named = named || sides[b] != Side::centre;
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
  auto mark = [&](int top, Side side, auto&& self) -> void {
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
        mark(legs[0], Side::left, mark);
        mark(legs[1], Side::right, mark);
        return sides;
      }
      next.insert(next.end(), children[static_cast<std::size_t>(b)].begin(),
                  children[static_cast<std::size_t>(b)].end());
    }
    level = std::move(next);
  }
  return sides;
}
Rgb fill_of(Side s) {
  switch (s) {
    case Side::left: return {0.62, 0.76, 0.93};
    case Side::right: return {0.17, 0.38, 0.72};
    default: return {0.62, 0.62, 0.64};
  }
}

class Painter {
 public:
  Painter(cairo_t* cr, const View& view, int width_px) : cr_(cr), view_(view), width_(width_px) {}
  double x(double x_m) const { return 0.5 * width_ + (x_m - view_.center_x_m) * view_.pixels_per_m; }
  double y(double z_m) const { return view_.ground_y_px - z_m * view_.pixels_per_m; }
  void move(const Vec2& p) const { cairo_move_to(cr_, x(p.x()), y(p.y())); }
  void line(const Vec2& p) const { cairo_line_to(cr_, x(p.x()), y(p.y())); }
  double px(double metres) const { return metres * view_.pixels_per_m; }
  cairo_t* cr() const { return cr_; }
  void color(const Rgb& c, double alpha = 1.0) const { cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha); }
  /// Fills the current path and outlines it.
  void fill_and_outline(const Rgb& fill, const Rgb& edge, double line_width_px) const {
    color(fill);
    cairo_fill_preserve(cr_);
    cairo_set_line_width(cr_, line_width_px);
    color(edge);
    cairo_stroke(cr_);
  }

 private:
  cairo_t* cr_;
  View view_;
  int width_;
};

void draw_ground(const Painter& p, int width_px, int height_px, const View& view) {
  cairo_t* cr = p.cr();
  cairo_rectangle(cr, 0, view.ground_y_px, width_px, height_px - view.ground_y_px);
  p.color({0.60, 0.78, 0.50});  // the paper's green ground
  cairo_fill(cr);
  cairo_set_line_width(cr, 1.5);
  p.color({0.25, 0.40, 0.20});
  cairo_move_to(cr, 0, view.ground_y_px);
  cairo_line_to(cr, width_px, view.ground_y_px);
  cairo_stroke(cr);
  // A tick every 0.1 m and a label every 0.5 m, so motion over the ground shows even when the
  // camera follows the robot.
  const double half_width_m = 0.5 * width_px / view.pixels_per_m;
  const long first = static_cast<long>(std::floor((view.center_x_m - half_width_m) * 10));
  const long last = static_cast<long>(std::ceil((view.center_x_m + half_width_m) * 10));
  cairo_set_font_size(cr, std::max(9.0, 0.035 * height_px));
  for (long tick = first; tick <= last; ++tick) {
    const double xt = p.x(0.1 * static_cast<double>(tick));
    const bool major = tick % 5 == 0;
    cairo_move_to(cr, xt, view.ground_y_px);
    cairo_line_to(cr, xt, view.ground_y_px + (major ? 0.04 : 0.02) * height_px);
    cairo_stroke(cr);
    if (major) {
      const std::string label = fmt::format("{:g} m", 0.1 * static_cast<double>(tick));
      cairo_text_extents_t ext;
      cairo_text_extents(cr, label.c_str(), &ext);
      cairo_move_to(cr, xt - 0.5 * ext.width, view.ground_y_px + 0.04 * height_px + ext.height + 3);
      cairo_show_text(cr, label.c_str());
    }
  }
}

void draw_body(const Painter& p, const Model& model, const DynamicsData& data, int b, Side side) {
  cairo_t* cr = p.cr();
  const Body& body = model.spec().bodies[static_cast<std::size_t>(b)];
  const Transform2 t = body_to_world(model, data, b);
  const Rgb fill = fill_of(side);
  const Rgb edge{0.10, 0.12, 0.18};
  const Shape& s = body.shape;
  switch (s.kind) {
    case Shape::Kind::segment: {
      // The outline first, a little wider, then the fill: a limb with a dark edge.
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      const double width = std::max(3.0, p.px(2 * s.radius_m));
      for (int pass = 0; pass < 2; ++pass) {
        cairo_set_line_width(cr, pass == 0 ? width + 2.0 : width);
        pass == 0 ? p.color(edge) : p.color(fill);
        p.move(t.apply(s.from_m));
        p.line(t.apply(s.to_m));
        cairo_stroke(cr);
      }
      break;
    }
    case Shape::Kind::box: {
      const Vec2 h = s.size_m / 2;
      const Vec2 c = s.center_m;
      p.move(t.apply(c + Vec2(-h.x(), -h.y())));
      p.line(t.apply(c + Vec2(h.x(), -h.y())));
      p.line(t.apply(c + Vec2(h.x(), h.y())));
      p.line(t.apply(c + Vec2(-h.x(), h.y())));
      cairo_close_path(cr);
      p.fill_and_outline(fill, edge, 1.5);
      break;
    }
    case Shape::Kind::circle: {
      const Vec2 c = t.apply(s.center_m);
      cairo_new_sub_path(cr);
      cairo_arc(cr, p.x(c.x()), p.y(c.y()), std::max(2.0, p.px(s.radius_m)), 0, 2 * M_PI);
      p.fill_and_outline(fill, edge, 1.5);
      break;
    }
    case Shape::Kind::none: {
      // No shape in the model: segments from the body's origin to the joints it carries and
      // to its points (the sole of a foot), which is the body's skeleton.
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_width(cr, 4.0);
      p.color(fill);
      const Vec2 origin = t.origin;
      for (const Joint& j : model.spec().joints)
        if (j.parent == body.name) p.move(origin), p.line(t.apply(j.origin_m));
      std::vector<Vec2> sole;
      for (const Point& pt : model.spec().points)
        if (pt.body == body.name) sole.push_back(t.apply(pt.position_m));
      for (const Vec2& q : sole) p.move(origin), p.line(q);
      for (std::size_t i = 1; i < sole.size(); ++i) p.move(sole[i - 1]), p.line(sole[i]);
      cairo_stroke(cr);
      cairo_new_sub_path(cr);
      const Vec2 com = t.apply(body.com_m);
      cairo_arc(cr, p.x(com.x()), p.y(com.y()), 3.0, 0, 2 * M_PI);
      cairo_fill(cr);
      break;
    }
  }
}

void draw_arrow(const Painter& p, const Vec2& from, const Vec2& to, const Rgb& color) {
  cairo_t* cr = p.cr();
  const double x0 = p.x(from.x()), y0 = p.y(from.y()), x1 = p.x(to.x()), y1 = p.y(to.y());
  const double length = std::hypot(x1 - x0, y1 - y0);
  if (length < 1.0) return;
  p.color(color);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
  const double head = std::min(8.0, 0.5 * length);
  const double ux = (x1 - x0) / length, uy = (y1 - y0) / length;
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - head * ux + 0.5 * head * uy, y1 - head * uy - 0.5 * head * ux);
  cairo_line_to(cr, x1 - head * ux - 0.5 * head * uy, y1 - head * uy + 0.5 * head * ux);
  cairo_close_path(cr);
  cairo_fill(cr);
}

}  // namespace

void draw_scene(cairo_t* cr, const Model& model, DynamicsData& data, const RobotPose& pose,
                const View& view, int width_px, int height_px, double force_scale_m_per_N,
                const SceneText& text) {
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, width_px, height_px);
  cairo_clip(cr);
  cairo_set_source_rgb(cr, 0.97, 0.97, 0.98);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const Painter p(cr, view, width_px);
  draw_ground(p, width_px, height_px, view);

  forward_kinematics(model, pose.q, VecX(), data);
  const auto& spec = model.spec();
  const std::vector<Side> sides = body_sides(spec);
  for (Side side : {Side::left, Side::centre, Side::right})
    for (std::size_t b = 0; b < spec.bodies.size(); ++b)
      if (sides[b] == side) draw_body(p, model, data, static_cast<int>(b), side);

  // Joints: a small ring at each revolute joint (the origin of the body it carries).
  for (const Joint& j : spec.joints) {
    if (j.type != JointType::revolute) continue;
    const Vec2 at = body_to_world(model, data, model.body_index(j.child)).origin;
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x(at.x()), p.y(at.y()), std::max(2.5, p.px(0.012)), 0, 2 * M_PI);
    p.fill_and_outline({1, 1, 1}, {0.1, 0.1, 0.1}, 1.2);
  }

  // Contact points (red when in contact) and the ground's force on each, as an arrow; an arrow
  // is capped at a metre so an impact's spike stays inside the picture.
  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    const Point& pt = spec.points[i];
    const Vec2 at = body_to_world(model, data, model.body_index(pt.body)).apply(pt.position_m);
    Vec2 arrow = pose.point_force_N[i] * force_scale_m_per_N;
    if (arrow.norm() > 1.0) arrow *= 1.0 / arrow.norm();
    draw_arrow(p, at, at + arrow, {0.85, 0.15, 0.10});
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x(at.x()), p.y(at.y()), 3.0, 0, 2 * M_PI);
    p.fill_and_outline(pose.point_in_contact[i] ? Rgb{0.85, 0.15, 0.10} : Rgb{1, 1, 1},
                       {0.1, 0.1, 0.1}, 1.0);
  }

  // Centre of mass: a quartered disc, the usual mark.
  const Vec2 com = center_of_mass(model, data);
  const double r = std::max(4.0, p.px(0.02));
  const double cx = p.x(com.x()), cy = p.y(com.y());
  cairo_new_sub_path(cr);
  cairo_arc(cr, cx, cy, r, 0, 2 * M_PI);
  p.fill_and_outline({1, 1, 1}, {0, 0, 0}, 1.0);
  for (int q = 0; q < 4; q += 2) {
    cairo_move_to(cr, cx, cy);
    cairo_arc(cr, cx, cy, r, q * M_PI / 2, (q + 1) * M_PI / 2);
    cairo_close_path(cr);
    cairo_fill(cr);
  }

  // Text: time stamp, title, and the force arrows' scale (the robot's weight).
  const double font = std::max(9.0, 0.045 * height_px);
  cairo_set_font_size(cr, font);
  p.color({0.1, 0.1, 0.1});
  cairo_move_to(cr, 0.4 * font, 1.3 * font);
  cairo_show_text(cr, text.top_left.c_str());
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.top_right.c_str(), &ext);
  cairo_move_to(cr, width_px - ext.x_advance - 0.4 * font, 1.3 * font);
  cairo_show_text(cr, text.top_right.c_str());
  const double weight_N = model.total_mass_kg() * model.gravity_mps2();
  if (text.force_legend && !spec.points.empty() && weight_N > 0) {
    cairo_set_font_size(cr, 0.8 * font);
    const std::string legend = fmt::format("force arrow: robot weight {:.0f} N", weight_N);
    const double arrow_px = std::min(p.px(weight_N * force_scale_m_per_N), 0.3 * height_px);
    const double x0 = 0.4 * font, y0 = 2.9 * font;
    p.color({0.85, 0.15, 0.10});
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x0 + arrow_px, y0);
    cairo_stroke(cr);
    cairo_move_to(cr, x0 + arrow_px, y0);
    cairo_line_to(cr, x0 + arrow_px - 7, y0 - 3.5);
    cairo_line_to(cr, x0 + arrow_px - 7, y0 + 3.5);
    cairo_close_path(cr);
    cairo_fill(cr);
    p.color({0.1, 0.1, 0.1});
    cairo_move_to(cr, x0 + arrow_px + 0.4 * font, y0 + 0.3 * font);
    cairo_show_text(cr, legend.c_str());
  }
  cairo_restore(cr);
}

}  // namespace bipedsim
