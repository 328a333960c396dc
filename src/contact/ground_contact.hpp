#pragma once
// The paper's ground (figure 3) and friction (figure 4), point by point, and the bookkeeping of
// which points touch: contact signals, touchdown/liftoff and the friction anchor latched at
// touchdown. Better physics sits beside the paper's behind options (no_pull, Coulomb).
//
// Every point of a model is a contact point. A "foot" is a body that has contact points; its
// friction point is the one marked `friction: true` (none: that foot has no friction).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "control/pid.hpp"
#include "dynamics/dynamics.hpp"

namespace bipedsim {

/// paper: the PID force as written, which may pull the foot down while it is below ground;
/// no_pull: the same force clamped at >= 0 (a ground can only push).
enum class GroundMode { paper, no_pull };
GroundMode parse_ground_mode(const std::string& text);  ///< "paper" | "no_pull"; InputError else
const char* to_string(GroundMode mode);

/// The ground: a plane through the world origin inclined by `slope_rad` about +y, descending
/// toward +x for a positive slope (a walker walks down it along +x). Heights are measured along
/// the plane's normal and slides along its tangent, so the contact models work on a slope just as
/// on the flat; the flat ground (slope 0) has normal (0, 1) and tangent (1, 0), which makes every
/// height and force bit for bit those of the z = 0 ground.
struct GroundPlane {
  double slope_rad = 0.0;
  Vec2 normal = Vec2(0.0, 1.0);   ///< unit normal, world (x, z): (sin γ, cos γ)
  Vec2 tangent = Vec2(1.0, 0.0);  ///< unit tangent, downhill: (cos γ, -sin γ)

