// The general model's pieces: the scene features read from the distance grid (closed form
// against the grid's own interpolation), a model of scene input trained on many scenes and
// sampled in a scene it never saw, and where each kind of model may plan (ModelScope).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/tiny_model.h"
#include "model/network.h"
#include "model/scene_features.h"
#include "model/training_data.h"
#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/model/model.h"
#include "ompl_ddp/model/trainer.h"
#include "ompl_ddp/scene/random_scenes.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/sampling/distill.h"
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

// A tiny model of scene input: 16 channels, one block, 20 diffusion steps, pauses of up to
// `pause` states at the goal (half that at the start).
model::TrainOptions tinySceneModel(const std::string& data, const std::string& out, model::SceneInput input, int steps, int pause) {
  model::TrainOptions t;
  t.data = data;
  t.out = out;
  t.steps = steps;
  t.network.base_dim = 16;
  t.network.blocks = 1;
  t.network.kernel = 3;
  t.network.scene_input = input;
  t.network.scene_resolution = 0.02;
  t.train.diffusion_steps = 20;
  t.train.batch = 8;
  t.train.max_inpaint = 4;
  t.train.max_free_pause = pause;
  t.train.max_free_pause_start = pause / 2;
  t.checkpoint_every = 1000;
  t.progress = false;
  return t;
}

// A model's sampler in a scene, two paths of a query across it.
struct UnseenScene {
  sampling::DiffusionSampler sampler;
  sampling::SamplerOptions options;
  geometry::Pose start{Eigen::Vector3d(0.35, -0.2, 0.35), Eigen::Quaterniond::Identity()};
  geometry::Pose goal{Eigen::Vector3d(0.45, 0.2, 0.5), Eigen::Quaterniond::Identity()};

  UnseenScene(std::shared_ptr<const model::DiffusionModel> model, const scene::Scene& scene, int horizon, int steps, int harmonize)
      : sampler(std::make_shared<const scene::CollisionWorld>(scene), modelSet(std::move(model))) {
    options.horizon = horizon;
    options.samples = 2;
    options.steps = steps;
    options.harmonize = harmonize;
  }
  sampling::SampleResult sample() const { return sampler.sample(start, goal, options); }

  static sampling::ModelSet modelSet(std::shared_ptr<const model::DiffusionModel> model) {
    sampling::ModelSet set;
    set.dense = std::move(model);
    return set;
  }
};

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

// Training's grids of a data set of many scenes: scene i's own grid at index i, filled in place.
TEST(SceneGrids, EachSceneOfADataSetHasItsOwnGridAtItsIndex) {
  const std::vector<scene::Scene> scenes = scene::randomScenes(3, 11);
  const data::Dataset ds = data::generateDataset(scenes, "random:3@11", fewPaths(30, 16));
  model::NetworkConfig network;
  network.scene_input = model::SceneInput::Distance;
  network.scene_resolution = 0.02;
  const scene::RandomSceneOptions box;
  const model::Normalizer norm = model::Normalizer::fromWorkspace(box.workspace_min, box.workspace_max);
  model::TrainingData td;
  model::attachSceneGrids(td, ds, network, norm);
  ASSERT_EQ(td.grids.dim(), 5);
  ASSERT_EQ(td.grids.size(0), 3);
  for (int i = 0; i < 3; ++i) {
    const torch::Tensor own = model::sceneGridTensor(model::sceneGrid(scene::CollisionWorld(scenes[i]), network, norm));
    EXPECT_TRUE(torch::equal(td.grids[i], own)) << "scene " << i;
  }
  EXPECT_FALSE(torch::equal(td.grids[0], td.grids[1]));
  ASSERT_EQ(td.scene_of.size(0), 30);
  EXPECT_EQ(td.scene_of[4].item<std::int64_t>(), 1);  // path n lies in scene n mod 3
}

