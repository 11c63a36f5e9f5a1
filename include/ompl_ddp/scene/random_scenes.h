// Random scenes in a workspace, the training and test set of the general model: blocks and
// cuboids on the floor (as scn1 and scn2), free boxes and spheres, walls that leave a gap at one
// side (a sideways detour, as wall.yaml) and tables (a top on legs). Drawn from a seed: scene i
// of a seed is the same whatever the number of scenes drawn.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::scene {

struct RandomSceneOptions {
  /// The shipped scenes' workspace.
  Eigen::Vector3d workspace_min{0.3, -0.25, 0.3};
  Eigen::Vector3d workspace_max{0.5, 0.25, 0.6};
  int max_obstacles{4};  ///< of the free boxes and spheres; a layout adds its own parts
  /// The share of scenes laid out as a wall with a gap at one side (in [0, 0.6]); the cuboids
  /// keep 0.25, the tables 0.15, the scenes of free boxes and spheres the rest. The default 0.2
  /// draws the scenes of every shipped set; another share draws other scenes of the same seed.
  double wall_share{0.2};
};

/// Scene `index` of the set drawn with `seed`, named "random-SEED-INDEX". Every obstacle reaches
/// into the workspace and leaves room around it.
Scene randomScene(std::uint64_t seed, int index, const RandomSceneOptions& options = {});
/// Scenes 0..count-1 of the seed.
std::vector<Scene> randomScenes(int count, std::uint64_t seed, const RandomSceneOptions& options = {});

/// Parses "random:N" (N scenes); returns N, or 0 when `text` is not of that form. Throws
/// std::invalid_argument for "random:" followed by anything but a count in [1, 100000].
int randomSceneCount(const std::string& text);

}  // namespace ompl_ddp::scene
