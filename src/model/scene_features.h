// Private to model/ and sampling/: the scene as the network's input (SceneInput::Distance). The
// scene's signed distance field on a grid over the model's workspace, read by trilinear
// interpolation at the positions of an estimate of the clean path: whether the estimate is
// given, tanh(d / scale) and the field's gradient, five channels a state.
#pragma once

#include <torch/torch.h>

#include "ompl_ddp/model/config.h"
#include "ompl_ddp/model/normalizer.h"
#include "ompl_ddp/scene/distance_grid.h"

namespace ompl_ddp::model {

/// The scene's grid over the box the normaliser maps to [-1, 1] (the model's workspace), at the
/// network's scene_resolution, so that normalised positions are the grid's coordinates.
scene::DistanceGrid sceneGrid(const scene::CollisionWorld& world, const NetworkConfig& network, const Normalizer& normalizer);

/// (4, Z, Y, X) float32: the grid's distances and their gradients, x the fastest axis.
torch::Tensor sceneGridTensor(const scene::DistanceGrid& grid);

/// The features (B, 5, L) of the paths x0 (B, D, L, normalised; their first three channels are
/// positions) read from `grids` (B or 1, 4, Z, Y, X); `present` (B, 1) is 1 where x0 is an
/// estimate to read and 0 where there is none (then every channel is 0).
torch::Tensor sceneFeatures(const torch::Tensor& grids, const torch::Tensor& x0, const torch::Tensor& present, double distance_scale);

/// The scene codes (S, sceneCodeSize()) of `grids` (S, 4, Z, Y, X) (SceneInput::DistanceGlobal):
/// tanh(d / distance_scale) min-pooled over the cells of kSceneCodeCells, z-major: a cell is as
/// near an obstacle as its nearest point, so a thin wall stays in the code.
torch::Tensor sceneCode(const torch::Tensor& grids, double distance_scale);

}  // namespace ompl_ddp::model
