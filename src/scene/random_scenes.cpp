#include "ompl_ddp/scene/random_scenes.h"

#include <algorithm>
#include <stdexcept>

#include "ompl_ddp/geometry/random.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/parse.h"

namespace ompl_ddp::scene {

namespace {

using Vec = Eigen::Vector3d;

// A box of the given corners cut to the workspace.
Box clipped(Vec lo, Vec hi, const RandomSceneOptions& o) {
  return {lo.cwiseMax(o.workspace_min), hi.cwiseMin(o.workspace_max)};
}

// A box of random size (a fraction of the workspace's extent per axis) somewhere in it; on the
// floor with probability `floor`.
Box randomBox(geometry::Random& rng, const RandomSceneOptions& o, double min_fraction, double max_fraction, double floor) {
  const Vec extent = o.workspace_max - o.workspace_min;
  Vec size;
  for (int a = 0; a < 3; ++a) size[a] = extent[a] * rng.uniform(min_fraction, max_fraction);
  // At least three quarters of the box along each axis inside the workspace.
  Vec centre = rng.uniformIn(o.workspace_min + 0.25 * size, o.workspace_max - 0.25 * size);
  if (rng.uniform() < floor) centre.z() = o.workspace_min.z() + 0.5 * size.z();
  return clipped(centre - 0.5 * size, centre + 0.5 * size, o);
}

Sphere randomSphere(geometry::Random& rng, const RandomSceneOptions& o) {
  const double r = rng.uniform(0.02, 0.07);
  return {rng.uniformIn(o.workspace_min + Vec::Constant(0.5 * r), o.workspace_max - Vec::Constant(0.5 * r)), r};
}

// A cuboid on the floor across most of x (as scn1), sometimes with a small block on top (scn2).
void addCuboid(geometry::Random& rng, const RandomSceneOptions& o, std::vector<Obstacle>& out) {
  const Vec lo = o.workspace_min, hi = o.workspace_max, extent = hi - lo;
  const double half_width = extent.y() * rng.uniform(0.08, 0.25);
  const double y = lo.y() + extent.y() * rng.uniform(0.35, 0.65);
  const double top = lo.z() + extent.z() * rng.uniform(0.25, 0.6);
  const double x0 = lo.x() + extent.x() * rng.uniform(0.0, 0.2), x1 = hi.x() - extent.x() * rng.uniform(0.0, 0.2);
  out.push_back(clipped({x0, y - half_width, lo.z()}, {x1, y + half_width, top}, o));
  if (rng.uniform() < 0.5) {
    const double s = rng.uniform(0.02, 0.04);
    const double cx = rng.uniform(x0 + s, x1 - s), cy = rng.uniform(y - half_width + s, y + half_width - s);
    out.push_back(clipped({cx - s, cy - s, top}, {cx + s, cy + s, top + 2 * s * rng.uniform(0.8, 1.5)}, o));
  }
}

// A thin wall from floor to ceiling across y (or x), open at one side: the way round is sideways.
void addWall(geometry::Random& rng, const RandomSceneOptions& o, std::vector<Obstacle>& out) {
  const Vec lo = o.workspace_min, hi = o.workspace_max, extent = hi - lo;
  const int across = rng.uniform() < 0.75 ? 1 : 0;  // the axis the wall blocks
  const int along = 1 - across;
  const double thickness = rng.uniform(0.02, 0.05);
  const double at = lo[across] + extent[across] * rng.uniform(0.3, 0.7);
  const double gap = extent[along] * rng.uniform(0.25, 0.45);
  Vec a = lo, b = hi;
  a[across] = at - 0.5 * thickness;
  b[across] = at + 0.5 * thickness;
  if (rng.uniform() < 0.5) {
    b[along] = hi[along] - gap;
  } else {
    a[along] = lo[along] + gap;
  }
  if (rng.uniform() < 0.3) b.z() = lo.z() + extent.z() * rng.uniform(0.6, 0.9);  // not quite to the ceiling
  out.push_back(clipped(a, b, o));
}

// A table: a thin top over part of the workspace on four legs.
void addTable(geometry::Random& rng, const RandomSceneOptions& o, std::vector<Obstacle>& out) {
  const Vec lo = o.workspace_min, hi = o.workspace_max, extent = hi - lo;
  const double z = lo.z() + extent.z() * rng.uniform(0.3, 0.6), thickness = rng.uniform(0.015, 0.03);
  const double x0 = lo.x() + extent.x() * rng.uniform(0.0, 0.25), x1 = hi.x() - extent.x() * rng.uniform(0.0, 0.25);
  const double y0 = lo.y() + extent.y() * rng.uniform(0.15, 0.4), y1 = hi.y() - extent.y() * rng.uniform(0.15, 0.4);
  out.push_back(clipped({x0, y0, z}, {x1, y1, z + thickness}, o));
  const double leg = rng.uniform(0.015, 0.025);
  for (const double x : {x0, x1 - leg}) {
    for (const double y : {y0, y1 - leg}) out.push_back(clipped({x, y, lo.z()}, {x + leg, y + leg, z}, o));
  }
}

}  // namespace

Scene randomScene(std::uint64_t seed, int index, const RandomSceneOptions& o) {
  // Scene i's own stream, independent of how many scenes are drawn.
  geometry::Random rng(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(index) * 0xBF58476D1CE4E5B9ULL + 1);
  Scene s;
  s.name = "random-" + std::to_string(seed) + "-" + std::to_string(index);
  s.source = "random:" + std::to_string(seed);
  s.workspace_min = o.workspace_min;
  s.workspace_max = o.workspace_max;
  if (!(o.wall_share >= 0.0 && o.wall_share <= 0.6)) {
    throw std::invalid_argument("random scenes: the wall share must be in [0, 0.6], got " + util::format("%g", o.wall_share));
  }
  const double layout = rng.uniform();
  const double walls_end = 0.25 + o.wall_share, tables_end = walls_end + 0.15;
  if (layout < 0.25) {
    addCuboid(rng, o, s.obstacles);
  } else if (layout < walls_end) {
    addWall(rng, o, s.obstacles);
  } else if (layout < tables_end) {
    addTable(rng, o, s.obstacles);
  }
  // Free boxes and spheres: one at least where no layout was drawn.
  const int extra = static_cast<int>(rng.uniform() * (o.max_obstacles + 1));
  const int count = layout < tables_end ? std::min(extra, 2) : std::max(1, extra);
  for (int k = 0; k < count; ++k) {
    if (rng.uniform() < 0.7) {
      s.obstacles.push_back(randomBox(rng, o, 0.1, 0.45, 0.4));
    } else {
      s.obstacles.push_back(randomSphere(rng, o));
    }
  }
  return s;
}

std::vector<Scene> randomScenes(int count, std::uint64_t seed, const RandomSceneOptions& options) {
  std::vector<Scene> out;
  out.reserve(static_cast<std::size_t>(std::max(0, count)));
  for (int i = 0; i < count; ++i) out.push_back(randomScene(seed, i, options));
  return out;
}

int randomSceneCount(const std::string& text) {
  const std::string prefix = "random:";
  if (text.rfind(prefix, 0) != 0) return 0;
  const auto n = util::parseInteger(text.substr(prefix.size()));
  if (!n || *n < 1 || *n > 100000) {
    throw std::invalid_argument("\"" + text + "\": expected random:N with N scenes in [1, 100000]");
  }
  return static_cast<int>(*n);
}

}  // namespace ompl_ddp::scene
