// Latency of one diffusion planning query with the shipped models: n = 5 paths, horizon 128,
// guidance on, for each strategy, with the default (strided) step count and with the full
// 200-step DDPM; cfg-dense also without the particle resampling (steer:0), the paper's sampler.
// Run: build/benchmarks/bench_sampler [--benchmark_repetitions=5]
// Environment: OMPL_DDP_MODELS (default models/scn1), OMPL_DDP_SCENE (default config/scenes/scn1.yaml).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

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

void planQuery(benchmark::State& state, sampling::Strategy strategy, int steps, double steer) {
  const Setup& s = setup();
  const auto& q = s.scene.queries.at(0);
  sampling::SamplerOptions o;
  o.strategy = strategy;
  o.horizon = 128;
  o.samples = 5;
  if (steps > 0) o.steps = steps;
  if (steer >= 0) o.steer = steer;
  std::uint64_t seed = 0;
  int valid = 0, total = 0;
  for (auto _ : state) {
    o.seed = seed++;
    const auto r = s.sampler->sample(q.start, q.goal, o);
    valid += r.metrics[static_cast<std::size_t>(r.best)].valid ? 1 : 0;
    ++total;
    benchmark::DoNotOptimize(r.best);
  }
  state.counters["valid"] = static_cast<double>(valid) / std::max(1, total);
  state.counters["steps"] = std::min(o.steps, 200);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const sampling::SamplerOptions defaults;
  for (auto strategy : sampling::allStrategies()) {
    const std::string name = std::string("query/") + sampling::toString(strategy) + "/steps:" + std::to_string(defaults.steps);
    benchmark::RegisterBenchmark(name.c_str(), planQuery, strategy, 0, -1.0)->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  const std::string plain = "query/cfg-dense/steps:" + std::to_string(defaults.steps) + "/steer:0";
  benchmark::RegisterBenchmark(plain.c_str(), planQuery, sampling::Strategy::CfgDense, 0, 0.0)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("query/cfg-dense+cg/steps:200", planQuery, sampling::Strategy::CfgDenseCg, 200, -1.0)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->Iterations(5);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
