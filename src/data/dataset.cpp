#include "ompl_ddp/data/dataset.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include <nlohmann/json.hpp>

#include "ompl_ddp/data/npz.h"
#include "ompl_ddp/geometry/random.h"
#include "ompl_ddp/scene/reward.h"
#include "ompl_ddp/scene/scene_json.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/util/hash.h"
#include "ompl_ddp/util/progress.h"

namespace ompl_ddp::data {

geometry::Pose Dataset::pose(std::int64_t path, int state) const {
  const float* v = poses.data() + (path * states() + state) * kStateDim;
  double d[kStateDim];
  for (int i = 0; i < kStateDim; ++i) d[i] = v[i];
  return geometry::fromVector(d);
}

namespace {

void checkOptions(const GenerateOptions& options) {
  if (options.paths <= 0) throw std::invalid_argument("--paths must be positive, got " + std::to_string(options.paths));
  if (options.length < 1 || options.length > 4096) {
    throw std::invalid_argument("--length must be in [1, 4096], got " + std::to_string(options.length));
  }
}

Dataset emptyDataset(const scene::Scene& scene, const GenerateOptions& options) {
  Dataset ds;
  ds.meta.scene_name = scene.name;
  ds.meta.scene_hash = scene.geometryHash();
  ds.meta.seed = options.seed;
  ds.meta.length = options.length;
  ds.meta.gamma = scene::kDiscount;
  ds.meta.dense_rate = scene::kDenseRewardRate;
  ds.meta.end_effector_radius = scene.end_effector_radius;
  ds.meta.workspace_min = scene.workspace_min;
  ds.meta.workspace_max = scene.workspace_max;
  ds.meta.obstacles = static_cast<int>(scene.obstacles.size());
  ds.paths = options.paths;
  const std::size_t states = static_cast<std::size_t>(options.length + 1);
  ds.poses.resize(static_cast<std::size_t>(options.paths) * states * kStateDim);
  ds.dense_reward.resize(static_cast<std::size_t>(options.paths) * states);
  ds.sparse_reward.resize(ds.dense_reward.size());
  ds.dense_return.resize(static_cast<std::size_t>(options.paths));
  ds.sparse_return.resize(ds.dense_return.size());
  return ds;
}

// Path n's poses written and each state labelled by the world, with the path's returns.
void storePath(Dataset& ds, std::int64_t n, const scene::CollisionWorld& world, const std::function<geometry::Pose(int)>& pose) {
  const int states = ds.states();
  std::vector<double> dense(static_cast<std::size_t>(states)), sparse(static_cast<std::size_t>(states));
  for (int t = 0; t < states; ++t) {
    const geometry::Pose p = pose(t);
    const geometry::Vector7 v = geometry::toVector(p);
    float* out = ds.poses.data() + (n * states + t) * kStateDim;
    for (int i = 0; i < kStateDim; ++i) out[i] = static_cast<float>(v[i]);
    const double d = world.signedClearance(p.position);
    dense[static_cast<std::size_t>(t)] = scene::denseReward(d);
    sparse[static_cast<std::size_t>(t)] = scene::sparseReward(d);
    ds.dense_reward[static_cast<std::size_t>(n * states + t)] = static_cast<float>(dense[static_cast<std::size_t>(t)]);
    ds.sparse_reward[static_cast<std::size_t>(n * states + t)] = static_cast<float>(sparse[static_cast<std::size_t>(t)]);
  }
  ds.dense_return[static_cast<std::size_t>(n)] = static_cast<float>(scene::discountedReturn(dense));
  ds.sparse_return[static_cast<std::size_t>(n)] = static_cast<float>(scene::discountedReturn(sparse));
}

// Path n: a straight line between two poses drawn uniformly in the workspace.
void drawPath(Dataset& ds, std::int64_t n, const scene::CollisionWorld& world, geometry::Random& rng) {
  const scene::Scene& scene = world.scene();
  const geometry::Pose a(rng.uniformIn(scene.workspace_min, scene.workspace_max), rng.rotation());
  const geometry::Pose b(rng.uniformIn(scene.workspace_min, scene.workspace_max), rng.rotation());
  storePath(ds, n, world, [&](int t) { return geometry::interpolate(a, b, static_cast<double>(t) / ds.meta.length); });
}

// An empty set over many scenes of one workspace (meta names it `set_name`, its hash that of
// every scene's geometry) and the scenes' worlds. Throws for no scenes or another workspace.
Dataset emptySceneSet(const std::vector<scene::Scene>& scenes, const std::string& set_name, const GenerateOptions& options,
                      const std::string& caller, std::vector<std::unique_ptr<scene::CollisionWorld>>& worlds) {
  if (scenes.empty()) throw std::invalid_argument(caller + ": no scenes");
  std::string hashes;
  for (const auto& s : scenes) {
    if (s.workspace_min != scenes.front().workspace_min || s.workspace_max != scenes.front().workspace_max) {
      throw std::invalid_argument(caller + ": scene '" + s.name + "' has another workspace than '" + scenes.front().name + "'");
    }
    worlds.push_back(std::make_unique<scene::CollisionWorld>(s));
    hashes += scene::formatHash(s.geometryHash());
  }
  Dataset ds = emptyDataset(scenes.front(), options);
  ds.meta.scene_name = set_name;
  ds.meta.scene_hash = util::fnv1a(hashes);
  ds.meta.obstacles = -1;
  ds.scenes = scenes;
  ds.scene_index.resize(static_cast<std::size_t>(options.paths));
  return ds;
}

}  // namespace

Dataset generateDataset(const scene::Scene& scene, const GenerateOptions& options) {
  checkOptions(options);
  const scene::CollisionWorld world(scene);
  geometry::Random rng(options.seed);
  Dataset ds = emptyDataset(scene, options);
  util::ProgressBar bar("generate", options.paths, "paths", options.progress);
  for (std::int64_t n = 0; n < options.paths; ++n) {
    drawPath(ds, n, world, rng);
    if ((n & 255) == 0) bar.update(n);
  }
  bar.finish();
  return ds;
}

Dataset pathDataset(const std::vector<geometry::Path>& paths, const scene::Scene& scene, std::uint64_t seed) {
  if (paths.empty()) throw std::invalid_argument("pathDataset: no paths");
  GenerateOptions options;
  options.paths = static_cast<std::int64_t>(paths.size());
  options.length = static_cast<int>(paths.front().size()) - 1;
  options.seed = seed;
  checkOptions(options);
  const scene::CollisionWorld world(scene);
  Dataset ds = emptyDataset(scene, options);
  for (std::int64_t n = 0; n < ds.paths; ++n) {
    const geometry::Path& path = paths[static_cast<std::size_t>(n)];
    if (path.size() != paths.front().size()) {
      throw std::invalid_argument("pathDataset: path " + std::to_string(n) + " has " + std::to_string(path.size()) + " states, the first " +
                                  std::to_string(paths.front().size()));
    }
    storePath(ds, n, world, [&](int t) { return path[static_cast<std::size_t>(t)]; });
  }
  return ds;
}

Dataset generateDataset(const std::vector<scene::Scene>& scenes, const std::string& set_name, const GenerateOptions& options) {
  checkOptions(options);
  std::vector<std::unique_ptr<scene::CollisionWorld>> worlds;
  Dataset ds = emptySceneSet(scenes, set_name, options, "generateDataset", worlds);
  geometry::Random rng(options.seed);
  util::ProgressBar bar("generate", options.paths, "paths", options.progress);
  for (std::int64_t n = 0; n < options.paths; ++n) {
    const std::size_t k = static_cast<std::size_t>(n) % scenes.size();
    ds.scene_index[static_cast<std::size_t>(n)] = static_cast<float>(k);
    drawPath(ds, n, *worlds[k], rng);
    if ((n & 255) == 0) bar.update(n);
  }
  bar.finish();
  return ds;
}

Dataset pathDataset(const std::vector<geometry::Path>& paths, const std::vector<int>& scene_of, const std::vector<scene::Scene>& scenes,
                    const std::string& set_name, std::uint64_t seed) {
  if (paths.empty()) throw std::invalid_argument("pathDataset: no paths");
  if (scene_of.size() != paths.size()) {
    throw std::invalid_argument("pathDataset: " + std::to_string(scene_of.size()) + " scene indices for " + std::to_string(paths.size()) +
                                " paths");
  }
  GenerateOptions options;
  options.paths = static_cast<std::int64_t>(paths.size());
  options.length = static_cast<int>(paths.front().size()) - 1;
  options.seed = seed;
  checkOptions(options);
  std::vector<std::unique_ptr<scene::CollisionWorld>> worlds;
  Dataset ds = emptySceneSet(scenes, set_name, options, "pathDataset", worlds);
  for (std::int64_t n = 0; n < ds.paths; ++n) {
    const geometry::Path& path = paths[static_cast<std::size_t>(n)];
    const int k = scene_of[static_cast<std::size_t>(n)];
    if (k < 0 || k >= static_cast<int>(scenes.size())) {
      throw std::invalid_argument("pathDataset: path " + std::to_string(n) + " of scene " + std::to_string(k) + ", of " +
                                  std::to_string(scenes.size()));
    }
    if (path.size() != paths.front().size()) {
      throw std::invalid_argument("pathDataset: path " + std::to_string(n) + " has " + std::to_string(path.size()) + " states, the first " +
                                  std::to_string(paths.front().size()));
    }
    ds.scene_index[static_cast<std::size_t>(n)] = static_cast<float>(k);
    storePath(ds, n, *worlds[static_cast<std::size_t>(k)], [&](int t) { return path[static_cast<std::size_t>(t)]; });
  }
  return ds;
}

namespace {

nlohmann::json metaToJson(const DatasetMeta& m, bool many_scenes) {
  return {{"format", "ompl_ddp straight-line data set"},
          {"format_version", many_scenes ? 2 : 1},
          {"scene", m.scene_name},
          {"scene_hash", scene::formatHash(m.scene_hash)},
          {"seed", m.seed},
          {"length", m.length},
          {"gamma", m.gamma},
          {"dense_rate", m.dense_rate},
          {"end_effector_radius", m.end_effector_radius},
          {"workspace_min", {m.workspace_min.x(), m.workspace_min.y(), m.workspace_min.z()}},
          {"workspace_max", {m.workspace_max.x(), m.workspace_max.y(), m.workspace_max.z()}},
          {"state_layout", {"x", "y", "z", "qx", "qy", "qz", "qw"}},
          {"obstacles", m.obstacles}};
}

DatasetMeta metaFromJson(const std::string& text, const std::string& path) {
  DatasetMeta m;
  try {
    const auto j = nlohmann::json::parse(text);
    if (j.value("format", "") != "ompl_ddp straight-line data set") throw FormatError(path + ": meta.json: not an ompl_ddp data set");
    m.format_version = j.at("format_version").get<int>();
    if (m.format_version < 1 || m.format_version > kDatasetFormatVersion) {
      throw FormatError(path + ": meta.json: format_version " + std::to_string(m.format_version) +
                        " is not supported (this build reads versions 1 to " + std::to_string(kDatasetFormatVersion) + ")");
    }
    m.scene_name = j.at("scene").get<std::string>();
    m.scene_hash = std::stoull(j.at("scene_hash").get<std::string>(), nullptr, 16);
    m.seed = j.at("seed").get<std::uint64_t>();
    m.length = j.at("length").get<int>();
    m.gamma = j.at("gamma").get<double>();
    m.dense_rate = j.at("dense_rate").get<double>();
    m.end_effector_radius = j.at("end_effector_radius").get<double>();
    const auto lo = j.at("workspace_min").get<std::vector<double>>();
    const auto hi = j.at("workspace_max").get<std::vector<double>>();
    if (lo.size() != 3 || hi.size() != 3) throw FormatError(path + ": meta.json: workspace bounds need 3 numbers");
    m.workspace_min = {lo[0], lo[1], lo[2]};
    m.workspace_max = {hi[0], hi[1], hi[2]};
    m.obstacles = j.value("obstacles", -1);
    const auto layout = j.at("state_layout").get<std::vector<std::string>>();
    if (layout != std::vector<std::string>{"x", "y", "z", "qx", "qy", "qz", "qw"}) {
      throw FormatError(path + ": meta.json: state_layout is not [x, y, z, qx, qy, qz, qw]");
    }
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path + ": meta.json: " + e.what());
  } catch (const std::logic_error& e) {
    if (dynamic_cast<const FormatError*>(&e) != nullptr) throw;
    throw FormatError(path + ": meta.json: bad value: " + e.what());
  }
  if (m.length < 1 || m.length > 4096) throw FormatError(path + ": meta.json: length " + std::to_string(m.length) + " out of range");
  return m;
}

}  // namespace

