#include "ompl_ddp/sampling/sampler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <tuple>
#include <utility>

#include "model/scene_features.h"
#include "model/torch_model.h"
#include "reverse_process.h"
#include "ompl_ddp/sampling/option_table.h"
#include "ompl_ddp/scene/reward.h"
#include "ompl_ddp/scene/shortest_path.h"
#include "ompl_ddp/util/format.h"

namespace ompl_ddp::sampling {

namespace {

struct StrategyName {
  Strategy strategy;
  const char* name;
};
constexpr StrategyName kStrategies[] = {{Strategy::CfgDense, "cfg-dense"},
                                        {Strategy::CfgSparse, "cfg-sparse"},
                                        {Strategy::Cg, "cg"},
                                        {Strategy::CfgDenseCg, "cfg-dense+cg"},
                                        {Strategy::CfgSparseCg, "cfg-sparse+cg"}};

// Largest batch of states (samples x (horizon + 1)) one reverse process may hold: the U-Net's
// activations for twice that many states (both guidance passes) stay near 1 GB.
constexpr std::int64_t kMaxBatchStates = 32768;

double elapsedMs(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

// SamplerOptions::retime: the states strictly between the last start state (index
// max(start_repeats, 1) - 1) and the first goal state (L - max(goal_repeats, 1)) are placed
// evenly along the polyline through those two and every state between them.
void retimeFreeStates(geometry::Path& path, int start_repeats, int goal_repeats) {
  const int L = static_cast<int>(path.size());
  const int lo = std::max(start_repeats, 1) - 1;
  const int hi = L - std::max(goal_repeats, 1);
  if (hi - lo < 2) return;
  const geometry::Path polyline(path.begin() + lo, path.begin() + hi + 1);
  const geometry::Path even = geometry::resampleEvenly(polyline, hi - lo + 1);
  for (int t = lo + 1; t < hi; ++t) path[static_cast<std::size_t>(t)] = even[static_cast<std::size_t>(t - lo)];
}

}  // namespace

const char* toString(Strategy s) {
  for (const auto& e : kStrategies) {
    if (e.strategy == s) return e.name;
  }
  return "?";
}

Strategy strategyFromString(const std::string& name) {
  std::string known;
  for (const auto& e : kStrategies) {
    if (name == e.name) return e.strategy;
    known += (known.empty() ? "" : ", ") + std::string(e.name);
  }
  throw std::invalid_argument("unknown strategy \"" + name + "\" (known: " + known + ")");
}

std::vector<Strategy> allStrategies() {
  std::vector<Strategy> out;
  for (const auto& e : kStrategies) out.push_back(e.strategy);
  return out;
}

scene::RewardType modelFor(Strategy s) {
  return (s == Strategy::CfgSparse || s == Strategy::CfgSparseCg) ? scene::RewardType::Sparse : scene::RewardType::Dense;
}

double defaultReturnCondition(scene::RewardType reward) { return reward == scene::RewardType::Dense ? -0.01 : 0.0; }

double collisionWeight(const SamplerOptions& o) {
  return o.cost_weight_collision.value_or(o.strategy == Strategy::Cg ? 3e-2 : 0.0);
}

double endEffectorWeight(const SamplerOptions& o) {
  switch (o.strategy) {
    case Strategy::Cg:
      return o.cost_weight_ee.value_or(1e-3);
    case Strategy::CfgDenseCg:
    case Strategy::CfgSparseCg:
      return o.cost_weight_ee.value_or(3e-5);
    default:
      return 0.0;
  }
}

void validate(const SamplerOptions& o) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  // Every number against its range in the table of options.
  const auto check = [&](const SamplerParameter& p, double v) {
    if (!std::isfinite(v)) bad(std::string(p.name) + " must be finite, got " + util::format("%g", v));
    if (v < p.low || v > p.high)
      bad(std::string(p.name) + " must be in [" + util::format("%g", p.low) + ", " + util::format("%g", p.high) + "], got " +
          util::format("%g", v));
  };
  for (const SamplerParameter& p : samplerParameters()) {
    if (const auto* f = std::get_if<int SamplerOptions::*>(&p.field)) check(p, o.**f);
    if (const auto* f = std::get_if<double SamplerOptions::*>(&p.field)) check(p, o.**f);
    if (const auto* f = std::get_if<std::optional<double> SamplerOptions::*>(&p.field)) {
      if (o.**f) check(p, *(o.**f));
    }
  }
  if (static_cast<std::int64_t>(o.samples) * (o.horizon + 1) > kMaxBatchStates) {
    bad("samples x (horizon + 1) = " + std::to_string(static_cast<std::int64_t>(o.samples) * (o.horizon + 1)) +
        " states exceeds the limit of " + std::to_string(kMaxBatchStates) + " per batch (memory); use fewer samples or a shorter horizon");
  }
  if (o.route_start && o.start_noise >= 1.0) {
    bad("route_start needs start_noise < 1 (the route is noised to step start_noise (K - 1); route_start off starts from pure noise), got start_noise " +
        util::format("%g", o.start_noise));
  }
  if (o.start_repeats + o.goal_repeats >= o.horizon + 1) {
    bad("start_repeats + goal_repeats = " + std::to_string(o.start_repeats + o.goal_repeats) +
        " leaves no free state in a path of horizon " + std::to_string(o.horizon) + " (" + std::to_string(o.horizon + 1) + " states)");
  }
}

std::string guidanceText(const SamplerOptions& o) {
  if (o.guidance_switch <= 0 || o.late_guidance_scale == o.guidance_scale) return util::format("w = %g", o.guidance_scale);
  return util::format("w = %g above %g of the chain, then %g", o.guidance_scale, o.guidance_switch, o.late_guidance_scale);
}

ModelSet ModelSet::loadDirectory(const std::string& dir, const std::string& device) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw model::CheckpointError(dir + ": model directory does not exist");
  ModelSet set;
  const auto load = [&](const char* file, scene::RewardType reward) -> std::shared_ptr<const model::DiffusionModel> {
    const std::string path = (fs::path(dir) / file).string();
    if (!fs::exists(path)) return nullptr;
    auto m = model::DiffusionModel::load(path, device);
    if (m->info().reward != reward) {
      throw model::CheckpointError(path + ": holds a " + std::string(scene::toString(m->info().reward)) +
                                   "-reward model, expected " + scene::toString(reward));
    }
    return m;
  };
  set.dense = load("dense.ckpt", scene::RewardType::Dense);
  set.sparse = load("sparse.ckpt", scene::RewardType::Sparse);
  if (!set.dense && !set.sparse) throw model::CheckpointError(dir + ": holds neither dense.ckpt nor sparse.ckpt");
  set.fast = load("fast.ckpt", scene::RewardType::Dense);
  return set;
}

