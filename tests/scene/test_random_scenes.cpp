// Random scenes (scene/random_scenes.h): seeded, each scene independent of the count drawn,
// valid as a scene file would be, and crossable.
#include <gtest/gtest.h>

#include <string>

#include "ompl_ddp/scene/random_scenes.h"
#include "ompl_ddp/scene/scene_json.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/util/hash.h"

using namespace ompl_ddp::scene;

TEST(RandomScenes, SeededAndIndependentOfTheCount) {
  const auto a = randomScenes(30, 5), b = randomScenes(10, 5), c = randomScenes(10, 6);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(a[static_cast<std::size_t>(i)].geometryHash(), b[static_cast<std::size_t>(i)].geometryHash()) << i;
    EXPECT_EQ(a[static_cast<std::size_t>(i)].name, "random-5-" + std::to_string(i));
  }
  int same = 0;
  for (int i = 0; i < 10; ++i) same += a[static_cast<std::size_t>(i)].geometryHash() == c[static_cast<std::size_t>(i)].geometryHash() ? 1 : 0;
  EXPECT_EQ(same, 0);
}

TEST(RandomScenes, EveryObstacleReachesIntoTheWorkspaceAndLeavesRoom) {
  int walls_or_tables = 0;
  for (const Scene& s : randomScenes(200, 11)) {
    ASSERT_FALSE(s.obstacles.empty()) << s.name;
    for (const Obstacle& o : s.obstacles) {
      const Box b = bounds(o);
      for (int a = 0; a < 3; ++a) {
        EXPECT_LT(b.min[a], b.max[a]) << s.name;
        EXPECT_LT(b.min[a], s.workspace_max[a]) << s.name;
        EXPECT_GT(b.max[a], s.workspace_min[a]) << s.name;
      }
    }
    walls_or_tables += s.obstacles.size() >= 3 ? 1 : 0;
    // The scene as a file would hold it: written as YAML-equivalent JSON and read back.
    EXPECT_EQ(sceneFromJson(sceneJson(s)).geometryHash(), s.geometryHash()) << s.name;
    // Room to plan in: most of the workspace is free.
    const CollisionWorld world(s);
    int free = 0;
    for (int n = 0; n < 200; ++n) {
      const Eigen::Vector3d p = s.workspace_min + (s.workspace_max - s.workspace_min).cwiseProduct(
                                                      Eigen::Vector3d((n % 7) / 6.0, ((n / 7) % 6) / 5.0, (n / 42) / 4.0));
      free += world.isValid(p) ? 1 : 0;
    }
    EXPECT_GT(free, 80) << s.name;
  }
  EXPECT_GT(walls_or_tables, 20);  // the layouts are drawn, not only single blocks
}

TEST(RandomScenes, CountsAreParsedAndBadOnesRefused) {
  EXPECT_EQ(randomSceneCount("random:20"), 20);
  EXPECT_EQ(randomSceneCount("config/scenes/scn1.yaml"), 0);
  EXPECT_THROW(randomSceneCount("random:"), std::invalid_argument);
  EXPECT_THROW(randomSceneCount("random:0"), std::invalid_argument);
  EXPECT_THROW(randomSceneCount("random:x"), std::invalid_argument);
}

// The share of wall layouts (RandomSceneOptions::wall_share): none at 0, most at 0.6, about a
// fifth by default; the default draws the scenes the shipped general model was trained on (the
// hash of its 2000 scenes of seed 7, as its checkpoint records it); a share outside [0, 0.6] is refused.
TEST(RandomScenes, TheWallShareSetsHowManyScenesAreWalls) {
  // A wall: on the floor, at most 5 cm thick across one horizontal axis, over half the other and
  // 60 % of the height (tables' legs are thin in both, cuboids and free boxes thicker or shorter).
  const auto walls = [](const RandomSceneOptions& o) {
    int count = 0;
    for (const Scene& s : randomScenes(100, 3, o)) {
      const Eigen::Vector3d extent = s.workspace_max - s.workspace_min;
      bool wall = false;
      for (const Obstacle& ob : s.obstacles) {
        const Box b = bounds(ob);
        const Eigen::Vector3d size = b.max - b.min;
        const bool thin_x = size.x() <= 0.05 && size.y() >= 0.5 * extent.y();
        const bool thin_y = size.y() <= 0.05 && size.x() >= 0.5 * extent.x();
        wall = wall || ((thin_x || thin_y) && b.min.z() <= s.workspace_min.z() + 1e-9 && size.z() >= 0.6 * extent.z() - 1e-9);
      }
      count += wall ? 1 : 0;
    }
    return count;
  };
  RandomSceneOptions o;
  const int by_default = walls(o);
  EXPECT_GE(by_default, 10);
  EXPECT_LE(by_default, 30);
  o.wall_share = 0.0;
  EXPECT_EQ(walls(o), 0);
  o.wall_share = 0.6;
  EXPECT_GE(walls(o), 45);

  std::string hashes;
  for (const Scene& s : randomScenes(2000, 7)) hashes += formatHash(s.geometryHash());
  EXPECT_EQ(formatHash(ompl_ddp::util::fnv1a(hashes)), "0xb4235ec8d9fd1c6e");

  o.wall_share = 0.7;
  try {
    randomScene(3, 0, o);
    ADD_FAILURE() << "a wall share of 0.7 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the wall share must be in [0, 0.6], got 0.7"), std::string::npos) << e.what();
  }
}
