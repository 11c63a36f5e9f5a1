// A trained diffusion model as the rest of the project sees it: loaded from one checkpoint
// file, read-only, shareable between threads and planners. The network itself (libtorch) is
// private to model/ and sampling/.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "ompl_ddp/model/config.h"
#include "ompl_ddp/model/normalizer.h"
#include "ompl_ddp/model/schedule.h"
#include "ompl_ddp/scene/reward.h"
#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::model {

constexpr int kCheckpointFormatVersion = 1;

/// Thrown for a missing, truncated, corrupt or mismatched checkpoint; what() names the file.
class CheckpointError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Where a model may plan.
enum class ModelScope {
  /// "scene": only in the scene it was trained for (its geometry hash): the model has learned
  /// where that scene's obstacles are.
  Scene,
  /// "workspace": in any scene inside the workspace it was trained on: a model trained on a
  /// scene without obstacles (a prior over paths that the scene enters through cost guidance
  /// only), or on many scenes with the scene as an input.
  Workspace,
};
const char* toString(ModelScope scope);
ModelScope modelScopeFromString(const std::string& name);

/// The scene a model was trained for: its name and geometry hash (scene::Scene::geometryHash),
/// and where the model may plan.
struct TrainedScene {
  std::string name;
  std::uint64_t geometry_hash{0};
  ModelScope scope{ModelScope::Scene};
};

/// Everything a checkpoint says about itself besides the weights (its meta.json, through the
/// field lists of model/model_json.h).
struct ModelInfo {
  NetworkConfig network;
  TrainConfig train;
  Normalizer normalizer;
  scene::RewardType reward{scene::RewardType::Dense};
  double return_scale{1.0};  ///< raw returns are divided by this (see scene/reward.h)
  int train_length{32};      ///< T of the training paths
  /// Where sampled orientations come from; Progress models have network.state_dim 3.
  OrientationMode orientation{OrientationMode::Model};
  TrainedScene scene;
  std::int64_t steps{0};  ///< training steps done
  double train_seconds{0};
  double loss{0};  ///< running mean of the training loss at the last checkpoint
  std::int64_t parameters{0};
  std::string data_file;
  std::string command;  ///< command line that trained it
};

class DiffusionModel {
public:
  /// Loads and checks a model checkpoint. `device` is a torch device string ("cpu", "cuda:0").
  static std::shared_ptr<const DiffusionModel> load(const std::string& path, const std::string& device = "cpu");

  const ModelInfo& info() const { return info_; }
  const NoiseSchedule& schedule() const { return schedule_; }
  const std::string& path() const { return path_; }
  /// Refuses a scene the model cannot plan in (CheckpointError naming both): one of another
  /// geometry for a ModelScope::Scene model, one whose workspace leaves the training workspace
  /// for a ModelScope::Workspace model.
  void checkScene(const scene::Scene& scene) const;
  /// Floating-point operations of one pass of the network over one path of `states` states:
  /// two per multiply-add of every convolution and linear layer (normalisations, activations
  /// and the scene features' interpolation not counted). Exact for the Eq-Net, whose
  /// convolutions all run at the path's length; an upper bound for the U-Net, whose deeper
  /// levels are shorter. Throws std::invalid_argument for states < 1.
  double flopsPerPath(int states) const;

  struct Impl;  // the libtorch network; defined in src/model/torch_model.h
  Impl& impl() const { return *impl_; }

  DiffusionModel(std::string path, ModelInfo info, std::shared_ptr<Impl> impl);

private:
  std::string path_;
  ModelInfo info_;
  NoiseSchedule schedule_;
  std::shared_ptr<Impl> impl_;
};

/// Reads only what a checkpoint says about itself (for `ddp info`), checking it as load() does.
ModelInfo readModelInfo(const std::string& path);
/// Same from the bytes of a checkpoint file (builds the network to check every weight).
ModelInfo parseModelInfo(const std::string& bytes, const std::string& path);

/// Makes glibc keep freed tensor memory instead of returning it to the kernel: libtorch's
/// many short-lived activation tensors otherwise cost a page fault each, which made a forward
/// pass several times slower here. Called by load() and by the trainer; harmless to repeat.
/// Set OMPL_DDP_NO_MALLOPT=1 to leave the host process's malloc settings alone.
void tuneAllocator();

}  // namespace ompl_ddp::model