ModelSet ModelSet::loadDirectory(const std::string& dir, const scene::Scene& scene, const std::string& device) {
  ModelSet set = loadDirectory(dir, device);
  if (set.dense) set.dense->checkScene(scene);
  if (set.sparse) set.sparse->checkScene(scene);
  if (set.fast) set.fast->checkScene(scene);
  return set;
}

bool ModelSet::anyScene() const {
  const auto any = [](const std::shared_ptr<const model::DiffusionModel>& m) {
    return !m || m->info().scene.scope == model::ModelScope::Workspace;
  };
  return (dense || sparse) && any(dense) && any(sparse);
}

const model::DiffusionModel& ModelSet::forStrategy(Strategy s, bool distilled) const {
  const bool sparse_needed = modelFor(s) == scene::RewardType::Sparse;
  if (distilled && !sparse_needed) {
    if (!fast) {
      throw model::CheckpointError(std::string("strategy ") + toString(s) +
                                   " with distilled needs fast.ckpt (ddp distill), which the model directory does not hold");
    }
    return *fast;
  }
  const auto& m = sparse_needed ? sparse : dense;
  if (!m) {
    throw model::CheckpointError(std::string("strategy ") + toString(s) + " needs " + (sparse_needed ? "sparse" : "dense") +
                                 ".ckpt, which the model directory does not hold");
  }
  return *m;
}

DiffusionSampler::DiffusionSampler(std::shared_ptr<const scene::CollisionWorld> world, ModelSet models)
    : world_(std::move(world)), models_(std::move(models)) {
  const auto grid = [&](const std::shared_ptr<const model::DiffusionModel>& m) -> std::shared_ptr<const scene::DistanceGrid> {
    if (!m || m->info().network.scene_input == model::SceneInput::None) return nullptr;
    return std::make_shared<const scene::DistanceGrid>(model::sceneGrid(*world_, m->info().network, m->info().normalizer));
  };
  dense_grid_ = grid(models_.dense);
  sparse_grid_ = grid(models_.sparse);
  fast_grid_ = grid(models_.fast);
}

