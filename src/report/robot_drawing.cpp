#include "report/robot_drawing.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace bipedsim {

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

namespace {

struct Rgb {
  double r, g, b;
};

Rgb fill_of(BodySide s) {
  switch (s) {
    case BodySide::left: return {0.62, 0.76, 0.93};
    case BodySide::right: return {0.17, 0.38, 0.72};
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

void draw_body(const Painter& p, const BodyGeometry& g) {
  cairo_t* cr = p.cr();
  const Rgb fill = fill_of(g.side);
  const Rgb edge{0.10, 0.12, 0.18};
  const std::vector<Vec2>& v = g.points_m;
  switch (g.kind) {
    case BodyGeometry::Kind::segment: {
      // The outline first, a little wider, then the fill: a limb with a dark edge.
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      const double width = std::max(3.0, p.px(2 * g.radius_m));
      for (int pass = 0; pass < 2; ++pass) {
        cairo_set_line_width(cr, pass == 0 ? width + 2.0 : width);
        pass == 0 ? p.color(edge) : p.color(fill);
        p.move(v[0]);
        p.line(v[1]);
        cairo_stroke(cr);
      }
      break;
    }
    case BodyGeometry::Kind::polygon: {
      p.move(v[0]);
      for (std::size_t i = 1; i < v.size(); ++i) p.line(v[i]);
      cairo_close_path(cr);
      p.fill_and_outline(fill, edge, 1.5);
      break;
    }
    case BodyGeometry::Kind::circle: {
      cairo_new_sub_path(cr);
      cairo_arc(cr, p.x(v[0].x()), p.y(v[0].y()), std::max(2.0, p.px(g.radius_m)), 0, 2 * M_PI);
      p.fill_and_outline(fill, edge, 1.5);
      break;
    }
    case BodyGeometry::Kind::skeleton: {
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_width(cr, 4.0);
      p.color(fill);
      for (std::size_t i = 0; i + 1 < v.size(); i += 2) p.move(v[i]), p.line(v[i + 1]);
      cairo_stroke(cr);
      cairo_new_sub_path(cr);
      cairo_arc(cr, p.x(g.com_m.x()), p.y(g.com_m.y()), 3.0, 0, 2 * M_PI);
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

  const SceneGeometry scene = scene_geometry(model, data, pose, force_scale_m_per_N);
  for (BodySide side : {BodySide::left, BodySide::centre, BodySide::right})
    for (const BodyGeometry& body : scene.bodies)
      if (body.side == side) draw_body(p, body);

  // Joints: a small ring at each revolute joint.
  for (const Vec2& at : scene.joints_m) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x(at.x()), p.y(at.y()), std::max(2.5, p.px(0.012)), 0, 2 * M_PI);
    p.fill_and_outline({1, 1, 1}, {0.1, 0.1, 0.1}, 1.2);
  }

  // Contact points (red when in contact) and the ground's force on each, as an arrow.
  for (const PointGeometry& pt : scene.points) {
    draw_arrow(p, pt.at_m, pt.at_m + pt.arrow_m, {0.85, 0.15, 0.10});
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x(pt.at_m.x()), p.y(pt.at_m.y()), 3.0, 0, 2 * M_PI);
    p.fill_and_outline(pt.in_contact ? Rgb{0.85, 0.15, 0.10} : Rgb{1, 1, 1}, {0.1, 0.1, 0.1}, 1.0);
  }

  // Centre of mass: a quartered disc, the usual mark.
  const Vec2 com = scene.com_m;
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
  if (text.force_legend && !model.spec().points.empty() && weight_N > 0) {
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
