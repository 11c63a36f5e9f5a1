// Random scenes (scene/random_scenes.h): seeded, each scene independent of the count drawn,
// valid as a scene file would be, and crossable.
#include <gtest/gtest.h>

#include "ompl_ddp/scene/random_scenes.h"
#include "ompl_ddp/scene/scene_json.h"
#include "ompl_ddp/scene/world.h"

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
