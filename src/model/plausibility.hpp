#pragma once
// Plausibility of a model's numbers: what a valid file can still get wrong by a unit (grams for
// kilograms, centimetres for metres) or by a mass changed without its inertia. Nothing here
// refuses a model; it says what looks wrong, naming the file and line, and the caller prints it.
//
// A body's shape read as a uniform plate, extruded along y (out of the plane) by its thinner
// in-plane extent (box: the smaller side; segment and circle: the diameter):
//   box a x b           area a b,            inertia about its centre m (a^2 + b^2) / 12
//   circle radius r     area pi r^2,         m r^2 / 2 (a disc turning in its own plane)
//   segment L, r        area 2 r L + pi r^2, m (L^2 + 4 r^2) / 12 (a rod of thickness 2r:
//                                            the slender rod's m L^2 / 12 as r -> 0)
// and about the body's centre of mass by the parallel-axis term m |com - centre|^2.
#include <string>
#include <vector>

#include "model/model.hpp"

namespace bipedsim {

/// The inertia (kg m^2, about +y at com_m) of `mass_kg` spread uniformly over `shape` (above);
/// NaN for a body without a shape. What `inertia_kgm2: from_shape` gives.
double uniform_inertia_kgm2(const Shape& shape, double mass_kg, const Vec2& com_m);

/// How far the checks below let a number stray before they speak (docs/model_format.md).
struct PlausibilityLimits {
  double min_density_kgpm3 = 1.0;    ///< below air: lengths in centimetres, or mass in tonnes
  double max_density_kgpm3 = 1.0e5;  ///< 4x osmium: mass in grams, or lengths in millimetres
  double max_neighbour_mass_ratio = 100.0;    ///< a body against the bodies joined to it
  double max_neighbour_length_ratio = 20.0;   ///< a link's length against its neighbours'
  double max_shape_length_ratio = 10.0;       ///< a link's length against its own shape's reach
  double max_inertia_ratio = 2.0;             ///< inertia_kgm2 against uniform_inertia_kgm2
};

/// One line a finding, "file:line: body 'thigh_l': ...". Point masses (inertia_kgm2: 0, an
/// idealisation such as the compass gait's legs) are left out of the mass and inertia checks:
/// their shapes are only drawn.
std::vector<std::string> plausibility_warnings(const ModelSpec& spec,
                                               const PlausibilityLimits& limits = {});

}  // namespace bipedsim
