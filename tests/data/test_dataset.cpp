#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "../support/run.h"
#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/data/npz.h"
#include "ompl_ddp/scene/reward.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/util/atomic_file.h"

using namespace ompl_ddp;
using ompl_ddp::testing::sourcePath;
using ompl_ddp::testing::TempDir;

namespace {

data::Dataset small(std::uint64_t seed, std::int64_t paths = 200) {
  const scene::Scene s = scene::loadScene(sourcePath("config/scenes/scn1.yaml"));
  data::GenerateOptions o;
  o.paths = paths;
  o.length = 32;
  o.seed = seed;
  o.progress = false;
  return data::generateDataset(s, o);
}

std::string errorOf(const std::string& path) {
  try {
    data::readDataset(path);
  } catch (const data::FormatError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Dataset, PathsAreStraightEquallySpacedAndInTheWorkspace) {
  const scene::Scene s = scene::loadScene(sourcePath("config/scenes/scn1.yaml"));
  const data::Dataset ds = small(1);
  ASSERT_EQ(ds.paths, 200);
  ASSERT_EQ(ds.states(), 33);
  for (std::int64_t n = 0; n < ds.paths; ++n) {
    const auto a = ds.pose(n, 0);
    const auto b = ds.pose(n, 32);
    EXPECT_TRUE(s.inWorkspace(a.position));
    EXPECT_TRUE(s.inWorkspace(b.position));
    const double total = geometry::rotationAngle(a.orientation, b.orientation);
    for (int t = 0; t < 33; ++t) {
      const auto p = ds.pose(n, t);
      const Eigen::Vector3d line = a.position + (b.position - a.position) * (t / 32.0);
      ASSERT_LT((p.position - line).norm(), 1e-6);  // float32 storage
      EXPECT_NEAR(p.orientation.norm(), 1.0, 1e-6);
      if (t > 0) {
        EXPECT_NEAR(geometry::rotationAngle(ds.pose(n, t - 1).orientation, p.orientation), total / 32, 2e-4);
        EXPECT_GE(p.orientation.dot(ds.pose(n, t - 1).orientation), 0.0);  // one hemisphere
      }
    }
  }
}

TEST(Dataset, LabelsMatchTheScene) {
  const scene::Scene s = scene::loadScene(sourcePath("config/scenes/scn1.yaml"));
  const scene::CollisionWorld w(s);
  const data::Dataset ds = small(2);
  int hits = 0;
  for (std::int64_t n = 0; n < ds.paths; ++n) {
    std::vector<double> dense, sparse;
    for (int t = 0; t < ds.states(); ++t) {
      const double d = w.clearance(ds.pose(n, t).position).distance;
      dense.push_back(scene::denseReward(d));
      sparse.push_back(scene::sparseReward(d));
      EXPECT_NEAR(ds.dense_reward[static_cast<std::size_t>(n * 33 + t)], dense.back(), 1e-5);
      EXPECT_EQ(ds.sparse_reward[static_cast<std::size_t>(n * 33 + t)], sparse.back());
      hits += sparse.back() < 0;
    }
    EXPECT_NEAR(ds.dense_return[static_cast<std::size_t>(n)], scene::discountedReturn(dense), 1e-4);
    EXPECT_NEAR(ds.sparse_return[static_cast<std::size_t>(n)], scene::discountedReturn(sparse), 1e-4);
  }
  EXPECT_GT(hits, 0);  // the cuboid fills a fifth of the workspace
}

TEST(Dataset, SameSeedGivesByteIdenticalFiles) {
  TempDir dir("dataset_seed");
  data::writeDataset(small(5), dir.file("a.npz"));
  data::writeDataset(small(5), dir.file("b.npz"));
  data::writeDataset(small(6), dir.file("c.npz"));
  const std::string a = util::readFile(dir.file("a.npz"));
  EXPECT_EQ(a, util::readFile(dir.file("b.npz")));
  EXPECT_NE(a, util::readFile(dir.file("c.npz")));
}

TEST(Dataset, WriteReadRoundTrip) {
  TempDir dir("dataset_rt");
  const data::Dataset ds = small(3, 50);
  data::writeDataset(ds, dir.file("d.npz"));
  const data::Dataset back = data::readDataset(dir.file("d.npz"));
  EXPECT_EQ(back.paths, ds.paths);
  EXPECT_EQ(back.poses, ds.poses);
  EXPECT_EQ(back.dense_return, ds.dense_return);
  EXPECT_EQ(back.sparse_reward, ds.sparse_reward);
  EXPECT_EQ(back.meta.scene_name, "scn1");
  EXPECT_EQ(back.meta.scene_hash, ds.meta.scene_hash);
  EXPECT_EQ(back.meta.length, 32);
}

// tests/data/golden/numpy_savez.npz was written by numpy's own np.savez (zip64 local headers)
// with meta.json appended by Python's zipfile (make_numpy_savez.py next to it): the promise that
// files numpy writes in the same layout are read, tested against numpy, not against our writer.
TEST(Dataset, ReadsAFileNumpyWroteWithNpSavez) {
  const std::string file = sourcePath("tests/data/golden/numpy_savez.npz");
  const data::NpzMembers members = data::decodeNpz(util::readFile(file), file);
  for (const char* name : {"poses.npy", "dense_reward.npy", "sparse_reward.npy", "dense_return.npy", "sparse_return.npy",
                           "meta.json"}) {
    EXPECT_EQ(members.count(name), 1u) << name;
  }
  EXPECT_EQ(data::decodeNpy(members.at("dense_return.npy"), "dense_return").dtype, "<f8");

  const data::Dataset ds = data::readDataset(file);
  ASSERT_EQ(ds.paths, 2);
  ASSERT_EQ(ds.states(), 3);
  EXPECT_EQ(ds.meta.scene_name, "golden");
  EXPECT_EQ(ds.meta.scene_hash, 0x0123456789abcdefull);
  EXPECT_EQ(ds.meta.seed, 7u);
  EXPECT_EQ(ds.meta.workspace_max, Eigen::Vector3d(0.5, 0.25, 0.6));
  for (std::int64_t n = 0; n < 2; ++n) {
    for (int t = 0; t < 3; ++t) {
      const geometry::Pose p = ds.pose(n, t);
      EXPECT_EQ(p.position, Eigen::Vector3d(0.375 + 0.0625 * t, -0.25 + 0.125 * static_cast<double>(n), 0.5)) << n << " " << t;
      EXPECT_EQ(p.orientation.w(), 1.0);
      EXPECT_EQ(ds.dense_reward[static_cast<std::size_t>(n * 3 + t)], -static_cast<float>(n * 3 + t) / 8) << n << " " << t;
    }
  }
  EXPECT_EQ(ds.sparse_reward, (std::vector<float>{0, 0, 0, 0, -1, 0}));
  EXPECT_EQ(ds.dense_return, (std::vector<float>{-0.5f, -1.25f}));
  EXPECT_EQ(ds.sparse_return, (std::vector<float>{0.0f, -0.75f}));
}

TEST(Dataset, TruncatedForeignAndCorruptFilesAreRefused) {
  TempDir dir("dataset_bad");
  data::writeDataset(small(3, 20), dir.file("d.npz"));
  const std::string good = util::readFile(dir.file("d.npz"));
  util::writeFileAtomically(dir.file("trunc.npz"), good.substr(0, good.size() * 2 / 3));
  EXPECT_NE(errorOf(dir.file("trunc.npz")).find("truncated"), std::string::npos) << errorOf(dir.file("trunc.npz"));
  util::writeFileAtomically(dir.file("foreign.npz"), "name: scn1\nworkspace: {}\n");
  EXPECT_NE(errorOf(dir.file("foreign.npz")).find("not an .npz"), std::string::npos);
  data::NpzMembers other{{"x.npy", data::encodeNpy(data::makeArray(std::vector<float>{1}, {1}))}};
  util::writeFileAtomically(dir.file("other.npz"), data::encodeNpz(other));
  EXPECT_NE(errorOf(dir.file("other.npz")).find("missing member 'meta.json'"), std::string::npos);
  EXPECT_NE(errorOf(dir.file("missing.npz")).find("cannot open"), std::string::npos);
  // A well-formed archive with a NaN in the poses.
  auto members = data::decodeNpz(good, "good");
  auto poses = data::decodeNpy(members["poses.npy"], "p");
  float nan = std::nanf("");
  std::memcpy(poses.bytes.data(), &nan, sizeof nan);
  members["poses.npy"] = data::encodeNpy(poses);
  util::writeFileAtomically(dir.file("nan.npz"), data::encodeNpz(members));
  EXPECT_NE(errorOf(dir.file("nan.npz")).find("NaN"), std::string::npos);
}

TEST(Dataset, BadOptionsAreRefused) {
  const scene::Scene s = scene::loadScene(sourcePath("config/scenes/scn1.yaml"));
  data::GenerateOptions o;
  o.progress = false;
  o.paths = 0;
  EXPECT_THROW(data::generateDataset(s, o), std::invalid_argument);
  o.paths = 10;
  o.length = 0;
  EXPECT_THROW(data::generateDataset(s, o), std::invalid_argument);
}

TEST(Dataset, StatsOfTheScn1DataSet) {
  const data::Dataset ds = small(9, 2000);
  const data::DatasetStats st = data::computeStats(ds);
  // End points are uniform in the workspace and the box fills 0.2 x 0.2 x 0.15 of its
  // 0.2 x 0.5 x 0.3 (20 %), so a fifth of the start states collide (binomial sd 0.9 %).
  int starts_in_box = 0;
  for (std::int64_t n = 0; n < ds.paths; ++n) starts_in_box += ds.sparse_reward[static_cast<std::size_t>(n * 33)] < 0;
  EXPECT_NEAR(starts_in_box / 2000.0, 0.2, 0.035);
  // Lines cross the middle of the workspace more often than its edges: more states collide than 20 %.
  EXPECT_GT(st.state_collision_fraction, 0.2);
  EXPECT_GT(st.collision_fraction, st.state_collision_fraction);
  EXPECT_LT(st.collision_fraction, 0.9);
  EXPECT_LE(st.dense_return_max, 0.0);
  EXPECT_GE(st.dense_return_min, -scene::returnScale(33) - 1e-6);
}

// A set of many scenes: each path labelled by its own scene's world, the scenes and their
// indices written and read back; a set of one scene stays version 1.
TEST(Dataset, ManyScenesAreLabelledEachByItsSceneAndRoundTrip) {
  TempDir dir("dataset_scenes");
  const scene::Scene scn1 = scene::loadScene(sourcePath("config/scenes/scn1.yaml"));
  const scene::Scene wall = scene::loadScene(sourcePath("config/scenes/wall.yaml"));
  data::GenerateOptions o;
  o.paths = 40;
  o.length = 16;
  o.progress = false;
  const data::Dataset ds = data::generateDataset({scn1, wall}, "two", o);
  ASSERT_EQ(ds.scenes.size(), 2u);
  const scene::CollisionWorld w1(scn1), w2(wall);
  for (std::int64_t n = 0; n < ds.paths; ++n) {
    EXPECT_EQ(ds.scene_index[static_cast<std::size_t>(n)], static_cast<float>(n % 2));
    const scene::CollisionWorld& w = n % 2 == 0 ? w1 : w2;
    for (int t = 0; t < ds.states(); t += 4) {
      const double expected = scene::denseReward(w.signedClearance(ds.pose(n, t).position));
      EXPECT_NEAR(ds.dense_reward[static_cast<std::size_t>(n * ds.states() + t)], expected, 1e-6);
    }
  }
  data::writeDataset(ds, dir.file("two.npz"));
  const data::Dataset back = data::readDataset(dir.file("two.npz"));
  EXPECT_EQ(back.meta.format_version, 2);
  EXPECT_EQ(back.meta.scene_name, "two");
  ASSERT_EQ(back.scenes.size(), 2u);
  EXPECT_EQ(back.scenes[1].geometryHash(), wall.geometryHash());
  EXPECT_EQ(back.scene_index, ds.scene_index);
  EXPECT_EQ(back.poses, ds.poses);
  // One scene: version 1, no scene members, the obstacle count recorded.
  data::writeDataset(small(1, 10), dir.file("one.npz"));
  const data::Dataset one = data::readDataset(dir.file("one.npz"));
  EXPECT_EQ(one.meta.format_version, 1);
  EXPECT_TRUE(one.scenes.empty());
  EXPECT_EQ(one.meta.obstacles, 1);
  // Scenes of different workspaces are refused; a bad scene index too.
  scene::Scene other = scn1;
  other.workspace_max.x() = 0.6;
  EXPECT_THROW(data::generateDataset({scn1, other}, "mixed", o), std::invalid_argument);
  auto members = data::decodeNpz(util::readFile(dir.file("two.npz")), "two");
  auto index = data::decodeNpy(members.at("scene_index.npy"), "index");
  const float bad = 2.0f;
  std::memcpy(index.bytes.data(), &bad, sizeof bad);
  members["scene_index.npy"] = data::encodeNpy(index);
  util::writeFileAtomically(dir.file("bad.npz"), data::encodeNpz(members));
  EXPECT_NE(errorOf(dir.file("bad.npz")).find("scene_index.npy: 2.000000 is not the index of one of the 2 scenes"), std::string::npos)
      << errorOf(dir.file("bad.npz"));
}
