#include "ompl_ddp/planner/scene_validity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>

#include "ompl_ddp/planner/state_space.h"
#include "ompl_ddp/util/format.h"

namespace ompl_ddp::planner {

namespace ob = ompl::base;

namespace {

// The tolerance of CollisionWorld::segmentFree: a segment passing closer than this is refused.
constexpr double kSegmentTolerance = 1e-4;

// Largest s in [0, 1] such that a + s (b - a) is still inside the box, a inside it.
double workspaceExit(const scene::Scene& scene, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  double s = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double d = b[i] - a[i];
    if (d > 0 && b[i] > scene.workspace_max[i]) s = std::min(s, (scene.workspace_max[i] - a[i]) / d);
    if (d < 0 && b[i] < scene.workspace_min[i]) s = std::min(s, (scene.workspace_min[i] - a[i]) / d);
  }
  return std::max(0.0, s);
}

}  // namespace

std::shared_ptr<const scene::CollisionWorld> withMargin(std::shared_ptr<const scene::CollisionWorld> world, double margin) {
  if (!(std::isfinite(margin) && margin >= 0.0)) {
    throw std::invalid_argument("margin must be >= 0 m, got " + util::format("%g", margin));
  }
  if (!world) throw std::invalid_argument("withMargin: no collision world");
  if (margin == 0.0) return world;
  // The signed distance of the end-effector sphere is the point's minus the radius
  // (CollisionWorld::clearance), so a sphere grown by the margin is valid exactly where the
  // clearance exceeds the margin, and a segment it sweeps freely keeps the margin.
  scene::Scene padded = world->scene();
  padded.end_effector_radius += margin;
  return std::make_shared<const scene::CollisionWorld>(padded);
}

SceneValidityChecker::SceneValidityChecker(const ob::SpaceInformationPtr& si, std::shared_ptr<const scene::CollisionWorld> world,
                                           double margin)
    : ob::StateValidityChecker(si), world_(world), padded_(withMargin(world, margin)), margin_(margin) {
  requireSupportedSpace(*si->getStateSpace(), "SceneValidityChecker");
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool SceneValidityChecker::isValid(const ob::State* state) const {
  return padded_->isValid(statePosition(*si_->getStateSpace(), state));
}

bool SceneValidityChecker::isValid(const ob::State* state, double& dist) const {
  const Eigen::Vector3d p = statePosition(*si_->getStateSpace(), state);
  const double padded = padded_->clearance(p).distance;
  dist = padded + margin_;
  return padded_->inWorkspace(p) && padded > 0.0;
}

double SceneValidityChecker::clearance(const ob::State* state) const {
  return world_->clearance(statePosition(*si_->getStateSpace(), state)).distance;
}

SceneMotionValidator::SceneMotionValidator(const ob::SpaceInformationPtr& si, std::shared_ptr<const scene::CollisionWorld> world,
                                           double margin)
    : ob::MotionValidator(si), world_(withMargin(std::move(world), margin)) {
  requireSupportedSpace(*si->getStateSpace(), "SceneMotionValidator");
}

bool SceneMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const ob::StateSpace& space = *si_->getStateSpace();
  const Eigen::Vector3d a = statePosition(space, s1);
  const Eigen::Vector3d b = statePosition(space, s2);
  const bool ok = world_->isValid(b) && world_->inWorkspace(a) && world_->segmentFree(a, b, kSegmentTolerance);
  if (ok) {
    ++valid_;
  } else {
    ++invalid_;
  }
  return ok;
}

bool SceneMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& lastValid) const {
  const ob::StateSpace& space = *si_->getStateSpace();
  const Eigen::Vector3d a = statePosition(space, s1);
  const Eigen::Vector3d b = statePosition(space, s2);
  if (world_->isValid(b) && world_->inWorkspace(a) && world_->segmentFree(a, b, kSegmentTolerance)) {
    ++valid_;
    return true;
  }
  ++invalid_;
  // Sphere tracing: the ball of radius clearance(p) around p is free, so stepping by it never
  // skips an obstacle. The last point traced before coming within the tolerance is free.
  const double length = (b - a).norm();
  const double s_exit = world_->inWorkspace(a) ? workspaceExit(world_->scene(), a, b) : 0.0;
  double s = 0.0;
  double last_free = 0.0;
  for (int step = 0; step < 1000000 && s <= s_exit; ++step) {
    const double d = world_->clearance(a + s * (b - a)).distance;
    if (d <= kSegmentTolerance) break;
    last_free = s;
    if (length <= 0.0) break;
    s += d / length;
  }
  // Free up to the workspace exit: the last valid point is just inside the workspace.
  if (s > s_exit) last_free = std::max(0.0, s_exit - 1e-9);
  if (lastValid.first != nullptr) space.interpolate(s1, s2, last_free, lastValid.first);
  lastValid.second = last_free;
  return false;
}

void useScene(const ob::SpaceInformationPtr& si, std::shared_ptr<const scene::CollisionWorld> world, double margin) {
  si->setStateValidityChecker(std::make_shared<SceneValidityChecker>(si, world, margin));
  si->setMotionValidator(std::make_shared<SceneMotionValidator>(si, world, margin));
}

}  // namespace ompl_ddp::planner
