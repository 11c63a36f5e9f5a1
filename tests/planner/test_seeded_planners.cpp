// SeededRRTstar and SeededPRM: the diffusion path (or a given one) as RRT*'s first solution
// and as PRM milestones.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <string>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>

#include "ompl_ddp/planner/objectives.h"
#include "ompl_ddp/planner/planner_factory.h"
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

struct CostLog {
  std::mutex mutex;
  std::vector<double> costs;
  std::vector<std::size_t> states;
  void attach(og::SimpleSetup& ss) {
    ss.getProblemDefinition()->setIntermediateSolutionCallback(
        [this](const ob::Planner*, const std::vector<const ob::State*>& s, const ob::Cost c) {
          std::lock_guard<std::mutex> lock(mutex);
          costs.push_back(c.value());
          states.push_back(s.size());
        });
  }
};

og::PathGeometric pathThrough(const ob::SpaceInformationPtr& si, const std::vector<Eigen::Vector3d>& points) {
  og::PathGeometric path(si);
  ob::ScopedState<> s(si);
  for (const auto& p : points) {
    planner::setStatePose(*si->getStateSpace(), geometry::Pose(p), s.get());
    path.append(s.get());
  }
  return path;
}

}  // namespace

TEST(SeededRRTstar, ReceivesTheDiffusionPathAsItsFirstSolutionAndImprovesIt) {
  auto ss = makeSetup();
  tp::setOpenQuery(*ss);
  const auto& si = ss->getSpaceInformation();
  auto paths = std::make_shared<planner::DiffusionBatchCache>(si, plannerFixture().sampler, fastOptions());
  auto rrt = std::make_shared<planner::SeededRRTstar>(si, paths);
  ss->setPlanner(rrt);
  CostLog log;
  log.attach(*ss);
  ASSERT_EQ(ss->solve(0.5), ob::PlannerStatus::EXACT_SOLUTION);
  const auto batch = paths->batch();
  ASSERT_NE(batch, nullptr);
  ASSERT_GE(batch->best_solution, 0) << "the tiny model should solve the open query";
  const og::PathGeometric& seed = *batch->paths[static_cast<std::size_t>(batch->best_solution)];
  ASSERT_FALSE(log.costs.empty());
  // The first solution RRT* reports is the diffusion path itself, with all its states.
  EXPECT_NEAR(log.costs.front(), seed.length(), 1e-9);
  EXPECT_NEAR(rrt->getSeedCost(), seed.length(), 1e-9);
  EXPECT_EQ(log.states.front(), seed.getStateCount() - 2);
  EXPECT_EQ(rrt->getSeedStateCount(), seed.getStateCount() - 1);
  // ...and it only gets better from there.
  for (std::size_t i = 1; i < log.costs.size(); ++i) EXPECT_LE(log.costs[i], log.costs[i - 1] + 1e-12);
  EXPECT_LE(ss->getSolutionPath().length(), seed.length() + 1e-9);
  EXPECT_EQ(planner::validPrefixLength(*si, ss->getSolutionPath()), ss->getSolutionPath().getStateCount());
  // clear() drops the batch: the next run samples a new one.
  ss->clear();
  ss->solve(0.2);
  EXPECT_EQ(paths->batchesSampled(), 2u);
}

