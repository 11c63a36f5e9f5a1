// The straight-line data set the model learns from: N straight end-effector paths between
// poses drawn uniformly in the workspace, each state labelled with its dense and sparse
// reward and each path with its discounted returns. File format: an .npz archive (docs/SCENES.md, "The straight-line data set")
// written atomically.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/geometry/pose.h"
#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::data {

/// Version 1: one scene. Version 2: many scenes (Dataset::scenes), the scene of each path in
/// scene_index. A one-scene set is written as version 1, as before there were two.
constexpr int kDatasetFormatVersion = 2;
constexpr int kStateDim = 7;  ///< x, y, z, qx, qy, qz, qw

struct DatasetMeta {
  int format_version{kDatasetFormatVersion};
  std::string scene_name;
  std::uint64_t scene_hash{0};
  std::uint64_t seed{0};
  int length{32};  ///< T: each path has T + 1 states
  double gamma{0.99};
  double dense_rate{46.0};
  double end_effector_radius{0.0};
  Eigen::Vector3d workspace_min{Eigen::Vector3d::Zero()};
  Eigen::Vector3d workspace_max{Eigen::Vector3d::Zero()};
  /// Obstacles of the scene; -1 = not recorded (files written before the key). A model trained
  /// on a scene without obstacles has learned no scene: it plans in any scene of the workspace.
  int obstacles{-1};
};

struct Dataset {
  DatasetMeta meta;
  std::int64_t paths{0};
  std::vector<float> poses;          ///< paths x (T+1) x 7
  std::vector<float> dense_reward;   ///< paths x (T+1)
  std::vector<float> sparse_reward;  ///< paths x (T+1)
  std::vector<float> dense_return;   ///< paths
  std::vector<float> sparse_return;  ///< paths
  /// A set of many scenes: every scene (boxes and spheres), and the index of each path's scene
  /// (whole numbers as float32, as in the file). Empty for a set of one scene (meta names it).
  std::vector<scene::Scene> scenes;
  std::vector<float> scene_index;

  int states() const { return meta.length + 1; }
  geometry::Pose pose(std::int64_t path, int state) const;
};

struct GenerateOptions {
  std::int64_t paths{60000};
  int length{32};
  std::uint64_t seed{0};
  bool progress{true};
};

Dataset generateDataset(const scene::Scene& scene, const GenerateOptions& options);
/// The same over many scenes of one workspace: path n lies in scene n mod scenes.size(), labelled
/// by that scene's world. meta names the set `set_name`; its hash is that of every scene's
/// geometry. Throws std::invalid_argument for no scenes or scenes of different workspaces.
Dataset generateDataset(const std::vector<scene::Scene>& scenes, const std::string& set_name, const GenerateOptions& options);

/// A data set of given paths (all of one length, each state's orientation as given) instead of
/// straight lines, labelled by the scene's world: the sampled paths a distilled model learns
/// from (sampling/distill.h). `seed` is recorded as the set's.
Dataset pathDataset(const std::vector<geometry::Path>& paths, const scene::Scene& scene, std::uint64_t seed);
/// The same over many scenes of one workspace: path n lies in scene scene_of[n], labelled by
/// that scene's world; meta as generateDataset's over the scenes. Throws std::invalid_argument
/// for no paths, an index out of range, paths of different lengths or scenes of different workspaces.
Dataset pathDataset(const std::vector<geometry::Path>& paths, const std::vector<int>& scene_of, const std::vector<scene::Scene>& scenes,
                    const std::string& set_name, std::uint64_t seed);

/// Writes the .npz atomically (temporary file + rename).
void writeDataset(const Dataset& dataset, const std::string& path);
/// Reads and validates an .npz written by writeDataset (or by numpy in the same layout).
/// Throws FormatError naming the file and what is wrong.
Dataset readDataset(const std::string& path);
/// Same from the bytes of such a file; `path` names it in errors.
Dataset parseDataset(const std::string& bytes, const std::string& path);

struct DatasetStats {
  std::int64_t paths{0};
  double collision_fraction{0};  ///< paths with at least one state in collision
  double state_collision_fraction{0};
  double dense_return_min{0}, dense_return_max{0}, dense_return_median{0};
  double sparse_return_min{0}, sparse_return_max{0};
  double mean_length{0};  ///< translational, metres
};

DatasetStats computeStats(const Dataset& dataset);

}  // namespace ompl_ddp::data
