// Private to model/ and its tests: the training data in tensors and the batches drawn from it.
#pragma once

#include <tuple>

#include <torch/torch.h>

#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/model/config.h"
#include "ompl_ddp/model/normalizer.h"
#include "ompl_ddp/scene/reward.h"

namespace ompl_ddp::model {

struct TrainingData {
  torch::Tensor x0;         // (N, D, L) normalised, D = 7 or 3 (positions)
  torch::Tensor rewards;    // (N, L) per-state rewards of the trained reward type
  torch::Tensor discounts;  // (1, L): gamma^t
  double return_scale;
  bool dense;
  // SceneInput::Distance: every scene's grid (S, 4, Z, Y, X) (scene_features.h) and each
  // path's scene (N) int64. Undefined otherwise.
  torch::Tensor grids;
  torch::Tensor scene_of;
  // SceneInput::DistanceGlobal: every scene's code (S, sceneCodeSize()). Undefined otherwise.
  torch::Tensor codes;
};

/// Normalised paths (their first `state_dim` channels) and per-state rewards of the chosen reward
/// type; with a `sparse_margin` > 0 the sparse reward is -1 wherever the clearance is below it
/// (read from the dense reward, which is -exp(-a d) outside the obstacles).
TrainingData prepareTrainingData(const data::Dataset& ds, const Normalizer& norm, scene::RewardType reward, double scale,
                                 int state_dim = 7, double sparse_margin = 0.0);

/// The paths `idx` of a batch, those flagged in start_pause (B, 1) pausing s states at their
/// start and those in goal_pause g states at their goal, after `free_pause` (B, 1; undefined = 0)
/// more states at the goal that are not marked known: the network learns to arrive early and
/// stay; likewise `free_pause_start` unmarked states after the known start states (leave late).
/// `part_from` / `part_to` (B, 1 floats in [0, 1]; undefined = 0 and 1) take that part of the
/// stored line instead of all of it: a shorter straight line, covered at a slower pace.
/// Returns (x0 (B, D, L), scaled return condition (B, 1), known-state mask (B, 1, L)).
/// Needs s + g + both free pauses <= L - 2 wherever both ends pause.
std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> pausedBatch(const TrainingData& td, const torch::Tensor& idx,
                                                                  const torch::Tensor& start_pause,
                                                                  const torch::Tensor& goal_pause, const torch::Tensor& s,
                                                                  const torch::Tensor& g, const torch::Tensor& free_pause = {},
                                                                  const torch::Tensor& free_pause_start = {},
                                                                  const torch::Tensor& part_from = {},
                                                                  const torch::Tensor& part_to = {});

/// The loss weight of every state of a batch's paths from its known-state mask (B, 1, L):
/// 1 + end_weight * exp(-(d - 1) / 4) for a free state d states from the nearest known one of
/// its path (TrainConfig::end_weight), 1 where its path has no known state, 0 for the known
/// states. Returns (B, 1, L) floats; with end_weight 0, 1 - known.
torch::Tensor stateWeights(const torch::Tensor& known, double end_weight);

/// Throws std::runtime_error naming the scenes, the gigabytes they need and those `available`
/// when `scenes` grids of `bytes_per_scene` each exceed 80 % of `available` bytes; a negative
/// `available` (not known) passes.
void checkSceneGridMemory(std::int64_t scenes, std::int64_t bytes_per_scene, std::int64_t available);
/// MemAvailable of /proc/meminfo in bytes, or -1 where it cannot be read.
std::int64_t availableMemoryBytes();

/// The grids of a data set's scenes over the normaliser's box, for a network with scene input.
/// Throws std::invalid_argument when the data set holds no scenes (a set of one scene keeps
/// only its name: generate it with --scenes), and checkSceneGridMemory's error, after the first
/// scene's grid, when all of them would not fit (training holds every scene's grid, 0.53 MB each
/// at 1 cm).
void attachSceneGrids(TrainingData& td, const data::Dataset& ds, const NetworkConfig& network, const Normalizer& norm);

/// One training batch: the clean paths, their conditions and known states, and the draws of the
/// forward process (noise level k and noise for each path, and whether its condition is kept).
struct TrainingBatch {
  torch::Tensor x0;              // (B, D, L)
  torch::Tensor condition;       // (B, 1) scaled returns
  torch::Tensor known;           // (B, 1, L) bool
  torch::Tensor level;           // (B) long: k in [0, K)
  torch::Tensor noise;           // (B, D, L)
  torch::Tensor keep_condition;  // (B, 1) float: 0 where the condition is dropped
  torch::Tensor scene;           // (B) int64, with scene input: each path's scene
  torch::Tensor use_estimate;    // (B, 1) float, with scene input: 1 where the features are read at an estimate
};

/// A batch of `c.batch` paths drawn from `gen` with the pauses of TrainConfig (see pausedBatch).
TrainingBatch drawBatch(const TrainingData& td, const TrainConfig& c, at::Generator& gen);

}  // namespace ompl_ddp::model
