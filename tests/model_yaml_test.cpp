// Tests of the model file reader (src/model/model_yaml.cpp) and of the paper's biped file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dynamics/dynamics.hpp"
#include "model/model.hpp"

namespace bipedsim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string source_path(const std::string& relative) {
  return std::string(BIPEDSIM_SOURCE_DIR) + "/" + relative;
}
std::string paper_file() { return source_path("examples/models/paper_biped.yaml"); }
std::string bad_file(const std::string& name) { return source_path("tests/data/models/" + name); }

struct Failure {
  std::string what;
  SourceLocation where;
};

// The InputError that loading `path` throws (a test failure if it throws nothing or another type).
Failure load_failure(const std::string& path) {
  try {
    load_model(path);
  } catch (const InputError& error) {
    return {error.what(), error.where()};
  } catch (const std::exception& error) {
    ADD_FAILURE() << path << ": expected an InputError, got another exception: " << error.what();
    return {};
  }
  ADD_FAILURE() << path << ": expected an InputError, loaded fine";
  return {};
}

Failure text_failure(const std::string& text) {
  try {
    load_model_from_string(text, "inline.yaml");
  } catch (const InputError& error) {
    return {error.what(), error.where()};
  } catch (const std::exception& error) {
    ADD_FAILURE() << "expected an InputError, got another exception: " << error.what();
    return {};
  }
  ADD_FAILURE() << "expected an InputError, loaded fine:\n" << text;
  return {};
}

// Loads tests/data/models/<file> and checks the message names the file and line and says `expected`.
void expect_error(const std::string& file, int line, const std::vector<std::string>& expected) {
  SCOPED_TRACE(file);
  const Failure failure = load_failure(bad_file(file));
  EXPECT_THAT(failure.what, HasSubstr(file + ":" + std::to_string(line) + ":"));
  EXPECT_EQ(failure.where.line, line);
  EXPECT_THAT(failure.where.file, HasSubstr(file));
  for (const std::string& text : expected) EXPECT_THAT(failure.what, HasSubstr(text));
}

// ---- the paper's biped -----------------------------------------------------------------------

TEST(PaperBipedFile, Loads) {
  const Model model = load_model(paper_file());
  EXPECT_EQ(model.name(), "paper_biped");
  EXPECT_DOUBLE_EQ(model.gravity_mps2(), 9.81);
  EXPECT_EQ(model.nq(), 9);
  EXPECT_THAT(model.coordinate_names(), ElementsAre("x_hip", "z_hip", "pitch", "hip_l", "knee_l",
                                                    "ankle_l", "hip_r", "knee_r", "ankle_r"));
  EXPECT_NEAR(model.total_mass_kg(), 37.0, 1e-12);
  EXPECT_THAT(model.actuated_joint_names(),
              ElementsAre("hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"));
  EXPECT_THAT(model.actuated_coordinates(), ElementsAre(3, 4, 5, 6, 7, 8));
  EXPECT_EQ(model.spec().bodies.size(), 8u);
  EXPECT_EQ(model.spec().joints.size(), 8u);
  ASSERT_EQ(model.spec().points.size(), 6u);
  for (const Point& point : model.spec().points) {
    EXPECT_EQ(point.friction, point.name == "center_l" || point.name == "center_r") << point.name;
  }
}

TEST(PaperBipedFile, RecordsWhereEachEntryIs) {
  const Model model = load_model(paper_file());
  EXPECT_THAT(model.spec().where.file, HasSubstr("paper_biped.yaml"));
  for (const Body& body : model.spec().bodies) {
    EXPECT_THAT(body.where.file, HasSubstr("paper_biped.yaml"));
    EXPECT_GT(body.where.line, 0) << body.name;
    EXPECT_GT(body.where.column, 0) << body.name;
  }
  for (const Joint& joint : model.spec().joints) EXPECT_GT(joint.where.line, 0) << joint.name;
  for (const Point& point : model.spec().points) EXPECT_GT(point.where.line, 0) << point.name;
  // Entries appear in file order.
  const auto& bodies = model.spec().bodies;
  for (size_t i = 1; i < bodies.size(); ++i) EXPECT_GT(bodies[i].where.line, bodies[i - 1].where.line);
}

