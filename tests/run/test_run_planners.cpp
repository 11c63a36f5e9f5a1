// The planners of the closed loop as executor callbacks: names, classic paths that are valid
// and end at the goal, the margin every planner keeps, the simplified planners, and the
// diffusion strategies with the tiny models.
#include <gtest/gtest.h>

#include <ompl/util/RandomNumbers.h>

#include "../support/tiny_model.h"
#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/planner/scene_validity.h"
#include "ompl_ddp/sampling/sampler.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/run/run_planners.h"

namespace ompl_ddp::run {
namespace {

using namespace ompl_ddp::sim;

// OMPL's global generator, seeded once per test process: classic-planner runs repeat exactly.
const bool ompl_seeded = (ompl::RNG::setSeed(7), true);

using ompl_ddp::testing::sourcePath;
using ompl_ddp::testing::tinyModels;

scene::Scene scn1() { return scene::loadScene(sourcePath("config/scenes/scn1.yaml")); }

PlanRequest across(const scene::Scene& scene) {
  const scene::Query& q = scene.query("across");
  return {q.start, q.goal};
}

double minClearance(const scene::CollisionWorld& world, const std::vector<geometry::Pose>& path) {
  double d = 1e9;
  for (const auto& p : path) d = std::min(d, world.pointDistance(p.position).distance);
  return d;
}

// DDP options of a quick plan with the tiny models: horizon 64, `samples` paths, `steps` steps.
RunPlannerOptions smallDiffusion(int samples, int steps) {
  RunPlannerOptions o;
  o.sampler.horizon = 64;
  o.sampler.samples = samples;
  o.sampler.steps = steps;
  return o;
}

std::shared_ptr<const sampling::DiffusionSampler> tinySampler(const scene::Scene& scene) {
  return std::make_shared<const sampling::DiffusionSampler>(std::make_shared<const scene::CollisionWorld>(scene),
                                                            sampling::ModelSet::loadDirectory(tinyModels().dir, scene));
}

TEST(RunPlannerNames, AliasesAndGroupsAreCanonicalAndUnknownNamesAreRefused) {
  EXPECT_EQ(canonicalRunPlanner("RRT*"), "RRTstar");
  EXPECT_EQ(canonicalRunPlanner("ddp-cfg-dense+cg"), "cfg-dense+cg");
  EXPECT_EQ(parseRunPlannerList("classic"), (std::vector<std::string>{"RRT", "RRTstar", "PRM", "RRTConnect"}));
  EXPECT_EQ(parseRunPlannerList("simplified"),
            (std::vector<std::string>{"RRT-simplified", "RRTstar-simplified", "PRM-simplified", "RRTConnect-simplified"}));
  EXPECT_EQ(canonicalRunPlanner("RRT*-simplified"), "RRTstar-simplified");
  EXPECT_TRUE(isSimplifiedRunPlanner("PRM-simplified"));
  EXPECT_FALSE(isSimplifiedRunPlanner("PRM"));
  EXPECT_EQ(runPlannerNames().size(), 13u);
  EXPECT_EQ(parseRunPlannerList("ddp").size(), 5u);
  EXPECT_EQ(parseRunPlannerList("all"), runPlannerNames());
  EXPECT_EQ(parseRunPlannerList("PRM,cg,PRM"), (std::vector<std::string>{"PRM", "cg"}));
  EXPECT_TRUE(isDiffusionRunPlanner("cfg-sparse"));
  EXPECT_FALSE(isDiffusionRunPlanner("RRTConnect"));
  try {
    canonicalRunPlanner("RRTfast");
    FAIL() << "an unknown planner was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RRTfast"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("RRTConnect"), std::string::npos) << "the known names are listed: " << e.what();
  }
}

TEST(RunPlanner, ClassicPathsStartAtTheTcpEndAtTheGoalAndAreCollisionFree) {
  const scene::Scene scene = scn1();
  const scene::CollisionWorld world(scene);
  for (const std::string name : {"RRT", "RRTstar", "PRM", "RRTConnect"}) {
    RunPlannerOptions options;
    options.classic_time_s = 0.2;
    RunPlanner planner(name, scene, nullptr, options);
    const PlanResponse r = planner.plan(across(scene));
    ASSERT_GE(r.path.size(), 2u) << name;
    EXPECT_FALSE(r.time_indexed) << name << ": a geometric path is time-parameterised by the executor";
    EXPECT_LT((r.path.front().position - scene.query("across").start.position).norm(), 1e-9) << name;
    EXPECT_LT((r.path.back().position - scene.query("across").goal.position).norm(), 1e-9) << name;
    for (std::size_t i = 0; i + 1 < r.path.size(); ++i)
      EXPECT_TRUE(world.segmentFree(r.path[i].position, r.path[i + 1].position)) << name << " segment " << i;
    EXPECT_EQ(planner.stats().plans, 1) << name;
    EXPECT_EQ(planner.stats().valid_plans, 1) << name;
  }
}

// One margin for every planner: no state of a classic path (raw or simplified) comes closer
// than it, nor any segment; a DDP plan is the sampler's best of n under the same margin.
TEST(RunPlanner, EveryPlannerKeepsTheMargin) {
  const scene::Scene scene = scn1();
  const auto world = std::make_shared<const scene::CollisionWorld>(scene);
  RunPlannerOptions options;
  options.classic_time_s = 0.2;
  options.margin_m = 0.04;
  const auto padded = planner::withMargin(world, options.margin_m);
  for (const std::string& name : parseRunPlannerList("classic,simplified")) {
    RunPlanner planner(name, scene, nullptr, options);
    const PlanResponse r = planner.plan(across(scene));
    ASSERT_GE(r.path.size(), 2u) << name;
    // Every state keeps the margin (the start and goal of "across" are 0.1 m from the box).
    EXPECT_GE(minClearance(*world, r.path), options.margin_m - 1e-9) << name;
    for (std::size_t i = 0; i + 1 < r.path.size(); ++i)
      EXPECT_TRUE(padded->segmentFree(r.path[i].position, r.path[i + 1].position)) << name << " segment " << i;
  }
  RunPlannerOptions ddp = smallDiffusion(4, 4);
  ddp.margin_m = 0.02;
  const auto sampler = tinySampler(scene);
  RunPlanner planner("cfg-dense", scene, sampler, ddp);
  const PlanResponse r = planner.plan(across(scene));
  sampling::SamplerOptions so = ddp.sampler;
  so.strategy = sampling::Strategy::CfgDense;
  so.seed = 0;
  so.margin = 0.02;
  const sampling::SampleResult expected = sampler->sample(across(scene).from, across(scene).goal, so);
  ASSERT_GE(expected.best, 0);
  const auto& best = expected.paths[static_cast<std::size_t>(expected.best)];
  ASSERT_EQ(r.path.size(), best.size());
  for (std::size_t i = 0; i < best.size(); ++i) EXPECT_LT((r.path[i].position - best[i].position).norm(), 1e-9) << i;
  const bool valid = expected.metrics[static_cast<std::size_t>(expected.best)].valid;
  EXPECT_EQ(planner.stats().valid_plans, valid ? 1 : 0);
  if (valid) {
    EXPECT_GT(minClearance(*world, r.path), 0.02);
  }
  options.margin_m = -0.01;
  EXPECT_THROW(RunPlanner("RRTConnect", scene, nullptr, options), std::invalid_argument);
}

// A measured TCP within the margin (or inside an obstacle) is moved out to the margin before the
// classic planner starts: away from the obstacle on its own side, not through it (scn2's cube is
// 6 cm wide, less than twice the margin and the step).
TEST(RunPlanner, AStartWithinTheMarginIsMovedOutOnItsOwnSide) {
  struct Case {
    const char* scene;
    Eigen::Vector3d from;
  };
  for (const Case& c : {Case{"scn1", {0.4, -0.11, 0.35}}, Case{"scn1", {0.4, -0.09, 0.35}}, Case{"scn2", {0.4, -0.04, 0.50}}}) {
    const scene::Scene scene = scene::loadScene(sourcePath(std::string("config/scenes/") + c.scene + ".yaml"));
    const scene::CollisionWorld world(scene);
    RunPlannerOptions options;
    options.classic_time_s = 0.2;
    options.margin_m = 0.03;
    RunPlanner planner("RRTConnect", scene, nullptr, options);
    PlanRequest request = across(scene);
    request.from.position = c.from;
    const PlanResponse r = planner.plan(request);
    ASSERT_GE(r.path.size(), 3u) << c.scene << " " << c.from.transpose();
    EXPECT_LT((r.path[0].position - c.from).norm(), 1e-12) << "the path begins at the TCP";
    EXPECT_GE(world.pointDistance(r.path[1].position).distance, 0.03) << c.from.transpose();
    EXPECT_LT(r.path[1].position.y(), c.from.y() < -0.1 || c.scene == std::string("scn2") ? c.from.y() : -0.1)
        << "moved out on the side it came from: " << r.path[1].position.transpose();
    EXPECT_EQ(planner.stats().projected_starts, 1);
  }
}

// The "-simplified" planners are the classic ones with their paths through PathSimplifier:
// RRT's paths get much shorter.
TEST(RunPlanner, SimplifiedPlannersShortenTheClassicPaths) {
  const scene::Scene scene = scn1();
  RunPlannerOptions options;
  options.classic_time_s = 0.2;
  RunPlanner raw("RRT", scene, nullptr, options);
  RunPlanner simplified("RRT-simplified", scene, nullptr, options);
  EXPECT_EQ(simplified.name(), "RRT-simplified");
  EXPECT_FALSE(simplified.isDiffusion());
  double raw_length = 0, simplified_length = 0;
  for (int k = 0; k < 3; ++k) {
    raw_length += geometry::pathLength(raw.plan(across(scene)).path);
    simplified_length += geometry::pathLength(simplified.plan(across(scene)).path);
  }
  EXPECT_LT(simplified_length, 0.85 * raw_length);
  EXPECT_EQ(simplified.stats().valid_plans, 3);
}

TEST(RunPlanner, TheBudgetOfPlansRefusesFurtherCalls) {
  const scene::Scene scene = scn1();
  RunPlannerOptions options;
  options.classic_time_s = 0.1;
  options.max_plans = 2;
  RunPlanner planner("RRTConnect", scene, nullptr, options);
  EXPECT_FALSE(planner.plan(across(scene)).path.empty());
  EXPECT_FALSE(planner.plan(across(scene)).path.empty());
  EXPECT_TRUE(planner.plan(across(scene)).path.empty());
  EXPECT_EQ(planner.stats().plans, 2);
  EXPECT_EQ(planner.stats().refused_calls, 1);
  EXPECT_TRUE(planner.stats().budget_exhausted);
}

TEST(RunPlanner, DiffusionStrategiesSampleTimeIndexedPathsFromTheTcpToTheGoal) {
  const scene::Scene scene = scn1();
  RunPlanner planner("cfg-dense", scene, tinySampler(scene), smallDiffusion(3, 10));
  EXPECT_TRUE(planner.isDiffusion());
  const PlanResponse r = planner.plan(across(scene));
  ASSERT_EQ(r.path.size(), 65u);
  EXPECT_TRUE(r.time_indexed);
  EXPECT_LT((r.path.front().position - scene.query("across").start.position).norm(), 1e-6);
  EXPECT_LT((r.path.back().position - scene.query("across").goal.position).norm(), 1e-6);
  EXPECT_GE(r.plan_time_ms, 0.0);
  EXPECT_EQ(planner.stats().plans, 1);
}

// In the loop, best of n is the valid path of highest dense return (the shortest grazes the
// obstacles the arm then touches): the plan is the sampler's choice by return for the same seed.
TEST(RunPlanner, TheLoopTakesTheValidPathOfHighestReturnAndShrinksItsHorizonByDefault) {
  EXPECT_FALSE(RunPlannerOptions{}.sampler.prefer_short);
  EXPECT_EQ(RunPlannerOptions{}.sampler.steer, 0.0);  // each sample on its own in the loop
  EXPECT_EQ(RunPlannerOptions{}.min_horizon, 32);
  const scene::Scene scene = scn1();
  const auto sampler = tinySampler(scene);
  RunPlannerOptions options = smallDiffusion(4, 4);
  const PlanRequest request = across(scene);
  // A run seed whose first batch has another shortest valid path than the one of highest return.
  sampling::SampleResult byReturn;
  bool differ = false;
  for (std::uint64_t seed = 0; seed < 10 && !differ; ++seed) {
    options.sampler.seed = seed;
    sampling::SamplerOptions so = options.sampler;
    so.strategy = sampling::Strategy::CfgDense;
    so.seed = seed * 1000;  // the seed of a run's first plan
    so.margin = options.margin_m;
    byReturn = sampler->sample(request.from, request.goal, so);
    so.prefer_short = true;
    const sampling::SampleResult shortest = sampler->sample(request.from, request.goal, so);
    differ = byReturn.best >= 0 && shortest.best >= 0 && byReturn.best != shortest.best;
  }
  ASSERT_TRUE(differ) << "in 10 seeds the shortest valid path was always the one of highest return";
  RunPlanner planner("cfg-dense", scene, sampler, options);
  const PlanResponse r = planner.plan(request);
  const auto& expected = byReturn.paths[static_cast<std::size_t>(byReturn.best)];
  ASSERT_EQ(r.path.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_LT((r.path[i].position - expected[i].position).norm(), 1e-9) << i;
}

TEST(RunPlanner, AMinimumHorizonShrinksThePlansWithTheDistanceLeft) {
  const scene::Scene scene = scn1();
  RunPlannerOptions options = smallDiffusion(2, 4);
  options.min_horizon = 20;
  RunPlanner planner("cfg-dense", scene, tinySampler(scene), options);
  const PlanRequest first = across(scene);  // 0.4 m
  ASSERT_EQ(planner.plan(first).path.size(), 65u);
  PlanRequest half = first;
  half.from.position = first.goal.position + Eigen::Vector3d(0, -0.2, 0.15);  // 0.25 m: 64 x 0.625 = 40
  EXPECT_EQ(planner.plan(half).path.size(), 41u);
  PlanRequest near = first;
  near.from.position = first.goal.position + Eigen::Vector3d(0, 0, 0.02);  // 3.2 states: the minimum
  EXPECT_EQ(planner.plan(near).path.size(), 21u);

  RunPlannerOptions fixed = options;
  fixed.min_horizon = 0;
  RunPlanner unchanged("cfg-dense", scene, tinySampler(scene), fixed);
  unchanged.plan(first);
  EXPECT_EQ(unchanged.plan(near).path.size(), 65u);

  // A floor at or above the horizon keeps every plan at the horizon.
  RunPlannerOptions above = options;
  above.min_horizon = 65;
  RunPlanner kept("cfg-dense", scene, tinySampler(scene), above);
  kept.plan(first);
  EXPECT_EQ(kept.plan(near).path.size(), 65u);

  RunPlannerOptions bad = options;
  bad.min_horizon = -1;
  EXPECT_THROW(RunPlanner("cfg-dense", scene, tinySampler(scene), bad), std::invalid_argument);
  bad.min_horizon = 8;  // 5 + 5 pinned states leave none free
  EXPECT_THROW(RunPlanner("cfg-dense", scene, tinySampler(scene), bad), std::invalid_argument);
}

TEST(RunPlanner, DiffusionStrategiesNeedASamplerOfTheirSceneWithTheirModel) {
  const scene::Scene scene = scn1();
  EXPECT_THROW(RunPlanner("cfg-dense", scene, nullptr), std::invalid_argument);
  scene::Scene other = scene;
  other.obstacles.pop_back();
  other.name = "other";
  EXPECT_THROW(RunPlanner("cfg-dense", other, tinySampler(scene)), std::invalid_argument);
}

}  // namespace
}  // namespace ompl_ddp::run
