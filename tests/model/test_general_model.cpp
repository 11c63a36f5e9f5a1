// The general model's pieces: the scene features read from the distance grid (closed form
// against the grid's own interpolation), a model of scene input trained on many scenes and
// sampled in a scene it never saw, and where each kind of model may plan (ModelScope).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/tiny_model.h"
#include "model/scene_features.h"
#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/model/model.h"
#include "ompl_ddp/model/trainer.h"
#include "ompl_ddp/scene/random_scenes.h"
#include "ompl_ddp/sampling/sampler.h"

using namespace ompl_ddp;
using ompl_ddp::testing::sourcePath;
using ompl_ddp::testing::TempDir;

namespace {

data::GenerateOptions fewPaths(std::int64_t paths, int length) {
  data::GenerateOptions g;
  g.paths = paths;
  g.length = length;
  g.progress = false;
  return g;
}

}  // namespace

TEST(SceneFeatures, AreTheGridsInterpolationAtTheEstimatesPositions) {
  const scene::Scene scn1 = scene::loadScene(sourcePath("config/scenes/scn1.yaml"));
  const scene::CollisionWorld world(scn1);
  const model::Normalizer norm = model::Normalizer::fromWorkspace(scn1.workspace_min, scn1.workspace_max);
  model::NetworkConfig network;
  network.scene_input = model::SceneInput::Distance;
  network.scene_resolution = 0.02;
  const scene::DistanceGrid grid = model::sceneGrid(world, network, norm);
  const torch::Tensor grids = model::sceneGridTensor(grid).unsqueeze(0);
  const std::vector<Eigen::Vector3d> points = {{0.4, -0.2, 0.35}, {0.31, 0.0, 0.5}, {0.4, 0.07, 0.42}, {0.47, 0.22, 0.58}};
  torch::Tensor x0 = torch::zeros({2, 3, static_cast<std::int64_t>(points.size())});
  for (std::size_t t = 0; t < points.size(); ++t) {
    const Eigen::Vector3d u = (points[t] - norm.offset.head<3>()).cwiseQuotient(norm.scale.head<3>());
    for (int a = 0; a < 3; ++a) x0.index_put_({torch::indexing::Slice(), a, static_cast<std::int64_t>(t)}, u[a]);
  }
  const torch::Tensor present = torch::tensor({{1.0f}, {0.0f}});
  const double scale = 0.03;
  const torch::Tensor f = model::sceneFeatures(grids, x0, present, scale);
  ASSERT_EQ(f.sizes(), (std::vector<std::int64_t>{2, 5, 4}));
  for (std::size_t t = 0; t < points.size(); ++t) {
    const auto i = static_cast<std::int64_t>(t);
    EXPECT_FLOAT_EQ(f[0][0][i].item<float>(), 1.0f);
    EXPECT_NEAR(f[0][1][i].item<double>(), std::tanh(grid.distance(points[t]) / scale), 1e-5) << t;
    const Eigen::Vector3d g = grid.gradient(points[t]);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(f[0][2 + a][i].item<double>(), g[a], 1e-4) << t << " axis " << a;
    for (int c = 0; c < 5; ++c) EXPECT_EQ(f[1][c][i].item<float>(), 0.0f);  // no estimate: nothing
  }
}

