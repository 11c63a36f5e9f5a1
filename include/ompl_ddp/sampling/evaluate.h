// How good one sampled path is, by the scene's FCL world: validity (states, segments, the goal
// reached), clearance, dense return, the gaps next to the pinned start and goal states, length
// and smoothness. The sampler scores every sample with it; reports and tests use it on any path.
#pragma once

#include <utility>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/scene/world.h"

namespace ompl_ddp::sampling {

struct PathMetrics {
  /// Every state in the workspace and free, every segment free, ends at the goal; "free" = more
  /// than the margin from every obstacle (evaluatePath's `margin`; 0 = collision-free).
  bool valid{false};
  bool states_free{false};     ///< every state free (segments not checked)
  double min_clearance{0};     ///< over the states (metres, negative = penetration)
  double dense_return{0};      ///< scaled: discounted dense return / returnScale(states)
  double goal_gap{0};          ///< distance from the last free (not pinned) state to the goal
  double start_gap{0};         ///< distance from the first free state to the start
  /// goal_gap and start_gap of the path as the model sampled it, before re-timing
  /// (SamplerOptions::retime); equal to them when the path was not re-timed.
  double model_goal_gap{0};
  double model_start_gap{0};
  bool retimed{false};  ///< the path was re-timed (not when re-timing would have made it invalid)
  double length{0};            ///< translational, metres
  double smoothness{0};        ///< geometry::smoothness
  int first_collision{-1};     ///< index of the first state or segment start that is not free, -1 if none
};

/// Scores `path` (its first `start_repeats` states pinned to the start, its last
/// `goal_repeats` to the goal). Valid states and segments keep more than `margin` metres from
/// the obstacles (SamplerOptions::margin; 0 = collision-free); min_clearance and the dense
/// return are the true ones. An empty path gives the default (invalid) metrics.
PathMetrics evaluatePath(const geometry::Path& path, const geometry::Pose& start, const geometry::Pose& goal,
                         const scene::CollisionWorld& world, int start_repeats, int goal_repeats, double margin = 0.0);

/// The straight segment a -> b keeps more than `margin` metres from every obstacle
/// (CollisionWorld::segmentFree for margin 0; the same covering by free balls, of the clearance
/// less the margin, above it). Exact up to 0.1 mm.
bool segmentKeepsMargin(const scene::CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double margin);

/// PathMetrics::goal_gap and start_gap: from the last free state to the goal and from the start
/// to the first free state (metres; 0 when no state is free).
std::pair<double, double> endGaps(const geometry::Path& path, const geometry::Pose& start, const geometry::Pose& goal,
                                  int start_repeats, int goal_repeats);

}  // namespace ompl_ddp::sampling
