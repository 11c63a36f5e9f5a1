// SceneValidityChecker and SceneMotionValidator against the scene's FCL world.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/MaximizeMinClearanceObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_ddp/planner/objectives.h"
#include "ompl_ddp/planner/scene_validity.h"
#include "ompl_ddp/planner/state_space.h"
#include "planner_fixture.h"

using namespace ompl_ddp;
namespace tp = ompl_ddp::testing;
namespace ob = ompl::base;
namespace og = ompl::geometric;
using tp::makeSetup;
using tp::plannerFixture;

namespace {

ob::ScopedState<> stateAt(const ob::SpaceInformationPtr& si, const Eigen::Vector3d& p) {
  ob::ScopedState<> s(si);
  planner::setStatePose(*si->getStateSpace(), geometry::Pose(p), s.get());
  return s;
}

}  // namespace

TEST(SceneValidity, ValidMeansInsideTheWorkspaceAndOutsideEveryObstacle) {
  for (bool position_only : {false, true}) {
    auto ss = makeSetup(position_only);
    const auto& si = ss->getSpaceInformation();
    EXPECT_TRUE(si->isValid(stateAt(si, {0.4, -0.2, 0.35}).get()));
    EXPECT_TRUE(si->isValid(stateAt(si, {0.4, 0.0, 0.5}).get()));
    EXPECT_FALSE(si->isValid(stateAt(si, {0.4, 0.0, 0.4}).get()));   // inside the box
    EXPECT_FALSE(si->isValid(stateAt(si, {0.4, -0.3, 0.35}).get()));  // outside the workspace
    const auto* checker = si->getStateValidityChecker().get();
    EXPECT_NEAR(checker->clearance(stateAt(si, {0.4, 0.0, 0.5}).get()), 0.05, 1e-9);
    EXPECT_NEAR(checker->clearance(stateAt(si, {0.4, 0.0, 0.43}).get()), -0.02, 1e-9);  // 2 cm deep
    double d = 0;
    EXPECT_TRUE(checker->isValid(stateAt(si, {0.4, -0.15, 0.35}).get(), d));
    EXPECT_NEAR(d, 0.05, 1e-9);
  }
}

TEST(SceneValidity, ClearanceIsWhatMaximizeMinClearanceObjectiveMeasures) {
  auto ss = makeSetup();
  const auto& si = ss->getSpaceInformation();
  ob::MaximizeMinClearanceObjective objective(si);
  og::PathGeometric path(si);
  path.append(stateAt(si, {0.4, -0.2, 0.5}).get());
  path.append(stateAt(si, {0.4, 0.0, 0.47}).get());  // 2 cm above the box
  path.append(stateAt(si, {0.4, 0.2, 0.5}).get());
  EXPECT_NEAR(objective.stateCost(path.getState(1)).value(), 0.02, 1e-9);
  EXPECT_NEAR(path.cost(std::make_shared<ob::MaximizeMinClearanceObjective>(si)).value(), 0.02, 1e-9);
}

TEST(SceneValidity, MotionValidatorAgreesWithADenseCheckOfTheSegment) {
  auto ss = makeSetup();
  const auto& si = ss->getSpaceInformation();
  si->setup();
  const auto& world = *plannerFixture().world;
  ompl::RNG rng(7);
  auto sampler = si->allocStateSampler();
  ob::ScopedState<> a(si), b(si), last(si);
  int free_segments = 0, blocked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    do {
      sampler->sampleUniform(a.get());
    } while (!si->isValid(a.get()));
    sampler->sampleUniform(b.get());
    const Eigen::Vector3d pa = planner::statePosition(*si->getStateSpace(), a.get());
    const Eigen::Vector3d pb = planner::statePosition(*si->getStateSpace(), b.get());
    bool dense_free = world.isValid(pb);
    for (int k = 0; k <= 2000 && dense_free; ++k) dense_free = world.isValid(pa + (pb - pa) * (k / 2000.0));
    const bool ok = si->checkMotion(a.get(), b.get());
    if (ok) {
      EXPECT_TRUE(dense_free) << "segment accepted although a point on it collides";
      ++free_segments;
    } else {
      ++blocked;
      std::pair<ob::State*, double> lv(last.get(), -1.0);
      EXPECT_FALSE(si->getMotionValidator()->checkMotion(a.get(), b.get(), lv));
      EXPECT_GE(lv.second, 0.0);
      EXPECT_LE(lv.second, 1.0);
      EXPECT_TRUE(si->isValid(last.get())) << "the last valid state of a blocked motion is invalid";
      // Up to the last valid state the motion is free.
      const Eigen::Vector3d pl = planner::statePosition(*si->getStateSpace(), last.get());
      for (int k = 0; k <= 200; ++k) EXPECT_TRUE(world.isValid(pa + (pl - pa) * (k / 200.0)));
    }
  }
  EXPECT_GT(free_segments, 20);
  EXPECT_GT(blocked, 20);
}

