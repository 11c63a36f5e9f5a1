#include "ompl_ddp/scene/shortest_path.h"

#include <cmath>
#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace ompl_ddp::scene {

namespace {

double polylineLength(const std::vector<Eigen::Vector3d>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
  return s;
}

// Greedy shortcutting: from each kept vertex jump to the farthest later vertex it sees.
std::vector<Eigen::Vector3d> shortcut(const CollisionWorld& world, const std::vector<Eigen::Vector3d>& p) {
  std::vector<Eigen::Vector3d> out{p.front()};
  std::size_t i = 0;
  while (i + 1 < p.size()) {
    std::size_t j = p.size() - 1;
    while (j > i + 1 && !world.segmentFree(p[i], p[j])) --j;
    out.push_back(p[j]);
    i = j;
  }
  return out;
}

// Every segment split into `parts`, so that the next shortcut can move the corners.
std::vector<Eigen::Vector3d> subdivide(const std::vector<Eigen::Vector3d>& p, int parts) {
  std::vector<Eigen::Vector3d> out{p.front()};
  for (std::size_t i = 1; i < p.size(); ++i) {
    for (int k = 1; k <= parts; ++k) out.push_back(p[i - 1] + (p[i] - p[i - 1]) * (static_cast<double>(k) / parts));
  }
  return out;
}

// One pass of an elastic band: each interior vertex moves towards the midpoint of its two
// neighbours as far (of 1, 1/2, ..., 1/64 of the way) as keeps both of its segments free.
void pullTowardsNeighbours(const CollisionWorld& world, std::vector<Eigen::Vector3d>& p) {
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Eigen::Vector3d mid = 0.5 * (p[i - 1] + p[i + 1]);
    for (double f = 1.0; f >= 1.0 / 64; f *= 0.5) {
      const Eigen::Vector3d moved = p[i] + f * (mid - p[i]);
      if (world.segmentFree(p[i - 1], moved) && world.segmentFree(moved, p[i + 1])) {
        p[i] = moved;
        break;
      }
    }
  }
}

// The workspace grid the search runs on: its nodes, then two extra nodes for a and b, with the
// clearance of each.
class SearchGrid {
public:
  SearchGrid(const CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double resolution)
      : world_(world), a_(a), b_(b), min_(world.scene().workspace_min), resolution_(resolution) {
    const Eigen::Vector3d extent = world.scene().workspace_max - min_;
    for (int d = 0; d < 3; ++d) n_[d] = static_cast<int>(std::floor(extent[d] / resolution + 1e-9)) + 1;
    const double nodes = static_cast<double>(n_[0]) * n_[1] * n_[2];
    if (nodes > 2e7) throw std::invalid_argument("shortest path: grid of " + std::to_string(nodes) + " nodes is too fine");
    count_ = n_[0] * n_[1] * n_[2];
    clearance_.assign(static_cast<std::size_t>(count_) + 2, std::numeric_limits<double>::quiet_NaN());
  }

  int size() const { return count_ + 2; }
  int start() const { return count_; }
  int goal() const { return count_ + 1; }
  const Eigen::Vector3d& goalPosition() const { return b_; }

  Eigen::Vector3d position(int id) const {
    if (id == start()) return a_;
    if (id == goal()) return b_;
    const int i = id % n_[0], j = (id / n_[0]) % n_[1], k = id / (n_[0] * n_[1]);
    return min_ + resolution_ * Eigen::Vector3d(i, j, k);
  }

  // The clearance of node id (-1 outside the workspace), computed when the search first asks:
  // A* reaches a fraction of the nodes.
  double clearance(int id) const {
    double& c = clearance_[static_cast<std::size_t>(id)];
    if (std::isnan(c)) {
      const Eigen::Vector3d p = position(id);
      c = world_.inWorkspace(p) ? world_.clearance(p).distance : -1.0;
    }
    return c;
  }

  // Two free balls that overlap cover the segment between their centres.
  bool edgeFree(int u, int v) const {
    const double cu = clearance(u), cv = clearance(v);
    if (cu <= 0 || cv <= 0) return false;
    const Eigen::Vector3d pu = position(u), pv = position(v);
    return cu + cv > (pu - pv).norm() || world_.segmentFree(pu, pv);
  }

  // The grid nodes of the cell around p and their neighbours: a and b connect to those they see.
  std::vector<int> nodesNear(const Eigen::Vector3d& p) const {
    std::vector<int> out;
    const Eigen::Vector3d g = (p - min_) / resolution_;
    for (int k = static_cast<int>(std::floor(g.z())) - 1; k <= static_cast<int>(std::floor(g.z())) + 2; ++k) {
      for (int j = static_cast<int>(std::floor(g.y())) - 1; j <= static_cast<int>(std::floor(g.y())) + 2; ++j) {
        for (int i = static_cast<int>(std::floor(g.x())) - 1; i <= static_cast<int>(std::floor(g.x())) + 2; ++i) {
          if (i >= 0 && j >= 0 && k >= 0 && i < n_[0] && j < n_[1] && k < n_[2]) out.push_back(i + n_[0] * (j + n_[1] * k));
        }
      }
    }
    return out;
  }

