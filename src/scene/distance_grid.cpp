#include "ompl_ddp/scene/distance_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ompl_ddp::scene {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The squared distance transform of one line of samples (Felzenszwalb and Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012): out[q] = min_p (q - p)^2 + f[p], with the
// lower envelope of the parabolas rooted at every p. Sample positions are in units of `step`.
void transformLine(const std::vector<double>& f, std::vector<double>& out, double step) {
  const int n = static_cast<int>(f.size());
  std::vector<int> v(static_cast<std::size_t>(n));
  std::vector<double> z(static_cast<std::size_t>(n) + 1);
  int k = -1;
  const double s2 = step * step;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[static_cast<std::size_t>(q)])) continue;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      const double x = ((f[static_cast<std::size_t>(q)] + s2 * q * q) - (f[static_cast<std::size_t>(p)] + s2 * p * p)) /
                       (2.0 * s2 * (q - p));
      if (x > z[static_cast<std::size_t>(k)]) {
        ++k;
        v[static_cast<std::size_t>(k)] = q;
        z[static_cast<std::size_t>(k)] = x;
        z[static_cast<std::size_t>(k) + 1] = kInf;
        break;
      }
      --k;
    }
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
    }
  }
  if (k < 0) {  // no finite sample on the line
    std::fill(out.begin(), out.end(), kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(q)] = s2 * (q - p) * (q - p) + f[static_cast<std::size_t>(p)];
  }
}

// Squared Euclidean distance (m^2) from every point to the nearest point with seed[i] true.
std::vector<double> squaredDistanceTo(const std::vector<bool>& seed, const std::array<int, 3>& n, const Eigen::Vector3d& step) {
  std::vector<double> d(seed.size());
  for (std::size_t i = 0; i < seed.size(); ++i) d[i] = seed[i] ? 0.0 : kInf;
  for (int axis = 0; axis < 3; ++axis) {
    const int len = n[static_cast<std::size_t>(axis)];
    const std::array<std::size_t, 3> stride{1, static_cast<std::size_t>(n[0]), static_cast<std::size_t>(n[0]) * n[1]};
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    std::vector<double> f(static_cast<std::size_t>(len)), out(static_cast<std::size_t>(len));
    for (int u = 0; u < n[static_cast<std::size_t>(a)]; ++u) {
      for (int w = 0; w < n[static_cast<std::size_t>(b)]; ++w) {
        const std::size_t base = u * stride[static_cast<std::size_t>(a)] + w * stride[static_cast<std::size_t>(b)];
        for (int q = 0; q < len; ++q) f[static_cast<std::size_t>(q)] = d[base + q * stride[static_cast<std::size_t>(axis)]];
        transformLine(f, out, step[axis]);
        for (int q = 0; q < len; ++q) d[base + q * stride[static_cast<std::size_t>(axis)]] = out[static_cast<std::size_t>(q)];
      }
    }
  }
  return d;
}

}  // namespace

DistanceGrid::DistanceGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double resolution) : lo_(lo), hi_(hi) {
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("distance grid: resolution must be > 0, got " + std::to_string(resolution));
  }
  double points = 1;
  for (int a = 0; a < 3; ++a) {
    const double extent = hi[a] - lo[a];
    if (!(extent > 0) || !std::isfinite(extent)) throw std::invalid_argument("distance grid: the box is empty along axis " + std::to_string(a));
    size_[static_cast<std::size_t>(a)] = static_cast<int>(std::ceil(extent / resolution - 1e-9)) + 1;
    spacing_[a] = extent / (size_[static_cast<std::size_t>(a)] - 1);
    points *= size_[static_cast<std::size_t>(a)];
  }
  if (points > (1 << 24)) {
    throw std::invalid_argument("distance grid: resolution " + std::to_string(resolution) + " makes " +
                                std::to_string(static_cast<long long>(points)) + " points (limit 2^24)");
  }
  values_.assign(static_cast<std::size_t>(points), 0.0f);
}

Eigen::Vector3d DistanceGrid::point(int i, int j, int k) const {
  return lo_ + Eigen::Vector3d(i * spacing_.x(), j * spacing_.y(), k * spacing_.z());
}

