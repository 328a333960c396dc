#pragma once
// Planar spatial algebra for the sagittal plane (Featherstone, RBDA ch. 2, planar vectors).
//
// Conventions, fixed once for the whole project (see docs/conventions.md):
//  - plane x-z, x forward, z up; angles are rotations about +y (y to the robot's left),
//    right-hand rule, so a positive angle turns +x toward -z (toe down) and -z toward -x.
//  - a point's 2-vector is (x, z).
//  - a motion vector is (omega_y, v_x, v_z): angular rate and the linear velocity of the frame's
//    origin, in that frame's coordinates. A force vector is (n_y, f_x, f_z): the moment about the
//    frame's origin and the force.
#include <Eigen/Core>
#include <cmath>

namespace bipedsim {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

/// omega (about +y) cross r, for r = (x, z): the velocity of a point at r on a body turning at omega.
inline Vec2 cross_y(double omega, const Vec2& r) { return omega * Vec2(r.y(), -r.x()); }

/// The y-component of r cross f: the moment about the origin of a force f applied at r.
inline double moment_y(const Vec2& r, const Vec2& f) { return r.y() * f.x() - r.x() * f.y(); }

/// Rotation by an angle about +y acting on (x, z): maps a frame's coordinates to its parent's.
inline Eigen::Matrix2d rotation_y(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix2d r;
  r << c, s, -s, c;
  return r;
}

/// The placement of a frame B in a frame A: a point with B-coordinates r has A-coordinates
/// origin + R(angle) r. Composes like a rigid motion. Stores cos and sin, not the angle.
struct Transform2 {
  double c = 1.0;  ///< cos of B's angle in A
  double s = 0.0;  ///< sin of B's angle in A
  Vec2 origin = Vec2::Zero();  ///< B's origin in A coordinates, metres

  static Transform2 from(double angle_rad, const Vec2& origin_m) {
    return {std::cos(angle_rad), std::sin(angle_rad), origin_m};
  }
  /// B-coordinates of a direction -> A-coordinates.
  Vec2 rotate(const Vec2& r) const { return {c * r.x() + s * r.y(), -s * r.x() + c * r.y()}; }
  /// A-coordinates of a direction -> B-coordinates.
  Vec2 unrotate(const Vec2& r) const { return {c * r.x() - s * r.y(), s * r.x() + c * r.y()}; }
  /// B-coordinates of a point -> A-coordinates.
  Vec2 apply(const Vec2& r) const { return origin + rotate(r); }
  /// A-coordinates of a point -> B-coordinates.
  Vec2 inverse_apply(const Vec2& r) const { return unrotate(r - origin); }
  double angle() const { return std::atan2(s, c); }

  /// This placement followed by `inner` (a frame C placed in B): C's placement in A.
  Transform2 operator*(const Transform2& inner) const {
    return {c * inner.c - s * inner.s, s * inner.c + c * inner.s, apply(inner.origin)};
  }

  /// Motion vector in A coordinates -> the same motion in B coordinates (Featherstone's B X A).
  Vec3 motion_to_child(const Vec3& m) const {
    const Vec2 v_at_b = m.tail<2>() + cross_y(m[0], origin);
    const Vec2 v = unrotate(v_at_b);
    return {m[0], v.x(), v.y()};
  }
  /// Motion vector in B coordinates -> A coordinates.
  Vec3 motion_to_parent(const Vec3& m) const {
    const Vec2 v = rotate(m.tail<2>());
    const Vec2 v_at_a = v - cross_y(m[0], origin);
    return {m[0], v_at_a.x(), v_at_a.y()};
  }
  /// Force vector in B coordinates -> A coordinates (Featherstone's A X* B).
  Vec3 force_to_parent(const Vec3& f) const {
    const Vec2 force = rotate(f.tail<2>());
    return {f[0] + moment_y(origin, force), force.x(), force.y()};
  }
  /// Force vector in A coordinates -> B coordinates.
  Vec3 force_to_child(const Vec3& f) const {
    const Vec2 force = unrotate(f.tail<2>());
    return {f[0] - moment_y(origin, f.tail<2>()), force.x(), force.y()};
  }
  /// The 3x3 matrix of motion_to_child (B X A), for transforming articulated inertias:
  /// [[1, 0, 0], [R^T (o_z, -o_x), R^T]].
  Mat3 motion_matrix_to_child() const {
    const Vec2 shift = unrotate(Vec2(origin.y(), -origin.x()));
    Mat3 x;
    x << 1.0, 0.0, 0.0,
         shift.x(), c, -s,
         shift.y(), s, c;
    return x;
  }

  /// X^T I X for X = motion_matrix_to_child(): a symmetric inertia in B coordinates seen from A
  /// (how ABA and CRBA hand a child's inertia to its parent). Uses X's structure
  /// [[1, 0], [r, R^T]]: alpha + 2 r.beta + r^T G r; R (beta + G r); R G R^T.
  Mat3 inertia_to_parent(const Mat3& i) const {
    const Vec2 r = unrotate(Vec2(origin.y(), -origin.x()));
    const Vec2 beta = i.block<2, 1>(1, 0);
    const Eigen::Matrix2d g = i.block<2, 2>(1, 1);
    const Vec2 g_r = g * r;
    const Vec2 top = rotate(beta + g_r);
    Eigen::Matrix2d rot;
    rot << c, s, -s, c;  // R: B -> A
    const Eigen::Matrix2d g_a = rot * g * rot.transpose();
    Mat3 out;
    out(0, 0) = i(0, 0) + 2.0 * r.dot(beta) + r.dot(g_r);
    out.block<2, 1>(1, 0) = top;
    out.block<1, 2>(0, 1) = top.transpose();
    out.block<2, 2>(1, 1) = g_a;
    return out;
  }
};

/// Spatial cross product of motions, m1 x m2 (Featherstone's crm(m1) m2), planar.
inline Vec3 cross_motion(const Vec3& m1, const Vec3& m2) {
  return {0.0, m1[0] * m2[2] - m2[0] * m1[2], -m1[0] * m2[1] + m2[0] * m1[1]};
}

/// Spatial cross product of a motion with a force, m x* f (Featherstone's crf(m) f), planar.
inline Vec3 cross_force(const Vec3& m, const Vec3& f) {
  return {m[2] * f[1] - m[1] * f[2], m[0] * f[2], -m[0] * f[1]};
}

/// Spatial inertia about a frame's origin of a body with the given mass, centre of mass (in that
/// frame) and rotational inertia about its centre of mass.
inline Mat3 spatial_inertia(double mass_kg, const Vec2& com_m, double inertia_com_kgm2) {
  Mat3 i;
  const double cx = com_m.x(), cz = com_m.y();
  i << inertia_com_kgm2 + mass_kg * (cx * cx + cz * cz), mass_kg * cz, -mass_kg * cx,
      mass_kg * cz, mass_kg, 0.0,
      -mass_kg * cx, 0.0, mass_kg;
  return i;
}

}  // namespace bipedsim
