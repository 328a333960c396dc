// The Robot tab's endpoints (docs/studio.md): POST /api/model/check answers for an edited model
// what GET /api/model answers for a file with the same edit made by hand, refuses a bad edit with
// the loader's own message for that file and names the edit; POST /api/model/save writes a model
// `bipedsim dynamics` loads; GET /api/model's "standing" is the report's geometry of the robot
// standing on the ground.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "dynamics/dynamics.hpp"
#include "model/model.hpp"
#include "report/scene_geometry.hpp"
#include "studio/scene_json.hpp"
#include "studio_fixture.hpp"

namespace bipedsim::studio_test {
namespace {

constexpr const char* kBiped = "models/paper_biped.yaml";

class StudioRobotTest : public StudioTest {
 protected:
  std::string program() const override { return "studio_robot_test"; }

  httplib::Result post(const char* endpoint, const Json& body) const {
    return client().Post(endpoint, body.dump(), "application/json");
  }
  static Json edit(const char* kind, const char* name, const char* field, const Json& value) {
    return Json{{kind, name}, {"field", field}, {"value", value}};
  }
  std::string biped_text() const { return cli_test::slurp(workspace_ / kBiped); }
  /// The biped's text with the first `from` replaced by `to` (a hand edit of the file).
  std::string hand_edited(std::string text, const std::string& from, const std::string& to) const {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  }
  /// The message the loader gives for the model `text` under the name the studio gives it.
  static std::string loader_message(const std::string& text) {
    try {
      (void)load_model_from_string(text, kBiped);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(loaded)";
  }
};

// Three edits, and the same three numbers changed by hand in a copy of the file: the answers
// agree in everything but the file's name, and the masses and inertias are the loaded model's.
TEST_F(StudioRobotTest, AnEditIsTheModelLoadedFromAFileWithThatEdit) {
  const Json edits = Json::array({edit("body", "torso", "mass_kg", 12.5),
                                  edit("body", "foot_l", "inertia_kgm2", 0.01),
                                  edit("body", "thigh_l", "com_z_m", -0.18),
                                  edit("joint", "knee_l", "upper_rad", 2.2)});
  const auto r = post("/api/model/check", Json{{"path", kBiped}, {"edits", edits}});
  ASSERT_EQ(r->status, 200) << r->body;
  std::string text = hand_edited(biped_text(), "mass_kg: 10", "mass_kg: 12.5");
  text = hand_edited(text, "inertia_kgm2: 0.005416666666666667", "inertia_kgm2: 0.01");  // foot_l's
  text = hand_edited(text, "com_m: [0, -0.2]", "com_m: [0, -0.18]");                     // thigh_l's
  text = hand_edited(text, "limits_rad: [-0.05, 2.4]", "limits_rad: [-0.05, 2.2]");      // knee_l's
  { std::ofstream(workspace_ / "models" / "by_hand.yaml") << text; }
  const auto by_hand = client().Get("/api/model?path=models/by_hand.yaml");
  ASSERT_EQ(by_hand->status, 200) << by_hand->body;
  Json answer = body(r), expected = body(by_hand);
  EXPECT_EQ(answer["edits"], 4);
  for (Json* j : {&answer, &expected}) j->erase("path"), j->erase("edits");
  EXPECT_EQ(answer, expected);

  const Model model = load_model_from_string(text, "by_hand.yaml");
  EXPECT_EQ(answer["total_mass_kg"].get<double>(), model.total_mass_kg());  // 39.5, bit for bit
  for (std::size_t b = 0; b < model.spec().bodies.size(); ++b) {
    EXPECT_EQ(answer["bodies"][b]["mass_kg"].get<double>(), model.spec().bodies[b].mass_kg);
    EXPECT_EQ(answer["bodies"][b]["inertia_kgm2"].get<double>(), model.spec().bodies[b].inertia_kgm2);
  }
  EXPECT_EQ(answer["bodies"][1]["mass_kg"], 12.5);
  EXPECT_EQ(answer["bodies"][4]["inertia_kgm2"], 0.01);
}

// A bad mass: 400 with exactly what the loader says of the file with that number typed in, at
// the torso's mass; the message's line and column are the file's.
TEST_F(StudioRobotTest, ABadMassIsTheLoadersMessageAtItsField) {
  for (const auto& [value, typed] : {std::pair<Json, std::string>{-1, "-1"}, {"abc", "abc"}, {0, "0"}}) {
    const auto r = post("/api/model/check", Json{{"path", kBiped},
                                                 {"edits", Json::array({edit("body", "torso", "mass_kg", value)})}});
    ASSERT_EQ(r->status, 400) << r->body;
    const std::string expected = loader_message(hand_edited(biped_text(), "mass_kg: 10", "mass_kg: " + typed));
    EXPECT_EQ(body(r)["error"], expected);
    EXPECT_NE(expected.find("models/paper_biped.yaml:"), std::string::npos) << expected;
    EXPECT_EQ(body(r)["field"], (Json{{"body", "torso"}, {"field", "mass_kg"}}));
  }
  // The second number of a list, after an edit that lengthened the first on the same line.
  const auto r = post("/api/model/check",
                      Json{{"path", kBiped}, {"edits", Json::array({edit("body", "foot_l", "com_x_m", 0.0751),
                                                                   edit("body", "foot_l", "com_z_m", "x")})}});
  ASSERT_EQ(r->status, 400);
  EXPECT_EQ(body(r)["error"], loader_message(hand_edited(biped_text(), "com_m: [0.075, -0.025]", "com_m: [0.0751, x]")));
  EXPECT_EQ(body(r)["field"], (Json{{"body", "foot_l"}, {"field", "com_z_m"}}));
  // A joint's limits crossed: the loader speaks of the list; the edit is named.
  const auto limits = post("/api/model/check", Json{{"path", kBiped},
                                                    {"edits", Json::array({edit("joint", "hip_l", "lower_rad", 1)})}});
  ASSERT_EQ(limits->status, 400);
  EXPECT_EQ(body(limits)["error"], loader_message(hand_edited(biped_text(), "[-2.0, 0.5]", "[1, 0.5]")));
  EXPECT_EQ(body(limits)["field"], (Json{{"joint", "hip_l"}, {"field", "lower_rad"}}));
}

TEST_F(StudioRobotTest, UnknownBodiesFieldsAndMalformedEditsAre400) {
  const auto check = [&](const Json& edits) {
    return post("/api/model/check", Json{{"path", kBiped}, {"edits", edits}});
  };
  const auto unknown_body = check(Json::array({edit("body", "torsoo", "mass_kg", 1)}));
  ASSERT_EQ(unknown_body->status, 400);
  EXPECT_NE(body(unknown_body)["error"].get<std::string>().find("no body 'torsoo'; did you mean 'torso'?"),
            std::string::npos) << unknown_body->body;
  EXPECT_EQ(body(unknown_body)["field"], (Json{{"body", "torsoo"}, {"field", "mass_kg"}}));
  const auto unknown_field = check(Json::array({edit("body", "torso", "length_m", 1)}));
  ASSERT_EQ(unknown_field->status, 400);
  EXPECT_NE(body(unknown_field)["error"].get<std::string>().find("no body field 'length_m'"), std::string::npos);
  EXPECT_EQ(check(Json::array({edit("joint", "torso", "lower_rad", 1)}))->status, 400);  // a body's name
  EXPECT_EQ(check(Json::array({edit("joint", "torso_weld", "lower_rad", 1)}))->status, 400);  // no limits
  EXPECT_EQ(check(Json::array({edit("body", "torso", "mass_kg", nullptr)}))->status, 400);
  EXPECT_EQ(check(Json::array({edit("body", "torso", "mass_kg", 1), edit("body", "torso", "mass_kg", 2)}))->status, 400);
  EXPECT_EQ(check(Json{{"body", "torso"}})->status, 400);
  EXPECT_EQ(check(Json::array({edit("body", "torso", "mass_kg", std::string(200, '1'))}))->status, 400);
  EXPECT_EQ(check(Json::array({edit("body", "torso", "mass_kg", "1\n  mass_kg: 2")}))->status, 400);
  EXPECT_EQ(post("/api/model/check", Json{{"path", kBiped}, {"x", 1}})->status, 400);
}

TEST_F(StudioRobotTest, PathsStayInTheWorkspace) {
  EXPECT_EQ(post("/api/model/check", Json{{"path", "../models/paper_biped.yaml"}})->status, 403);
  EXPECT_EQ(post("/api/model/check", Json{{"path", "/etc/hostname"}})->status, 403);
  EXPECT_EQ(post("/api/model/check", Json{{"scenario", "scenarios/paper_walk.yaml"},
                                          {"set", Json{{"model", "../../outside.yaml"}}}})->status, 403);
  EXPECT_EQ(post("/api/model/save", Json{{"path", kBiped}, {"to", "../outside.yaml"}})->status, 403);
  EXPECT_EQ(post("/api/model/save", Json{{"path", kBiped}, {"to", "/tmp/outside.yaml"}})->status, 403);
  EXPECT_FALSE(fs::exists(workspace_.parent_path() / "outside.yaml"));
}

// A scenario's model, found as the loader finds it (its folder resolves model:, and a `model`
// override): the Robot tab's default.
TEST_F(StudioRobotTest, AScenariosModelIsItsModelOrItsOverride) {
  const auto r = post("/api/model/check", Json{{"scenario", "scenarios/paper_walk.yaml"}});
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(body(r)["path"], kBiped);
  const auto other = post("/api/model/check", Json{{"scenario", "scenarios/paper_walk.yaml"},
                                                   {"set", Json{{"model", "../models/compass_gait.yaml"}}}});
  ASSERT_EQ(other->status, 200) << other->body;
  EXPECT_EQ(body(other)["path"], "models/compass_gait.yaml");
}

TEST_F(StudioRobotTest, SaveWritesAModelBipedsimLoadsAndRefusesToReplaceOne) {
  const Json request{{"path", kBiped}, {"to", "models/heavy/torso12.yaml"},
                     {"edits", Json::array({edit("body", "torso", "mass_kg", 12)})}};
  const auto r = post("/api/model/save", request);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(body(r)["path"], "models/heavy/torso12.yaml");
  EXPECT_EQ(body(r)["kind"], "model");
  const fs::path saved = workspace_ / "models" / "heavy" / "torso12.yaml";
  // The original with the one number changed: its comments and lines kept.
  EXPECT_EQ(cli_test::slurp(saved), hand_edited(biped_text(), "mass_kg: 10", "mass_kg: 12"));
  const auto again = post("/api/model/save", request);
  EXPECT_EQ(again->status, 409) << again->body;
  Json replace = request;
  replace["overwrite"] = true;
  replace["edits"][0]["value"] = 11;
  ASSERT_EQ(post("/api/model/save", replace)->status, 200);
  // The x slide's row of the mass matrix carries the whole mass: 37 kg + 1 kg more torso.
  const cli_test::Outcome o = cli_test::run(program(), "dynamics", "dynamics '" + saved.string() + "' --json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_DOUBLE_EQ(Json::parse(o.out)["mass_matrix"][0][0].get<double>(), 38.0);
  // A bad edit is refused at its field and nothing is written.
  Json bad = request;
  bad["to"] = "models/bad.yaml";
  bad["edits"][0]["value"] = -1;
  const auto refused = post("/api/model/save", bad);
  EXPECT_EQ(refused->status, 400);
  EXPECT_EQ(body(refused)["field"], (Json{{"body", "torso"}, {"field", "mass_kg"}}));
  EXPECT_FALSE(fs::exists(workspace_ / "models" / "bad.yaml"));
  bad["to"] = "models/torso.txt";
  bad["edits"][0]["value"] = 12;
  EXPECT_EQ(post("/api/model/save", bad)->status, 400);
}

// Standing: every coordinate 0 but the base's height, which puts the soles on the ground — the
// hip 0.85 m up (examples/models/paper_biped.yaml) — drawn by the report's geometry.
TEST_F(StudioRobotTest, StandingIsTheReportsGeometryOnTheGround) {
  const auto r = client().Get("/api/model?path=models/paper_biped.yaml");
  ASSERT_EQ(r->status, 200);
  const Json standing = body(r)["standing"];
  EXPECT_NEAR(standing["base_z_m"].get<double>(), 0.85, 1e-12);
  const Model model = load_model((workspace_ / kBiped).string());
  RobotPose pose{0.0, VecX::Zero(model.nq()), std::vector<Vec2>(6, Vec2::Zero()), std::vector<bool>(6, true)};
  pose.q[1] = standing["base_z_m"].get<double>();
  DynamicsData data(model);
  const SceneGeometry g = scene_geometry(model, data, pose, force_scale_for(model));
  EXPECT_EQ(standing["frame"], studio::scene_frame_json(g));
  EXPECT_EQ(standing["layout"], studio::scene_layout_json(model, g));
  for (const Json& p : standing["frame"]["points"]) {
    EXPECT_EQ(p[1], 0.0);  // every sole point on the ground, in contact
    EXPECT_EQ(p[6], 1);
  }
}

}  // namespace
}  // namespace bipedsim::studio_test