TEST(PaperBipedFile, ValuesAreThePapers) {
  const Model model = load_model(paper_file());
  const ModelSpec& spec = model.spec();
  auto body = [&](const std::string& name) -> const Body& {
    const int index = model.body_index(name);
    EXPECT_GE(index, 0) << name;
    return spec.bodies.at(static_cast<size_t>(index));
  };
  EXPECT_DOUBLE_EQ(body("pelvis").mass_kg, 5.0);
  EXPECT_NEAR(body("pelvis").inertia_kgm2, 5.0 * 0.10 * 0.10 / 12.0, 1e-15);
  EXPECT_DOUBLE_EQ(body("torso").mass_kg, 10.0);
  EXPECT_NEAR(body("torso").inertia_kgm2, 10.0 * 0.50 * 0.50 / 12.0, 1e-15);
  for (const std::string side : {"l", "r"}) {
    EXPECT_DOUBLE_EQ(body("thigh_" + side).mass_kg, 5.0);
    EXPECT_NEAR(body("thigh_" + side).inertia_kgm2, 5.0 * 0.4 * 0.4 / 12.0, 1e-15);
    EXPECT_DOUBLE_EQ(body("calf_" + side).mass_kg, 5.0);
    EXPECT_NEAR(body("calf_" + side).inertia_kgm2, 5.0 * 0.4 * 0.4 / 12.0, 1e-15);
    EXPECT_DOUBLE_EQ(body("foot_" + side).mass_kg, 1.0);
    EXPECT_NEAR(body("foot_" + side).inertia_kgm2, (0.25 * 0.25 + 0.05 * 0.05) / 12.0, 1e-15);
    EXPECT_TRUE(body("foot_" + side).com_m.isApprox(Vec2(0.075, -0.025)));
  }
}

// Standing straight with flat feet (z_hip = 0.85, all else 0) puts every sole point on z = 0
// and the torso top at 1.45 m; the sign conventions of docs/paper_biped.md hold.
TEST(PaperBipedFile, StandsOnItsSolesAndFollowsTheSignConventions) {
  const Model model = load_model(paper_file());
  DynamicsData data(model);
  VecX q = VecX::Zero(model.nq());
  q[1] = 0.85;
  forward_kinematics(model, q, VecX(), data);
  auto world = [&](int point) {
    const Model::LinkPoint p = model.link_point(point);
    return point_position(data, p.link, p.position_m);
  };
  for (const std::string side : {"l", "r"}) {
    const Vec2 heel = world(model.point_index("heel_" + side));
    const Vec2 center = world(model.point_index("center_" + side));
    const Vec2 toe = world(model.point_index("toe_" + side));
    EXPECT_NEAR(heel.y(), 0.0, 1e-12);
    EXPECT_NEAR(center.y(), 0.0, 1e-12);
    EXPECT_NEAR(toe.y(), 0.0, 1e-12);
    EXPECT_NEAR(heel.x(), -0.05, 1e-12);
    EXPECT_NEAR(center.x(), 0.075, 1e-12);
    EXPECT_NEAR(toe.x(), 0.20, 1e-12);
  }
  const Model::LinkPoint head = model.body_point(model.body_index("torso"), Vec2(0, 0.5));
  EXPECT_NEAR(point_position(data, head.link, head.position_m).y(), 1.45, 1e-12);

  auto ankle_l = [&](const VecX& qs) {
    forward_kinematics(model, qs, VecX(), data);
    const Model::LinkPoint p = model.body_point(model.body_index("foot_l"), Vec2::Zero());
    return point_position(data, p.link, p.position_m);
  };
  VecX bent = q;
  bent[model.coordinate_index("hip_l")] = 0.2;  // positive hip: leg backward
  EXPECT_LT(ankle_l(bent).x(), -0.1);
  bent = q;
  bent[model.coordinate_index("knee_l")] = 0.2;  // positive knee: shank backward
  EXPECT_LT(ankle_l(bent).x(), -0.05);
  bent = q;
  bent[model.coordinate_index("ankle_l")] = 0.2;  // positive ankle: toe down, heel up
  forward_kinematics(model, bent, VecX(), data);
  EXPECT_LT(world(model.point_index("toe_l")).y(), -0.01);
  EXPECT_GT(world(model.point_index("heel_l")).y(), 0.0);
}