void writeDataset(const Dataset& ds, const std::string& path) {
  const std::int64_t s = ds.states();
  NpzMembers members;
  members["meta.json"] = metaToJson(ds.meta, !ds.scenes.empty()).dump(2);
  members["poses.npy"] = encodeNpy(makeArray(ds.poses, {ds.paths, s, kStateDim}));
  members["dense_reward.npy"] = encodeNpy(makeArray(ds.dense_reward, {ds.paths, s}));
  members["sparse_reward.npy"] = encodeNpy(makeArray(ds.sparse_reward, {ds.paths, s}));
  members["dense_return.npy"] = encodeNpy(makeArray(ds.dense_return, {ds.paths}));
  members["sparse_return.npy"] = encodeNpy(makeArray(ds.sparse_return, {ds.paths}));
  if (!ds.scenes.empty()) {
    nlohmann::json scenes = nlohmann::json::array();
    for (const auto& s : ds.scenes) scenes.push_back(scene::sceneJson(s));
    members["scenes.json"] = scenes.dump();
    members["scene_index.npy"] = encodeNpy(makeArray(ds.scene_index, {ds.paths}));
  }
  util::writeFileAtomically(path, encodeNpz(members));
}

Dataset readDataset(const std::string& path) {
  std::string bytes;
  try {
    bytes = util::readFile(path);
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
  return parseDataset(bytes, path);
}

namespace {

// The scenes of a version-2 set and each path's scene: whole numbers indexing them.
void readScenes(Dataset& ds, const NpzMembers&, const std::string& path, const std::string& scenes_json, const std::string& index_npy) {
  try {
    const nlohmann::json scenes = nlohmann::json::parse(scenes_json);
    if (!scenes.is_array() || scenes.empty()) throw FormatError(path + ": scenes.json: expected a non-empty list of scenes");
    for (const auto& s : scenes) ds.scenes.push_back(scene::sceneFromJson(s));
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path + ": scenes.json: " + e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const FormatError*>(&e) != nullptr) throw;
    throw FormatError(path + ": scenes.json: " + e.what());
  }
  const auto a = decodeNpy(index_npy, path + ": scene_index.npy");
  if (a.shape != std::vector<std::int64_t>{ds.paths}) throw FormatError(path + ": scene_index.npy: shape does not match poses.npy");
  ds.scene_index = toFloats(a, path + ": scene_index.npy");
  for (float k : ds.scene_index) {
    if (!(k >= 0) || k >= static_cast<float>(ds.scenes.size()) || k != std::floor(k)) {
      throw FormatError(path + ": scene_index.npy: " + std::to_string(k) + " is not the index of one of the " +
                        std::to_string(ds.scenes.size()) + " scenes");
    }
  }
}

}  // namespace

