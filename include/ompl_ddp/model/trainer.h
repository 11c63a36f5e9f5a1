// Training of the diffusion model on a straight-line data set: the MSE of the network's
// prediction (noise, clean path or v; optionally min-SNR weighted), classifier-free condition
// dropout, Adam, an EMA of the weights, periodic atomic checkpoints and exact resumption after
// a kill. The defaults of TrainOptions and its configs are the shipped models' recipe.
#pragma once

#include <cstdint>
#include <string>

#include "ompl_ddp/model/config.h"
#include "ompl_ddp/scene/reward.h"

namespace ompl_ddp::model {

struct TrainOptions {
  std::string data;  ///< .npz data set from `ddp generate`
  scene::RewardType reward{scene::RewardType::Dense};
  std::string out;  ///< model checkpoint; the training state goes to out + ".train"
  std::int64_t steps{20000};
  bool resume{false};
  NetworkConfig network;  ///< state_dim is set from `orientation`
  TrainConfig train;
  OrientationMode orientation{OrientationMode::Progress};
  std::int64_t checkpoint_every{2000};  ///< steps between checkpoints
  /// Also keep a copy of the model every this many steps as OUT.stepNNNNNN (0 = none), for
  /// choosing the training length by validation afterwards. Must be a multiple of checkpoint_every.
  std::int64_t snapshot_every{0};
  std::string device{"cpu"};
  int threads{1};  ///< torch intra-op threads, 0 = libtorch's default (docs/SPEED.md, "Threads")
  bool progress{true};
  std::string command;  ///< recorded in the checkpoint
  /// A model checkpoint of the same network whose weights the run starts from (fine-tuning, a
  /// distilled model from its teacher); empty = random initialisation. Ignored on --resume.
  std::string init;
};

struct TrainReport {
  std::int64_t start_step{0};
  std::int64_t steps{0};  ///< total steps in the checkpoint
  double seconds{0};      ///< this run
  double steps_per_second{0};
  double loss{0};
  std::int64_t parameters{0};
  bool interrupted{false};  ///< stopped by SIGINT/SIGTERM after writing a checkpoint
};

/// Trains (or, with resume, continues) and writes checkpoints. Throws on bad input.
TrainReport train(const TrainOptions& options);

}  // namespace ompl_ddp::model
