// Latency of one diffusion planning query with the shipped models: n = 5 paths, horizon 128,
// guidance on, for each strategy, with the default (strided) step count and with the full
// 200-step DDPM; cfg-dense also without the particle resampling (steer:0), the paper's sampler,
// with guidance only above the switch (late_w:1) and without guidance at fewer steps (the
// preset fast), with the preset distilled where the directory holds fast.ckpt; cfg-dense's cost
// against the horizon (32-256) and the samples (1-32). Each query reports its network passes,
// the paths through the network, the FLOPs of those passes (model::DiffusionModel::flopsPerPath)
// and the GFLOP/s they ran at in the network's own time; peak/ measures this machine's float32
// matrix product and the Eq-Net's convolution through libtorch, the ceiling those GFLOP/s are a
// fraction of (docs/SPEED.md); encoding/ the general model's scene encoding of a validity
// checker and route/ the route its preset starts from (docs/GENERAL.md); with
// OMPL_DDP_MODELS=models/general, query/cfg-dense/general and /general-fast.
// Run: build/benchmarks/bench_sampler [--benchmark_repetitions=5] [--benchmark_filter=query/]
// Environment: OMPL_DDP_MODELS (default models/scn1), OMPL_DDP_SCENE (default config/scenes/scn1.yaml).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include <ompl/base/spaces/SE3StateSpace.h>

#include "ompl_ddp/model/compute.h"
#include "ompl_ddp/planner/validity_scene.h"
#include "ompl_ddp/scene/distance_grid.h"
#include "ompl_ddp/scene/shortest_path.h"
#include "ompl_ddp/sampling/option_table.h"
#include "ompl_ddp/sampling/sampler.h"

