// Plausibility warnings (issue 22, part 2): numbers that parse but look wrong by a unit or by a
// stale value are named with their file and line, in the terminal, summary.json and the report;
// `inertia_kgm2: from_shape` keeps an inertia with its mass. The example models raise none.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "control/trajectory.hpp"
#include "core/input_error.hpp"
#include "model/model.hpp"
#include "model/plausibility.hpp"
#include "scenario/scenario.hpp"

namespace bipedsim {
namespace {

namespace fs = std::filesystem;
using cli_test::slurp;

const fs::path kRoot = BIPEDSIM_SOURCE_DIR;
const fs::path kModels = kRoot / "examples" / "models";
const std::string kPaperModel = slurp(kModels / "paper_biped.yaml");

// The paper's model text with the first `from` after `anchor` replaced by `to`.
std::string edited(const std::string& anchor, const std::string& from, const std::string& to,
                   std::string text = kPaperModel) {
  const std::size_t a = text.find(anchor);
  const std::size_t at = text.find(from, a);
  EXPECT_TRUE(a != std::string::npos && at != std::string::npos) << anchor << " / " << from;
  if (a == std::string::npos || at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

std::vector<std::string> warnings_of(const std::string& text) {
  return plausibility_warnings(parse_model_spec(text, "robot.yaml"));
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return text;
}

int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  return at == std::string::npos ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

TEST(Plausibility, TheExampleModelsRaiseNone) {
  for (const auto& entry : fs::directory_iterator(kModels)) {
    SCOPED_TRACE(entry.path().string());
    const ModelSpec spec = parse_model_spec(slurp(entry.path()), entry.path().string());
    EXPECT_EQ(joined(plausibility_warnings(spec)), "");
  }
}

// The uniform plate's inertias (header of model/plausibility.hpp), against closed forms.
TEST(Plausibility, UniformInertiaOfEachShape) {
  Shape box;
  box.kind = Shape::Kind::box;
  box.center_m = Vec2(0.075, -0.025);
  box.size_m = Vec2(0.25, 0.05);
  EXPECT_NEAR(uniform_inertia_kgm2(box, 1.0, box.center_m), (0.25 * 0.25 + 0.05 * 0.05) / 12, 1e-15);
  // Parallel axis: about a point 0.1 m from the centre, m d^2 more.
  EXPECT_NEAR(uniform_inertia_kgm2(box, 2.0, box.center_m + Vec2(0.0, 0.1)),
              2.0 * ((0.25 * 0.25 + 0.05 * 0.05) / 12 + 0.01), 1e-15);
  Shape circle;
  circle.kind = Shape::Kind::circle;
  circle.radius_m = 0.06;
  EXPECT_NEAR(uniform_inertia_kgm2(circle, 10.0, Vec2::Zero()), 10.0 * 0.06 * 0.06 / 2, 1e-15);
  Shape rod;
  rod.kind = Shape::Kind::segment;
  rod.to_m = Vec2(0.0, -0.4);
  EXPECT_NEAR(uniform_inertia_kgm2(rod, 5.0, Vec2(0.0, -0.2)), 5.0 * 0.16 / 12, 1e-15);
  rod.radius_m = 0.03;
  EXPECT_NEAR(uniform_inertia_kgm2(rod, 5.0, Vec2(0.0, -0.2)), 5.0 * (0.16 + 4 * 0.0009) / 12, 1e-15);
  EXPECT_TRUE(std::isnan(uniform_inertia_kgm2(Shape{}, 1.0, Vec2::Zero())));
}

// A 20 kg torso with the 10 kg torso's inertia: more than 2x below its box's, named at its line.
TEST(Plausibility, AStaleInertiaAfterAMassChange) {
  const std::string text = edited("- name: torso", "mass_kg: 10", "mass_kg: 20");
  const std::vector<std::string> w = warnings_of(text);
  ASSERT_EQ(w.size(), 1u) << joined(w);
  const int line = line_of(text, "- name: torso");
  EXPECT_EQ(w[0].rfind("robot.yaml:" + std::to_string(line) + ": body 'torso': inertia_kgm2 0.2083 is 2.12x below", 0), 0u) << w[0];
  EXPECT_NE(w[0].find("from_shape"), std::string::npos);
  // The same mass with from_shape: the box's own inertia, and nothing to say.
  const std::string fixed =
      edited("- name: torso", "inertia_kgm2: 0.20833333333333334", "inertia_kgm2: from_shape", text);
  EXPECT_EQ(joined(warnings_of(fixed)), "");
  const Model model = Model::compile(parse_model_spec(fixed, "robot.yaml"));
  const Body& torso = model.spec().bodies[static_cast<std::size_t>(model.body_index("torso"))];
  EXPECT_NEAR(torso.inertia_kgm2, 20.0 * (0.12 * 0.12 + 0.5 * 0.5) / 12, 1e-15);
}

TEST(Plausibility, FromShapeNeedsAShape) {
  const std::string text = edited("- name: torso", "    shape: {type: box, center_m: [0, 0.25], size_m: [0.12, 0.50]}\n", "",
                                  edited("- name: torso", "inertia_kgm2: 0.20833333333333334", "inertia_kgm2: from_shape"));
  try {
    parse_model_spec(text, "robot.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'inertia_kgm2: from_shape' needs the body's 'shape'"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line, line_of(text, "inertia_kgm2: from_shape"));
  }
}

// A thigh of 4000 "kg" (grams): one warning, the mass, not also its inertia.
TEST(Plausibility, AMassInGrams) {
  const std::string text = edited("- name: thigh_l", "mass_kg: 5", "mass_kg: 4000");
  const std::vector<std::string> w = warnings_of(text);
  ASSERT_EQ(w.size(), 1u) << joined(w);
  EXPECT_EQ(w[0].rfind("robot.yaml:" + std::to_string(line_of(text, "- name: thigh_l")) + ": body 'thigh_l': 4000 kg", 0), 0u) << w[0];
  EXPECT_NE(w[0].find("grams"), std::string::npos) << w[0];
}

// A body without a shape is judged by its neighbours alone.
TEST(Plausibility, AMassInGramsWithoutAShape) {
  const std::string text = edited("- name: thigh_l", "    shape: {type: segment, from_m: [0, 0], to_m: [0, -0.4], radius_m: 0.03}\n", "",
                                  edited("- name: thigh_l", "mass_kg: 5", "mass_kg: 4000"));
  const std::vector<std::string> w = warnings_of(text);
  ASSERT_EQ(w.size(), 1u) << joined(w);
  EXPECT_NE(w[0].find("body 'thigh_l': 4000 kg is 800x heavier than every body joined to it"), std::string::npos) << w[0];
}

// The left shank in centimetres (its ankle 40 "m" below the knee, its shape still in metres).
TEST(Plausibility, AShankInCentimetres) {
  const std::string text = edited("- name: ankle_l", "origin_m: [0, -0.4]", "origin_m: [0, -40]");
  const std::vector<std::string> w = warnings_of(text);
  ASSERT_EQ(w.size(), 1u) << joined(w);
  EXPECT_EQ(w[0].rfind("robot.yaml:" + std::to_string(line_of(text, "- name: ankle_l")) + ": joint 'ankle_l' sits 40 m from body 'calf_l''s frame, 100x", 0), 0u) << w[0];
  EXPECT_NE(w[0].find("centimetres"), std::string::npos) << w[0];
}

// The whole robot in centimetres: every ratio holds, the density does not.
TEST(Plausibility, AWholeRobotInCentimetres) {
  ModelSpec spec = parse_model_spec(kPaperModel, "robot.yaml");
  for (Body& b : spec.bodies) {
    b.com_m *= 100.0;
    b.inertia_kgm2 *= 1e4;
    b.shape.center_m *= 100.0;
    b.shape.size_m *= 100.0;
    b.shape.from_m *= 100.0;
    b.shape.to_m *= 100.0;
    b.shape.radius_m *= 100.0;
  }
  for (Joint& j : spec.joints) j.origin_m *= 100.0;
  const std::vector<std::string> w = plausibility_warnings(spec);
  EXPECT_EQ(w.size(), spec.bodies.size()) << joined(w);
  for (const std::string& line : w) EXPECT_NE(line.find("lengths in centimetres"), std::string::npos) << line;
}

// Trajectory angles: a column in degrees without `# units: deg`, and one outside limits_rad.
TEST(Plausibility, TrajectoryAnglesInDegreesOrOutOfRange) {
  const std::string model_text = kPaperModel;  // knee_l: limits_rad [-0.05, 2.4]
  const Model model = Model::compile(parse_model_spec(model_text, "robot.yaml"));
  const std::string csv =
      "time,hip_l,knee_l\n"
      "0,0,0\n"
      "1,-30,0.5\n"      // line 3: hip_l 30 degrees
      "2,-20,2.6\n"      // line 4: knee_l past 2.4
      "3,0,0.3\n";
  std::vector<std::string> w;
  parse_trajectory(csv, "walk.csv", std::nullopt, &model, &w);
  ASSERT_EQ(w.size(), 2u) << joined(w);
  EXPECT_EQ(w[0], "walk.csv:3: column 'hip_l': -30 rad is outside joint 'hip_l''s range [-2, 0.5] rad (limits_rad, robot.yaml:" + std::to_string(line_of(model_text, "- name: hip_l")) + "): looks like degrees: add `# units: deg` (2 of 4 rows)");
  EXPECT_EQ(w[1].rfind("walk.csv:4: column 'knee_l': 2.6 rad is outside joint 'knee_l''s range [-0.05, 2.4] rad (limits_rad, robot.yaml:" + std::to_string(line_of(model_text, "- name: knee_l")) + ")", 0), 0u) << w[1];
  // Declared in degrees: the hip is fine, the knee (2.6 degrees) too.
  w.clear();
  parse_trajectory("# units: deg\n" + csv, "walk.csv", std::nullopt, &model, &w);
  EXPECT_EQ(joined(w), "");
  // A joint without a range: a full turn is the bound.
  const Model free_hip = Model::compile(parse_model_spec(
      edited("- name: hip_l", "    limits_rad: [-2.0, 0.5]", "#", model_text), "robot.yaml"));
  w.clear();
  parse_trajectory(csv, "walk.csv", std::nullopt, &free_hip, &w);
  ASSERT_EQ(w.size(), 2u) << joined(w);
  EXPECT_EQ(w[0], "walk.csv:3: column 'hip_l': -30 rad is more than a full turn (2 pi rad): looks like degrees: add `# units: deg` (2 of 4 rows)");
  // A knee column in degrees that fits the range once read as degrees gets the hint too.
  w.clear();
  parse_trajectory("time,knee_l\n0,0\n1,40\n", "walk.csv", std::nullopt, &model, &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("looks like degrees"), std::string::npos) << w[0];
}

// In a run: the warning on stderr with its file and line, in summary.json's notes and in the
// report; a joint the trajectory leaves out gets a note with the angle it holds.
TEST(Plausibility, ARunSaysItsWarningsAndNotesEverywhere) {
  const fs::path dir = cli_test::temp_dir("plausibility_test", "run");
  std::ofstream(dir / "heavy.yaml") << edited("- name: torso", "mass_kg: 10", "mass_kg: 20");
  std::ofstream(dir / "crouch.csv") << "time,hip_l,knee_l,ankle_l,hip_r,knee_r\n0,0,0,0,0,0\n0.5,-0.2,0.4,-0.2,-0.2,0.4\n";
  std::ofstream(dir / "run.yaml") << "model: heavy.yaml\nduration_s: 0.3\ninitial: {q: {z_hip: 0.85}}\n"
                                     "trajectory: {file: crouch.csv}\n"
                                     "servos: {joints: {ankle_r: {hold_rad: 0.05}}}\n";
  const cli_test::Outcome o = cli_test::run("plausibility_test", "run",
                                            "run '" + (dir / "run.yaml").string() + "' --out '" + (dir / "out").string() +
                                                "' --fps 10 --video-size 160x90 --quiet");
  ASSERT_EQ(o.exit_code, 0) << o.out << o.err;
  const std::string warning = "warning: " + (dir / "heavy.yaml").string() + ":" +
                              std::to_string(line_of(kPaperModel, "- name: torso")) + ": body 'torso': inertia_kgm2";
  EXPECT_NE(o.err.find(warning), std::string::npos) << o.err;
  const std::string note = "joint 'ankle_r' has no column in crouch.csv: its servo holds it at 0.05 rad";
  EXPECT_NE(o.err.find("note: " + note), std::string::npos) << o.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  const std::string notes = j.at("notes").dump();
  EXPECT_NE(notes.find(note), std::string::npos) << notes;
  EXPECT_NE(notes.find("warning: " + (dir / "heavy.yaml").string()), std::string::npos) << notes;
  const std::string html = slurp(dir / "out" / "report.html");
  EXPECT_NE(html.find("<h2>Notes and warnings</h2>"), std::string::npos);
  EXPECT_NE(html.find("body &apos;torso&apos;: inertia_kgm2"), std::string::npos);
}

}  // namespace
}  // namespace bipedsim