// useScene's margin: a state closer than it to an obstacle is invalid, a motion passing closer
// is refused, clearance() stays the true distance; a negative margin is refused.
TEST(SceneValidity, AMarginMakesStatesAndMotionsCloserThanItInvalid) {
  const auto& f = plannerFixture();
  auto ss = makeSetup();
  const auto& si = ss->getSpaceInformation();
  planner::useScene(si, f.world, 0.03);
  si->setup();
  const auto* checker = si->getStateValidityChecker().get();
  const auto near = stateAt(si, {0.4, 0.0, 0.47});  // 2 cm above the box
  const auto far = stateAt(si, {0.4, 0.0, 0.49});   // 4 cm above it
  EXPECT_FALSE(si->isValid(near.get()));
  EXPECT_TRUE(si->isValid(far.get()));
  EXPECT_NEAR(checker->clearance(near.get()), 0.02, 1e-9) << "clearance() is the true distance";
  double d = 0;
  EXPECT_FALSE(checker->isValid(near.get(), d));
  EXPECT_NEAR(d, 0.02, 1e-9);
  EXPECT_TRUE(checker->isValid(far.get(), d));
  EXPECT_NEAR(d, 0.04, 1e-9);
  const auto high_a = stateAt(si, {0.4, -0.2, 0.50}), high_b = stateAt(si, {0.4, 0.0, 0.50});
  EXPECT_TRUE(si->checkMotion(high_a.get(), high_b.get())) << "5 cm from the box all along";
  // From 4 cm beside the box's side face (y = -0.14, z = 0.44) to 4 cm above its top: the
  // segment passes its edge (y = -0.1, z = 0.45) at 1.3 cm.
  const auto side = stateAt(si, {0.4, -0.14, 0.44}), top = stateAt(si, {0.4, -0.06, 0.49});
  ASSERT_TRUE(si->isValid(side.get()));
  ASSERT_TRUE(si->isValid(top.get()));
  EXPECT_FALSE(si->checkMotion(side.get(), top.get())) << "the segment passes the edge closer than the margin";
  planner::useScene(si, f.world, 0.0);
  EXPECT_TRUE(si->checkMotion(side.get(), top.get())) << "without the margin it is free";
  EXPECT_THROW(planner::useScene(si, f.world, -0.01), std::invalid_argument);
  EXPECT_THROW(planner::useScene(si, f.world, std::nan("")), std::invalid_argument);
  try {
    planner::withMargin(f.world, -1);
    FAIL() << "a negative margin was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("margin must be >= 0 m, got -1"), std::string::npos) << e.what();
  }
}