TEST(SeededRRTstar, StartsFromAGivenPath) {
  auto ss = makeSetup();
  tp::setAcross(*ss);
  const auto& si = ss->getSpaceInformation();
  auto rrt = std::make_shared<planner::SeededRRTstar>(si, nullptr);
  const og::PathGeometric over = pathThrough(si, {{0.4, -0.2, 0.35}, {0.4, -0.15, 0.5}, {0.4, 0.15, 0.5}, {0.4, 0.2, 0.35}});
  rrt->setSeedPath(over);
  ss->setPlanner(rrt);
  CostLog log;
  log.attach(*ss);
  ASSERT_EQ(ss->solve(0.3), ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_FALSE(log.costs.empty());
  EXPECT_NEAR(log.costs.front(), over.length(), 1e-9);
  EXPECT_LE(ss->getSolutionPath().length(), over.length() + 1e-9);
}

TEST(SeededRRTstar, ParametersAreDeclared) {
  auto ss = makeSetup();
  planner::SeededRRTstar rrt(ss->getSpaceInformation(), nullptr);
  EXPECT_TRUE(rrt.params().setParams({{"diffusion_ratio", "0.25"}, {"diffusion_spread", "0.02"}, {"range", "0.1"}}));
  EXPECT_DOUBLE_EQ(rrt.getDiffusionRatio(), 0.25);
  EXPECT_DOUBLE_EQ(rrt.getDiffusionSpread(), 0.02);
  EXPECT_FALSE(rrt.params().setParam("diffusion_ratio", "2"));
  EXPECT_DOUBLE_EQ(rrt.getDiffusionRatio(), 0.25);
}

TEST(SeededPRM, PutsTheDiffusionPathIntoItsRoadmap) {
  auto ss = makeSetup();
  tp::setOpenQuery(*ss);
  const auto& si = ss->getSpaceInformation();
  auto paths = std::make_shared<planner::DiffusionBatchCache>(si, plannerFixture().sampler, fastOptions());
  auto prm = std::make_shared<planner::SeededPRM>(si, paths);
  ss->setPlanner(prm);
  ASSERT_EQ(ss->solve(2.0), ob::PlannerStatus::EXACT_SOLUTION);
  const auto batch = paths->batch();
  ASSERT_NE(batch, nullptr);
  ASSERT_GE(batch->best_solution, 0);
  const og::PathGeometric& seed = *batch->paths[static_cast<std::size_t>(batch->best_solution)];
  EXPECT_EQ(prm->getSeedStateCount(), seed.getStateCount() - 2);
  ob::PlannerData data(si);
  prm->getPlannerData(data);
  // Every interior state of the diffusion path is a roadmap vertex.
  for (std::size_t i = 1; i + 1 < seed.getStateCount(); ++i) {
    bool found = false;
    for (unsigned v = 0; v < data.numVertices() && !found; ++v) found = si->equalStates(data.getVertex(v).getState(), seed.getState(i));
    EXPECT_TRUE(found) << "state " << i;
  }
  EXPECT_EQ(planner::validPrefixLength(*si, ss->getSolutionPath()), ss->getSolutionPath().getStateCount());
}

// A seed that does not reach the goal (a path straight through the box: only its prefix up to
// the box is valid) leaves the seeded RRT* and Informed RRT* to solve the query as their
// unseeded selves do, on the clearance-aware objective too.
TEST(SeededRRTstar, WithoutAValidSeedSolvesLikeItsUnseededSelf) {
  for (bool informed : {false, true}) {
    auto ss = makeSetup();
    tp::setAcross(*ss);
    const auto& si = ss->getSpaceInformation();
    ss->setOptimizationObjective(planner::makeObjective(si, planner::Objective::Clearance));
    auto rrt = std::make_shared<planner::SeededRRTstar>(si, nullptr);
    if (informed) {
      rrt->setInformedSampling(true);
      rrt->setTreePruning(true);
      rrt->setAdmissibleCostToCome(true);
      rrt->setSampleRejection(false);
      rrt->setNewStateRejection(false);
    }
    rrt->setSeedPath(pathThrough(si, {{0.4, -0.2, 0.35}, {0.4, 0.0, 0.35}, {0.4, 0.2, 0.35}}));  // through the box
    ss->setPlanner(rrt);
    ASSERT_EQ(ss->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION) << (informed ? "informed" : "plain");
    EXPECT_TRUE(std::isnan(rrt->getSeedCost())) << "the seed did not reach the goal";
    EXPECT_EQ(planner::validPrefixLength(*si, ss->getSolutionPath()), ss->getSolutionPath().getStateCount());
  }
}

namespace {

// A property of the planner's data, as a number.
double plannerProperty(const ob::Planner& p, const std::string& name) {
  ob::PlannerData data(p.getSpaceInformation());
  p.getPlannerData(data);
  return std::stod(data.properties.at(name));
}

}  // namespace

// Informed RRT*'s settings: the seed is the first solution, and the samples inside the seed's
// informed set mix diffusion states with the objective's informed samples.
TEST(SeededInformedRRTstar, MixesDiffusionStatesIntoItsInformedSamples) {
  auto ss = makeSetup();
  tp::setOpenQuery(*ss);
  const auto& si = ss->getSpaceInformation();
  const ob::OptimizationObjectivePtr objective = planner::makeObjective(si, planner::Objective::Clearance);
  objective->setCostThreshold(ob::Cost(0.0));  // anytime: use the whole time
  ss->setOptimizationObjective(objective);
  planner::PlannerModels models;
  models.sampler = plannerFixture().sampler;
  models.options = fastOptions();
  models.mix = {0.5, 0.005};
  const ob::PlannerPtr p = planner::makePlanner("InformedRRTstar-seeded", si, models);
  auto* rrt = dynamic_cast<planner::SeededRRTstar*>(p.get());
  ASSERT_NE(rrt, nullptr);
  ss->setPlanner(p);
  CostLog log;
  log.attach(*ss);
  ASSERT_EQ(ss->solve(0.5), ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_FALSE(std::isnan(rrt->getSeedCost())) << "the tiny model should solve the open query";
  ASSERT_FALSE(log.costs.empty());
  EXPECT_NEAR(log.costs.front(), rrt->getSeedCost(), 1e-9) << "the seed is the first solution";
  for (std::size_t i = 1; i < log.costs.size(); ++i) EXPECT_LE(log.costs[i], log.costs[i - 1] + 1e-12);
  const double drawn = plannerProperty(*rrt, "diffusion samples INTEGER");
  const double iterations = rrt->numIterations();
  // The open query's seed is nearly straight: its informed set is thin, and only diffusion states
  // inside it are taken (DiffusionInformedSampler's own test counts the mix).
  EXPECT_GT(drawn, 0.0) << "the planner samples through DiffusionInformedSampler";
  EXPECT_LT(drawn, 0.6 * iterations) << drawn << " diffusion samples in " << iterations << " iterations";
}

// BIT* in SE(3): with an objective whose informed sampler gives up it plans and returns, query
// after query, and keeps to its budget once it prunes (after the first solution; it drops its
// unconnected samples there); it solves a goal whose rotation differs; with OMPL's own path
// length objective it refuses (that sampler hangs in SE(3)).
TEST(BITstar, PlansInSE3WithAnObjectiveWhoseSamplerGivesUp) {
  auto ss = makeSetup();
  tp::setAcross(*ss);
  const auto& si = ss->getSpaceInformation();
  const ob::PlannerPtr p = planner::makePlanner("BITstar", si);
  EXPECT_TRUE(p->as<og::BITstar>()->getDropSamplesOnPrune());
  EXPECT_FALSE(planner::makePlanner("BITstar", makeSetup(true)->getSpaceInformation())->as<og::BITstar>()->getDropSamplesOnPrune())
      << "OMPL's default among positions";
  ss->setPlanner(p);
  const auto timedSolve = [&](double budget, double* seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = ss->solve(budget);
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return status;
  };
  for (planner::Objective objective : {planner::Objective::Length, planner::Objective::Clearance}) {
    const auto o = planner::makeObjective(si, objective);
    ss->setOptimizationObjective(o);
    for (int query = 0; query < 3; ++query) {
      const std::string what = std::string(planner::toString(objective)) + " query " + std::to_string(query);
      ss->clear();
      // The threshold is infinite: the first solution ends the solve, however long it takes here.
      double seconds = 0;
      ASSERT_EQ(timedSolve(20.0, &seconds), ob::PlannerStatus::EXACT_SOLUTION) << what;
      EXPECT_EQ(planner::validPrefixLength(*si, ss->getSolutionPath()), ss->getSolutionPath().getStateCount());
      // Anytime from there: it samples the informed set and prunes, and ends near its budget.
      o->setCostThreshold(ob::Cost(0.0));
      EXPECT_EQ(timedSolve(0.3, &seconds), ob::PlannerStatus::EXACT_SOLUTION) << what;
      EXPECT_LT(seconds, 0.8) << what;
      o->setCostThreshold(o->infiniteCost());
    }
  }
  // A goal turned by 2 rad about z: BIT* samples only states whose whole-state heuristic is at
  // least its start's cost-to-go, which the positions alone never reach.
  const auto& across = plannerFixture().scene.query("across");
  ob::ScopedState<> start(si), turned(si);
  planner::setStatePose(*si->getStateSpace(), geometry::Pose(across.start.position), start.get());
  planner::setStatePose(*si->getStateSpace(),
                        geometry::Pose(across.goal.position, Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()))),
                        turned.get());
  ss->setStartAndGoalStates(start, turned);
  ss->setOptimizationObjective(planner::makeObjective(si, planner::Objective::Clearance));
  ss->clear();
  double seconds = 0;
  EXPECT_EQ(timedSolve(20.0, &seconds), ob::PlannerStatus::EXACT_SOLUTION) << "a turned goal";
  EXPECT_LT(seconds, 5.0);
  ss->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  ss->clear();
  EXPECT_EQ(ss->solve(0.2), ob::PlannerStatus::ABORT);
}