bool same_shape(const Shape& a, const Shape& b) {
  return a.kind == b.kind && a.from_m == b.from_m && a.to_m == b.to_m && a.center_m == b.center_m &&
         a.size_m == b.size_m && a.radius_m == b.radius_m;
}

TEST(PaperBipedFile, EqualsTheModelBuiltInCode) {
  const Model file = load_model(paper_file());
  const Model code = paper_biped();
  EXPECT_EQ(file.name(), code.name());
  EXPECT_DOUBLE_EQ(file.gravity_mps2(), code.gravity_mps2());
  EXPECT_EQ(file.coordinate_names(), code.coordinate_names());
  EXPECT_EQ(file.actuated_joint_names(), code.actuated_joint_names());
  EXPECT_EQ(file.actuated_coordinates(), code.actuated_coordinates());
  EXPECT_DOUBLE_EQ(file.total_mass_kg(), code.total_mass_kg());

  const ModelSpec& a = file.spec();
  const ModelSpec& b = code.spec();
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (const Body& body : a.bodies) {
    SCOPED_TRACE("body " + body.name);
    const int index = code.body_index(body.name);
    ASSERT_GE(index, 0);
    const Body& other = b.bodies[static_cast<size_t>(index)];
    EXPECT_DOUBLE_EQ(body.mass_kg, other.mass_kg);
    EXPECT_NEAR(body.inertia_kgm2, other.inertia_kgm2, 1e-12);
    EXPECT_TRUE(body.com_m.isApprox(other.com_m, 1e-12)) << body.com_m.transpose();
    EXPECT_TRUE(same_shape(body.shape, other.shape)) << "the drawing shapes differ";
  }
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t i = 0; i < a.joints.size(); ++i) {
    const Joint& x = a.joints[i];
    const Joint& y = b.joints[i];
    SCOPED_TRACE("joint " + x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.type, y.type);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.child, y.child);
    EXPECT_LT((x.origin_m - y.origin_m).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(x.origin_pitch_rad, y.origin_pitch_rad);
    ASSERT_EQ(x.limits.has_value(), y.limits.has_value());
    if (x.limits) {
      EXPECT_EQ(x.limits->lower_rad, y.limits->lower_rad);
      EXPECT_EQ(x.limits->upper_rad, y.limits->upper_rad);
    }
    EXPECT_EQ(x.coordinates, y.coordinates);
    EXPECT_EQ(x.actuated, y.actuated);
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    SCOPED_TRACE("point " + a.points[i].name);
    EXPECT_EQ(a.points[i].name, b.points[i].name);
    EXPECT_EQ(a.points[i].body, b.points[i].body);
    EXPECT_NEAR((a.points[i].position_m - b.points[i].position_m).norm(), 0.0, 1e-12);
    EXPECT_EQ(a.points[i].friction, b.points[i].friction);
  }
  ASSERT_EQ(file.links().size(), code.links().size());
  for (size_t i = 0; i < file.links().size(); ++i) {
    SCOPED_TRACE("link " + std::to_string(i));
    const Link& x = file.links()[i];
    const Link& y = code.links()[i];
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.body, y.body);
    EXPECT_LT((x.inertia - y.inertia).cwiseAbs().maxCoeff(), 1e-12) << x.inertia << "\n\n" << y.inertia;
    EXPECT_NEAR(x.placement.c, y.placement.c, 1e-12);
    EXPECT_NEAR(x.placement.s, y.placement.s, 1e-12);
    EXPECT_LT((x.placement.origin - y.placement.origin).norm(), 1e-12);
  }
}

// ---- defaults and small valid files ------------------------------------------------------------