const scene::DistanceGrid* DiffusionSampler::sceneGrid(const model::DiffusionModel& model) const {
  if (models_.dense.get() == &model) return dense_grid_.get();
  if (models_.sparse.get() == &model) return sparse_grid_.get();
  if (models_.fast.get() == &model) return fast_grid_.get();
  return nullptr;
}

namespace {

// The start and goal as the model sees them: the data's quaternions start with w >= 0 and stay
// on one hemisphere along a path.
std::pair<geometry::Pose, geometry::Pose> onOneHemisphere(geometry::Pose start, geometry::Pose goal) {
  if (start.orientation.w() < 0) start.orientation.coeffs() = -start.orientation.coeffs();
  if (goal.orientation.dot(start.orientation) < 0) goal.orientation.coeffs() = -goal.orientation.coeffs();
  return {start, goal};
}

// Denormalised paths inside the scene's workspace with unit quaternions, continuous in sign, and
// the pinned states set exactly (not through float32).
// With positions only (OrientationMode::Progress) the orientations are slerped from the start
// to the goal by arc-length progress.
std::vector<geometry::Path> decodePaths(const torch::Tensor& x, const model::Normalizer& normalizer, const geometry::Pose& start,
                                        const geometry::Pose& goal, int start_repeats, int goal_repeats, const scene::Scene& scene) {
  const torch::Tensor out = x.to(torch::kFloat64).contiguous();
  auto a = out.accessor<double, 3>();
  const int n = static_cast<int>(x.size(0));
  const int D = static_cast<int>(x.size(1));
  const int L = static_cast<int>(x.size(2));
  // Channels a positions-only model does not sample keep the start's values until decoded.
  const geometry::Vector7 fill = normalizer.normalize(geometry::toVector(start));
  std::vector<geometry::Path> paths;
  for (int b = 0; b < n; ++b) {
    geometry::Path path(static_cast<std::size_t>(L));
    for (int t = 0; t < L; ++t) {
      geometry::Vector7 v = fill;
      for (int ch = 0; ch < D; ++ch) v[ch] = a[b][ch][t];
      v = normalizer.denormalize(v);
      // A state outside the workspace is invalid whatever its clearance: the nearest point of
      // the workspace box instead (queries at a face otherwise fail on states a hair beyond it).
      v.head<3>() = v.head<3>().cwiseMax(scene.workspace_min).cwiseMin(scene.workspace_max);
      if (v.tail<4>().norm() < 1e-9) v.tail<4>() = geometry::toVector(t > 0 ? path[static_cast<std::size_t>(t - 1)] : start).tail<4>();
      path[static_cast<std::size_t>(t)] = geometry::fromVector(v);
    }
    for (int t = 0; t < start_repeats; ++t) path[static_cast<std::size_t>(t)] = start;
    for (int t = L - goal_repeats; t < L; ++t) path[static_cast<std::size_t>(t)] = goal;
    if (D == 3) geometry::orientByProgress(path, start.orientation, goal.orientation);
    geometry::makeHemisphereContinuous(path);
    paths.push_back(std::move(path));
  }
  return paths;
}

// Scores one decoded path, re-timing it first when asked (SamplerOptions::retime). Re-timed
// states lie on the sampled polyline, but a segment between two of them cuts the corner at a
// sampled state: a valid path whose re-timed version collides keeps the model's timing. The
// sampled path is scored only when the re-timed one is invalid.
PathMetrics scorePath(geometry::Path& path, const geometry::Pose& start, const geometry::Pose& goal,
                      const scene::CollisionWorld& world, const SamplerOptions& o) {
  const auto [model_goal_gap, model_start_gap] = endGaps(path, start, goal, o.start_repeats, o.goal_repeats);
  PathMetrics metrics;
  if (o.retime) {
    geometry::Path timed = path;
    retimeFreeStates(timed, o.start_repeats, o.goal_repeats);
    geometry::makeHemisphereContinuous(timed);
    metrics = evaluatePath(timed, start, goal, world, o.start_repeats, o.goal_repeats, o.margin);
    bool keep_model_timing = false;
    if (!metrics.valid) {
      const PathMetrics sampled = evaluatePath(path, start, goal, world, o.start_repeats, o.goal_repeats, o.margin);
      if (sampled.valid) {
        metrics = sampled;
        keep_model_timing = true;
      }
    }
    if (!keep_model_timing) {
      path = std::move(timed);
      metrics.retimed = true;
    }
  } else {
    metrics = evaluatePath(path, start, goal, world, o.start_repeats, o.goal_repeats, o.margin);
  }
  metrics.model_goal_gap = model_goal_gap;
  metrics.model_start_gap = model_start_gap;
  return metrics;
}

// SamplerOptions::steer: the fraction of each predicted clean path's states (n, D, L) in
// collision (minus the mean sparse reward), by their positions (the first three channels).
// Leaving the workspace is not counted: the early, blurred predictions spill over its faces
// wherever the path runs along one, which says nothing of the route.
std::vector<double> collidingFractions(const torch::Tensor& x0, const model::Normalizer& normalizer,
                                       const scene::CollisionWorld& world) {
  const torch::Tensor in = x0.to(torch::kFloat64).contiguous();
  auto a = in.accessor<double, 3>();
  std::vector<double> fractions;
  for (std::int64_t b = 0; b < in.size(0); ++b) {
    int colliding = 0;
    for (std::int64_t t = 0; t < in.size(2); ++t) {
      geometry::Vector7 v = geometry::Vector7::Zero();
      for (int ch = 0; ch < 3; ++ch) v[ch] = a[b][ch][t];
      if (world.inCollision(normalizer.denormalize(v).head<3>())) ++colliding;
    }
    fractions.push_back(static_cast<double>(colliding) / static_cast<double>(in.size(2)));
  }
  return fractions;
}

// The samples drawn again with weights exp(-steer f), f their predicted paths' colliding
// fractions (systematic resampling, one uniform draw from the sampler's stream): the indices of
// the samples kept.
torch::Tensor steerSamples(const std::vector<double>& colliding, double steer, at::Generator& gen) {
  const double fewest = *std::min_element(colliding.begin(), colliding.end());
  std::vector<double> weights;
  for (double f : colliding) weights.push_back(std::exp(-steer * (f - fewest)));
  const double u = torch::rand({1}, gen, torch::kFloat64).item<double>();
  return torch::tensor(systematicResample(weights, u), torch::kLong);
}

// Best-of-n: a valid path first, then the highest dense return (Diffuser's sort_by_values) or,
// with prefer_short, the shortest.
int selectBest(const std::vector<PathMetrics>& metrics, bool prefer_short) {
  int best = -1;
  for (int b = 0; b < static_cast<int>(metrics.size()); ++b) {
    const auto& mb = metrics[static_cast<std::size_t>(b)];
    if (best < 0) {
      best = b;
      continue;
    }
    const auto& cur = metrics[static_cast<std::size_t>(best)];
    const bool better = prefer_short ? mb.length < cur.length : mb.dense_return > cur.dense_return;
    if ((mb.valid && !cur.valid) || (mb.valid == cur.valid && better)) best = b;
  }
  return best;
}

}  // namespace

