#include "model/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <fmt/format.h>

namespace bipedsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A shape read as a uniform plate (see the header).
struct ShapeGeometry {
  double area_m2 = 0.0;
  double depth_m = 0.0;         // the extrusion along y
  Vec2 centre_m = Vec2::Zero();
  double inertia_per_kg = 0.0;  // m^2: about the centre, per kilogram
  double reach_m = 0.0;         // the farthest point from the body's frame origin
};

ShapeGeometry geometry(const Shape& shape) {
  ShapeGeometry g;
  switch (shape.kind) {
    case Shape::Kind::box: {
      const double a = shape.size_m.x(), b = shape.size_m.y();
      g.area_m2 = a * b;
      g.depth_m = std::min(a, b);
      g.centre_m = shape.center_m;
      g.inertia_per_kg = (a * a + b * b) / 12.0;
      g.reach_m = (shape.center_m.cwiseAbs() + 0.5 * shape.size_m).norm();
      break;
    }
    case Shape::Kind::circle: {
      const double r = shape.radius_m;
      g.area_m2 = std::numbers::pi * r * r;
      g.depth_m = 2.0 * r;
      g.centre_m = shape.center_m;
      g.inertia_per_kg = r * r / 2.0;
      g.reach_m = shape.center_m.norm() + r;
      break;
    }
    case Shape::Kind::segment: {
      const double r = shape.radius_m, length = (shape.to_m - shape.from_m).norm();
      g.area_m2 = 2.0 * r * length + std::numbers::pi * r * r;
      g.depth_m = 2.0 * r;
      g.centre_m = 0.5 * (shape.from_m + shape.to_m);
      g.inertia_per_kg = (length * length + 4.0 * r * r) / 12.0;
      g.reach_m = std::max(shape.from_m.norm(), shape.to_m.norm()) + r;
      break;
    }
    case Shape::Kind::none:
      break;
  }
  return g;
}

// What the checks know of one body: its mass, link length and neighbours.
struct BodyFacts {
  const Body* body = nullptr;
  bool point_mass = false;
  double link_length_m = 0.0;  // farthest child joint from the body's frame
  const Joint* longest_child = nullptr;
  std::vector<int> neighbours;  // bodies joined to it, either way
};

std::vector<BodyFacts> body_facts(const ModelSpec& spec) {
  std::map<std::string, int> index;
  std::vector<BodyFacts> facts(spec.bodies.size());
  for (std::size_t i = 0; i < spec.bodies.size(); ++i) {
    index[spec.bodies[i].name] = static_cast<int>(i);
    facts[i].body = &spec.bodies[i];
    facts[i].point_mass = spec.bodies[i].inertia_kgm2 == 0.0;
  }
  for (const Joint& j : spec.joints) {
    const auto child = index.find(j.child), parent = index.find(j.parent);
    if (child == index.end() || parent == index.end()) continue;
    facts[parent->second].neighbours.push_back(child->second);
    facts[child->second].neighbours.push_back(parent->second);
    BodyFacts& p = facts[parent->second];
    if (j.origin_m.norm() > p.link_length_m) {
      p.link_length_m = j.origin_m.norm();
      p.longest_child = &j;
    }
  }
  return facts;
}

std::string at(const SourceLocation& where, const std::string& message) {
  return located_message(SourceLocation{where.file, where.line, 0}, message);
}

// The density of a body's mass over its shape's volume; a finding when far from any material's.
bool check_density(const BodyFacts& f, const PlausibilityLimits& limits,
                   std::vector<std::string>& out) {
  const Body& b = *f.body;
  const ShapeGeometry g = geometry(b.shape);
  const double volume_m3 = g.area_m2 * g.depth_m;
  if (f.point_mass || !(volume_m3 > 0.0)) return false;
  const double density = b.mass_kg / volume_m3;
  if (density >= limits.min_density_kgpm3 && density <= limits.max_density_kgpm3) return false;
  const bool dense = density > limits.max_density_kgpm3;
  out.push_back(at(b.where, fmt::format(
      "body '{}': {:g} kg in its shape ({:.3g} m^3 read as a plate {:.3g} m thick) is {:.3g} "
      "kg/m^3, {} any material (water 1000, steel 7850): {}?",
      b.name, b.mass_kg, volume_m3, g.depth_m, density, dense ? "denser than" : "lighter than",
      dense ? "mass_kg in grams, or the shape in millimetres"
            : "lengths in centimetres, or mass_kg in tonnes")));
  return true;
}