constexpr const char* kMinimal = R"(name: two_links
bodies:
  - {name: trunk, mass_kg: 10, com_m: [0, 0.25], inertia_kgm2: 0.2}
  - {name: leg, mass_kg: 5, com_m: [0, -0.2], inertia_kgm2: 0.07}
joints:
  - {name: base, type: planar, parent: world, child: trunk}
  - {name: hip, type: revolute, parent: trunk, child: leg}
)";

TEST(ModelYaml, OptionalKeysTakeTheirDefaults) {
  const ModelSpec spec = parse_model_spec(kMinimal, "minimal.yaml");
  EXPECT_EQ(spec.where.file, "minimal.yaml");
  EXPECT_DOUBLE_EQ(spec.gravity_mps2, 9.81);
  EXPECT_TRUE(spec.points.empty());
  ASSERT_EQ(spec.joints.size(), 2u);
  const Joint& hip = spec.joints[1];
  EXPECT_EQ(hip.origin_m, Vec2::Zero());
  EXPECT_EQ(hip.origin_pitch_rad, 0.0);
  EXPECT_FALSE(hip.limits.has_value());
  EXPECT_TRUE(hip.actuated);
  EXPECT_FALSE(spec.joints[0].actuated);
  EXPECT_EQ(spec.bodies[0].shape.kind, Shape::Kind::none);
  EXPECT_EQ(hip.where.line, 7);
  EXPECT_EQ(hip.where.column, 5);

  const Model model = load_model_from_string(kMinimal, "minimal.yaml");
  EXPECT_THAT(model.coordinate_names(), ElementsAre("base_x", "base_z", "base_pitch", "hip"));
}

TEST(ModelYaml, ReadsEveryOptionalKey) {
  const ModelSpec spec = parse_model_spec(R"(name: all_keys
gravity_mps2: 1.62
bodies:
  - name: trunk
    mass_kg: 10
    com_m: [0, 0.25]
    inertia_kgm2: 0.2
    shape: {type: circle, center_m: [0, 0.25], radius_m: 0.1}
  - name: leg
    mass_kg: 5
    com_m: [0, -0.2]
    inertia_kgm2: 0.07
    shape: {type: segment, from_m: [0, 0], to_m: [0, -0.4], radius_m: 0.02}
  - name: box
    mass_kg: 1
    com_m: [0, 0]
    inertia_kgm2: 0.01
    shape: {type: box, size_m: [0.1, 0.2]}
joints:
  - {name: base, type: planar, parent: world, child: trunk, coordinates: [x, z, theta]}
  - name: hip
    type: revolute
    parent: trunk
    child: leg
    origin_m: [0.1, -0.05]
    origin_pitch_rad: 0.3
    limits_rad: [-1.5, 1.5]
    coordinates: [hip_angle]
    actuated: false
  - {name: fix, type: weld, parent: leg, child: box, origin_m: [0, -0.4], origin_pitch_rad: -0.1}
points:
  - {name: tip, body: leg, position_m: [0, -0.4], friction: true}
)",
                                          "all.yaml");
  EXPECT_DOUBLE_EQ(spec.gravity_mps2, 1.62);
  EXPECT_EQ(spec.bodies[0].shape.kind, Shape::Kind::circle);
  EXPECT_DOUBLE_EQ(spec.bodies[0].shape.radius_m, 0.1);
  EXPECT_EQ(spec.bodies[1].shape.kind, Shape::Kind::segment);
  EXPECT_EQ(spec.bodies[1].shape.to_m, Vec2(0, -0.4));
  EXPECT_EQ(spec.bodies[2].shape.kind, Shape::Kind::box);
  EXPECT_EQ(spec.bodies[2].shape.center_m, Vec2::Zero());
  EXPECT_EQ(spec.bodies[2].shape.size_m, Vec2(0.1, 0.2));
  EXPECT_THAT(spec.joints[0].coordinates, ElementsAre("x", "z", "theta"));
  const Joint& hip = spec.joints[1];
  EXPECT_EQ(hip.origin_m, Vec2(0.1, -0.05));
  EXPECT_DOUBLE_EQ(hip.origin_pitch_rad, 0.3);
  ASSERT_TRUE(hip.limits.has_value());
  EXPECT_DOUBLE_EQ(hip.limits->lower_rad, -1.5);
  EXPECT_DOUBLE_EQ(hip.limits->upper_rad, 1.5);
  EXPECT_THAT(hip.coordinates, ElementsAre("hip_angle"));
  EXPECT_FALSE(hip.actuated);
  EXPECT_EQ(spec.joints[2].type, JointType::weld);
  EXPECT_DOUBLE_EQ(spec.joints[2].origin_pitch_rad, -0.1);
  ASSERT_EQ(spec.points.size(), 1u);
  EXPECT_TRUE(spec.points[0].friction);
}