namespace {

// Adds the time since it was made to a field of the profile when it goes.
class Timed {
public:
  explicit Timed(double& into) : into_(into), since_(std::chrono::steady_clock::now()) {}
  ~Timed() { into_ += elapsedMs(since_); }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

private:
  double& into_;
  std::chrono::steady_clock::time_point since_;
};

// One call of the reverse process: what the steps share (Diffuser's p_sample_loop), and the
// paths x as they are denoised.
struct ReverseRun {
  const SamplerOptions& o;
  const model::DiffusionModel& m;
  const model::ModelInfo& info;
  const model::NoiseSchedule& sch;
  const scene::CollisionWorld& world;
  const scene::DistanceGrid* grid;
  torch::Device device;
  geometry::Pose start, goal;
  bool cfg;
  CostWeights weights;
  double condition;
  int n, D, L;
  at::Generator gen;
  Conditioning cond;
  std::vector<int> steps;
  torch::Tensor x, grid_tensor, scene_features, scene_code;
  SampleProfile profile;

  ReverseRun(const SamplerOptions& options, const model::DiffusionModel& model, const scene::CollisionWorld& w,
             const scene::DistanceGrid* g, const geometry::Pose& start_pose, const geometry::Pose& goal_pose)
      : o(options),
        m(model),
        info(model.info()),
        sch(model.schedule()),
        world(w),
        grid(g),
        device(model.impl().device),
        start(start_pose),
        goal(goal_pose),
        cfg(options.strategy != Strategy::Cg),
        weights{endEffectorWeight(options), collisionWeight(options),
                options.collision_margin},
        condition(options.return_condition.value_or(defaultReturnCondition(model.info().reward))),
        n(options.samples),
        D(model.info().network.state_dim),
        L(options.horizon + 1),
        gen(at::detail::createCPUGenerator(options.seed)) {
    Timed t(profile.setup_ms);
    cond = makeConditioning(info.normalizer.normalize(geometry::toVector(start)), info.normalizer.normalize(geometry::toVector(goal)),
                            D, L, o.start_repeats, o.goal_repeats);
    x = torch::randn({n, D, L}, gen, torch::kFloat32);
    steps = sch.stridedSteps(std::min(o.steps, sch.steps()));
    if (o.start_noise < 1.0) {
      const int k0 = static_cast<int>(std::lround(o.start_noise * (sch.steps() - 1)));
      steps = sch.stridedSteps(std::min(o.steps, k0 + 1), k0);
      const double ab = sch.alphaBar(k0);
      const torch::Tensor warm = o.route_start ? routeSegment() : straightSegment(cond, o.start_repeats, o.goal_repeats);
      x = std::sqrt(ab) * warm + std::sqrt(1.0 - ab) * x;
    }
    x = applyConditioning(x, cond);
    // A model with scene input reads the scene at its own last estimate of the paths; none yet.
    if (grid) {
      grid_tensor = model::sceneGridTensor(*grid).unsqueeze(0);
      scene_features = torch::zeros({n, info.network.sceneChannels(), L});
      if (info.network.sceneCodeSize() > 0) scene_code = model::sceneCode(grid_tensor, info.network.scene_distance_scale);
    }
  }