// A body far heavier or lighter than every body joined to it.
bool check_neighbour_mass(const std::vector<BodyFacts>& facts, const BodyFacts& f,
                          const PlausibilityLimits& limits, std::vector<std::string>& out) {
  if (f.point_mass) return false;
  double lightest = std::numeric_limits<double>::infinity(), heaviest = 0.0;
  std::string lightest_name, heaviest_name;
  for (int n : f.neighbours) {
    if (facts[n].point_mass) continue;
    const Body& other = *facts[n].body;
    if (other.mass_kg < lightest) { lightest = other.mass_kg; lightest_name = other.name; }
    if (other.mass_kg > heaviest) { heaviest = other.mass_kg; heaviest_name = other.name; }
  }
  const Body& b = *f.body;
  if (heaviest == 0.0) return false;
  const bool heavy = b.mass_kg > limits.max_neighbour_mass_ratio * heaviest;
  const bool light = lightest > limits.max_neighbour_mass_ratio * b.mass_kg;
  if (!heavy && !light) return false;
  out.push_back(at(b.where, fmt::format(
      "body '{}': {:g} kg is {:.3g}x {} than every body joined to it ({} '{}', {:g} kg): {}?",
      b.name, b.mass_kg, heavy ? b.mass_kg / heaviest : lightest / b.mass_kg,
      heavy ? "heavier" : "lighter", heavy ? "the heaviest," : "the lightest,",
      heavy ? heaviest_name : lightest_name, heavy ? heaviest : lightest,
      heavy ? "mass_kg in grams" : "mass_kg in tonnes")));
  return true;
}

// inertia_kgm2 far from the shape's uniform-density inertia for the body's mass.
void check_inertia(const BodyFacts& f, const PlausibilityLimits& limits,
                   std::vector<std::string>& out) {
  const Body& b = *f.body;
  if (f.point_mass) return;
  const double uniform = uniform_inertia_kgm2(b.shape, b.mass_kg, b.com_m);
  if (!(uniform > 0.0)) return;
  const double ratio = b.inertia_kgm2 / uniform;
  // "More than" the ratio: one exactly at it (the paper's pelvis, m h^2 / 12 for a square box,
  // is half the box's m (a^2 + b^2) / 12) is not, whatever the last bit of the division.
  const double bound = limits.max_inertia_ratio * (1.0 + 1e-9);
  if (ratio <= bound && ratio >= 1.0 / bound) return;
  out.push_back(at(b.where, fmt::format(
      "body '{}': inertia_kgm2 {:.4g} is {:.3g}x {} the uniform-density inertia of its {} for "
      "{:g} kg ({:.4g}): an inertia left from another mass? `inertia_kgm2: from_shape` keeps it "
      "with the mass",
      b.name, b.inertia_kgm2, ratio > 1.0 ? ratio : 1.0 / ratio,
      ratio > 1.0 ? "above" : "below",
      b.shape.kind == Shape::Kind::box ? "box" : b.shape.kind == Shape::Kind::circle ? "circle"
                                                                                    : "segment",
      b.mass_kg, uniform)));
}

// A link far longer than its neighbours' links, or than its own shape reaches.
void check_lengths(const std::vector<BodyFacts>& facts, const BodyFacts& f,
                   const PlausibilityLimits& limits, std::vector<std::string>& out) {
  if (f.longest_child == nullptr) return;
  const Body& b = *f.body;
  const Joint& j = *f.longest_child;
  const double length = f.link_length_m;
  for (int n : f.neighbours) {
    const double other = facts[n].link_length_m;
    if (other > 0.0 && length > limits.max_neighbour_length_ratio * other) {
      out.push_back(at(j.where, fmt::format(
          "joint '{}' sits {:.4g} m from body '{}''s frame, {:.3g}x the link of '{}' joined to "
          "it ({:.4g} m): origin_m in centimetres?",
          j.name, length, b.name, length / other, facts[n].body->name, other)));
      return;
    }
  }
  const double reach = geometry(b.shape).reach_m;
  if (!(reach > 0.0)) return;
  const double ratio = length / reach;
  if (ratio <= limits.max_shape_length_ratio && ratio >= 1.0 / limits.max_shape_length_ratio)
    return;
  out.push_back(at(j.where, fmt::format(
      "joint '{}' sits {:.4g} m from body '{}''s frame, where its shape reaches {:.4g} m: the "
      "shape or origin_m in other units?",
      j.name, length, b.name, reach)));
}

}  // namespace

double uniform_inertia_kgm2(const Shape& shape, double mass_kg, const Vec2& com_m) {
  if (shape.kind == Shape::Kind::none) return kNaN;
  const ShapeGeometry g = geometry(shape);
  return mass_kg * (g.inertia_per_kg + (com_m - g.centre_m).squaredNorm());
}

std::vector<std::string> plausibility_warnings(const ModelSpec& spec,
                                               const PlausibilityLimits& limits) {
  std::vector<std::string> out;
  const std::vector<BodyFacts> facts = body_facts(spec);
  for (const BodyFacts& f : facts) {
    // One finding a cause: a mass off by a unit also puts the inertia off; say the mass.
    const bool mass_off = check_density(f, limits, out) || check_neighbour_mass(facts, f, limits, out);
    if (!mass_off) check_inertia(f, limits, out);
    check_lengths(facts, f, limits, out);
  }
  return out;
}

}  // namespace bipedsim