// ---- one bad file per error kind ---------------------------------------------------------------

TEST(ModelYamlErrors, UnknownKey) {
  expect_error("unknown_key.yaml", 9,
               {"body 'leg'", "unknown key 'masss'",
                "expected one of: name, mass_kg, com_m, inertia_kgm2, shape", "did you mean 'mass_kg'"});
}

TEST(ModelYamlErrors, MissingField) {
  expect_error("missing_field.yaml", 8, {"body 'leg'", "missing required key 'mass_kg'"});
}

TEST(ModelYamlErrors, NonPositiveMass) {
  expect_error("nonpositive_mass.yaml", 8, {"body 'leg'", "mass_kg", "positive"});
}

TEST(ModelYamlErrors, NonPositiveInertia) {
  expect_error("nonpositive_inertia.yaml", 8, {"body 'leg'", "inertia_kgm2", "positive"});
}

TEST(ModelYamlErrors, NaN) {
  expect_error("nan.yaml", 9, {"body 'leg'", "'mass_kg' must be finite", ".nan"});
}

TEST(ModelYamlErrors, Inf) {
  expect_error("inf.yaml", 10, {"body 'leg'", "'com_m' must be finite", "-.inf"});
}

TEST(ModelYamlErrors, DuplicateBodyName) {
  expect_error("duplicate_body.yaml", 8, {"duplicate body name 'trunk'"});
}

TEST(ModelYamlErrors, DuplicateJointName) {
  expect_error("duplicate_joint.yaml", 17, {"duplicate joint name 'base'"});
}

TEST(ModelYamlErrors, JointToUnknownBody) {
  expect_error("unknown_body_joint.yaml", 17, {"joint 'hip'", "unknown child body 'legg'"});
}

TEST(ModelYamlErrors, BodyWithTwoParentJoints) {
  expect_error("two_parents.yaml", 21, {"joint 'hip2'", "body 'leg' already has a parent joint 'hip'"});
}

TEST(ModelYamlErrors, CycleIsNotATree) {
  expect_error("cycle.yaml", 17, {"joint 'hip'", "loop", "tree"});
}

TEST(ModelYamlErrors, BodyNotConnectedToTheWorld) {
  expect_error("unconnected.yaml", 12, {"body 'arm'", "attached by no joint"});
}

// 'leg' hangs from 'arm', which nothing attaches, and 'leg' is listed first: the walk up from
// 'leg' reaches a body without a parent joint. Still an InputError naming the orphan.
TEST(ModelYamlErrors, SubtreeNotConnectedToTheWorld) {
  const Failure failure = load_failure(bad_file("unconnected_subtree.yaml"));
  EXPECT_THAT(failure.what, HasSubstr("unconnected_subtree.yaml:"));
  EXPECT_THAT(failure.what, HasSubstr("'arm'"));
  EXPECT_GT(failure.where.line, 0);
}

TEST(ModelYamlErrors, PointOnUnknownBody) {
  expect_error("point_unknown_body.yaml", 22, {"point 'foot'", "unknown body 'shin'"});
}

TEST(ModelYamlErrors, WrongVectorLength) {
  expect_error("wrong_vector_length.yaml", 10,
               {"body 'leg'", "'com_m' must be a list of 2 numbers", "got a list of 3"});
}