  // SamplerOptions::route_start: the pinned states of cond with the free ones spread evenly
  // along a route through the scene, orientations slerped by progress. The route keeps
  // route_clearance beyond the margin the paths must keep where start and goal allow it, else
  // the margin, else it only avoids the obstacles; the straight segment when there is none. A
  // model with scene input finds it on its distance grid (scene::gridRoute, milliseconds), the
  // others (and a route the grid misses, through a gap narrower than its spacing) by
  // scene::shortestPath with FCL (tens of milliseconds).
  torch::Tensor routeSegment() const {
    std::vector<double> keeps{o.margin + o.route_clearance};
    if (o.route_clearance > 0) keeps.push_back(o.margin);
    if (o.margin > 0) keeps.push_back(0.0);
    std::vector<Eigen::Vector3d> route;
    for (const double keep : keeps) {
      if (!route.empty()) break;
      if (grid) {
        route = scene::gridRoute(*grid, world, start.position, goal.position, keep);
      } else if (keep > 0) {
        scene::Scene wide = world.scene();
        wide.end_effector_radius += keep;
        route = scene::shortestPath(scene::CollisionWorld(wide), start.position, goal.position);
      }
    }
    if (route.size() < 2) route = scene::shortestPath(world, start.position, goal.position);
    if (route.size() < 2) return straightSegment(cond, o.start_repeats, o.goal_repeats);
    geometry::Path polyline;
    for (const Eigen::Vector3d& p : route) polyline.emplace_back(p, start.orientation);
    geometry::orientByProgress(polyline, start.orientation, goal.orientation);
    const int first = o.start_repeats - 1, last = L - o.goal_repeats;
    const geometry::Path even = geometry::resampleEvenly(polyline, last - first + 1);
    torch::Tensor out = cond.values.clone();
    auto a = out.accessor<float, 3>();
    for (int t = first; t <= last; ++t) {
      const geometry::Vector7 v = info.normalizer.normalize(geometry::toVector(even[static_cast<std::size_t>(t - first)]));
      for (int ch = 0; ch < D; ++ch) a[0][ch][t] = static_cast<float>(v[ch]);
    }
    // The pinned states beyond first and last keep cond's values, as straightSegment's do.
    return out;
  }

  // The network's (guided) prediction at step k, and the scene features of its estimate.
  torch::Tensor predict(int k, double w, bool want_clean, torch::Tensor& predicted_clean) {
    torch::Tensor prediction;
    {
      Timed t(profile.network_ms);
      prediction = guidedPrediction(*m.impl().net, device, x, cond.mask, k, condition, w, cfg, scene_features, scene_code);
      ++profile.network_passes;
      profile.network_paths += guidedBatch(n, w, cfg);
    }
    if (want_clean || grid) {
      Timed t(profile.update_ms);
      predicted_clean = applyConditioning(predictedClean(sch, info.train.prediction, x, prediction, k), cond);
    }
    if (grid) {
      Timed t(profile.scene_features_ms);
      scene_features = model::sceneFeatures(grid_tensor, predicted_clean.clamp(-1.0, 1.0), torch::ones({n, 1}),
                                            info.network.scene_distance_scale);
    }
    return prediction;
  }