DistanceGrid DistanceGrid::fromWorld(const CollisionWorld& world, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                     double resolution, double cap) {
  DistanceGrid g(lo, hi, resolution);
  for (int k = 0; k < g.size_[2]; ++k) {
    for (int j = 0; j < g.size_[1]; ++j) {
      for (int i = 0; i < g.size_[0]; ++i) {
        g.values_[g.index(i, j, k)] = static_cast<float>(std::clamp(world.signedClearance(g.point(i, j, k)), -cap, cap));
      }
    }
  }
  return g;
}

DistanceGrid DistanceGrid::fromValidity(const std::function<bool(const Eigen::Vector3d&)>& is_free, const Eigen::Vector3d& lo,
                                        const Eigen::Vector3d& hi, double resolution, double cap) {
  DistanceGrid g(lo, hi, resolution);
  std::vector<bool> free(g.values_.size()), occupied(g.values_.size());
  for (int k = 0; k < g.size_[2]; ++k) {
    for (int j = 0; j < g.size_[1]; ++j) {
      for (int i = 0; i < g.size_[0]; ++i) {
        const bool f = is_free(g.point(i, j, k));
        free[g.index(i, j, k)] = f;
        occupied[g.index(i, j, k)] = !f;
      }
    }
  }
  const std::vector<double> to_occupied = squaredDistanceTo(occupied, g.size_, g.spacing_);
  const std::vector<double> to_free = squaredDistanceTo(free, g.size_, g.spacing_);
  // The surface lies between an occupied point and a free neighbour: half a spacing from each.
  const double half = 0.5 * g.spacing_.minCoeff();
  for (std::size_t i = 0; i < g.values_.size(); ++i) {
    const double d = free[i] ? std::sqrt(to_occupied[i]) - half : -(std::sqrt(to_free[i]) - half);
    g.values_[i] = static_cast<float>(std::clamp(std::isfinite(d) ? d : cap, -cap, cap));
  }
  return g;
}

template <typename T, typename F>
T DistanceGrid::interpolate(const Eigen::Vector3d& p, F value_at) const {
  int c[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const int n = size_[static_cast<std::size_t>(a)];
    const double u = std::clamp((p[a] - lo_[a]) / spacing_[a], 0.0, static_cast<double>(n - 1));
    c[a] = std::min(static_cast<int>(u), std::max(0, n - 2));
    t[a] = u - c[a];
  }
  T v = (1 - t[0]) * (1 - t[1]) * (1 - t[2]) * value_at(c[0], c[1], c[2]);
  for (int corner = 1; corner < 8; ++corner) {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]) * (dk ? t[2] : 1 - t[2]);
    if (w != 0) v += w * value_at(c[0] + di, c[1] + dj, c[2] + dk);
  }
  return v;
}

double DistanceGrid::distance(const Eigen::Vector3d& p) const {
  if (values_.empty()) return kInf;
  return interpolate<double>(p, [this](int i, int j, int k) { return at(i, j, k); });
}

Eigen::Vector3d DistanceGrid::gradientAt(int i, int j, int k) const {
  Eigen::Vector3d g;
  const int idx[3] = {i, j, k};
  for (int a = 0; a < 3; ++a) {
    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
    lo[a] = std::max(0, idx[a] - 1);
    hi[a] = std::min(size_[static_cast<std::size_t>(a)] - 1, idx[a] + 1);
    const int span = hi[a] - lo[a];
    g[a] = span == 0 ? 0.0 : (at(hi[0], hi[1], hi[2]) - at(lo[0], lo[1], lo[2])) / (span * spacing_[a]);
  }
  return g;
}

Eigen::Vector3d DistanceGrid::gradient(const Eigen::Vector3d& p) const {
  if (values_.empty()) return Eigen::Vector3d::Zero();
  return interpolate<Eigen::Vector3d>(p, [this](int i, int j, int k) { return gradientAt(i, j, k); });
}

std::vector<float> DistanceGrid::gradients() const {
  std::vector<float> out(values_.size() * 3);
  for (int k = 0; k < size_[2]; ++k) {
    for (int j = 0; j < size_[1]; ++j) {
      for (int i = 0; i < size_[0]; ++i) {
        const Eigen::Vector3d g = gradientAt(i, j, k);
        for (int a = 0; a < 3; ++a) out[index(i, j, k) * 3 + static_cast<std::size_t>(a)] = static_cast<float>(g[a]);
      }
    }
  }
  return out;
}

}  // namespace ompl_ddp::scene
