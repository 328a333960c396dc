#pragma once
// Pictures of the robot from its log: draw_scene paints one pose (RobotLogReader's, placed by
// scene_geometry, scene_geometry.hpp) with Cairo — the ground, every body by its model shape,
// joints, contact points and their force arrows, the centre of mass. The animation and the snapshots are both made of these pictures.
#include <cairo.h>

#include <string>
#include <vector>

#include "report/scene_geometry.hpp"

namespace bipedsim {

/// Where the camera looks: world x at the picture's centre, the ground line's height in the
/// picture and the scale.
struct View {
  double center_x_m = 0.0;
  double ground_y_px = 0.0;
  double pixels_per_m = 100.0;
};

/// A view for a picture of that size that shows a robot of `robot_height_m` whole, centred on x.
View fit_view(double center_x_m, int width_px, int height_px, double robot_height_m);

/// Height of the model standing straight (every coordinate 0 but the floating base): the
/// highest drawn point above the lowest contact point, metres (at least 0.5).
double model_height_m(const Model& model);

/// What to write on a picture besides the robot.
struct SceneText {
  std::string top_left;   ///< e.g. "t = 1.250 s"
  std::string top_right;  ///< e.g. the scenario name, "slow motion x4"
  bool force_legend = true;  ///< the sample arrow that gives the force scale
};

/// Paints `pose` into `cr` (a picture of width x height pixels): background, ground with a
/// metre scale, bodies, joints, contact points (filled when in contact), force arrows
/// (`force_scale_m_per_N` metres of arrow per newton) and the centre of mass.
void draw_scene(cairo_t* cr, const Model& model, DynamicsData& data, const RobotPose& pose,
                const View& view, int width_px, int height_px, double force_scale_m_per_N,
                const SceneText& text);

}  // namespace bipedsim
