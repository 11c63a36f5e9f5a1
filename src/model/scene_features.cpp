#include "scene_features.h"

namespace ompl_ddp::model {

namespace F = torch::nn::functional;

scene::DistanceGrid sceneGrid(const scene::CollisionWorld& world, const NetworkConfig& network, const Normalizer& normalizer) {
  const Eigen::Vector3d lo = normalizer.offset.head<3>() - normalizer.scale.head<3>();
  const Eigen::Vector3d hi = normalizer.offset.head<3>() + normalizer.scale.head<3>();
  return scene::DistanceGrid::fromWorld(world, lo, hi, network.scene_resolution);
}

torch::Tensor sceneGridTensor(const scene::DistanceGrid& grid) {
  const auto& n = grid.size();
  const std::int64_t points = static_cast<std::int64_t>(grid.values().size());
  const torch::Tensor d = torch::from_blob(const_cast<float*>(grid.values().data()), {1, points}, torch::kFloat32);
  std::vector<float> g = grid.gradients();
  const torch::Tensor gradient = torch::from_blob(g.data(), {points, 3}, torch::kFloat32).t();
  return torch::cat({d, gradient}, 0).reshape({4, n[2], n[1], n[0]}).contiguous();
}

torch::Tensor sceneFeatures(const torch::Tensor& grids, const torch::Tensor& x0, const torch::Tensor& present, double distance_scale) {
  const std::int64_t B = x0.size(0), L = x0.size(2);
  // grid_sample's coordinates are (x, y, z) in [-1, 1] over (W, H, D): the normalised positions.
  const torch::Tensor where = x0.narrow(1, 0, 3).permute({0, 2, 1}).reshape({B, L, 1, 1, 3}).clamp(-1.0, 1.0);
  const torch::Tensor source = grids.size(0) == B ? grids : grids.expand({B, -1, -1, -1, -1});
  const torch::Tensor read = F::grid_sample(source, where,
                                            F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kBorder).align_corners(true))
                                 .reshape({B, 4, L});
  const torch::Tensor p = present.view({B, 1, 1}).expand({B, 1, L});
  return torch::cat({p, torch::tanh(read.narrow(1, 0, 1) / distance_scale) * p, read.narrow(1, 1, 3) * p}, 1);
}

torch::Tensor sceneCode(const torch::Tensor& grids, double distance_scale) {
  const torch::Tensor near = torch::tanh(grids.narrow(1, 0, 1) / distance_scale);
  const torch::Tensor pooled =
      -F::adaptive_max_pool3d(-near, F::AdaptiveMaxPool3dFuncOptions({kSceneCodeCells[0], kSceneCodeCells[1], kSceneCodeCells[2]}));
  return pooled.reshape({grids.size(0), -1}).contiguous();
}

}  // namespace ompl_ddp::model
