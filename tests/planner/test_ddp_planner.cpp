// DdpPlanner as an OMPL planner: SimpleSetup, parameters by name, termination, statuses,
// validity of every reported path, repeated solves, planner data.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <type_traits>
#include <variant>

#include <nlohmann/json.hpp>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/goals/GoalStates.h>

#include "../support/tiny_model.h"
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "ompl_ddp/planner/ddp_planner.h"
#include "ompl_ddp/planner/planner_config.h"
#include "ompl_ddp/planner/sampler_parameters.h"
#include "ompl_ddp/planner/seeded_prm.h"
#include "ompl_ddp/planner/seeded_rrtstar.h"
#include "ompl_ddp/planner/state_space.h"
#include "planner_fixture.h"

using namespace ompl_ddp;
namespace tp = ompl_ddp::testing;
namespace ob = ompl::base;
namespace og = ompl::geometric;
using tp::fastOptions;
using tp::makeSetup;
using tp::plannerFixture;

namespace {

std::shared_ptr<planner::DdpPlanner> makeDdp(const og::SimpleSetup& ss,
                                             const sampling::SamplerOptions& options = fastOptions()) {
  auto ddp = std::make_shared<planner::DdpPlanner>(ss.getSpaceInformation(), plannerFixture().sampler);
  ddp->setSamplerOptions(options);
  return ddp;
}

// The whole path is valid under the SpaceInformation: states and motions.
void expectValidPath(const og::PathGeometric& path) {
  const auto& si = *path.getSpaceInformation();
  ASSERT_GE(path.getStateCount(), 2u);
  EXPECT_EQ(planner::validPrefixLength(si, path), path.getStateCount());
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    EXPECT_TRUE(si.checkMotion(path.getState(i - 1), path.getState(i))) << "motion " << i - 1 << " -> " << i;
  }
  EXPECT_TRUE(path.check());
}

Eigen::Vector3d positionOf(const og::PathGeometric& path, std::size_t i) {
  return planner::statePosition(*path.getSpaceInformation()->getStateSpace(), path.getState(i));
}

}  // namespace

TEST(DdpPlanner, SolvesTheAcrossQueryThroughSimpleSetup) {
  auto ss = makeSetup();
  tp::setAcross(*ss);
  auto o = fastOptions(sampling::Strategy::Cg);
  o.horizon = 64;
  ss->setPlanner(makeDdp(*ss, o));
  const ob::PlannerStatus status = ss->solve(10.0);
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();
  const og::PathGeometric& path = ss->getSolutionPath();
  expectValidPath(path);
  EXPECT_TRUE(ss->haveExactSolutionPath());
  const auto& q = plannerFixture().scene.query("across");
  EXPECT_EQ(positionOf(path, 0), q.start.position);
  EXPECT_EQ(positionOf(path, path.getStateCount() - 1), q.goal.position);
  EXPECT_TRUE(ss->getProblemDefinition()->getGoal()->isSatisfied(path.getState(path.getStateCount() - 1)));
  // The box is in the way: the path must leave the straight line.
  double highest = 0;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) highest = std::max(highest, positionOf(path, i).z());
  EXPECT_GT(highest, 0.45);
}

