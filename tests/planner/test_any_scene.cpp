// DdpPlanner in a SimpleSetup whose validity checker is the user's own code: a model that plans
// in any scene (here a tiny prior trained on the empty workspace) reads the scene from the
// checker (planner/validity_scene.h), plans around obstacles no scene file holds, reads it
// again after clear(), and refuses a space its models were not trained for.
#include <gtest/gtest.h>

#include <filesystem>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>

#include "../support/tiny_model.h"
#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/model/trainer.h"
#include "ompl_ddp/planner/ddp_planner.h"
#include "ompl_ddp/planner/state_space.h"
#include "ompl_ddp/planner/validity_scene.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace ompl_ddp;
using ompl_ddp::testing::sourcePath;

namespace {

// A prior over straight paths of the empty workspace, trained once per test process.
std::string priorDirectory() {
  static const std::string dir = [] {
    const std::string d = (std::filesystem::path(OMPL_DDP_BINARY_DIR) / "test_tmp" / "any_scene_prior").string();
    std::filesystem::create_directories(d);
    data::GenerateOptions g;
    g.paths = 2000;
    g.length = 16;
    g.seed = 2;
    g.progress = false;
    data::writeDataset(data::generateDataset(scene::loadScene(sourcePath("config/scenes/empty.yaml")), g), d + "/data.npz");
    model::train(ompl_ddp::testing::tinyTrainOptions(d + "/data.npz", d + "/dense.ckpt", scene::RewardType::Dense, 400));
    return d;
  }();
  return dir;
}

// The user's scene: a block across the middle of the workspace and a ball, as a lambda.
bool userValid(const ob::State* s) {
  const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
  const Eigen::Vector3d p(se3->getX(), se3->getY(), se3->getZ());
  const bool in_block = p.x() >= 0.3 && p.x() <= 0.5 && p.y() >= -0.05 && p.y() <= 0.05 && p.z() <= 0.45;
  const bool in_ball = (p - Eigen::Vector3d(0.4, 0.15, 0.5)).norm() < 0.03;
  return !in_block && !in_ball;
}

og::SimpleSetupPtr userSetup(double z_max = 0.6) {
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  bounds.setLow(0, 0.3), bounds.setHigh(0, 0.5);
  bounds.setLow(1, -0.25), bounds.setHigh(1, 0.25);
  bounds.setLow(2, 0.3), bounds.setHigh(2, z_max);
  space->setBounds(bounds);
  auto ss = std::make_shared<og::SimpleSetup>(space);
  ss->setStateValidityChecker(userValid);
  ss->getSpaceInformation()->setStateValidityCheckingResolution(0.005);
  ob::ScopedState<ob::SE3StateSpace> start(space), goal(space);
  start->setXYZ(0.4, -0.2, 0.35);
  start->rotation().setIdentity();
  goal->setXYZ(0.4, 0.2, 0.35);  // the block is in the way
  goal->rotation().setIdentity();
  ss->setStartAndGoalStates(start, goal);
  return ss;
}

}  // namespace

TEST(ValidityScene, TheCheckersInvalidCellsBecomeBoxes) {
  const auto ss = userSetup();
  ss->setup();
  const scene::Scene s = planner::sceneFromValidityChecker(*ss->getSpaceInformation(), 0.01);
  EXPECT_EQ(s.workspace_max.z(), 0.6);
  EXPECT_FALSE(s.obstacles.empty());
  const scene::CollisionWorld world(s);
  EXPECT_TRUE(world.inCollision(Eigen::Vector3d(0.4, 0.0, 0.4)));   // in the block
  EXPECT_TRUE(world.inCollision(Eigen::Vector3d(0.4, 0.15, 0.5)));  // in the ball
  EXPECT_FALSE(world.inCollision(Eigen::Vector3d(0.4, -0.15, 0.4)));
  EXPECT_FALSE(world.inCollision(Eigen::Vector3d(0.4, 0.0, 0.5)));  // above the block
  // Within one cell of the block's face.
  EXPECT_NEAR(world.signedClearance(Eigen::Vector3d(0.4, -0.1, 0.4)), 0.05, 0.01);
  EXPECT_THROW(planner::sceneFromValidityChecker(*ss->getSpaceInformation(), 0.0), std::invalid_argument);
}

