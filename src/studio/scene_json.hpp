#pragma once
// The robot's geometry (report/scene_geometry.hpp) as the page draws it: world metres rounded to
// 1e-4 m (a tenth of a millimetre, well under a pixel of any view of the robot), forces to 0.1 N.
#include "io/json.hpp"
#include "report/scene_geometry.hpp"

namespace bipedsim::studio {

/// What stays the same from frame to frame: per body {"name", "kind" (segment, polygon, circle,
/// skeleton), "side" (left, centre, right), "radius_m"}, per point {"name", "body"}.
Json scene_layout_json(const Model& model, const SceneGeometry& any_frame);

/// One frame: {"bodies": [[x, z, x, z, ...] per body, BodyGeometry::points_m flattened],
/// "body_com": [[x, z] per body], "joints": [x, z, ...], "points": [[x, z, fx_N, fz_N, arrow_x,
/// arrow_z, in_contact 0/1] per point], "com": [x, z]}.
Json scene_frame_json(const SceneGeometry& g);

/// The robot standing: {"layout", "frame" (scene_frame_json), "ground": {"z_m": 0},
/// "base_z_m"}: every coordinate 0 but the floating base's z (the first planar joint on the
/// world), which puts the lowest contact point on the ground (base_z_m: 0 without such a base or
/// without points). Points on the ground are in contact; no forces.
Json standing_scene_json(const Model& model);

/// `value` rounded to `decimals` decimal places (JSON prints the shortest text that reads back);
/// 0 for nan and infinities.
double rounded(double value, int decimals);

}  // namespace bipedsim::studio