TEST(DdpPlanner, SolvesTheAcrossQueryWithTheShippedModel) {
  const std::string dir = ompl_ddp::testing::sourcePath("models/scn1");
  if (!std::filesystem::exists(dir + "/dense.ckpt")) GTEST_SKIP() << "no shipped model in " << dir;
  auto ss = makeSetup();
  tp::setAcross(*ss);
  auto ddp = std::make_shared<planner::DdpPlanner>(ss->getSpaceInformation());
  ASSERT_TRUE(ddp->params().setParams({{"model_dir", dir}, {"scene_file", ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml")},
                                       {"strategy", "cfg-dense"}, {"seed", "1"}}));
  ss->setPlanner(ddp);
  ASSERT_EQ(ss->solve(20.0), ob::PlannerStatus::EXACT_SOLUTION);
  expectValidPath(ss->getSolutionPath());
}

TEST(DdpPlanner, SetParamsFromAStringMapChangesItsBehaviour) {
  auto ss = makeSetup();
  tp::setOpenQuery(*ss);
  auto ddp = std::make_shared<planner::DdpPlanner>(ss->getSpaceInformation(), plannerFixture().sampler);
  ss->setPlanner(ddp);
  const auto statesFor = [&](const std::string& horizon) {
    const std::map<std::string, std::string> params{{"strategy", "cfg-dense"}, {"horizon", horizon}, {"samples", "4"},
                                                    {"steps", "10"}, {"start_repeats", "5"}, {"goal_repeats", "5"},
                                                    {"seed", "3"}};
    EXPECT_TRUE(ddp->params().setParams(params));
    ss->clear();
    EXPECT_EQ(ss->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
    return ss->getSolutionPath().getStateCount();
  };
  // T + 1 states, of which the first 5 are the start and the last 5 the goal: the repeats
  // are reported once.
  EXPECT_EQ(statesFor("16"), 9u);
  EXPECT_EQ(ddp->getHorizon(), 16);
  EXPECT_EQ(statesFor("40"), 33u);
  std::string value;
  ASSERT_TRUE(ddp->params().getParam("strategy", value));
  EXPECT_EQ(value, "cfg-dense");
  ASSERT_TRUE(ddp->params().setParams({{"strategy", "cfg-sparse+cg"}, {"guidance_scale", "3"}, {"return_condition", "-0.2"}}));
  EXPECT_EQ(ddp->getSamplerOptions().strategy, sampling::Strategy::CfgSparseCg);
  EXPECT_DOUBLE_EQ(ddp->getGuidanceScale(), 3.0);
  ASSERT_TRUE(ddp->getSamplerOptions().return_condition.has_value());
  EXPECT_DOUBLE_EQ(*ddp->getSamplerOptions().return_condition, -0.2);
  ASSERT_TRUE(ddp->params().setParam("return_condition", "default"));
  EXPECT_FALSE(ddp->getSamplerOptions().return_condition.has_value());
  ASSERT_TRUE(ddp->params().getParam("return_condition", value));
  EXPECT_EQ(value, "default");
  // The end-effector weight: the strategy's own until set, "default" again when cleared.
  ASSERT_TRUE(ddp->params().getParam("cost_weight_ee", value));
  EXPECT_EQ(value, "default");
  EXPECT_DOUBLE_EQ(ddp->getCostWeightEndEffector(), 3e-5);  // cfg-sparse+cg's
  ASSERT_TRUE(ddp->params().setParam("strategy", "cg"));
  EXPECT_DOUBLE_EQ(ddp->getCostWeightEndEffector(), 1e-3);
  ASSERT_TRUE(ddp->params().setParam("cost_weight_ee", "0.002"));
  EXPECT_DOUBLE_EQ(ddp->getCostWeightEndEffector(), 0.002);
  ASSERT_TRUE(ddp->params().setParam("cost_weight_ee", "default"));
  EXPECT_FALSE(ddp->getSamplerOptions().cost_weight_ee.has_value());
  ASSERT_TRUE(ddp->params().setParam("strategy", "cfg-sparse+cg"));
  EXPECT_FALSE(ddp->getRetime());  // the default
  ASSERT_TRUE(ddp->params().setParam("retime", "1"));
  EXPECT_TRUE(ddp->getSamplerOptions().retime);
  ASSERT_TRUE(ddp->params().getParam("retime", value));
  EXPECT_EQ(value, "1");
}

TEST(DdpPlanner, LoadsItsModelsFromTheModelDirAndSceneFileParameters) {
  auto ss = makeSetup();
  tp::setOpenQuery(*ss);
  auto ddp = std::make_shared<planner::DdpPlanner>(ss->getSpaceInformation());
  EXPECT_EQ(ddp->getSampler(), nullptr);
  // std::map orders model_dir before scene_file: the models wait for the scene.
  ASSERT_TRUE(ddp->params().setParams({{"model_dir", ompl_ddp::testing::tinyModels().dir},
                                       {"scene_file", ompl_ddp::testing::tinyModels().scene},
                                       {"horizon", "32"}, {"steps", "10"}, {"samples", "4"}}));
  ASSERT_NE(ddp->getSampler(), nullptr);
  EXPECT_EQ(ddp->getSampler()->world().scene().name, "scn1");
  ss->setPlanner(ddp);
  EXPECT_EQ(ss->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
}

TEST(DdpPlanner, BadParameterValuesAreRejectedWithAMessageNamingTheParameter) {
  auto ss = makeSetup();
  planner::DdpPlanner ddp(ss->getSpaceInformation(), plannerFixture().sampler);
  const auto message = [&](const std::function<void()>& set) {
    try {
      set();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { ddp.setHorizon(1); }).find("parameter 'horizon' must be in [2, 4096], got 1"), std::string::npos);
  EXPECT_NE(message([&] { ddp.setSamples(0); }).find("'samples'"), std::string::npos);
  EXPECT_NE(message([&] { ddp.setGuidanceScale(-1); }).find("'guidance_scale'"), std::string::npos);
  EXPECT_NE(message([&] { ddp.setReturnCondition(2.0); }).find("'return_condition'"), std::string::npos);
  EXPECT_NE(message([&] { ddp.setReturnConditionText("high"); }).find("'return_condition'"), std::string::npos);
  EXPECT_NE(message([&] { ddp.setEta(1.5); }).find("'eta'"), std::string::npos);
  const std::string strategy = message([&] { ddp.setStrategy("fast"); });
  EXPECT_NE(strategy.find("'strategy'"), std::string::npos) << strategy;
  EXPECT_NE(strategy.find("cfg-sparse+cg"), std::string::npos) << "should list the known strategies: " << strategy;
  EXPECT_NE(message([&] { ddp.setModelDirectory("/nonexistent/models"); }).find("'model_dir'"), std::string::npos);
  EXPECT_NE(message([&] { ddp.setSceneFile("/nonexistent/scene.yaml"); }).find("'scene_file'"), std::string::npos);
  // Through the parameter interface (MoveIt, Benchmark): false, and the value is not taken.
  EXPECT_FALSE(ddp.params().setParam("horizon", "1"));
  EXPECT_FALSE(ddp.params().setParam("steps", "many"));
  // Text OMPL's own conversions would throw on, or read in part ("1e9" as 1), is refused too.
  EXPECT_FALSE(ddp.params().setParam("guidance_scale", "abc"));
  EXPECT_FALSE(ddp.params().setParam("steps", "1e9"));
  EXPECT_FALSE(ddp.params().setParam("samples", "99999999999999999999"));
  EXPECT_FALSE(ddp.params().setParam("seed", "-3"));
  EXPECT_FALSE(ddp.params().setParam("eta", "nan"));
  EXPECT_FALSE(ddp.params().setParam("retime", "2"));
  EXPECT_FALSE(ddp.params().setParams({{"samples", "3"}, {"strategy", "fast"}}));
  EXPECT_EQ(ddp.getHorizon(), 128);  // the default
  EXPECT_EQ(ddp.getSteps(), 12);
  EXPECT_EQ(ddp.getStrategy(), "cfg-dense");  // the default, unchanged by the refused value
  // A combination that no single setter can judge is refused when solving.
  tp::setOpenQuery(*ss);
  ss->setPlanner(std::make_shared<planner::DdpPlanner>(ss->getSpaceInformation(), plannerFixture().sampler));
  ASSERT_TRUE(ss->getPlanner()->params().setParams({{"horizon", "8"}, {"goal_repeats", "9"}}));
  EXPECT_EQ(ss->solve(1.0), ob::PlannerStatus::ABORT);
}

// The table of the sampler's options drives the planner's declarations and checks; its ranges
// must be ones sampling::validate agrees with: every low end is a valid option and the number
// below it is refused by both, and where validate has an upper end it is the table's.
TEST(SamplerParameters, RangesAgreeWithTheSamplersValidation) {
  const auto validates = [](const sampling::SamplerOptions& o) {
    try {
      sampling::validate(o);
      return true;
    } catch (const std::invalid_argument&) {
      return false;
    }
  };
  for (const planner::SamplerParameter& p : planner::samplerParameters()) {
    const bool number = std::holds_alternative<int sampling::SamplerOptions::*>(p.field) ||
                        std::holds_alternative<double sampling::SamplerOptions::*>(p.field) ||
                        std::holds_alternative<std::optional<double> sampling::SamplerOptions::*>(p.field);
    if (!number) continue;
    sampling::SamplerOptions o;
    o.horizon = 64;
    o.samples = 2;
    o.start_repeats = o.goal_repeats = 1;  // a horizon of 2 leaves one free state
    planner::setParameter(o, p, p.low, "test");
    EXPECT_TRUE(validates(o)) << p.name << " = " << p.low;
    EXPECT_THROW(planner::setParameter(o, p, p.low - p.step, "test"), std::invalid_argument) << p.name;
    EXPECT_THROW(planner::setParameter(o, p, p.high + p.step, "test"), std::invalid_argument) << p.name;
    sampling::SamplerOptions below = o;
    std::visit([&](auto field) {
      using T = std::decay_t<decltype(below.*field)>;
      if constexpr (std::is_same_v<T, int>) {
        below.*field = static_cast<int>(p.low) - 1;
      } else if constexpr (!std::is_same_v<T, sampling::Strategy>) {
        below.*field = p.low - p.step;
      }
    }, p.field);
    EXPECT_FALSE(validates(below)) << p.name << " below " << p.low;
  }
  // The upper ends that validate checks on its own.
  for (const char* name : {"horizon", "eta", "guidance_scale", "return_condition", "collision_margin"}) {
    const planner::SamplerParameter& p = planner::samplerParameter(name);
    sampling::SamplerOptions o;
    o.samples = 1;
    planner::setParameter(o, p, p.high, "test");
    EXPECT_TRUE(validates(o)) << name << " = " << p.high;
    std::visit([&](auto field) {
      using T = std::decay_t<decltype(o.*field)>;
      if constexpr (std::is_same_v<T, int>) {
        o.*field = static_cast<int>(p.high) + 1;
      } else if constexpr (!std::is_same_v<T, sampling::Strategy>) {
        o.*field = p.high + p.step;
      }
    }, p.field);
    EXPECT_FALSE(validates(o)) << name << " above " << p.high;
  }
}

TEST(DdpPlanner, ATenMillisecondTerminationConditionStopsItOnTime) {
  auto ss = makeSetup();
  tp::setAcross(*ss);
  // A batch of this size takes ~170 ms on the tiny model (all its 50 steps, ~3.4 ms each):
  // the deadline falls in the middle of the reverse process.
  auto o = fastOptions();
  o.horizon = 64;
  o.samples = 4;
  o.steps = 50;
  auto ddp = makeDdp(*ss, o);
  ss->setPlanner(ddp);
  ss->setup();
  double latest = 0;
  for (int trial = 0; trial < 3; ++trial) {
    ss->clear();
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = ss->solve(ob::timedPlannerTerminationCondition(0.010));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(status, ob::PlannerStatus::TIMEOUT) << status.asString();
    // Wall-clock time (label timing): 3 ms after the deadline was measured here; one step of a
    // loaded machine's reverse process is the bound that matters, and no batch may finish.
    EXPECT_LT(seconds, 0.5) << "returned " << (seconds - 0.010) * 1000 << " ms after the deadline";
    EXPECT_EQ(ddp->getBatchCount(), 0u);
    EXPECT_GT(ddp->getDenoisingStepCount(), 0u) << "it should have been denoising when stopped";
    latest = std::max(latest, seconds - 0.010);
  }
  std::printf("stopped at most %.1f ms after a 10 ms deadline\n", latest * 1000);
}

TEST(DdpPlanner, InvalidStartOrGoalGiveTheirStatus) {
  auto ss = makeSetup();
  ss->setPlanner(makeDdp(*ss));
  tp::setQuery(*ss, {0.4, 0.0, 0.4}, {0.4, 0.2, 0.35});  // start inside the box
  EXPECT_EQ(ss->solve(1.0), ob::PlannerStatus::INVALID_START);
  tp::setQuery(*ss, {0.4, -0.2, 0.35}, {0.4, 0.05, 0.44});  // goal inside the box
  EXPECT_EQ(ss->solve(1.0), ob::PlannerStatus::INVALID_GOAL);
  tp::setQuery(*ss, {0.4, -0.2, 0.35}, {0.4, 0.2, 0.65});  // goal above the workspace
  EXPECT_EQ(ss->solve(1.0), ob::PlannerStatus::INVALID_GOAL);
  // A region DDP cannot draw a goal state from.
  struct AboveTheBox : ob::GoalRegion {
    using ob::GoalRegion::GoalRegion;
    double distanceGoal(const ob::State* s) const override {
      return std::max(0.0, 0.5 - planner::statePosition(*si_->getStateSpace(), s).z());
    }
  };
  ss->setGoal(std::make_shared<AboveTheBox>(ss->getSpaceInformation()));
  EXPECT_EQ(ss->solve(1.0), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
}

TEST(DdpPlanner, EveryReportedPathPassesTheMotionValidatorAndRepeatedSolvesKeepTheBest) {
  auto ss = makeSetup();
  tp::setAcross(*ss);
  auto o = fastOptions(sampling::Strategy::Cg);
  o.horizon = 64;
  auto ddp = makeDdp(*ss, o);
  ddp->setMaxBatches(1);
  ss->setPlanner(ddp);
  int exact = 0, approximate = 0, nothing = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int call = 1; call <= 8; ++call) {
    ss->getProblemDefinition()->clearSolutionPaths();
    const ob::PlannerStatus status = ss->solve(10.0);
    EXPECT_EQ(ddp->getBatchCount(), static_cast<unsigned>(call)) << "each solve() draws a new batch";
    if (status == ob::PlannerStatus::TIMEOUT) {
      // Only before anything was found: a batch whose paths all collide on their first motion.
      EXPECT_EQ(exact + approximate, 0) << "a repeated solve() must report the best path so far";
      EXPECT_FALSE(ss->haveSolutionPath());
      ++nothing;
      continue;
    }
    ASSERT_TRUE(status == ob::PlannerStatus::EXACT_SOLUTION || status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
        << status.asString();
    const og::PathGeometric& path = ss->getSolutionPath();
    expectValidPath(path);
    if (status == ob::PlannerStatus::EXACT_SOLUTION) {
      ++exact;
      const double cost = ddp->getBestCost();
      EXPECT_LE(cost, best) << "the best path so far is kept";
      best = cost;
      EXPECT_NEAR(path.length(), cost, 1e-9);
    } else {
      EXPECT_EQ(exact, 0) << "an exact solution, once found, is reported again";
      ++approximate;
      EXPECT_GT(ss->getProblemDefinition()->getSolutionDifference(), 0.0);
    }
  }
  EXPECT_GE(exact + approximate, 4);
  EXPECT_EQ(exact + approximate + nothing, 8);
  // Every sampled path's valid prefix is in the planner data, and the figures add up.
  ob::PlannerData data(ss->getSpaceInformation());
  ddp->getPlannerData(data);
  EXPECT_GT(data.numVertices(), 10u);
  EXPECT_EQ(data.numStartVertices(), 1u);
  EXPECT_EQ(data.properties["batches INTEGER"], "8");
  EXPECT_EQ(data.properties["samples INTEGER"], std::to_string(8 * o.samples));
  EXPECT_EQ(std::stoi(data.properties["valid samples INTEGER"]), static_cast<int>(ddp->getValidSampleCount()));
  EXPECT_GT(std::stod(data.properties["denoise time REAL"]), 0.0);
  EXPECT_EQ(data.properties["denoising steps INTEGER"], std::to_string(8 * o.steps));
  for (unsigned v = 0; v < data.numVertices(); ++v) {
    std::vector<unsigned> out;
    data.getEdges(v, out);
    for (unsigned w : out) EXPECT_TRUE(ss->getSpaceInformation()->checkMotion(data.getVertex(v).getState(), data.getVertex(w).getState()));
  }
}

TEST(DdpPlanner, DrawsNewBatchesWithAnAdvancingSeed) {
  auto ss = makeSetup();
  tp::setOpenQuery(*ss);
  auto ddp = makeDdp(*ss);
  ddp->setMaxBatches(1);
  ss->setPlanner(ddp);
  ss->solve(10.0);
  const Eigen::Vector3d a = positionOf(ss->getSolutionPath(), 8);
  ss->getProblemDefinition()->clearSolutionPaths();
  ss->clear();  // clear() forgets the path but not the seed sequence
  ss->solve(10.0);
  const Eigen::Vector3d b = positionOf(ss->getSolutionPath(), 8);
  EXPECT_NE(a, b);
  // Setting the seed restarts the sequence: the first batch again.
  ddp->setSeed(fastOptions().seed);
  ss->clear();
  ss->solve(10.0);
  EXPECT_EQ(positionOf(ss->getSolutionPath(), 8), a);
}

TEST(DdpPlanner, PlansPositionOnlyProblemsAndSampleableGoalRegions) {
  auto ss = makeSetup(true);
  tp::setOpenQuery(*ss);
  ss->setPlanner(makeDdp(*ss));
  ASSERT_EQ(ss->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  expectValidPath(ss->getSolutionPath());

  auto se3 = makeSetup();
  const auto& si = se3->getSpaceInformation();
  ob::ScopedState<> start(si), g1(si), g2(si);
  planner::setStatePose(*si->getStateSpace(), geometry::Pose(tp::kOpenStart), start.get());
  planner::setStatePose(*si->getStateSpace(), geometry::Pose(tp::kOpenGoal), g1.get());
  planner::setStatePose(*si->getStateSpace(), geometry::Pose(Eigen::Vector3d(0.45, 0.18, 0.5)), g2.get());
  auto goals = std::make_shared<ob::GoalStates>(si);
  goals->addState(g1);
  goals->addState(g2);
  se3->setStartState(start);
  se3->setGoal(goals);
  se3->setPlanner(makeDdp(*se3));
  ASSERT_EQ(se3->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  const og::PathGeometric& path = se3->getSolutionPath();
  expectValidPath(path);
  EXPECT_TRUE(goals->isSatisfied(path.getState(path.getStateCount() - 1)));
}

// Every parameter has a typed setter and getter, which take what its declared name takes and
// refuse what it refuses.
TEST(DdpPlanner, EveryParameterHasATypedSetterThatChecksItsRange) {
  auto ss = makeSetup();
  planner::DdpPlanner ddp(ss->getSpaceInformation());
  ddp.setLateGuidanceScale(2.5);
  EXPECT_DOUBLE_EQ(ddp.getLateGuidanceScale(), 2.5);
  ddp.setGuidanceSwitch(0.25);
  EXPECT_DOUBLE_EQ(ddp.getGuidanceSwitch(), 0.25);
  ddp.setPreferShort(false);
  EXPECT_FALSE(ddp.getPreferShort());
  ddp.setStartNoise(0.5);
  EXPECT_DOUBLE_EQ(ddp.getStartNoise(), 0.5);
  ddp.setHarmonize(0);
  EXPECT_EQ(ddp.getHarmonize(), 0);
  ddp.setSteer(10.0);
  EXPECT_DOUBLE_EQ(ddp.getSteer(), 10.0);
  EXPECT_EQ(ddp.params().getParam("steer")->getValue(), "10");
  EXPECT_THROW(ddp.setLateGuidanceScale(-1), std::invalid_argument);
  EXPECT_THROW(ddp.setGuidanceSwitch(1.5), std::invalid_argument);
  EXPECT_THROW(ddp.setStartNoise(0), std::invalid_argument);
  EXPECT_THROW(ddp.setHarmonize(21), std::invalid_argument);
  EXPECT_THROW(ddp.setSteer(std::nan("")), std::invalid_argument);
  EXPECT_DOUBLE_EQ(ddp.getSteer(), 10.0);  // a refused value leaves the parameter as it was
  // One setter per declared parameter of the option table: the declared names are the table's.
  std::vector<std::string> declared;
  ddp.params().getParamNames(declared);
  for (const auto& p : sampling::samplerParameters()) {
    EXPECT_NE(std::find(declared.begin(), declared.end(), p.name), declared.end()) << p.name;
  }
  for (const auto& p : planner::plannerParameters()) {
    EXPECT_NE(std::find(declared.begin(), declared.end(), p.name), declared.end()) << p.name;
  }
  EXPECT_EQ(declared.size(), sampling::samplerParameters().size() + planner::plannerParameters().size());
}

TEST(DdpPlanner, TheExampleParameterFileConfiguresEveryPlannerItNames) {
  const std::string file = ompl_ddp::testing::sourcePath("config/ompl_planning.yaml");
  // Its paths are relative to the repository root, where a user runs from.
  struct Cwd {
    std::filesystem::path saved = std::filesystem::current_path();
    Cwd() { std::filesystem::current_path(OMPL_DDP_SOURCE_DIR); }
    ~Cwd() { std::filesystem::current_path(saved); }
  } cwd;
  auto ss = makeSetup();
  const auto& si = ss->getSpaceInformation();
  planner::PlannerConfig ddp_config = planner::readPlannerConfig(file, "DDP");
  EXPECT_EQ(ddp_config.type, "ompl_ddp::planner::DdpPlanner");
  // The shipped models may not exist yet: the tiny ones stand in for them.
  ddp_config.parameters["model_dir"] = ompl_ddp::testing::tinyModels().dir;
  planner::DdpPlanner ddp(si);
  EXPECT_TRUE(ddp.params().setParams(ddp_config.parameters));
  // The entry DDP is every parameter at its default (the sampler's, and seed 0).
  EXPECT_EQ(nlohmann::json(ddp.getSamplerOptions()).dump(), nlohmann::json(sampling::SamplerOptions{}).dump());
  EXPECT_EQ(ddp.getMaxBatches(), 0u);
  EXPECT_NE(ddp.getSampler(), nullptr);
  // Every declared key of every entry is known to its planner.
  planner::SeededRRTstar rrt(si, nullptr);
  EXPECT_TRUE(rrt.params().setParams(planner::readPlannerConfig(file, "RRTstarSeeded").parameters));
  planner::SeededPRM prm(si, nullptr);
  EXPECT_TRUE(prm.params().setParams(planner::readPlannerConfig(file, "PRMSeeded").parameters));
  og::RRTConnect connect(si);
  EXPECT_TRUE(connect.params().setParams(planner::readPlannerConfig(file, "RRTConnect").parameters));
  // The objective is the problem's: read beside the parameters, not passed to setParams.
  EXPECT_FALSE(planner::readPlannerConfig(file, "RRTstarSeeded").objective.has_value());
  EXPECT_EQ(planner::makeObjective(si, planner::readPlannerConfig(file, "RRTstarSeeded")), nullptr);
  const planner::PlannerConfig informed = planner::readPlannerConfig(file, "InformedRRTstarSeededClearance");
  ASSERT_TRUE(informed.objective.has_value());
  EXPECT_EQ(*informed.objective, planner::Objective::Clearance);
  EXPECT_EQ(informed.clearance.weight, 1.0);
  EXPECT_EQ(informed.clearance.reference, 0.1);
  EXPECT_NE(std::dynamic_pointer_cast<planner::ClearanceLengthObjective>(planner::makeObjective(si, informed)), nullptr);
  planner::SeededRRTstar informed_rrt(si, nullptr);
  EXPECT_TRUE(informed_rrt.params().setParams(informed.parameters));
  EXPECT_TRUE(informed_rrt.getInformedSampling());
  EXPECT_TRUE(informed_rrt.getTreePruning());
  auto sparse = planner::readPlannerConfig(file, "DDPSparse").parameters;
  sparse["model_dir"] = ompl_ddp::testing::tinyModels().dir;
  EXPECT_TRUE(ddp.params().setParams(sparse));
  EXPECT_EQ(ddp.getStrategy(), "cfg-sparse+cg");
  // The entry DDPFast is the preset distilled, nothing else (its seed drawn from ompl::RNG).
  auto fast = planner::readPlannerConfig(file, "DDPFast").parameters;
  fast["model_dir"] = ompl_ddp::testing::tinyModels().dir;
  planner::DdpPlanner distilled(si);
  EXPECT_TRUE(distilled.params().setParams(fast));
  sampling::SamplerOptions preset = sampling::samplerPreset("distilled").options;
  preset.seed = distilled.getSamplerOptions().seed;
  EXPECT_EQ(nlohmann::json(distilled.getSamplerOptions()).dump(), nlohmann::json(preset).dump());
  // The entry DDPGeneralFast is the preset general-fast with the shipped general model.
  auto general_fast = planner::readPlannerConfig(file, "DDPGeneralFast").parameters;
  EXPECT_EQ(general_fast["model_dir"], "models/general");
  general_fast["model_dir"] = tp::sourcePath("models/general");
  planner::DdpPlanner any_scene(si);
  EXPECT_TRUE(any_scene.params().setParams(general_fast));
  preset = sampling::samplerPreset("general-fast").options;
  preset.seed = any_scene.getSamplerOptions().seed;
  EXPECT_EQ(nlohmann::json(any_scene.getSamplerOptions()).dump(), nlohmann::json(preset).dump());
  try {
    planner::readPlannerConfig(file, "BITstar");
    FAIL() << "no such entry";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("DDPSparse"), std::string::npos) << e.what();
  }
}

TEST(PlannerConfig, AnUnknownObjectiveOrAClearanceTermOutOfRangeIsRefusedByFileEntryAndKey) {
  ompl_ddp::testing::TempDir dir("planner_config_objective");
  const auto write = [&](const std::string& body) {
    std::ofstream(dir.file("p.yaml")) << "planner_configs:\n  Mine:\n    type: ompl_ddp::planner::SeededRRTstar\n" << body;
    return dir.file("p.yaml");
  };
  const auto refused = [&](const std::string& body, const std::string& message) {
    try {
      planner::readPlannerConfig(write(body), "Mine");
      ADD_FAILURE() << "accepted: " << body;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("planner_configs/Mine"), std::string::npos) << e.what();
    }
  };
  refused("    optimization_objective: Shortest\n", "optimization_objective: unknown objective \"Shortest\"");
  refused("    optimization_objective: clearance\n    clearance_weight: -2\n", "clearance weight must be in [0, 100], got -2");
  refused("    clearance_reference: far\n", "clearance_reference: expected a number, got \"far\"");
  const planner::PlannerConfig ok = planner::readPlannerConfig(write("    optimization_objective: PathLengthOptimizationObjective\n"), "Mine");
  EXPECT_EQ(ok.objective.value_or(planner::Objective::Clearance), planner::Objective::Length);
}
