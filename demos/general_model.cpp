// The general model in a SimpleSetup whose obstacles exist only in the user's own validity
// checker: a lambda over a shelf and a post that no scene file describes. DdpPlanner reads the
// scene from the checker (its invalid cells on a 1 cm grid), then plans as with any OMPL planner;
// RRTConnect with simplification solves the same problem for comparison.
//   demo_general_model [MODEL_DIR]      (default: models/general)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "ompl_ddp/planner/ddp_planner.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// A shelf board across the workspace at mid height, and a post in front of it.
bool valid(const ob::State* s) {
  const auto* p = s->as<ob::SE3StateSpace::StateType>();
  const bool board = p->getX() > 0.32 && p->getX() < 0.48 && p->getY() > -0.04 && p->getY() < 0.04 && p->getZ() < 0.47;
  const double dx = p->getX() - 0.40, dy = p->getY() + 0.12;
  const bool post = dx * dx + dy * dy < 0.025 * 0.025 && p->getZ() < 0.42;
  return !board && !post;
}

og::SimpleSetup makeSetup() {
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);  // the general model's workspace
  bounds.setLow(0, 0.3), bounds.setHigh(0, 0.5);
  bounds.setLow(1, -0.25), bounds.setHigh(1, 0.25);
  bounds.setLow(2, 0.3), bounds.setHigh(2, 0.6);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker(valid);
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.002);
  ob::ScopedState<ob::SE3StateSpace> start(space), goal(space);
  start->setXYZ(0.40, -0.21, 0.36);
  start->rotation().setIdentity();
  goal->setXYZ(0.42, 0.20, 0.34);  // behind the board
  goal->rotation().setIdentity();
  ss.setStartAndGoalStates(start, goal);
  return ss;
}

// The path's length in space (SE(3)'s own distance adds the rotations).
double translationalLength(const og::PathGeometric& path) {
  double length = 0;
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    const auto* a = path.getState(i - 1)->as<ob::SE3StateSpace::StateType>();
    const auto* b = path.getState(i)->as<ob::SE3StateSpace::StateType>();
    length += std::hypot(b->getX() - a->getX(), b->getY() - a->getY(), b->getZ() - a->getZ());
  }
  return length;
}

void report(const char* name, og::SimpleSetup& ss, ob::PlannerStatus status, double seconds) {
  std::printf("%-24s %-16s %6.1f ms", name, status.asString().c_str(), 1e3 * seconds);
  if (ss.haveExactSolutionPath()) {
    std::printf("  translational length %.3f m, %zu states", translationalLength(ss.getSolutionPath()), ss.getSolutionPath().getStateCount());
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string models = argc > 1 ? argv[1] : "models/general";

  og::SimpleSetup ss = makeSetup();
  auto ddp = std::make_shared<ompl_ddp::planner::DdpPlanner>(ss.getSpaceInformation(), models);
  ddp->setSeed(1);
  ss.setPlanner(ddp);
  auto t0 = std::chrono::steady_clock::now();
  ob::PlannerStatus status = ss.solve(5.0);
  report("DdpPlanner (first solve)", ss, status, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (!ss.haveExactSolutionPath()) return 1;
  // The scene read from the checker is kept: the second query costs only its sampling.
  ss.getProblemDefinition()->clearSolutionPaths();
  t0 = std::chrono::steady_clock::now();
  status = ss.solve(5.0);
  report("DdpPlanner (again)", ss, status, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());

  og::SimpleSetup rrt = makeSetup();
  rrt.setPlanner(std::make_shared<og::RRTConnect>(rrt.getSpaceInformation()));
  t0 = std::chrono::steady_clock::now();
  status = rrt.solve(5.0);
  rrt.simplifySolution();
  report("RRTConnect + simplify", rrt, status, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}