  // x from step k to k_prev: the strided update, cost guidance, its noise, the known states.
  void update(const torch::Tensor& prediction, int k, int k_prev) {
    double sigma = 0;
    torch::Tensor mean;
    {
      Timed t(profile.update_ms);
      mean = reverseMean(sch, info.train.prediction, x, prediction, k, k_prev, o.eta, sigma);
    }
    if (weights.end_effector > 0 || weights.collision > 0) {
      Timed t(profile.cost_guidance_ms);
      mean = costGuidanceStep(mean, info.normalizer, goal, weights, world, static_cast<double>(k - k_prev));
    }
    Timed t(profile.update_ms);
    if (sigma > 0) mean = mean + sigma * torch::randn({n, D, L}, gen, torch::kFloat32);
    x = applyConditioning(mean, cond);
  }

  // Denoising step i, with harmonizing (RePaint's resampling, Lugmayr et al. 2022: the step is
  // taken, noised back to k and taken again, `harmonize` more times, so the free states settle
  // against the pinned ones) and particle resampling after it.
  void step(std::size_t i) {
    const int k = steps[i];
    const int k_prev = i + 1 < steps.size() ? steps[i + 1] : -1;
    const int repeats = k_prev >= 0 ? o.harmonize : 0;
    const double w = k < o.guidance_switch * (sch.steps() - 1) ? o.late_guidance_scale : o.guidance_scale;
    // Not after the last two steps: the last adds no noise, so copies made before it would stay copies.
    const bool steer = o.steer > 0 && i + 2 < steps.size();
    torch::Tensor predicted_clean;
    for (int r = 0; r <= repeats; ++r) {
      const torch::Tensor prediction = predict(k, w, steer && r == repeats, predicted_clean);
      update(prediction, k, k_prev);
      if (r < repeats) {
        Timed t(profile.update_ms);
        const double back = sch.alphaBar(k) / sch.alphaBar(k_prev);
        x = applyConditioning(std::sqrt(back) * x + std::sqrt(1.0 - back) * torch::randn({n, D, L}, gen, torch::kFloat32), cond);
      }
    }
    if (steer) {
      Timed t(profile.steering_ms);
      const torch::Tensor kept = steerSamples(collidingFractions(predicted_clean, info.normalizer, world), o.steer, gen);
      x = x.index_select(0, kept);
      if (grid) scene_features = scene_features.index_select(0, kept);
    }
  }
};

}  // namespace

SampleResult DiffusionSampler::sample(const geometry::Pose& start_in, const geometry::Pose& goal_in,
                                      const SamplerOptions& o, const std::function<bool()>& stop) const {
  validate(o);
  const auto t_start = std::chrono::steady_clock::now();
  const model::DiffusionModel& m = models_.forStrategy(o.strategy, o.distilled);
  const auto [start, goal] = onOneHemisphere(start_in, goal_in);
  torch::InferenceMode inference;
  ReverseRun run(o, m, *world_, sceneGrid(m), start, goal);
  SampleResult result;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    if (stop && stop()) {
      result.stopped = true;
      result.steps_done = static_cast<int>(i);
      result.denoise_ms = result.total_ms = elapsedMs(t_start);
      result.profile = run.profile;
      return result;
    }
    run.step(i);
    result.steps_done = static_cast<int>(i + 1);
  }
  result.denoise_ms = elapsedMs(t_start);
  {
    Timed t(run.profile.decode_ms);
    result.paths = decodePaths(run.x, m.info().normalizer, start, goal, o.start_repeats, o.goal_repeats, world_->scene());
  }
  {
    Timed t(run.profile.scoring_ms);
    for (auto& path : result.paths) result.metrics.push_back(scorePath(path, start, goal, *world_, o));
    result.best = selectBest(result.metrics, o.prefer_short);
  }
  result.profile = run.profile;
  result.total_ms = elapsedMs(t_start);
  return result;
}

}  // namespace ompl_ddp::sampling