  /// The plane of slope γ; InputError unless |γ| <= kMaxSlope_rad.
  static GroundPlane inclined(double slope_rad);
  /// Height of a world point above the plane, m (negative below it).
  double height_m(const Vec2& p) const { return normal.x() * p.x() + normal.y() * p.y(); }
  /// Position of a world point along the plane (downhill), m.
  double along_m(const Vec2& p) const { return tangent.x() * p.x() + tangent.y() * p.y(); }
  /// World force of a normal and a tangential (downhill) component, N.
  Vec2 force_N(double normal_N, double tangential_N) const {
    return {tangent.x() * tangential_N + normal.x() * normal_N,
            tangent.y() * tangential_N + normal.y() * normal_N};
  }
};
/// Steepest slope accepted, rad (45°): beyond it the friction the models need to hold a foot
/// exceeds its normal force, and no walking model here is meant for it.
inline constexpr double kMaxSlope_rad = 0.7853981633974483;

/// Everything the contact model needs to know, with the paper's numbers by default.
struct ContactSettings {
  PidGains ground = paper_ground_gains;
  PidGains friction = paper_friction_gains;
  GroundMode mode = GroundMode::paper;
  /// Beyond the paper: |Fx| <= mu Fz at each foot. While the PID asks for more, the force is held
  /// at the limit, its integral stops, and after each step the anchor is re-latched so that the
  /// PID asks for exactly the limit: the foot slips. Off (nullopt) in the paper.
  std::optional<double> coulomb_mu;
  /// Beyond the paper: the ground's slope (the paper's ground is flat, slope 0).
  GroundPlane plane;
};

/// Normal force at one point in contact (figure 3): PID on e = 0 - z, de = -dz/dt.
inline double ground_normal_force(const ContactSettings& s, double height_m,
                                  double height_rate_mps, double integral_ms) {
  const double f = pid_output(s.ground, -height_m, -height_rate_mps, integral_ms);
  return s.mode == GroundMode::no_pull && f < 0.0 ? 0.0 : f;
}

/// The contact points and feet of a model, fixed when the model is.
struct ContactLayout {
  struct ContactPointInfo {
    int point = -1;  ///< index in Model::spec().points
    int foot = -1;   ///< index in feet
    Model::LinkPoint at;
  };
  struct Foot {
    int body = -1;             ///< index in Model::spec().bodies
    std::string name;          ///< the body's name
    std::vector<int> points;   ///< indices into ContactLayout::points
    int friction_point = -1;   ///< index into ContactLayout::points, -1 for none
  };
  std::vector<ContactPointInfo> points;
  std::vector<Foot> feet;
  int foot_index(const std::string& body_name) const;  ///< -1 if that body has no contact points
};
ContactLayout make_contact_layout(const Model& model);

/// Where the contact model keeps its state inside a SimState (all plain values, so a run can be
/// copied and replayed). In SimState::z: a ground integral ∫e dt per contact point (m·s), then a
/// friction integral per foot (m·s), then the friction anchor x per foot (m; constant between
/// events: its rate is zero). In SimState::mode: an in-contact flag per contact point, then a
/// contact-signal flag per foot.
struct ContactStateLayout {
  int z_offset = 0;
  int mode_offset = 0;
  int points = 0;
  int feet = 0;
  ContactStateLayout() = default;
  ContactStateLayout(const ContactLayout& layout, int z_offset, int mode_offset);
  int z_size() const { return points + 2 * feet; }
  int mode_size() const { return points + feet; }
  int ground_integral(int point) const { return z_offset + point; }
  int friction_integral(int foot) const { return z_offset + points + foot; }
  int anchor(int foot) const { return z_offset + points + feet + foot; }
  int in_contact(int point) const { return mode_offset + point; }
  int signal(int foot) const { return mode_offset + points + foot; }
};

using ModeFlags = std::vector<std::uint8_t>;

/// Sets the initial contact state: no point in contact, every signal on, integrals zero.
void init_contact_state(const ContactStateLayout& offsets, std::span<double> z, ModeFlags& mode);
bool foot_in_contact(const ContactLayout& layout, const ContactStateLayout& offsets,
                     const ModeFlags& mode, int foot);

/// What the contact model produced at one instant (sized once, reused).
struct ContactOutput {
  std::vector<PointForce> forces;       ///< one per contact point (zero when not in contact)
  std::vector<double> normal_N;         ///< per contact point
  std::vector<double> height_m;         ///< per contact point
  std::vector<double> friction_N;       ///< per foot (force on the robot along x)
  std::vector<double> slide_m;          ///< per foot: friction point x - anchor (0 when free)
  std::vector<double> normal_total_N;   ///< per foot
  explicit ContactOutput(const ContactLayout& layout = {});
};

/// Forces of the ground and friction for the current kinematics (forward_kinematics already run
/// on data), and the rates of the contact integrals, written into zdot at the layout's offsets.
void contact_forces(const ContactLayout& layout, const ContactSettings& settings,
                    const ContactStateLayout& offsets, const ModeFlags& mode,
                    const DynamicsData& data, std::span<const double> z, std::span<double> zdot,
                    ContactOutput& out);

/// The derivatives of contact_forces() at the current kinematics (forward_kinematics already run
/// with q and qd), added into the blocks of a System's StiffJacobian: ∂τ/∂q, ∂τ/∂qd, ∂τ/∂z of the
/// generalized contact forces and ∂ż/∂q of the contact integrals (z indices are the SimState's).
/// A point force n F with F = Kp(-h) + Kd(-ḣ) + Ki ∫, h = n·p, gives τ = a F with a = Jᵀn, so
/// ∂τ/∂q = -Kp a aᵀ, ∂τ/∂qd = -Kd a aᵀ, ∂τ/∂∫ = Ki a (the friction PID the same along the
/// tangent, with ∂τ/∂anchor = Kp b). Left out, as in StiffJacobian: the change of a with q. A
/// force held at a clamp (no_pull at zero, the Coulomb limit) has no derivative there.
/// `jacobian_scratch` and `direction_scratch` are sized by the caller (2 x nq, nq).
void add_contact_jacobian(const Model& model, const ContactLayout& layout,
                          const ContactSettings& settings, const ContactStateLayout& offsets,
                          const ModeFlags& mode, const DynamicsData& data,
                          std::span<const double> z, MatX& tau_q, MatX& tau_v, MatX& tau_z,
                          MatX& zdot_q, Eigen::Matrix<double, 2, Eigen::Dynamic>& jacobian_scratch,
                          VecX& direction_scratch);

/// A point in contact lifts off once it is this high above the ground, not at zero: a hysteresis
/// band of 0.1 µm, below anything the ground model resolves (the paper's ground sinks 0.1 mm
/// under the robot). Without it a toe grazing the ground chattered on the integrators' round-off:
/// located just past its touchdown, the next step's error took it back above zero (the paper's
/// walk had 660 contact events with rosenbrock2, ~250 with the band; CVODE at rtol 1e-12 counted
/// 938 touchdowns of one toe). The force law is unchanged: in contact between 0 and the band the
/// paper's ground pulls with at most Kp · 0.1 µm (0.18 N).
inline constexpr double kLiftoffHeight_m = 1e-7;

/// Guard of a contact point: its height above the ground plane, less kLiftoffHeight_m while it is
/// in contact. A point out of contact (signal on) touches down when its guard crosses zero
/// downward; a point in contact lifts off when it crosses upward.
double contact_guard_m(const ContactLayout& layout, const ContactStateLayout& offsets,
                       const GroundPlane& plane, const ModeFlags& mode, const DynamicsData& data,
                       int contact_point);
/// Direction of the crossing that matters now: -1 down, +1 up, 0 none (signal off).
int guard_direction(const ContactLayout& layout, const ContactStateLayout& offsets,
                    const ModeFlags& mode, int contact_point);

/// Height of a contact point above the ground plane now (forward_kinematics already run), m.
double contact_point_height_m(const ContactLayout& layout, const GroundPlane& plane,
                              const DynamicsData& data, int contact_point);

/// Applies the crossing of one point's guard: toggles its contact, resets its integral, latches or
/// releases its foot's friction anchor (the friction point's position along the ground now).
/// Returns true on a change.
bool apply_contact_crossing(const ContactLayout& layout, const ContactStateLayout& offsets,
                            const GroundPlane& plane, int contact_point, const DynamicsData& data,
                            ModeFlags& mode, std::span<double> z);

/// Switches a foot's contact signal (the paper's "digital signal"). Off: its points leave contact
/// and every integral and the anchor are released. On: points at or below the ground touch down
/// at once.
void set_contact_signal(const ContactLayout& layout, const ContactStateLayout& offsets,
                        const GroundPlane& plane, int foot, bool on, const DynamicsData& data,
                        ModeFlags& mode, std::span<double> z);

/// Coulomb option: re-latches the anchor of every foot whose friction PID exceeds mu Fz, so the
/// PID asks for exactly the limit (the foot has slipped). No-op without the option. Returns true
/// if an anchor moved.
bool relatch_slipping_anchors(const ContactLayout& layout, const ContactSettings& settings,
                              const ContactStateLayout& offsets, const ModeFlags& mode,
                              const DynamicsData& data, std::span<double> z);

/// Puts every point at or below the ground (signal on) into contact: the start of a run.
void settle_initial_contacts(const ContactLayout& layout, const ContactStateLayout& offsets,
                             const GroundPlane& plane, const DynamicsData& data, ModeFlags& mode,
                             std::span<double> z);

}  // namespace bipedsim