Dataset parseDataset(const std::string& bytes, const std::string& path) {
  const NpzMembers members = decodeNpz(bytes, path);
  const auto member = [&](const std::string& name) -> const std::string& {
    const auto it = members.find(name);
    if (it == members.end()) throw FormatError(path + ": missing member '" + name + "' (not an ompl_ddp data set?)");
    return it->second;
  };
  Dataset ds;
  ds.meta = metaFromJson(member("meta.json"), path);
  const auto poses = decodeNpy(member("poses.npy"), path + ": poses.npy");
  if (poses.shape.size() != 3 || poses.shape[1] != ds.states() || poses.shape[2] != kStateDim) {
    throw FormatError(path + ": poses.npy: expected shape (N, " + std::to_string(ds.states()) + ", 7)");
  }
  ds.paths = poses.shape[0];
  ds.poses = toFloats(poses, path + ": poses.npy");
  const auto load = [&](const std::string& name, std::vector<std::int64_t> shape) {
    const auto a = decodeNpy(member(name), path + ": " + name);
    if (a.shape != shape) throw FormatError(path + ": " + name + ": shape does not match poses.npy");
    return toFloats(a, path + ": " + name);
  };
  ds.dense_reward = load("dense_reward.npy", {ds.paths, ds.states()});
  ds.sparse_reward = load("sparse_reward.npy", {ds.paths, ds.states()});
  ds.dense_return = load("dense_return.npy", {ds.paths});
  ds.sparse_return = load("sparse_return.npy", {ds.paths});
  if (ds.meta.format_version == 2) readScenes(ds, members, path, member("scenes.json"), member("scene_index.npy"));
  for (float v : ds.poses) {
    if (!std::isfinite(v)) throw FormatError(path + ": poses.npy: holds a NaN or infinite value");
  }
  for (const auto* vec : {&ds.dense_return, &ds.sparse_return, &ds.dense_reward, &ds.sparse_reward}) {
    for (float v : *vec) {
      if (!std::isfinite(v) || v > 0.0f || v < -1e6f) throw FormatError(path + ": rewards or returns hold an invalid value (" + std::to_string(v) + ")");
    }
  }
  return ds;
}

