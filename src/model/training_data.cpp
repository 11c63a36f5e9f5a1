// The training data in tensors and the batches drawn from it: the straight lines of a data set,
// normalised, with their rewards; each batch a draw of lines, noise levels and pauses.
#include "training_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ompl_ddp/scene/world.h"
#include "scene_features.h"

namespace ompl_ddp::model {

TrainingData prepareTrainingData(const data::Dataset& ds, const Normalizer& norm, scene::RewardType reward, double scale,
                                 int state_dim, double sparse_margin) {
  const std::int64_t n = ds.paths;
  const int L = ds.states();
  torch::Tensor x = torch::from_blob(const_cast<float*>(ds.poses.data()), {n, L, 7}, torch::kFloat32).clone();
  torch::Tensor offset = torch::empty({7});
  torch::Tensor s = torch::empty({7});
  for (int k = 0; k < 7; ++k) {
    offset[k] = norm.offset[k];
    s[k] = norm.scale[k];
  }
  x = ((x - offset) / s).narrow(2, 0, state_dim).permute({0, 2, 1}).contiguous();
  const auto& r = reward == scene::RewardType::Dense ? ds.dense_reward : ds.sparse_reward;
  torch::Tensor rewards = torch::from_blob(const_cast<float*>(r.data()), {n, L}, torch::kFloat32).clone();
  if (reward == scene::RewardType::Sparse && sparse_margin > 0) {
    // d < margin  <=>  -exp(-a d) < -exp(-a margin); a collision's dense reward is -1, below both.
    const torch::Tensor dense = torch::from_blob(const_cast<float*>(ds.dense_reward.data()), {n, L}, torch::kFloat32);
    const double threshold = scene::denseReward(sparse_margin);
    rewards = torch::where(dense < threshold, torch::full_like(rewards, -1.0), torch::zeros_like(rewards));
  }
  torch::Tensor discounts = torch::pow(torch::full({1, L}, ds.meta.gamma, torch::kFloat64), torch::arange(L).view({1, L})).to(torch::kFloat32);
  return {x, rewards, discounts, scale, reward == scene::RewardType::Dense, {}, {}, {}};
}

// Paths of the batch, some with a pause at one end or both. The line runs from state a (the
// last start state: s - 1 with a start pause, else 0) to state e (the first goal state: L - g - p
// with a goal pause of g known and p free states, else L - 1): source state index along the
// stored line u(t) = (from + clamp((t - a) / (e - a), 0, 1) (to - from)) (L - 1), where [from, to]
// is the part of the line taken (all of it: [0, 1]). States between stored ones are interpolated
// (positions exactly, quaternions by normalised lerp of neighbours a few degrees apart), and so
// are the rewards (dense linearly, sparse by the worse neighbour), from which the condition
// (the scaled discounted return of the paused path) is recomputed.
std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> pausedBatch(const TrainingData& td, const torch::Tensor& idx,
                                                                  const torch::Tensor& start_pause,
                                                                  const torch::Tensor& goal_pause, const torch::Tensor& s,
                                                                  const torch::Tensor& g, const torch::Tensor& free_pause,
                                                                  const torch::Tensor& free_pause_start,
                                                                  const torch::Tensor& part_from,
                                                                  const torch::Tensor& part_to) {
  const std::int64_t B = idx.size(0);
  const std::int64_t L = td.x0.size(2);
  const torch::Tensor x0 = td.x0.index_select(0, idx);
  const torch::Tensor r0 = td.rewards.index_select(0, idx);
  const torch::Tensor t = torch::arange(L, torch::kFloat32).view({1, L}).expand({B, L});
  const double last = static_cast<double>(L - 1);
  const torch::Tensor q = free_pause_start.defined() ? free_pause_start : torch::zeros_like(s);
  const torch::Tensor first = torch::where(start_pause, s - 1 + q, torch::zeros_like(s)).to(torch::kFloat32);
  const torch::Tensor p = free_pause.defined() ? free_pause : torch::zeros_like(g);
  const torch::Tensor end = torch::where(goal_pause, L - g - p, torch::full_like(g, L - 1)).to(torch::kFloat32);
  const torch::Tensor from = part_from.defined() ? part_from.to(torch::kFloat32) : torch::zeros({B, 1});
  const torch::Tensor to = part_to.defined() ? part_to.to(torch::kFloat32) : torch::ones({B, 1});
  const torch::Tensor u = ((from + ((t - first) / (end - first)).clamp(0.0, 1.0) * (to - from)) * last).clamp(0.0, last);
  const torch::Tensor i0 = u.floor().to(torch::kLong).clamp(0, L - 1);
  const torch::Tensor i1 = (i0 + 1).clamp_max(L - 1);
  const torch::Tensor f = u - i0.to(torch::kFloat32);
  const std::int64_t D = x0.size(1);
  const auto e = [&](const torch::Tensor& i) { return i.unsqueeze(1).expand({B, D, L}); };
  torch::Tensor x = x0.gather(2, e(i0)) * (1 - f).unsqueeze(1) + x0.gather(2, e(i1)) * f.unsqueeze(1);
  if (D == 7) {
    const torch::Tensor q = x.narrow(1, 3, 4);
    x = torch::cat({x.narrow(1, 0, 3), q / q.norm(2, 1, true).clamp_min(1e-8)}, 1);
  }
  const torch::Tensor ra = r0.gather(1, i0);
  const torch::Tensor rb = r0.gather(1, i1);
  const torch::Tensor r = td.dense ? ra * (1 - f) + rb * f : torch::where(f > 0, torch::minimum(ra, rb), ra);
  const torch::Tensor cond = (r * td.discounts).sum(1, true) / td.return_scale;
  const torch::Tensor pos = torch::arange(L).view({1, 1, L});
  const torch::Tensor known = (start_pause.unsqueeze(2) & (pos < s.unsqueeze(2))) | (goal_pause.unsqueeze(2) & (pos >= L - g.unsqueeze(2)));
  return {x, cond, known};
}

namespace {

// The paused paths and parts of lines of a batch (TrainConfig's pauses), from the rows idx.
void drawPausedPaths(TrainingBatch& batch, const TrainingData& td, const TrainConfig& c, const torch::Tensor& idx, at::Generator& gen) {
  const int B = c.batch;
  // A fraction of the batch is trained with a known end: the path pauses at its start for s
  // states or at its goal for g states (the line re-spaced over the other states), as the
  // sampler pins repeated start and goal states; the paused states are marked known. Of
  // those, the fraction pause_both pauses at both ends.
  const torch::Tensor use = torch::rand({B, 1}, gen) < c.inpaint_prob;
  const torch::Tensor at_start = torch::rand({B, 1}, gen) < 0.5;
  const torch::Tensor s = torch::randint(1, c.max_inpaint + 1, {B, 1}, gen, torch::kLong);
  const torch::Tensor g = torch::randint(1, c.max_inpaint + 1, {B, 1}, gen, torch::kLong);
  // The draws below happen only when their option is on, so that a run without it keeps the
  // random stream it always had.
  const torch::Tensor both = c.pause_both > 0 ? torch::rand({B, 1}, gen) < c.pause_both : torch::zeros({B, 1}, torch::kBool);
  const torch::Tensor free_pause = c.max_free_pause > 0 ? torch::randint(0, c.max_free_pause + 1, {B, 1}, gen, torch::kLong)
                                                        : torch::zeros({B, 1}, torch::kLong);
  const torch::Tensor free_pause_start = c.max_free_pause_start > 0
                                             ? torch::randint(0, c.max_free_pause_start + 1, {B, 1}, gen, torch::kLong)
                                             : torch::zeros({B, 1}, torch::kLong);
  // A fraction of the paths are a random part of their line (at least min_part of it), a
  // shorter line at a slower pace.
  torch::Tensor part_from, part_to;
  if (c.part_prob > 0) {
    const torch::Tensor cut = torch::rand({B, 1}, gen) < c.part_prob;
    const torch::Tensor span = torch::where(cut, c.min_part + (1.0 - c.min_part) * torch::rand({B, 1}, gen), torch::ones({B, 1}));
    part_from = torch::rand({B, 1}, gen) * (1.0 - span);
    part_to = part_from + span;
  }
  std::tie(batch.x0, batch.condition, batch.known) = pausedBatch(td, idx, use & (at_start | both), use & (~at_start | both), s, g,
                                                                 free_pause, free_pause_start, part_from, part_to);
}

}  // namespace

TrainingBatch drawBatch(const TrainingData& td, const TrainConfig& c, at::Generator& gen) {
  const int B = c.batch;
  const std::int64_t n = td.x0.size(0);
  const std::int64_t L = td.x0.size(2);
  TrainingBatch batch;
  // The order of the draws is the random stream of every shipped model: keep it.
  const torch::Tensor idx = torch::randint(n, {B}, gen, torch::kLong);
  batch.level = torch::randint(c.diffusion_steps, {B}, gen, torch::kLong);
  batch.noise = torch::randn({B, td.x0.size(1), L}, gen, torch::kFloat32);
  batch.keep_condition = (torch::rand({B, 1}, gen) >= c.cond_dropout).to(torch::kFloat32);
  if (c.known_ends > 0) {
    // The data's paths as they are, their ends known (TrainConfig::known_ends).
    batch.x0 = td.x0.index_select(0, idx);
    batch.condition = (td.rewards.index_select(0, idx) * td.discounts).sum(1, true) / td.return_scale;
    const torch::Tensor pos = torch::arange(L).view({1, 1, L});
    batch.known = ((pos < c.known_ends) | (pos >= L - c.known_ends)).expand({B, 1, L});
  } else {
    drawPausedPaths(batch, td, c, idx, gen);
  }
  if (td.scene_of.defined()) {
    batch.scene = td.scene_of.index_select(0, idx);
    // Self-conditioning: half the paths are trained with features read at the network's own
    // estimate of them, half with none (the sampler's first step).
    batch.use_estimate = (torch::rand({B, 1}, gen) < 0.5).to(torch::kFloat32);
  }
  return batch;
}

torch::Tensor stateWeights(const torch::Tensor& known, double end_weight) {
  const torch::Tensor free = 1.0 - known.to(torch::kFloat32);
  if (end_weight == 0.0) return free;
  const std::int64_t B = known.size(0), L = known.size(2);
  const torch::Tensor k = known.select(1, 0).contiguous();
  const auto ka = k.accessor<bool, 2>();
  torch::Tensor w = torch::ones({B, 1, L});
  auto wa = w.accessor<float, 3>();
  constexpr double kWidth = 4.0;  // states
  for (std::int64_t b = 0; b < B; ++b) {
    std::vector<std::int64_t> distance(static_cast<std::size_t>(L), L + 1);
    for (std::int64_t t = 0, last = -L - 1; t < L; ++t) {
      if (ka[b][t]) last = t;
      distance[static_cast<std::size_t>(t)] = t - last;
    }
    for (std::int64_t t = L - 1, next = 2 * L + 1; t >= 0; --t) {
      if (ka[b][t]) next = t;
      distance[static_cast<std::size_t>(t)] = std::min(distance[static_cast<std::size_t>(t)], next - t);
    }
    for (std::int64_t t = 0; t < L; ++t) {
      const std::int64_t d = distance[static_cast<std::size_t>(t)];
      wa[b][0][t] = d == 0 ? 0.0F : d > L ? 1.0F : static_cast<float>(1.0 + end_weight * std::exp(-(d - 1) / kWidth));
    }
  }
  return w;
}

std::int64_t availableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  long long kb = 0;
  for (std::string line; std::getline(in, line);) {
    if (std::sscanf(line.c_str(), "MemAvailable: %lld kB", &kb) == 1) return static_cast<std::int64_t>(kb) * 1024;
  }
  return -1;
}