namespace {

using namespace ompl_ddp;

struct Setup {
  scene::Scene scene;
  std::shared_ptr<sampling::DiffusionSampler> sampler;
};

const Setup& setup() {
  static const Setup s = [] {
    const char* models = std::getenv("OMPL_DDP_MODELS");
    const char* scene_file = std::getenv("OMPL_DDP_SCENE");
    Setup out;
    out.scene = scene::loadScene(scene_file ? scene_file : OMPL_DDP_SOURCE_DIR "/config/scenes/scn1.yaml");
    const auto world = std::make_shared<const scene::CollisionWorld>(out.scene);
    out.sampler = std::make_shared<sampling::DiffusionSampler>(
        world, sampling::ModelSet::loadDirectory(models ? models : OMPL_DDP_SOURCE_DIR "/models/scn1", out.scene));
    return out;
  }();
  return s;
}

struct Query {
  sampling::Strategy strategy{sampling::Strategy::CfgDense};
  int steps{0};          // 0: the options' own
  double steer{-1};      // < 0: the options' own
  double late_w{-1};     // < 0: the options' own
  int horizon{128};
  int samples{5};
  const char* preset{"default"};
  int harmonize{-1};     // < 0: the options' own
};

void planQuery(benchmark::State& state, Query q) {
  const Setup& s = setup();
  const auto& query = s.scene.queries.at(0);
  sampling::SamplerOptions o = sampling::samplerPreset(q.preset).options;
  o.strategy = q.strategy;
  o.horizon = q.horizon;
  o.samples = q.samples;
  if (q.steps > 0) o.steps = q.steps;
  if (q.steer >= 0) o.steer = q.steer;
  if (q.late_w >= 0) o.late_guidance_scale = q.late_w;
  if (q.harmonize >= 0) o.harmonize = q.harmonize;
  std::uint64_t seed = 0;
  int valid = 0, total = 0;
  double passes = 0, paths = 0, seconds = 0;
  for (auto _ : state) {
    o.seed = seed++;
    const auto r = s.sampler->sample(query.start, query.goal, o);
    valid += r.metrics[static_cast<std::size_t>(r.best)].valid ? 1 : 0;
    ++total;
    passes += r.profile.network_passes;
    paths += static_cast<double>(r.profile.network_paths);
    seconds += 1e-3 * r.profile.network_ms;
    benchmark::DoNotOptimize(r.best);
  }
  const double n = std::max(1, total);
  const double flops = paths / n * s.sampler->models().forStrategy(o.strategy, o.distilled).flopsPerPath(o.horizon + 1);
  state.counters["valid"] = valid / n;
  state.counters["steps"] = std::min(o.steps, 200);
  state.counters["passes"] = passes / n;
  state.counters["net_paths"] = paths / n;
  state.counters["GFLOP"] = flops * 1e-9;
  state.counters["net_GFLOP/s"] = flops * 1e-9 / std::max(seconds / n, 1e-12);  // in the network's own time
}

// This machine's float32 ceiling through libtorch: a 1024 x 1024 matrix product, and the
// Eq-Net's own layer (64 channels, kernel 5) over 10 paths of 129 states and over 64 paths of
// 1024 states.
void peakMatmul(benchmark::State& state) {
  double g = 0;
  for (auto _ : state) g = model::measureMatmulGflops(1024, 5);
  state.counters["GFLOP/s"] = g;
}

void peakConv(benchmark::State& state) {
  double g = 0;
  const int batch = static_cast<int>(state.range(0)), length = static_cast<int>(state.range(1));
  for (auto _ : state) g = model::measureConv1dGflops(batch, 64, length, 5, 5);
  state.counters["GFLOP/s"] = g;
}

// The general model's scene encoding, once per problem (docs/GENERAL.md): the scene read from
// a validity checker (a lambda's block and ball) on the model's 1 cm grid, then its distance
// grid from the FCL world of those boxes.
std::shared_ptr<ompl::base::SpaceInformation> lambdaSpace() {
  auto space = std::make_shared<ompl::base::SE3StateSpace>();
  ompl::base::RealVectorBounds bounds(3);
  bounds.setLow(0, 0.3), bounds.setHigh(0, 0.5);
  bounds.setLow(1, -0.25), bounds.setHigh(1, 0.25);
  bounds.setLow(2, 0.3), bounds.setHigh(2, 0.6);
  space->setBounds(bounds);
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  si->setStateValidityChecker([](const ompl::base::State* st) {
    const auto* p = st->as<ompl::base::SE3StateSpace::StateType>();
    const bool block = p->getX() >= 0.3 && p->getX() <= 0.5 && p->getY() >= -0.05 && p->getY() <= 0.05 && p->getZ() <= 0.45;
    const double dx = p->getX() - 0.4, dy = p->getY() - 0.15, dz = p->getZ() - 0.5;
    return !block && dx * dx + dy * dy + dz * dz >= 0.03 * 0.03;
  });
  si->setup();
  return si;
}

void encodeFromChecker(benchmark::State& state) {
  const auto si = lambdaSpace();
  std::size_t boxes = 0;
  for (auto _ : state) boxes = planner::sceneFromValidityChecker(*si, 0.01).obstacles.size();
  state.counters["boxes"] = static_cast<double>(boxes);
}

void encodeDistanceGrid(benchmark::State& state) {
  const auto si = lambdaSpace();
  const scene::CollisionWorld world(planner::sceneFromValidityChecker(*si, 0.01));
  for (auto _ : state) {
    const auto grid = scene::DistanceGrid::fromWorld(world, world.scene().workspace_min, world.scene().workspace_max, 0.01);
    benchmark::DoNotOptimize(&grid);
  }
}

// The route the preset general starts from (sampling::SamplerOptions::route_start), scn1's
// across query keeping 2.5 cm: on the 1 cm distance grid a model with scene input holds, and by
// FCL in the scene inflated by 2.5 cm (the route of a model without scene input).
void routeOnGrid(benchmark::State& state) {
  const scene::CollisionWorld world(scene::loadScene(OMPL_DDP_SOURCE_DIR "/config/scenes/scn1.yaml"));
  const auto grid = scene::DistanceGrid::fromWorld(world, world.scene().workspace_min, world.scene().workspace_max, 0.01);
  std::size_t vertices = 0;
  for (auto _ : state) vertices = scene::gridRoute(grid, world, {0.4, -0.2, 0.35}, {0.4, 0.2, 0.35}, 0.025).size();
  state.counters["vertices"] = static_cast<double>(vertices);
}

void routeByFcl(benchmark::State& state) {
  scene::Scene inflated = scene::loadScene(OMPL_DDP_SOURCE_DIR "/config/scenes/scn1.yaml");
  inflated.end_effector_radius += 0.025;
  std::size_t vertices = 0;
  for (auto _ : state) vertices = scene::shortestPath(scene::CollisionWorld(inflated), {0.4, -0.2, 0.35}, {0.4, 0.2, 0.35}).size();
  state.counters["vertices"] = static_cast<double>(vertices);
}

void add(const std::string& name, const Query& q, int iterations = 0) {
  auto* b = benchmark::RegisterBenchmark(name.c_str(), planQuery, q)->Unit(benchmark::kMillisecond)->UseRealTime();
  if (iterations > 0) b->Iterations(iterations);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const sampling::SamplerOptions defaults;
  const std::string steps = "/steps:" + std::to_string(defaults.steps);
  for (auto strategy : sampling::allStrategies()) {
    Query q;
    q.strategy = strategy;
    add(std::string("query/") + sampling::toString(strategy) + steps, q);
  }
  add("query/cfg-dense" + steps + "/steer:0", Query{sampling::Strategy::CfgDense, 0, 0.0});
  add("query/cfg-dense" + steps + "/late_w:1", Query{sampling::Strategy::CfgDense, 0, -1, 1.0});
  for (auto strategy : sampling::allStrategies()) {
    Query q;
    q.strategy = strategy;
    q.preset = "fast";
    add(std::string("query/") + sampling::toString(strategy) + "/fast", q);
  }
  if (setup().sampler->models().fast) {
    // The preset distilled: the dense strategies from fast.ckpt (ddp distill --end-input), 4
    // steps with 1 harmonizing pass at w = 1; and without the harmonizing pass.
    for (auto strategy : sampling::allStrategies()) {
      Query q;
      q.strategy = strategy;
      q.preset = "distilled";
      add(std::string("query/") + sampling::toString(strategy) + "/distilled", q);
    }
    Query q;
    q.preset = "distilled";
    q.harmonize = 0;
    add("query/cfg-dense/distilled/harmonize:0", q);
  }
  if (setup().sampler->models().anyScene()) {
    // A model of any scene (OMPL_DDP_MODELS=models/general): the presets general and general-fast.
    for (const char* preset : {"general", "general-fast"}) {
      Query q;
      q.preset = preset;
      add(std::string("query/cfg-dense/") + preset, q);
    }
  }
  add("query/cfg-dense+cg/steps:200", Query{sampling::Strategy::CfgDenseCg, 200}, 5);
  for (int h : {32, 64, 128, 256}) {
    Query q;
    q.horizon = h;
    add("horizon/cfg-dense/h:" + std::to_string(h), q);
  }
  for (int n : {1, 2, 5, 10, 20, 32}) {
    Query q;
    q.samples = n;
    add("samples/cfg-dense/n:" + std::to_string(n), q);
  }
  benchmark::RegisterBenchmark("encoding/scene-from-validity-checker", encodeFromChecker)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("encoding/distance-grid", encodeDistanceGrid)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("route/grid", routeOnGrid)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("route/fcl", routeByFcl)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("peak/matmul:1024", peakMatmul)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
  benchmark::RegisterBenchmark("peak/conv1d:64ch-k5", peakConv)->Args({10, 129})->Args({64, 1024})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
