// Cost of the collision world against scene size: one signed-distance query (at random points
// of the workspace) and the straight-line data set of `ddp generate` (data::generateDataset,
// paths of 65 states) for 1 to 10 000 sphere obstacles of 1 mm, one box (scn1's), and a closed
// mesh (a UV sphere of 8 cm) of 10^2 to 10^5 triangles.
//   build/benchmarks/bench_world [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
// scripts/bench_scene_scaling.py runs it and draws docs/figures/scene_scaling.png.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>

#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/scene/world.h"

namespace {

using namespace ompl_ddp;

scene::Scene workspaceScene(const std::string& name) {
  scene::Scene s;
  s.name = name;
  s.workspace_min = Eigen::Vector3d(0.3, -0.25, 0.3);
  s.workspace_max = Eigen::Vector3d(0.5, 0.25, 0.6);
  return s;
}

scene::Scene sphereScene(int n) {
  scene::Scene s = workspaceScene("spheres");
  std::mt19937 rng(0);
  std::uniform_real_distribution<double> x(0.3, 0.5), y(-0.25, 0.25), z(0.3, 0.6);
  for (int i = 0; i < n; ++i) s.obstacles.emplace_back(scene::Sphere{Eigen::Vector3d(x(rng), y(rng), z(rng)), 0.001});
  return s;
}

scene::Scene boxScene() {
  scene::Scene s = workspaceScene("box");
  s.obstacles.emplace_back(scene::Box{Eigen::Vector3d(0.3, -0.1, 0.3), Eigen::Vector3d(0.5, 0.1, 0.45)});
  return s;
}

// A closed UV sphere of about `triangles` triangles: 2 s (t - 1) for s slices and t stacks.
scene::Scene meshScene(int triangles) {
  const int slices = std::max(3, static_cast<int>(std::lround(std::sqrt(triangles))));
  const int stacks = std::max(2, triangles / (2 * slices) + 1);
  auto m = std::make_shared<scene::TriangleMesh>();
  const Eigen::Vector3d c(0.4, 0.0, 0.45);
  const double r = 0.08;
  m->vertices.push_back(c + Eigen::Vector3d(0, 0, r));
  for (int i = 1; i < stacks; ++i) {
    const double th = M_PI * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double ph = 2 * M_PI * j / slices;
      m->vertices.push_back(c + r * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  }
  m->vertices.push_back(c - Eigen::Vector3d(0, 0, r));
  const int bottom = static_cast<int>(m->vertices.size()) - 1;
  const auto ring = [slices](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) m->triangles.emplace_back(0, ring(1, j), ring(1, j + 1));
  for (int i = 1; i < stacks - 1; ++i) {
    for (int j = 0; j < slices; ++j) {
      m->triangles.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      m->triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  for (int j = 0; j < slices; ++j) m->triangles.emplace_back(bottom, ring(stacks - 1, j + 1), ring(stacks - 1, j));
  m->closed = scene::closedSurface(m->triangles);
  m->min = c.array() - r;
  m->max = c.array() + r;
  scene::Scene s = workspaceScene("mesh");
  scene::Mesh mesh;
  mesh.geometry = m;
  s.obstacles.emplace_back(mesh);
  return s;
}

std::vector<Eigen::Vector3d> randomPoints() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> x(0.3, 0.5), y(-0.25, 0.25), z(0.3, 0.6);
  std::vector<Eigen::Vector3d> p(4096);
  for (auto& v : p) v = Eigen::Vector3d(x(rng), y(rng), z(rng));
  return p;
}

void distanceQueries(benchmark::State& state, const scene::Scene& s) {
  const scene::CollisionWorld world(s);
  const auto points = randomPoints();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(world.pointDistance(points[i++ % points.size()]));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["obstacles"] = static_cast<double>(s.obstacles.size());
}

void generatePaths(benchmark::State& state, const scene::Scene& s) {
  data::GenerateOptions o;
  o.paths = 5000;  // enough to make the world's set-up (tree, geometry hash) a small part
  o.length = 64;
  o.progress = false;
  for (auto _ : state) benchmark::DoNotOptimize(data::generateDataset(s, o));
  state.counters["paths_per_s"] = benchmark::Counter(static_cast<double>(o.paths * state.iterations()), benchmark::Counter::kIsRate);
}

void BM_DistanceSpheres(benchmark::State& state) { distanceQueries(state, sphereScene(static_cast<int>(state.range(0)))); }
void BM_DistanceBox(benchmark::State& state) { distanceQueries(state, boxScene()); }
void BM_DistanceMesh(benchmark::State& state) { distanceQueries(state, meshScene(static_cast<int>(state.range(0)))); }
void BM_GenerateSpheres(benchmark::State& state) { generatePaths(state, sphereScene(static_cast<int>(state.range(0)))); }
void BM_GenerateBox(benchmark::State& state) { generatePaths(state, boxScene()); }
void BM_GenerateMesh(benchmark::State& state) { generatePaths(state, meshScene(static_cast<int>(state.range(0)))); }

}  // namespace

BENCHMARK(BM_DistanceBox);
BENCHMARK(BM_DistanceSpheres)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK(BM_DistanceMesh)->Arg(100)->Arg(1000)->Arg(10000)->Arg(100000);
BENCHMARK(BM_GenerateBox)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GenerateSpheres)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GenerateMesh)->Arg(100)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