void checkSceneGridMemory(std::int64_t scenes, std::int64_t bytes_per_scene, std::int64_t available) {
  if (available < 0) return;
  const double need = static_cast<double>(scenes) * static_cast<double>(bytes_per_scene);
  if (need <= 0.8 * static_cast<double>(available)) return;
  char text[320];
  std::snprintf(text, sizeof text,
                "the scene grids of %lld scenes need %.1f GB (%.2f MB a scene), more than 80 %% of the %.1f GB of memory "
                "available: train on fewer scenes (ddp generate --scenes random:N) or a coarser --scene-resolution",
                static_cast<long long>(scenes), need / 1e9, static_cast<double>(bytes_per_scene) / 1e6,
                static_cast<double>(available) / 1e9);
  throw std::runtime_error(text);
}

void attachSceneGrids(TrainingData& td, const data::Dataset& ds, const NetworkConfig& network, const Normalizer& norm) {
  if (ds.scenes.empty()) {
    throw std::invalid_argument("scene input \"" + std::string(toString(network.scene_input)) + "\" needs a data set of many scenes " +
                                "(ddp generate --scenes random:N); scene '" + ds.meta.scene_name + "' is one");
  }
  // Filled one scene at a time: stacking a list of them needed twice their memory (0.53 MB a
  // scene's grid: 20 000 scenes were killed at 21 GB when they were stacked).
  for (std::size_t i = 0; i < ds.scenes.size(); ++i) {
    const scene::CollisionWorld world(ds.scenes[i]);
    const torch::Tensor grid = sceneGridTensor(sceneGrid(world, network, norm));
    if (i == 0) {
      checkSceneGridMemory(static_cast<std::int64_t>(ds.scenes.size()), grid.numel() * static_cast<std::int64_t>(sizeof(float)),
                           availableMemoryBytes());
      std::vector<std::int64_t> shape{static_cast<std::int64_t>(ds.scenes.size())};
      shape.insert(shape.end(), grid.sizes().begin(), grid.sizes().end());
      td.grids = torch::empty(shape, grid.options());
    }
    td.grids[static_cast<std::int64_t>(i)].copy_(grid);
  }
  if (network.sceneCodeSize() > 0) td.codes = sceneCode(td.grids, network.scene_distance_scale);
  td.scene_of = torch::from_blob(const_cast<float*>(ds.scene_index.data()), {ds.paths}, torch::kFloat32).to(torch::kLong);
}

}  // namespace ompl_ddp::model
