#include "ompl_ddp/sampling/evaluate.h"

#include <algorithm>
#include <limits>
#include <tuple>
#include <vector>

#include "ompl_ddp/scene/reward.h"

namespace ompl_ddp::sampling {

std::pair<double, double> endGaps(const geometry::Path& path, const geometry::Pose& start, const geometry::Pose& goal,
                                  int start_repeats, int goal_repeats) {
  const int L = static_cast<int>(path.size());
  const int last_free = L - 1 - goal_repeats;
  return {last_free >= 0 ? (path[static_cast<std::size_t>(last_free)].position - goal.position).norm() : 0.0,
          start_repeats < L ? (path[static_cast<std::size_t>(start_repeats)].position - start.position).norm() : 0.0};
}

bool segmentKeepsMargin(const scene::CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double margin) {
  constexpr double kTolerance = 1e-4;  // CollisionWorld::segmentFree's
  if (margin <= 0.0) return world.segmentFree(a, b, kTolerance);
  // Balls of radius clearance - margin around two points keep the margin; where they overlap
  // along the segment it keeps it between them. Otherwise split, as segmentFree does.
  const auto free = [&](const Eigen::Vector3d& p) { return world.signedClearance(p) - margin; };
  struct Piece {
    Eigen::Vector3d a, b;
    double da, db;
  };
  const double da = free(a), db = free(b);
  if (da <= 0 || db <= 0) return false;
  std::vector<Piece> stack{{a, b, da, db}};
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    if (piece.da + piece.db > (piece.b - piece.a).norm()) continue;
    const Eigen::Vector3d mid = 0.5 * (piece.a + piece.b);
    const double dm = free(mid);
    if (dm <= kTolerance) return false;
    stack.push_back({piece.a, mid, piece.da, dm});
    stack.push_back({mid, piece.b, dm, piece.db});
  }
  return true;
}

PathMetrics evaluatePath(const geometry::Path& path, const geometry::Pose& start, const geometry::Pose& goal,
                         const scene::CollisionWorld& world, int start_repeats, int goal_repeats, double margin) {
  PathMetrics m;
  if (path.empty()) return m;
  const int L = static_cast<int>(path.size());
  m.min_clearance = std::numeric_limits<double>::infinity();
  std::vector<double> rewards;
  bool states_free = true;
  for (int t = 0; t < L; ++t) {
    const Eigen::Vector3d& p = path[static_cast<std::size_t>(t)].position;
    const double d = world.clearance(p).distance;
    m.min_clearance = std::min(m.min_clearance, d);
    rewards.push_back(scene::denseReward(d));
    if (d <= margin || !world.inWorkspace(p)) {
      if (states_free) m.first_collision = t;
      states_free = false;
    }
  }
  m.states_free = states_free;
  bool segments_free = true;
  for (int t = 0; t + 1 < L && states_free; ++t) {
    if (!segmentKeepsMargin(world, path[static_cast<std::size_t>(t)].position, path[static_cast<std::size_t>(t + 1)].position,
                            margin)) {
      segments_free = false;
      m.first_collision = t;
      break;
    }
  }
  const bool at_goal = (path.back().position - goal.position).norm() < 1e-9;
  m.valid = states_free && segments_free && at_goal;
  m.dense_return = scene::discountedReturn(rewards) / scene::returnScale(L);
  std::tie(m.goal_gap, m.start_gap) = endGaps(path, start, goal, start_repeats, goal_repeats);
  m.length = geometry::pathLength(path);
  m.smoothness = geometry::smoothness(path);
  return m;
}

}  // namespace ompl_ddp::sampling