TEST(DdpPlannerAnyScene, PlansAroundTheUsersObstaclesFromItsValidityCheckerAlone) {
  const auto ss = userSetup();
  auto ddp = std::make_shared<planner::DdpPlanner>(ss->getSpaceInformation(), priorDirectory());
  // A model of any scene starts from the preset general: its collision cost and its start from
  // the scene's route.
  ASSERT_TRUE(ddp->getSamplerOptions().cost_weight_collision.has_value());
  EXPECT_EQ(*ddp->getSamplerOptions().cost_weight_collision, 0.003);
  EXPECT_EQ(ddp->getSamplerOptions().collision_margin, 0.02);
  EXPECT_EQ(ddp->getSamplerOptions().start_noise, 0.3);
  EXPECT_TRUE(ddp->getSamplerOptions().route_start);
  ASSERT_TRUE(ddp->params().setParams({{"strategy", "cg"}, {"horizon", "48"}, {"samples", "8"}, {"steps", "20"},
                                       {"harmonize", "0"}, {"start_repeats", "2"}, {"goal_repeats", "2"}, {"seed", "1"}}));
  ss->setPlanner(ddp);
  ASSERT_EQ(ss->solve(20.0), ob::PlannerStatus::EXACT_SOLUTION);
  const og::PathGeometric& path = ss->getSolutionPath();
  for (std::size_t i = 0; i < path.getStateCount(); ++i) EXPECT_TRUE(userValid(path.getState(i))) << i;
  EXPECT_TRUE(path.check());
  // The sampler's scene is the checker's, not a file's.
  ASSERT_NE(ddp->getSampler(), nullptr);
  EXPECT_EQ(ddp->getSampler()->world().scene().name, "validity checker");
  const auto first = ddp->getSampler();
  ss->getProblemDefinition()->clearSolutionPaths();
  ASSERT_EQ(ss->solve(20.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(ddp->getSampler(), first);  // kept while the checker is the same
  ddp->clear();
  EXPECT_EQ(ddp->getSampler(), nullptr);  // read again at the next solve
}

TEST(DdpPlannerAnyScene, RefusesASpaceOutsideItsWorkspaceAndModelsOfOneScene) {
  const auto ss = userSetup(0.7);
  auto ddp = std::make_shared<planner::DdpPlanner>(ss->getSpaceInformation(), priorDirectory());
  ss->setPlanner(ddp);
  EXPECT_EQ(ss->solve(5.0), ob::PlannerStatus::ABORT);
  // The tiny models of scn1 plan only in scn1: without its scene they are refused by name.
  try {
    planner::DdpPlanner per_scene(ss->getSpaceInformation(), ompl_ddp::testing::tinyModels().dir);
    FAIL() << "models of one scene were taken for any scene";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("plan only in the scene they were trained for"), std::string::npos) << e.what();
  }
}

// The shipped general model (models/general) with the planner's defaults, in the user's scene
// of a lambda: the block and the ball were never a scene of its training.
TEST(DdpPlannerAnyScene, TheShippedGeneralModelPlansInTheUsersScene) {
  const std::string dir = sourcePath("models/general");
  if (!std::filesystem::exists(dir + "/dense.ckpt")) GTEST_SKIP() << dir << " does not exist";
  const auto ss = userSetup();
  auto ddp = std::make_shared<planner::DdpPlanner>(ss->getSpaceInformation(), dir);
  ddp->setSeed(3);
  ss->setPlanner(ddp);
  ASSERT_EQ(ss->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  const og::PathGeometric& path = ss->getSolutionPath();
  for (std::size_t i = 0; i < path.getStateCount(); ++i) EXPECT_TRUE(userValid(path.getState(i))) << i;
  EXPECT_TRUE(path.check());
  EXPECT_EQ(ddp->getSampler()->world().scene().name, "validity checker");
}