  // The 26 neighbours of grid node u.
  template <typename Visit>
  void forEachNeighbour(int u, Visit&& visit) const {
    const int i = u % n_[0], j = (u / n_[0]) % n_[1], k = u / (n_[0] * n_[1]);
    for (int dk = -1; dk <= 1; ++dk) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if ((di | dj | dk) == 0) continue;
          const int ii = i + di, jj = j + dj, kk = k + dk;
          if (ii < 0 || jj < 0 || kk < 0 || ii >= n_[0] || jj >= n_[1] || kk >= n_[2]) continue;
          visit(ii + n_[0] * (jj + n_[1] * kk));
        }
      }
    }
  }

private:
  const CollisionWorld& world_;
  Eigen::Vector3d a_, b_, min_;
  double resolution_;
  Eigen::Vector3i n_;
  int count_{0};
  mutable std::vector<double> clearance_;  // NaN: not computed yet
};

// A* from a to b over the grid (straight-line distance to b as the heuristic); empty when b
// cannot be reached.
std::vector<Eigen::Vector3d> gridPath(const SearchGrid& grid) {
  const int start = grid.start(), goal = grid.goal();
  const Eigen::Vector3d& b = grid.goalPosition();
  const std::vector<int> near_a = grid.nodesNear(grid.position(start)), near_b = grid.nodesNear(b);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(static_cast<std::size_t>(grid.size()), kInf);
  std::vector<int> parent(static_cast<std::size_t>(grid.size()), -1);
  using Entry = std::pair<double, int>;  // (distance + heuristic, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[static_cast<std::size_t>(start)] = 0;
  open.push({(grid.position(start) - b).norm(), start});
  const auto relax = [&](int u, int v) {
    const double d = dist[static_cast<std::size_t>(u)] + (grid.position(u) - grid.position(v)).norm();
    if (d < dist[static_cast<std::size_t>(v)] && grid.edgeFree(u, v)) {
      dist[static_cast<std::size_t>(v)] = d;
      parent[static_cast<std::size_t>(v)] = u;
      open.push({d + (grid.position(v) - b).norm(), v});
    }
  };
  while (!open.empty()) {
    const double f = open.top().first;
    const int u = open.top().second;
    open.pop();
    if (u == goal) break;
    if (f > dist[static_cast<std::size_t>(u)] + (grid.position(u) - b).norm() + 1e-12) continue;  // stale entry
    if (u == start) {
      for (int v : near_a) relax(u, v);
      continue;
    }
    grid.forEachNeighbour(u, [&](int v) { relax(u, v); });
    for (int v : near_b) {
      if (v == u) relax(u, goal);
    }
  }
  if (parent[static_cast<std::size_t>(goal)] < 0) return {};
  std::vector<Eigen::Vector3d> path;
  for (int v = goal; v >= 0; v = parent[static_cast<std::size_t>(v)]) path.insert(path.begin(), grid.position(v));
  return path;
}

// Pulls a grid path taut: shortcut, then alternate subdividing, an elastic band and
// shortcutting until a pass gains less than 0.1 mm.
std::vector<Eigen::Vector3d> pullTaut(const CollisionWorld& world, std::vector<Eigen::Vector3d> path, int passes) {
  path = shortcut(world, path);
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<Eigen::Vector3d> tighter = subdivide(path, 4);
    for (int band = 0; band < 20; ++band) pullTowardsNeighbours(world, tighter);
    tighter = shortcut(world, tighter);
    const double gain = polylineLength(path) - polylineLength(tighter);
    if (gain > 0) path = tighter;
    if (gain < 1e-4) break;
  }
  return path;
}

}  // namespace

std::vector<Eigen::Vector3d> shortestPath(const CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const ShortestPathOptions& options) {
  if (!(options.resolution > 0)) throw std::invalid_argument("shortest path: resolution must be > 0");
  if (!world.isValid(a) || !world.isValid(b)) return {};
  if (world.segmentFree(a, b)) return {a, b};
  const std::vector<Eigen::Vector3d> path = gridPath(SearchGrid(world, a, b, options.resolution));
  if (path.empty()) return {};
  return pullTaut(world, path, options.taut_passes);
}

std::optional<double> shortestPathLength(const CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const ShortestPathOptions& options) {
  const auto path = shortestPath(world, a, b, options);
  if (path.empty()) return std::nullopt;
  return polylineLength(path);
}

namespace {

// The grid's interpolated distance stays above `keep` at every point of the segment, sampled at a
// quarter of the smallest spacing.
bool segmentKeeps(const DistanceGrid& grid, const Eigen::Vector3d& p, const Eigen::Vector3d& q, double keep) {
  const double step = 0.25 * grid.spacing().minCoeff();
  const int pieces = std::max(1, static_cast<int>(std::ceil((q - p).norm() / step)));
  for (int i = 0; i <= pieces; ++i) {
    if (grid.distance(p + (q - p) * (static_cast<double>(i) / pieces)) <= keep) return false;
  }
  return true;
}

bool insideBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p.array() >= lo.array() - 1e-12).all() && (p.array() <= hi.array() + 1e-12).all();
}

}  // namespace