// Trained on a few random scenes, a model of scene input plans in one it never saw; a model
// of one scene does not, a model of an empty scene does, and neither in a larger workspace.
TEST(GeneralModel, TrainsOnManyScenesAndPlansInAnUnseenOne) {
  TempDir dir("general_model");
  data::writeDataset(data::generateDataset(scene::randomScenes(12, 3), "random:12@3", fewPaths(600, 48)), dir.file("many.npz"));
  model::TrainOptions t;
  t.data = dir.file("many.npz");
  t.out = dir.file("general.ckpt");
  t.steps = 30;
  t.network.base_dim = 16;
  t.network.blocks = 1;
  t.network.kernel = 3;
  t.network.scene_input = model::SceneInput::Distance;
  t.network.scene_resolution = 0.02;
  t.train.diffusion_steps = 20;
  t.train.batch = 8;
  t.train.max_inpaint = 4;
  t.train.max_free_pause = 8;
  t.train.max_free_pause_start = 4;
  t.checkpoint_every = 1000;
  t.progress = false;
  model::train(t);
  const auto general = model::DiffusionModel::load(dir.file("general.ckpt"));
  EXPECT_EQ(general->info().scene.scope, model::ModelScope::Workspace);
  EXPECT_EQ(general->info().network.scene_input, model::SceneInput::Distance);

  const scene::Scene unseen = scene::randomScene(99, 0);
  EXPECT_NO_THROW(general->checkScene(unseen));
  sampling::ModelSet set;
  set.dense = general;
  const sampling::DiffusionSampler sampler(std::make_shared<const scene::CollisionWorld>(unseen), set);
  ASSERT_NE(sampler.sceneGrid(*general), nullptr);
  sampling::SamplerOptions o;
  o.horizon = 48;
  o.samples = 2;
  o.steps = 4;
  o.harmonize = 1;
  const geometry::Pose start(Eigen::Vector3d(0.35, -0.2, 0.35), Eigen::Quaterniond::Identity());
  const geometry::Pose goal(Eigen::Vector3d(0.45, 0.2, 0.5), Eigen::Quaterniond::Identity());
  const auto r = sampler.sample(start, goal, o);
  ASSERT_EQ(r.paths.size(), 2u);
  EXPECT_EQ(r.paths[0].front().position, start.position);
  EXPECT_EQ(r.paths[0].back().position, goal.position);
  // The same seed gives the same paths (the features are a function of the estimate).
  EXPECT_EQ(sampler.sample(start, goal, o).paths[1].at(20).position, r.paths[1].at(20).position);

  // A workspace the model was not trained on is refused, by name and with what it expected.
  scene::Scene wider = unseen;
  wider.workspace_max.z() = 0.7;
  try {
    general->checkScene(wider);
    FAIL() << "a wider workspace was accepted";
  } catch (const model::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("plans in scenes inside the workspace it was trained on (x [0.3, 0.5], y [-0.25, "
                                         "0.25], z [0.3, 0.6])"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("z [0.3, 0.7]"), std::string::npos) << e.what();
  }
  // Scene input needs a data set of many scenes.
  t.data = ompl_ddp::testing::tinyModels().data;
  t.out = dir.file("one.ckpt");
  t.train.max_free_pause = t.train.max_free_pause_start = 0;  // its paths are short
  try {
    model::train(t);
    FAIL() << "scene input on one scene was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs a data set of many scenes"), std::string::npos) << e.what();
  }
}

TEST(GeneralModel, AModelOfAnEmptySceneMayPlanAnywhereInItsWorkspace) {
  TempDir dir("empty_model");
  data::writeDataset(data::generateDataset(scene::loadScene(sourcePath("config/scenes/empty.yaml")), fewPaths(200, 16)),
                     dir.file("empty.npz"));
  auto t = ompl_ddp::testing::tinyTrainOptions(dir.file("empty.npz"), dir.file("prior.ckpt"), scene::RewardType::Dense, 2);
  model::train(t);
  const auto prior = model::DiffusionModel::load(dir.file("prior.ckpt"));
  EXPECT_EQ(prior->info().scene.scope, model::ModelScope::Workspace);
  EXPECT_NO_THROW(prior->checkScene(scene::loadScene(sourcePath("config/scenes/wall.yaml"))));
  const auto per_scene = model::DiffusionModel::load(ompl_ddp::testing::tinyModels().dir + "/dense.ckpt");
  EXPECT_EQ(per_scene->info().scene.scope, model::ModelScope::Scene);
  EXPECT_THROW(per_scene->checkScene(scene::loadScene(sourcePath("config/scenes/wall.yaml"))), model::CheckpointError);
}
