#include <gtest/gtest.h>

#include "../support/run.h"
#include "ompl_ddp/scene/scene.h"

using namespace ompl_ddp::scene;
using ompl_ddp::testing::sourcePath;

namespace {

const std::string kValid = R"(
name: test
workspace: {min: [0.3, -0.25, 0.3], max: [0.5, 0.25, 0.6]}
obstacles:
  - {type: box, min: [0.3, -0.1, 0.3], max: [0.5, 0.1, 0.45]}
  - {type: sphere, center: [0.4, 0.0, 0.5], radius: 0.03}
queries:
  - {name: across, start: [0.4, -0.2, 0.35], goal: [0.4, 0.2, 0.35]}
)";

// Replaces the first occurrence of `from` in the valid scene with `to`.
std::string variant(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  return s;
}

std::string errorOf(const std::string& yaml) {
  try {
    parseScene(yaml, "bad.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Scene, ShippedScenesLoad) {
  const Scene s1 = loadScene(sourcePath("config/scenes/scn1.yaml"));
  EXPECT_EQ(s1.name, "scn1");
  ASSERT_EQ(s1.obstacles.size(), 1u);
  const auto& box = std::get<Box>(s1.obstacles[0]);
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector3d(0.3, -0.1, 0.3)));
  EXPECT_TRUE(box.max.isApprox(Eigen::Vector3d(0.5, 0.1, 0.45)));
  EXPECT_TRUE(s1.workspace_max.isApprox(Eigen::Vector3d(0.5, 0.25, 0.6)));
  const auto& q = s1.query("across");
  EXPECT_TRUE(q.start.position.isApprox(Eigen::Vector3d(0.4, -0.2, 0.35)));
  EXPECT_TRUE(q.goal.position.isApprox(Eigen::Vector3d(0.4, 0.2, 0.35)));
  const Scene s2 = loadScene(sourcePath("config/scenes/scn2.yaml"));
  ASSERT_EQ(s2.obstacles.size(), 2u);
  const auto& cube = std::get<Box>(s2.obstacles[1]);
  EXPECT_TRUE(cube.min.isApprox(Eigen::Vector3d(0.37, -0.03, 0.45)));
  EXPECT_TRUE(cube.max.isApprox(Eigen::Vector3d(0.43, 0.03, 0.51)));
  EXPECT_NE(s1.geometryHash(), s2.geometryHash());
}

TEST(Scene, ParsesSpheresDefaultsAndOrientation) {
  const Scene s = parseScene(kValid);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(std::get<Sphere>(s.obstacles[1]).radius, 0.03);
  EXPECT_DOUBLE_EQ(s.end_effector_radius, 0.0);
  EXPECT_TRUE(s.default_orientation.isApprox(Eigen::Quaterniond::Identity()));
  const Scene r = parseScene(variant("obstacles:", "default_orientation: [0, 0, 1, 0]\nend_effector_radius: 0.01\nobstacles:"));
  EXPECT_NEAR(std::abs(r.default_orientation.z()), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(r.queries[0].start.orientation.z()), 1.0, 1e-12);  // short poses take the default
  EXPECT_DOUBLE_EQ(r.end_effector_radius, 0.01);
}

TEST(Scene, HashIgnoresNamesButNotGeometry) {
  const Scene a = parseScene(kValid);
  const Scene b = parseScene(variant("name: test", "name: other"));
  const Scene c = parseScene(variant("radius: 0.03", "radius: 0.031"));
  EXPECT_EQ(a.geometryHash(), b.geometryHash());
  EXPECT_NE(a.geometryHash(), c.geometryHash());
}

TEST(SceneErrors, MissingAndUnknownKeys) {
  EXPECT_EQ(errorOf(variant("name: test\n", "")), "bad.yaml: line 2: name: missing");
  EXPECT_NE(errorOf(variant("name: test", "name: test\ncolour: red")).find("colour: unknown key"), std::string::npos);
  EXPECT_NE(errorOf(variant("radius: 0.03", "radius: 0.03, size: 2")).find("obstacles[1].size: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf(variant(", max: [0.5, 0.1, 0.45]", "")).find("obstacles[0].max: missing"), std::string::npos);
  EXPECT_NE(errorOf(variant("type: sphere", "type: cone")).find("obstacles[1].type: expected \"box\", \"sphere\", \"mesh\" or \"octomap\", got \"cone\""),
            std::string::npos);
}

TEST(SceneErrors, WrongTypes) {
  EXPECT_NE(errorOf(variant("radius: 0.03", "radius: big")).find("obstacles[1].radius: expected a number, got \"big\""),
            std::string::npos);
  EXPECT_NE(errorOf(variant("min: [0.3, -0.25, 0.3]", "min: 0.3")).find("workspace.min: expected a list of numbers"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("min: [0.3, -0.25, 0.3]", "min: [0.3, -0.25]")).find("workspace.min: expected 3 numbers, got 2"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("obstacles:\n", "obstacles: 3\nx:\n")).find("unknown key"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]").find("expected a map"), std::string::npos);
  EXPECT_NE(errorOf("").find("is empty"), std::string::npos);
  EXPECT_NE(errorOf("name: [unclosed").find("not valid YAML"), std::string::npos);
}

TEST(SceneErrors, BadValues) {
  EXPECT_NE(errorOf(variant("max: [0.5, 0.1, 0.45]", "max: [0.2, 0.1, 0.45]")).find("obstacles[0]: max.x 0.2 <= min.x 0.3"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("max: [0.5, 0.25, 0.6]", "max: [0.5, 0.25, 0.1]")).find("workspace: max.z 0.1 <= min.z 0.3"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("radius: 0.03", "radius: -0.03")).find("obstacles[1].radius: must be > 0, got -0.03"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("radius: 0.03", "radius: .nan")).find("obstacles[1].radius: must be finite"), std::string::npos);
  EXPECT_NE(errorOf(variant("center: [0.4, 0.0, 0.5]", "center: [0.4, .inf, 0.5]")).find("obstacles[1].center[1]: must be finite"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("obstacles:", "end_effector_radius: -1\nobstacles:")).find("end_effector_radius: must be >= 0"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("center: [0.4, 0.0, 0.5]", "center: [400, 0.0, 0.5]")).find("obstacles[1]: lies outside the workspace along x"),
            std::string::npos);
}

TEST(SceneErrors, BadQueries) {
  EXPECT_NE(errorOf(variant("goal: [0.4, 0.2, 0.35]", "goal: [0.4, 0.9, 0.35]")).find("queries[0].goal: y 0.9 is outside the workspace"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("goal: [0.4, 0.2, 0.35]", "goal: [0.4, 0.0, 0.35]")).find("queries[0].goal: (0.4, 0, 0.35) is inside obstacles[0]"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("goal: [0.4, 0.2, 0.35]", "goal: [0.4, 0.2, 0.35, 0, 0, 0, 0]")).find("zero length"),
            std::string::npos);
  EXPECT_NE(errorOf(variant("name: across,", "name: across, colour: 1,")).find("queries[0].colour: unknown key"),
            std::string::npos);
}

TEST(SceneErrors, UnreadableFile) {
  try {
    loadScene("/nonexistent/scene.yaml");
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/scene.yaml: cannot open scene file");
  }
}

TEST(Scene, UnknownQueryListsKnownOnes) {
  const Scene s = parseScene(kValid);
  try {
    s.query("nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known: across"), std::string::npos);
  }
}