std::vector<Eigen::Vector3d> gridRoute(const DistanceGrid& grid, const CollisionWorld& world, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, double clearance) {
  if (grid.empty()) return {};
  const Eigen::Vector3d& lo = grid.lower();
  const Eigen::Vector3d& h = grid.spacing();
  const std::array<int, 3>& n = grid.size();
  if (!insideBox(a, lo, grid.upper()) || !insideBox(b, lo, grid.upper()) || !world.inWorkspace(a) || !world.inWorkspace(b)) return {};
  const double end_keep = 1e-4;  // the segments from a and to b need only be free
  if (segmentKeeps(grid, a, b, std::min({clearance, grid.distance(a), grid.distance(b)}) - end_keep)) return {a, b};

  const int count = n[0] * n[1] * n[2];
  const int start = count, goal = count + 1;
  const auto position = [&](int id) -> Eigen::Vector3d {
    if (id == start) return a;
    if (id == goal) return b;
    return lo + Eigen::Vector3d((id % n[0]) * h.x(), ((id / n[0]) % n[1]) * h.y(), (id / (n[0] * n[1])) * h.z());
  };
  const auto value = [&](int id) { return static_cast<double>(grid.values()[static_cast<std::size_t>(id)]); };
  const auto usable = [&](int id) { return value(id) > clearance && world.inWorkspace(position(id)); };
  // The grid points within two spacings of p that a free segment joins to it.
  const auto joined = [&](const Eigen::Vector3d& p) {
    std::vector<int> out;
    const Eigen::Vector3d g = (p - lo).cwiseQuotient(h);
    for (int k = static_cast<int>(std::floor(g.z())) - 1; k <= static_cast<int>(std::floor(g.z())) + 2; ++k) {
      for (int j = static_cast<int>(std::floor(g.y())) - 1; j <= static_cast<int>(std::floor(g.y())) + 2; ++j) {
        for (int i = static_cast<int>(std::floor(g.x())) - 1; i <= static_cast<int>(std::floor(g.x())) + 2; ++i) {
          if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) continue;
          const int id = i + n[0] * (j + n[1] * k);
          if (usable(id) && segmentKeeps(grid, p, position(id), end_keep)) out.push_back(id);
        }
      }
    }
    return out;
  };
  const std::vector<int> near_a = joined(a), near_b = joined(b);
  if (near_a.empty() || near_b.empty()) return {};
  std::vector<char> ends_at_b(static_cast<std::size_t>(count), 0);
  for (int id : near_b) ends_at_b[static_cast<std::size_t>(id)] = 1;

  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(static_cast<std::size_t>(count) + 2, kInf);
  std::vector<int> parent(static_cast<std::size_t>(count) + 2, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const auto relax = [&](int u, int v) {
    const double d = dist[static_cast<std::size_t>(u)] + (position(u) - position(v)).norm();
    if (d < dist[static_cast<std::size_t>(v)]) {
      dist[static_cast<std::size_t>(v)] = d;
      parent[static_cast<std::size_t>(v)] = u;
      open.push({d + (position(v) - b).norm(), v});
    }
  };
  dist[static_cast<std::size_t>(start)] = 0;
  for (int v : near_a) relax(start, v);
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (u == goal) break;
    if (f > dist[static_cast<std::size_t>(u)] + (position(u) - b).norm() + 1e-12) continue;  // stale entry
    if (ends_at_b[static_cast<std::size_t>(u)]) relax(u, goal);
    const int i = u % n[0], j = (u / n[0]) % n[1], k = u / (n[0] * n[1]);
    const double du = value(u);
    for (int dk = -1; dk <= 1; ++dk) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj, kk = k + dk;
          if ((di | dj | dk) == 0 || ii < 0 || jj < 0 || kk < 0 || ii >= n[0] || jj >= n[1] || kk >= n[2]) continue;
          const int v = ii + n[0] * (jj + n[1] * kk);
          const double half = 0.5 * Eigen::Vector3d(di * h.x(), dj * h.y(), dk * h.z()).norm();
          if (usable(v) && std::min(du, value(v)) - half > clearance) relax(u, v);
        }
      }
    }
  }
  if (parent[static_cast<std::size_t>(goal)] < 0) return {};
  std::vector<Eigen::Vector3d> path;
  for (int v = goal; v >= 0; v = parent[static_cast<std::size_t>(v)]) path.insert(path.begin(), position(v));

  // Greedy shortcutting: from each kept vertex to the farthest later one the clearance allows.
  std::vector<double> keep(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) keep[i] = std::min(clearance, grid.distance(path[i]) - end_keep);
  std::vector<Eigen::Vector3d> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = path.size() - 1;
    while (j > i + 1 && !segmentKeeps(grid, path[i], path[j], std::min(keep[i], keep[j]))) --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

}  // namespace ompl_ddp::scene
