// Collision checking of OMPL states against a scene through its FCL world: a state validity
// checker whose clearance() is the signed distance of the end effector (so OMPL's
// MaximizeMinClearanceObjective works), and a motion validator that is exact for the
// end-effector sphere along the straight translational segment of a motion. Both may require
// a clearance margin, the one margin `ddp bench`, `ddp run` and `ddp experiment` give every
// planner.
#pragma once

#include <memory>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include "ompl_ddp/scene/world.h"

namespace ompl_ddp::planner {

/// The clearance margin (metres) that `ddp bench`, `ddp run` and `ddp experiment` give every
/// planner unless told otherwise: the smallest at which simplified RRTConnect paths executed on
/// the simulated Panda keep the arm off the obstacles (how it was measured: docs/SIM.md, "The
/// clearance margin").
inline constexpr double kDefaultMargin = 0.035;

/// `world` with the end effector grown by `margin` metres: valid where `world`'s clearance
/// exceeds the margin, its clearance `world`'s minus the margin. `world` itself for margin 0.
/// Throws std::invalid_argument unless margin is finite and >= 0 ("margin must be >= 0 m, got -1").
std::shared_ptr<const scene::CollisionWorld> withMargin(std::shared_ptr<const scene::CollisionWorld> world, double margin);

/// Valid = inside the workspace and the end effector more than `margin` metres from every
/// obstacle (margin 0: collision-free). Only the position of a state matters: the end effector
/// is a point or a sphere (Scene::end_effector_radius). clearance() is the true signed distance,
/// whatever the margin.
class SceneValidityChecker : public ompl::base::StateValidityChecker {
public:
  /// Throws std::invalid_argument for a negative or non-finite margin.
  SceneValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const scene::CollisionWorld> world,
                       double margin = 0.0);

  bool isValid(const ompl::base::State* state) const override;
  /// Validity and clearance in one distance query.
  bool isValid(const ompl::base::State* state, double& dist) const override;
  /// Signed distance (metres) of the end effector to the nearest obstacle, negative when
  /// penetrating; +infinity in a scene without obstacles.
  double clearance(const ompl::base::State* state) const override;

  /// The scene's own world (the end effector without the margin).
  const scene::CollisionWorld& world() const { return *world_; }
  double margin() const { return margin_; }

private:
  std::shared_ptr<const scene::CollisionWorld> world_;
  std::shared_ptr<const scene::CollisionWorld> padded_;  // withMargin(world_, margin_)
  double margin_{0.0};
};

/// checkMotion(s1, s2) is true when s2 is valid (workspace, collision, margin) and the straight
/// segment between the positions keeps the margin (CollisionWorld::segmentFree of the padded
/// world, exact up to 0.1 mm). The workspace is a box, so a segment between two points inside
/// it stays inside. The last-valid variant walks the segment by free balls (sphere tracing) to
/// the first point within the margin. Orientations do not collide, so the SO(3) part of an
/// SE(3) motion needs no checking.
class SceneMotionValidator : public ompl::base::MotionValidator {
public:
  /// Throws std::invalid_argument for a negative or non-finite margin.
  SceneMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const scene::CollisionWorld> world,
                       double margin = 0.0);

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

private:
  std::shared_ptr<const scene::CollisionWorld> world_;  // padded by the margin
};

/// Installs a SceneValidityChecker and a SceneMotionValidator for `world` on `si`, both
/// requiring `margin` metres of clearance. Throws std::invalid_argument for a negative or
/// non-finite margin.
void useScene(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const scene::CollisionWorld> world,
              double margin = 0.0);

}  // namespace ompl_ddp::planner