TEST(ModelYamlErrors, NonNumericValue) {
  expect_error("non_numeric.yaml", 9, {"body 'leg'", "'mass_kg' must be a number, got 'abc'"});
}

TEST(ModelYamlErrors, UnknownJointType) {
  expect_error("unknown_joint_type.yaml", 18,
               {"joint 'hip'", "unknown joint type 'hinge'", "expected one of: revolute, weld, planar"});
}

TEST(ModelYamlErrors, SyntaxError) {
  // The list opened on line 10 is found unclosed where the parser gives up, on line 11.
  expect_error("syntax_error.yaml", 11, {"YAML syntax error", "end of sequence flow not found"});
}

TEST(ModelYamlErrors, EmptyFile) {
  const Failure failure = load_failure(bad_file("empty.yaml"));
  EXPECT_THAT(failure.what, HasSubstr("empty.yaml"));
  EXPECT_THAT(failure.what, HasSubstr("empty"));
  EXPECT_THAT(failure.what, HasSubstr("expected a map with keys name, gravity_mps2, bodies, joints, points"));
}

TEST(ModelYamlErrors, OnlyCommentsIsEmpty) {
  EXPECT_THAT(text_failure("# nothing here\n\n").what, HasSubstr("inline.yaml: the model file is empty"));
}

TEST(ModelYamlErrors, MissingFile) {
  const Failure failure = load_failure(bad_file("no_such_model.yaml"));
  EXPECT_THAT(failure.what, HasSubstr("no_such_model.yaml"));
  EXPECT_THAT(failure.what, HasSubstr("no such file"));
}

TEST(ModelYamlErrors, DirectoryIsNotAFile) {
  EXPECT_THAT(load_failure(source_path("tests/data/models")).what, HasSubstr("directory"));
}

TEST(ModelYamlErrors, TopLevelNotAMap) {
  expect_error("top_level_list.yaml", 2, {"top level must be a map", "got a list"});
}

TEST(ModelYamlErrors, DuplicateKey) {
  expect_error("duplicate_key.yaml", 11, {"body 'leg'", "duplicate key 'mass_kg'", "line 9"});
}

TEST(ModelYamlErrors, WrongCoordinateCount) {
  expect_error("wrong_coordinate_count.yaml", 17,
               {"joint 'base'", "'coordinates' must be a list of 3 names for a planar joint"});
}

// ---- smaller errors, inline ------------------------------------------------------------------