DatasetStats computeStats(const Dataset& ds) {
  DatasetStats st;
  st.paths = ds.paths;
  if (ds.paths == 0) return st;
  std::int64_t hit = 0;
  std::int64_t states_hit = 0;
  double length = 0;
  const int s = ds.states();
  for (std::int64_t n = 0; n < ds.paths; ++n) {
    bool any = false;
    for (int t = 0; t < s; ++t) {
      if (ds.sparse_reward[static_cast<std::size_t>(n * s + t)] < 0) {
        any = true;
        ++states_hit;
      }
    }
    hit += any ? 1 : 0;
    length += (ds.pose(n, s - 1).position - ds.pose(n, 0).position).norm();
  }
  st.collision_fraction = static_cast<double>(hit) / static_cast<double>(ds.paths);
  st.state_collision_fraction = static_cast<double>(states_hit) / static_cast<double>(ds.paths * s);
  st.mean_length = length / static_cast<double>(ds.paths);
  std::vector<float> dense = ds.dense_return;
  std::sort(dense.begin(), dense.end());
  st.dense_return_min = dense.front();
  st.dense_return_max = dense.back();
  st.dense_return_median = dense[dense.size() / 2];
  const auto [smin, smax] = std::minmax_element(ds.sparse_return.begin(), ds.sparse_return.end());
  st.sparse_return_min = *smin;
  st.sparse_return_max = *smax;
  return st;
}

}  // namespace ompl_ddp::data