// The clearance-aware objective in closed form: a motion of length d between states of
// penalties p1 and p2 costs d (1 + w (p1 + p2) / 2), p = max(0, 1 - c / reference)^2; never
// less than the length; weight 0 is path length; bad settings refused by name.
TEST(ClearanceObjective, CostsTheLengthTimesOnePlusTheWeightedShortfallAndNeverLessThanTheLength) {
  auto ss = makeSetup(true);  // positions: distance is the Euclidean one
  const auto& si = ss->getSpaceInformation();
  planner::ClearanceTerm term;
  term.weight = 2.0;
  term.reference = 0.1;
  const planner::ClearanceLengthObjective objective(si, term);
  const auto a = stateAt(si, {0.35, 0.0, 0.47});  // 2 cm above the box: p = (1 - 0.2)^2 = 0.64
  const auto b = stateAt(si, {0.40, 0.0, 0.47});
  const auto far = stateAt(si, {0.40, 0.0, 0.58});  // 13 cm above: beyond the reference, p = 0
  EXPECT_NEAR(objective.penalty(a.get()), 0.64, 1e-9);
  EXPECT_NEAR(objective.penalty(far.get()), 0.0, 1e-12);
  EXPECT_NEAR(objective.motionCost(a.get(), b.get()).value(), 0.05 * (1 + 2.0 * 0.64), 1e-9);
  EXPECT_NEAR(objective.motionCost(b.get(), far.get()).value(), 0.11 * (1 + 2.0 * 0.32), 1e-9);
  ompl::RNG rng(3);
  ob::ScopedState<> s1(si), s2(si);
  for (int i = 0; i < 200; ++i) {
    si->allocStateSampler()->sampleUniform(s1.get());
    si->allocStateSampler()->sampleUniform(s2.get());
    EXPECT_GE(objective.motionCost(s1.get(), s2.get()).value(), si->distance(s1.get(), s2.get()) - 1e-12);
  }
  const auto length = planner::makeObjective(si, planner::Objective::Clearance, planner::ClearanceTerm{0.0, 0.1});
  EXPECT_NEAR(length->motionCost(a.get(), b.get()).value(), 0.05, 1e-12);
  EXPECT_TRUE(planner::makeObjective(si, planner::Objective::Length)->isSatisfied(ob::Cost(1e9)));  // infinite threshold
  EXPECT_EQ(planner::objectiveFromString("clearance"), planner::Objective::Clearance);
  EXPECT_THROW(planner::objectiveFromString("time"), std::invalid_argument);
  try {
    planner::ClearanceTerm{-1.0, 0.1}.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("clearance weight must be in [0, 100], got -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW((planner::ClearanceTerm{1.0, 0.0}.validate()), std::invalid_argument);
  EXPECT_THROW((planner::ClearanceTerm{1.0, std::nan("")}.validate()), std::invalid_argument);
}

// The heuristic of a motion is its length: a lower bound on the cost of any path between its ends
// (a detour away from the obstacle can cost less than the straight motion past it), and free of
// the clearance queries that motionCost makes, since BIT* and Informed RRT* call it for every edge
// they order or prune.
TEST(ClearanceObjective, TheMotionHeuristicIsTheLengthALowerBoundThatQueriesNoClearance) {
  auto ss = makeSetup(true);
  const auto& si = ss->getSpaceInformation();
  const planner::ClearanceLengthObjective objective(si, planner::ClearanceTerm{2.0, 0.1});
  const auto a = stateAt(si, {0.35, 0.0, 0.47});
  const auto b = stateAt(si, {0.40, 0.0, 0.47});
  EXPECT_NEAR(objective.motionCostHeuristic(a.get(), b.get()).value(), 0.05, 1e-12);
  EXPECT_GT(objective.motionCost(a.get(), b.get()).value(), 0.06);
  struct CountingChecker : ob::StateValidityChecker {
    explicit CountingChecker(const ob::SpaceInformationPtr& s) : ob::StateValidityChecker(s) {}
    bool isValid(const ob::State*) const override { return true; }
    double clearance(const ob::State*) const override { return ++count, 0.0; }
    mutable int count{0};
  };
  auto counting = std::make_shared<CountingChecker>(si);
  si->setStateValidityChecker(counting);
  objective.motionCostHeuristic(a.get(), b.get());
  EXPECT_EQ(counting->count, 0);
  objective.motionCost(a.get(), b.get());
  EXPECT_EQ(counting->count, 2) << "the checker is the one the objective asks";
}

// The informed sampler of the project's objectives in SE(3), between two costs as BIT* asks:
// with the lower cost at the start's whole-state cost-to-go (a goal turned by 2 rad, so that the
// positions' detour alone never reaches it) it draws states, each of a whole-state heuristic in
// [lower, upper); below the upper cost alone as OMPL's does.
TEST(InformedSampler, BetweenTwoCostsMeasuresTheWholeStateAsBITstarDoes) {
  auto ss = makeSetup();
  const auto& si = ss->getSpaceInformation();
  ob::ScopedState<> start(si), goal(si), s(si);
  planner::setStatePose(*si->getStateSpace(), geometry::Pose(Eigen::Vector3d(0.3, -0.2, 0.4)), start.get());
  planner::setStatePose(*si->getStateSpace(),
                        geometry::Pose(Eigen::Vector3d(0.3, 0.2, 0.4), Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()))),
                        goal.get());
  ss->setStartAndGoalStates(start, goal);
  for (planner::Objective kind : {planner::Objective::Length, planner::Objective::Clearance}) {
    const auto objective = planner::makeObjective(si, kind);
    ss->getProblemDefinition()->setOptimizationObjective(objective);
    const auto sampler = objective->allocInformedStateSampler(ss->getProblemDefinition(), 100);
    const ob::Cost lower(si->distance(start.get(), goal.get()));
    const ob::Cost upper(lower.value() + 1.0);
    int drawn = 0;
    for (int i = 0; i < 50; ++i) {
      if (!sampler->sampleUniform(s.get(), lower, upper)) continue;
      ++drawn;
      const double h = si->distance(start.get(), s.get()) + si->distance(s.get(), goal.get());
      EXPECT_GE(h, lower.value() - 1e-9);
      EXPECT_LT(h, upper.value() + 1e-9);
    }
    EXPECT_GE(drawn, 25) << planner::toString(kind);
    EXPECT_TRUE(sampler->sampleUniform(s.get(), objective->infiniteCost())) << "no solution yet: anywhere";
  }
}