TEST(ModelYamlErrors, InlineCases) {
  struct Case {
    std::string text;
    int line;
    std::string expected;
  };
  const std::string bodies = R"(bodies:
  - {name: a, mass_kg: 1, com_m: [0, 0], inertia_kgm2: 0.1}
)";
  const std::vector<Case> cases = {
      {"name: x\nbodies: 3\njoints: []\n", 2, "'bodies' must be a list of body maps, got '3'"},
      {"name: x\nbodies: []\njoints: []\n", 2, "'bodies' must list at least one body"},
      {"name: x\nbodys: []\n", 2, "unknown key 'bodys' (expected one of: name, gravity_mps2, bodies, joints, points); did you mean 'bodies'?"},
      {"bodies: []\n", 1, "missing required key 'name'"},
      {"name: x\n" + bodies, 1, "missing required key 'joints'"},
      {"name: x\n" + bodies + "joints:\n  - 7\n", 5, "each entry of 'joints' must be a map"},
      {"name: [x]\n", 1, "'name' must be a non-empty name, got a list"},
      {"name: x\ngravity_mps2: -9.81\n", 2, "'gravity_mps2' must be >= 0"},
      {"name: x\nbodies:\n  - {name: a, mass_kg: 1, com_m: 0, inertia_kgm2: 0.1}\n", 3,
       "body 'a': 'com_m' must be a list of 2 numbers [x, z], got '0'"},
      {"name: x\nbodies:\n  - {name: a, mass_kg: 1, com_m: [0, x], inertia_kgm2: 0.1}\n", 3,
       "'com_m' must be a list of 2 numbers [x, z], got 'x' as element 2"},
      {"name: x\nbodies:\n  - {name: a, mass_kg: [1], com_m: [0, 0], inertia_kgm2: 0.1}\n", 3,
       "'mass_kg' must be a number, got a list"},
      {"name: x\nbodies:\n  - name: a\n    mass_kg:\n", 4, "'mass_kg' must be a number, got nothing"},
      {"name: x\nbodies:\n  - {mass_kg: 1}\n", 3, "body #1: missing required key 'name'"},
      {"name: x\nbodies:\n  - {name: a, mass_kg: 1, com_m: [0, 0], inertia_kgm2: 0.1, shape: {type: star}}\n", 3,
       "body 'a': shape: unknown shape type 'star' (expected one of: segment, box, circle)"},
      {"name: x\nbodies:\n  - {name: a, mass_kg: 1, com_m: [0, 0], inertia_kgm2: 0.1, shape: {type: box, size_m: [0, 1]}}\n",
       3, "'size_m' must be 2 positive numbers"},
      {"name: x\nbodies:\n  - {name: a, mass_kg: 1, com_m: [0, 0], inertia_kgm2: 0.1, shape: {type: circle, size_m: [1, 1]}}\n",
       3, "shape: unknown key 'size_m' (expected one of: type, center_m, radius_m)"},
      {"name: x\n" + bodies + "joints:\n  - {name: j, type: weld, parent: world, child: a, limits_rad: [0, 1]}\n", 5,
       "joint 'j': 'limits_rad' applies to revolute joints only"},
      {"name: x\n" + bodies + "joints:\n  - {name: j, type: planar, parent: world, child: a, actuated: true}\n", 5,
       "joint 'j': 'actuated' applies to revolute joints only"},
      {"name: x\n" + bodies + "joints:\n  - {name: j, type: weld, parent: world, child: a, coordinates: [q]}\n", 5,
       "'coordinates' is not allowed on a weld joint"},
      {"name: x\n" + bodies + "joints:\n  - {name: j, type: revolute, parent: world, child: a, limits_rad: [1, -1]}\n", 5,
       "'limits_rad' must be [lower, upper] with lower < upper"},
      {"name: x\n" + bodies + "joints:\n  - {name: j, type: revolute, parent: world, child: a, actuated: maybe}\n", 5,
       "'actuated' must be true or false, got 'maybe'"},
      {"name: x\n" + bodies + "joints: []\npoints:\n  - {name: p, body: a, position_m: [0, 0], friction: 2}\n", 6,
       "point 'p': 'friction' must be true or false, got '2'"},
      {"name: x\n---\nname: y\n", 2, "expected one YAML document, found 2"},  // at the ---
      {"name: x\n  bodies: []\n", 2, "YAML syntax error"},
      // yaml-cpp 0.7 reads a stray ',' as an empty document forever (the fuzzer's input for it
      // is in tests/fuzz/regressions/model/): an error at the comma.
      {"# a model\n, name: x\nbodies: []\n", 2, "cannot read past this character"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Failure failure = text_failure(c.text);
    EXPECT_THAT(failure.what, HasSubstr("inline.yaml:" + std::to_string(c.line) + ":"));
    EXPECT_THAT(failure.what, HasSubstr(c.expected));
  }
}

TEST(ModelYamlErrors, SemanticErrorsNameTheLineOfTheEntry) {
  // Model::compile's messages use the `where` the reader recorded for each entry.
  const Failure failure = text_failure(R"(name: x
bodies:
  - {name: a, mass_kg: 1, com_m: [0, 0], inertia_kgm2: 0.1}
joints:
  - {name: j, type: planar, parent: world, child: a}
points:
  - {name: p, body: a, position_m: [0, 0]}
  - {name: p, body: a, position_m: [0, 1]}
)");
  EXPECT_THAT(failure.what, HasSubstr("inline.yaml:8:5:"));
  EXPECT_THAT(failure.what, HasSubstr("duplicate point name 'p'"));
}

}  // namespace
}  // namespace bipedsim
