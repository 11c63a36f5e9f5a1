// A tiny model trained once per test process on a small scn1 data set: small enough to train
// in seconds, trained enough to sample from.
#pragma once

#include <filesystem>
#include <mutex>

#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/model/trainer.h"
#include "run.h"

namespace ompl_ddp::testing {

struct TinyModelFiles {
  std::string dir;      ///< holds dense.ckpt and sparse.ckpt
  std::string data;     ///< the data set
  std::string scene;    ///< scn1.yaml
};

inline model::TrainOptions tinyTrainOptions(const std::string& data, const std::string& out, scene::RewardType reward,
                                            std::int64_t steps) {
  model::TrainOptions t;
  t.data = data;
  t.out = out;
  t.reward = reward;
  t.steps = steps;
  // The temporal U-Net over whole poses with the noise loss and one end paused at a time: the
  // tests' small, quick network, not the shipped recipe (a path of 17 states is too short for
  // the recipe's waits at both ends).
  t.network.architecture = model::Architecture::TemporalUnet;
  t.orientation = model::OrientationMode::Model;
  t.train.prediction = model::Prediction::Noise;
  t.train.loss_weighting = model::LossWeighting::Uniform;
  t.train.pause_both = 0.0;
  t.train.max_free_pause = 0;
  t.train.max_free_pause_start = 0;
  t.network.base_dim = 16;
  t.network.dim_mults = {1, 2};
  t.network.groups = 4;
  t.train.diffusion_steps = 50;
  t.train.batch = 16;
  t.train.learning_rate = 3e-3;
  t.train.max_inpaint = 4;
  t.checkpoint_every = 1000000;
  t.threads = 1;
  t.progress = false;
  return t;
}

/// Where the tiny models live: one directory per build, made by the make_tiny_models
/// program (a ctest fixture that runs before the tests that need it).
inline std::string tinyModelDir() { return (std::filesystem::path(OMPL_DDP_BINARY_DIR) / "test_tmp" / "tiny_models").string(); }

/// Trains dense and sparse tiny models for scn1 into `dir` (deterministic: seed 0).
inline void makeTinyModels(const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string scene = sourcePath("config/scenes/scn1.yaml");
  const std::string data_path = dir + "/data.npz";
  data::GenerateOptions g;
  g.paths = 2000;
  g.length = 16;
  g.seed = 1;
  g.progress = false;
  data::writeDataset(data::generateDataset(scene::loadScene(scene), g), data_path);
  model::train(tinyTrainOptions(data_path, dir + "/dense.ckpt", scene::RewardType::Dense, 800));
  model::train(tinyTrainOptions(data_path, dir + "/sparse.ckpt", scene::RewardType::Sparse, 200));
}

/// The tiny models, made on first use if the fixture has not made them (e.g. when a test
/// binary is run by hand).
inline const TinyModelFiles& tinyModels() {
  static TinyModelFiles files;
  static std::once_flag once;
  std::call_once(once, [] {
    files.dir = tinyModelDir();
    files.scene = sourcePath("config/scenes/scn1.yaml");
    files.data = files.dir + "/data.npz";
    if (!std::filesystem::exists(files.dir + "/sparse.ckpt")) makeTinyModels(files.dir);
  });
  return files;
}

}  // namespace ompl_ddp::testing