TEST(SceneGrids, MoreScenesThanTheMemoryHoldsAreRefusedWithWhatTheyNeed) {
  EXPECT_NO_THROW(model::checkSceneGridMemory(2000, 1'000'000, 8'000'000'000));
  EXPECT_NO_THROW(model::checkSceneGridMemory(20000, 1'000'000, -1));  // not known: no check
  try {
    model::checkSceneGridMemory(20000, 1'070'000, 20'000'000'000);
    FAIL() << "20 000 grids of 1.07 MB fitted in 20 GB";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("20000 scenes need 21.4 GB"), std::string::npos) << what;
    EXPECT_NE(what.find("1.07 MB a scene"), std::string::npos) << what;
    EXPECT_NE(what.find("20.0 GB of memory available"), std::string::npos) << what;
    EXPECT_NE(what.find("--scene-resolution"), std::string::npos) << what;
  }
  EXPECT_GT(model::availableMemoryBytes(), 0);  // Linux: /proc/meminfo
}

// The code of SceneInput::DistanceGlobal: each coarse cell holds the smallest tanh(d / scale) of
// the grid points in it (adaptive pooling's cells: from floor(o n / m) to ceil((o + 1) n / m)).
TEST(SceneCode, IsTheNearestObstaclesDistanceInEachCoarseCell) {
  const scene::Scene scn2 = scene::loadScene(sourcePath("config/scenes/scn2.yaml"));
  const scene::CollisionWorld world(scn2);
  const model::Normalizer norm = model::Normalizer::fromWorkspace(scn2.workspace_min, scn2.workspace_max);
  model::NetworkConfig network;
  network.scene_input = model::SceneInput::DistanceGlobal;
  network.scene_resolution = 0.02;
  const scene::DistanceGrid grid = model::sceneGrid(world, network, norm);
  const double scale = 0.03;
  const torch::Tensor code = model::sceneCode(model::sceneGridTensor(grid).unsqueeze(0), scale);
  ASSERT_EQ(code.sizes(), (std::vector<std::int64_t>{1, network.sceneCodeSize()}));
  const auto& n = grid.size();  // x, y, z
  const int cells[3] = {model::kSceneCodeCells[2], model::kSceneCodeCells[1], model::kSceneCodeCells[0]};  // x, y, z
  const auto from = [&](int o, int axis) { return o * n[axis] / cells[axis]; };
  const auto to = [&](int o, int axis) { return ((o + 1) * n[axis] + cells[axis] - 1) / cells[axis]; };
  int index = 0, near_obstacle = 0;
  for (int cz = 0; cz < cells[2]; ++cz) {
    for (int cy = 0; cy < cells[1]; ++cy) {
      for (int cx = 0; cx < cells[0]; ++cx, ++index) {
        double nearest = 1.0;
        for (int k = from(cz, 2); k < to(cz, 2); ++k) {
          for (int j = from(cy, 1); j < to(cy, 1); ++j) {
            for (int i = from(cx, 0); i < to(cx, 0); ++i) {
              nearest = std::min(nearest, std::tanh(grid.values()[(k * n[1] + j) * n[0] + i] / scale));
            }
          }
        }
        EXPECT_NEAR(code[0][index].item<double>(), nearest, 1e-5) << cx << " " << cy << " " << cz;
        near_obstacle += nearest < 0 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(near_obstacle, 0);  // the cuboid is in the code
}

// Trained on a few random scenes, a model of scene input plans in one it never saw; a model
// of one scene does not, a model of an empty scene does, and neither in a larger workspace.
TEST(GeneralModel, TrainsOnManyScenesAndPlansInAnUnseenOne) {
  TempDir dir("general_model");
  data::writeDataset(data::generateDataset(scene::randomScenes(12, 3), "random:12@3", fewPaths(600, 48)), dir.file("many.npz"));
  model::TrainOptions t = tinySceneModel(dir.file("many.npz"), dir.file("general.ckpt"), model::SceneInput::Distance, 30, 8);
  model::train(t);
  const auto general = model::DiffusionModel::load(dir.file("general.ckpt"));
  EXPECT_EQ(general->info().scene.scope, model::ModelScope::Workspace);
  EXPECT_EQ(general->info().network.scene_input, model::SceneInput::Distance);

  const scene::Scene unseen = scene::randomScene(99, 0);
  EXPECT_NO_THROW(general->checkScene(unseen));
  const UnseenScene u(general, unseen, 48, 4, 1);
  ASSERT_NE(u.sampler.sceneGrid(*general), nullptr);
  const auto r = u.sample();
  ASSERT_EQ(r.paths.size(), 2u);
  EXPECT_EQ(r.paths[0].front().position, u.start.position);
  EXPECT_EQ(r.paths[0].back().position, u.goal.position);
  // The same seed gives the same paths (the features are a function of the estimate).
  EXPECT_EQ(u.sample().paths[1].at(20).position, r.paths[1].at(20).position);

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

// ddp distill over random scenes (--scenes): a teacher of any scene plans queries in each, its
// paths are kept with their scenes, and the student, with scene and end input, plans in a scene
// it never saw. Too few queries for the scenes, or both a scene file and random scenes, are refused.
TEST(GeneralModel, DistillsOverRandomScenesIntoAStudentOfAnyScene) {
  TempDir dir("general_distill");
  data::writeDataset(data::generateDataset(scene::randomScenes(12, 3), "random:12@3", fewPaths(600, 48)), dir.file("many.npz"));
  model::train(tinySceneModel(dir.file("many.npz"), dir.file("teacher.ckpt"), model::SceneInput::Distance, 400, 8));
  sampling::DistillOptions o;
  o.scenes = "random:3";
  o.scene_seed = 5;
  o.teacher = dir.file("teacher.ckpt");
  o.out = dir.file("student.ckpt");
  o.queries = 12;
  o.steps = 2;
  o.checkpoint_every = 2;
  o.end_input = true;
  o.progress = false;
  o.teacher_options.horizon = 48;
  o.teacher_options.samples = 2;
  o.teacher_options.steps = 4;
  o.teacher_options.harmonize = 0;
  const sampling::DistillReport r = sampling::distill(o);
  ASSERT_GE(r.paths, 1);
  const data::Dataset kept = data::readDataset(o.out + ".paths.npz");
  ASSERT_EQ(kept.scenes.size(), 3u);
  EXPECT_EQ(kept.meta.scene_name, "random:3@5");
  ASSERT_EQ(kept.scene_index.size(), static_cast<std::size_t>(r.paths));
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(kept.scenes[k].obstacles.size(), scene::randomScene(5, static_cast<int>(k)).obstacles.size());
  EXPECT_TRUE(std::is_sorted(kept.scene_index.begin(), kept.scene_index.end()));
  EXPECT_LE(kept.scene_index.back(), 2.0F);

  const auto student = model::DiffusionModel::load(o.out);
  EXPECT_EQ(student->info().scene.scope, model::ModelScope::Workspace);
  EXPECT_EQ(student->info().network.scene_input, model::SceneInput::Distance);
  EXPECT_TRUE(student->info().network.end_input);
  EXPECT_EQ(student->info().train.known_ends, o.teacher_options.start_repeats);
  UnseenScene u(student, scene::randomScene(99, 0), 48, 4, 0);
  u.options.distilled = false;  // the student as the dense model of its set
  const auto planned = u.sample();
  ASSERT_EQ(planned.paths.size(), 2u);
  EXPECT_EQ(planned.paths[0].back().position, u.goal.position);

  const auto refused = [&](sampling::DistillOptions bad, const std::string& text) {
    bad.out = dir.file("never.ckpt");
    try {
      sampling::distill(bad);
      ADD_FAILURE() << text << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  sampling::DistillOptions few = o;
  few.queries = 5;
  refused(few, "distill: --queries 5 for 3 scenes: give at least 2 a scene");
  sampling::DistillOptions both = o;
  both.scene_file = sourcePath("config/scenes/scn1.yaml");
  refused(both, "give a scene file or random scenes");
  sampling::DistillOptions none = o;
  none.scenes = "boxes:3";
  refused(none, "--scenes \"boxes:3\": expected random:N");
  EXPECT_THROW(data::pathDataset(std::vector<geometry::Path>(1, geometry::Path(49)), {3}, scene::randomScenes(3, 5), "x", 0),
               std::invalid_argument);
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

// A model with the scene's code (SceneInput::DistanceGlobal) trains and plans like one with the
// features alone, its prediction depends on the code, and only the Eq-Net takes one.
TEST(GeneralModel, TheSceneCodeReachesThePredictionOfEveryState) {
  TempDir dir("global_model");
  data::writeDataset(data::generateDataset(scene::randomScenes(6, 5), "random:6@5", fewPaths(300, 32)), dir.file("many.npz"));
  model::TrainOptions t = tinySceneModel(dir.file("many.npz"), dir.file("global.ckpt"), model::SceneInput::DistanceGlobal, 10, 4);
  model::train(t);
  const auto global = model::DiffusionModel::load(dir.file("global.ckpt"));
  EXPECT_EQ(global->info().network.scene_input, model::SceneInput::DistanceGlobal);

  const UnseenScene u(global, scene::randomScene(98, 0), 32, 3, 0);
  const auto r = u.sample();
  ASSERT_EQ(r.paths.size(), 2u);
  EXPECT_EQ(r.paths[0].back().position, u.goal.position);

  // The same paths and step under two scenes' codes: every state's prediction changes.
  model::Denoiser net = model::makeDenoiser(t.network);
  torch::NoGradGuard no_grad;
  const std::int64_t L = 9;
  const torch::Tensor x = torch::randn({2, 3, L});
  const torch::Tensor code_a = torch::ones({2, t.network.sceneCodeSize()});
  const torch::Tensor code_b = code_a.clone().index_fill_(1, torch::arange(0, 40), -1.0);
  const auto predict = [&](const torch::Tensor& code) {
    return net->forward(x, torch::zeros({2, 1, L}), torch::full({2}, 5, torch::kLong), torch::full({2, 1}, -0.1), torch::ones({2, 1}),
                        torch::zeros({2, 5, L}), code);
  };
  const torch::Tensor change = (predict(code_a) - predict(code_b)).abs().sum(1);
  EXPECT_GT(change.min().item<double>(), 0.0);
  EXPECT_THROW(net->forward(x, torch::zeros({2, 1, L}), torch::full({2}, 5, torch::kLong), torch::full({2, 1}, -0.1),
                            torch::ones({2, 1}), torch::zeros({2, 5, L})),
               std::invalid_argument);  // no code
  t.network.architecture = model::Architecture::TemporalUnet;
  try {
    t.network.validate();
    FAIL() << "a unet with the scene code was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scene_input distance-global needs architecture eqnet, got unet"), std::string::npos) << e.what();
  }
}
