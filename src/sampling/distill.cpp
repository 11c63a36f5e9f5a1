#include "ompl_ddp/sampling/distill.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/geometry/random.h"
#include "ompl_ddp/scene/random_scenes.h"
#include "ompl_ddp/sampling/quality.h"
#include "ompl_ddp/util/progress.h"

namespace ompl_ddp::sampling {

namespace {

// Half crossing queries, half two free poses anywhere (most of them joined by a free straight
// line): the student sees detours and the paths that need none.
std::vector<scene::Query> teacherQueries(const scene::CollisionWorld& world, int count, std::uint64_t seed) {
  std::vector<scene::Query> queries = crossingQueries(world, count / 2, seed, true);
  geometry::Random rng(seed + 1);
  const scene::Scene& s = world.scene();
  while (static_cast<int>(queries.size()) < count) {
    const Eigen::Vector3d a = rng.uniformIn(s.workspace_min, s.workspace_max);
    const Eigen::Vector3d b = rng.uniformIn(s.workspace_min, s.workspace_max);
    if (!world.isValid(a) || !world.isValid(b) || (a - b).norm() < 0.05) continue;
    const bool turn = queries.size() % 2 == 1;
    queries.push_back({"", geometry::Pose(a, turn ? rng.rotation() : s.default_orientation),
                       geometry::Pose(b, turn ? rng.rotation() : s.default_orientation)});
  }
  return queries;
}

// The teacher's valid paths over the queries, `count` a scene split over the scenes (scene k's
// queries from seed query_seed + 2k; one scene: query_seed): of each batch, those within
// keep_within of its shortest valid one (every valid one by default, not only the best), and
// the scene of each.
std::vector<geometry::Path> teacherPaths(const DistillOptions& o, const std::vector<scene::Scene>& scenes, std::vector<int>& scene_of,
                                         double& seconds) {
  ModelSet teacher;
  teacher.dense = model::DiffusionModel::load(o.teacher);
  std::vector<geometry::Path> paths;
  util::ProgressBar bar("teacher", o.queries, "queries", o.progress);
  const auto t0 = std::chrono::steady_clock::now();
  SamplerOptions so = o.teacher_options;
  const int n = static_cast<int>(scenes.size());
  std::int64_t i = 0;
  for (int k = 0; k < n; ++k) {
    teacher.dense->checkScene(scenes[static_cast<std::size_t>(k)]);
    const auto world = std::make_shared<const scene::CollisionWorld>(scenes[static_cast<std::size_t>(k)]);
    const DiffusionSampler sampler(world, teacher);
    const int count = o.queries / n + (k < o.queries % n ? 1 : 0);
    for (const scene::Query& q : teacherQueries(*world, count, o.query_seed + 2 * static_cast<std::uint64_t>(k))) {
      so.seed = o.query_seed * 100000 + static_cast<std::uint64_t>(i);
      const SampleResult r = sampler.sample(q.start, q.goal, so);
      double shortest = std::numeric_limits<double>::infinity();
      for (const PathMetrics& m : r.metrics) {
        if (m.valid) shortest = std::min(shortest, m.length);
      }
      for (std::size_t b = 0; b < r.paths.size(); ++b) {
        if (r.metrics[b].valid && r.metrics[b].length <= (1.0 + o.keep_within) * shortest) {
          paths.push_back(r.paths[b]);
          scene_of.push_back(k);
        }
      }
      bar.update(++i, std::to_string(paths.size()) + " paths");
    }
  }
  bar.finish(std::to_string(paths.size()) + " paths");
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return paths;
}

}  // namespace

DistillReport distill(const DistillOptions& o) {
  if (!(o.keep_within >= 0)) throw std::invalid_argument("distill: --keep-within must be >= 0");
  if (o.queries < 2) throw std::invalid_argument("distill: --queries must be >= 2, got " + std::to_string(o.queries));
  if (o.teacher_options.strategy != Strategy::CfgDense) throw std::invalid_argument("distill: the teacher samples with cfg-dense");
  if (o.teacher_options.start_repeats != o.teacher_options.goal_repeats) {
    throw std::invalid_argument("distill: the teacher pins as many states at each end (start_repeats = goal_repeats)");
  }
  validate(o.teacher_options);
  if (o.scene_file.empty() == o.scenes.empty()) throw std::invalid_argument("distill: give a scene file or random scenes (--scene or --scenes)");
  const std::vector<scene::Scene> scenes =
      o.scenes.empty() ? std::vector<scene::Scene>{scene::loadScene(o.scene_file)} : scene::randomScenes(scene::randomSceneCount(o.scenes), o.scene_seed);
  if (scenes.empty()) throw std::invalid_argument("distill: --scenes \"" + o.scenes + "\": expected random:N");
  if (o.queries < 2 * static_cast<int>(scenes.size())) {
    throw std::invalid_argument("distill: --queries " + std::to_string(o.queries) + " for " + std::to_string(scenes.size()) +
                                " scenes: give at least 2 a scene");
  }
  DistillReport report;
  report.queries = o.queries;
  const std::string data = o.out + ".paths.npz";
  if (std::filesystem::exists(data)) {
    report.reused_paths = true;
    report.paths = static_cast<int>(data::readDataset(data).paths);
  } else {
    std::vector<int> scene_of;
    const std::vector<geometry::Path> paths = teacherPaths(o, scenes, scene_of, report.teacher_seconds);
    if (paths.empty()) throw std::invalid_argument("distill: the teacher found no valid path in " + std::to_string(o.queries) + " queries");
    report.paths = static_cast<int>(paths.size());
    data::writeDataset(o.scenes.empty() ? data::pathDataset(paths, scenes.front(), o.query_seed)
                                        : data::pathDataset(paths, scene_of, scenes, o.scenes + "@" + std::to_string(o.scene_seed), o.query_seed),
                       data);
  }
  // The student: the teacher's network and recipe, its weights to start from, the paths as
  // they are with their pinned ends known.
  const model::ModelInfo teacher = model::readModelInfo(o.teacher);
  model::TrainOptions t;
  t.data = data;
  t.reward = scene::RewardType::Dense;
  t.out = o.out;
  t.steps = o.steps;
  t.resume = o.resume;
  t.network = teacher.network;
  t.network.end_input = o.end_input;
  t.orientation = teacher.orientation;
  t.train = teacher.train;
  t.train.known_ends = o.teacher_options.start_repeats;
  t.train.end_weight = o.end_weight;
  t.checkpoint_every = o.checkpoint_every;
  t.init = o.teacher;
  t.progress = o.progress;
  t.command = o.command;
  report.train = model::train(t);
  return report;
}

}  // namespace ompl_ddp::sampling
