#include "ompl_ddp/scene/world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include <fcl/fcl.h>
#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>

namespace ompl_ddp::scene {

namespace {

// The closest point of triangle (a, b, c) to p, and which of its features holds it: 0 the face,
// 1..3 the edges ab, bc, ca, 4..6 the vertices a, b, c (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c, int& feature) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return feature = 4, a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return feature = 5, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return feature = 1, a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return feature = 6, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return feature = 3, a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return feature = 2, b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  feature = 0;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Angle-weighted pseudo-normals of a closed mesh's faces, edges and vertices (Bærentzen and
// Aanæs 2005): p lies inside exactly when (p - q) . n < 0, with q its closest surface point and
// n the pseudo-normal of the feature that holds q.
struct PseudoNormals {
  std::vector<Eigen::Vector3d> face;
  std::vector<std::array<Eigen::Vector3d, 3>> edge;  // per triangle: edges ab, bc, ca
  std::vector<Eigen::Vector3d> vertex;

  explicit PseudoNormals(const TriangleMesh& m) {
    face.reserve(m.triangles.size());
    vertex.assign(m.vertices.size(), Eigen::Vector3d::Zero());
    std::map<std::pair<int, int>, Eigen::Vector3d> edge_sum;
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
      const Eigen::Vector3d& b = m.vertices[static_cast<std::size_t>(t[1])];
      const Eigen::Vector3d& c = m.vertices[static_cast<std::size_t>(t[2])];
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      face.push_back(n);
      const std::array<Eigen::Vector3d, 3> corner{a, b, c};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d u = (corner[(k + 1) % 3] - corner[k]).normalized();
        const Eigen::Vector3d w = (corner[(k + 2) % 3] - corner[k]).normalized();
        vertex[static_cast<std::size_t>(t[k])] += std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * n;
        const int i = t[k], j = t[(k + 1) % 3];
        // try_emplace with zero: Eigen vectors are not initialised by default.
        edge_sum.try_emplace({std::min(i, j), std::max(i, j)}, Eigen::Vector3d::Zero()).first->second += n;
      }
    }
    edge.reserve(m.triangles.size());
    for (const auto& t : m.triangles) {
      std::array<Eigen::Vector3d, 3> e;
      for (int k = 0; k < 3; ++k) {
        const int i = t[k], j = t[(k + 1) % 3];
        e[static_cast<std::size_t>(k)] = edge_sum[{std::min(i, j), std::max(i, j)}];
      }
      edge.push_back(e);
    }
  }

  const Eigen::Vector3d& at(std::size_t triangle, int feature, const Eigen::Vector3i& t) const {
    if (feature == 0) return face[triangle];
    if (feature <= 3) return edge[triangle][static_cast<std::size_t>(feature - 1)];
    return vertex[static_cast<std::size_t>(t[feature - 4])];
  }
};

}  // namespace

struct CollisionWorld::Impl {
  // One per box, sphere and octomap, one per connected piece of a mesh: each closed piece has
  // its own inside, so a point inside one piece is inside even where another piece's surface,
  // seen from outside, is nearer.
  struct Entry {
    int obstacle{0};  // index in Scene::obstacles
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::shared_ptr<const TriangleMesh> mesh;    // the piece, for mesh obstacles
    std::unique_ptr<PseudoNormals> normals;      // closed meshes
    bool octree{false};
    std::shared_ptr<const octomap::OcTree> tree;  // octomap obstacles
    const Box* box{nullptr};                      // boxes and spheres: closed forms, no solver
    const Sphere* sphere{nullptr};
  };
  std::vector<Entry> entries;
  std::shared_ptr<fcl::Sphered> probe;  // radius 0: FCL's sphere routines are exact for a point
  // The pointer-based tree: FCL 0.7's array variant leaks its node arrays (LeakSanitizer).
  fcl::DynamicAABBTreeCollisionManagerd manager;

  DistanceResult signedDistance(std::size_t i, const Eigen::Vector3d& p, fcl::CollisionObjectd& probe_object,
                                bool nearest) const;
  DistanceResult query(const Eigen::Vector3d& p, bool nearest) const;
};

namespace {

std::shared_ptr<fcl::CollisionGeometryd> meshGeometry(const TriangleMesh& m) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(m.triangles.size());
  for (const auto& t : m.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
  }
  model->beginModel(static_cast<int>(m.triangles.size()), static_cast<int>(m.vertices.size()));
  model->addSubModel(m.vertices, triangles);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

// Boxes and spheres in closed form: what FCL's exact sphere-box and sphere-sphere routines
// return (checked against them in the tests), without the solver's set-up per call.
DistanceResult boxDistance(const Box& box, const Eigen::Vector3d& p) {
  DistanceResult r;
  const Eigen::Vector3d q = p.cwiseMax(box.min).cwiseMin(box.max);
  if (q != p) {
    r.nearest_point = q;
    r.distance = (p - q).norm();
    return r;
  }
  // Inside or on the surface: out through the nearest face.
  const Eigen::Vector3d below = p - box.min, above = box.max - p;
  int axis = 0;
  bool up = false;
  double depth = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (below[k] < depth) depth = below[k], axis = k, up = false;
    if (above[k] < depth) depth = above[k], axis = k, up = true;
  }
  r.nearest_point = p;
  r.nearest_point[axis] = up ? box.max[axis] : box.min[axis];
  r.distance = -depth;
  return r;
}

DistanceResult sphereDistance(const Sphere& sphere, const Eigen::Vector3d& p) {
  DistanceResult r;
  const Eigen::Vector3d v = p - sphere.center;
  const double n = v.norm();
  r.distance = n - sphere.radius;
  r.nearest_point = sphere.center + sphere.radius * (n > 1e-12 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::UnitZ());
  return r;
}

// FCL's distance to a mesh is unsigned: the nearest triangle gives the surface point, and the
// pseudo-normal of its nearest feature tells inside from outside (an open mesh, without
// normals, has no inside).
void signMeshDistance(const TriangleMesh& mesh, const PseudoNormals* normals, const fcl::DistanceResultd& result,
                      const Eigen::Vector3d& p, DistanceResult& r) {
  // The triangle's index is FCL's primitive id of the mesh (b2, or b1 where FCL swapped the pair).
  const std::size_t t = static_cast<std::size_t>(result.b2 >= 0 ? result.b2 : result.b1);
  const Eigen::Vector3i& tri = mesh.triangles.at(t);
  int feature = 0;
  r.nearest_point = closestOnTriangle(p, mesh.vertices[static_cast<std::size_t>(tri[0])],
                                      mesh.vertices[static_cast<std::size_t>(tri[1])],
                                      mesh.vertices[static_cast<std::size_t>(tri[2])], feature);
  r.distance = (p - r.nearest_point).norm();
  if (normals && (p - r.nearest_point).dot(normals->at(t, feature, tri)) < 0) r.distance = -r.distance;
}

// FCL's octree distance leaves the nearest points at zero: take them from the occupied cells
// within the distance found (octomap's bounding-box iterator), nearest first.
void nearestOccupiedCell(const octomap::OcTree& tree, const Eigen::Vector3d& translation, const Eigen::Vector3d& p,
                         DistanceResult& r) {
  const Eigen::Vector3d local = p - translation;
  const double reach = r.distance * (1 + 1e-9) + 1e-9;
  const octomap::point3d lo(static_cast<float>(local.x() - reach), static_cast<float>(local.y() - reach),
                            static_cast<float>(local.z() - reach));
  const octomap::point3d hi(static_cast<float>(local.x() + reach), static_cast<float>(local.y() + reach),
                            static_cast<float>(local.z() + reach));
  double best = std::numeric_limits<double>::infinity();
  for (auto it = tree.begin_leafs_bbx(lo, hi); it != tree.end_leafs_bbx(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3d centre(c.x(), c.y(), c.z());
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * it.getSize());
    const Eigen::Vector3d q = local.cwiseMax(centre - half).cwiseMin(centre + half);
    const double d = (local - q).norm();
    if (d < best) {
      best = d;
      r.nearest_point = q + translation;
    }
  }
}

// Penetrating: FCL's contact query, whose sphere-box and sphere-sphere routines give the exact
// depth and normal (for an octomap: those of the occupied cell that holds p). FCL 0.7's
// signed-distance query through libccd is not exact: for a point straight below a box it
// reports the distance to a corner.
void penetration(const fcl::CollisionObjectd& probe_object, const fcl::CollisionObjectd& object, const Eigen::Vector3d& p,
                 DistanceResult& r) {
  fcl::CollisionRequestd contact_request(1, true);
  contact_request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd contact;
  fcl::collide(&probe_object, &object, contact_request, contact);
  if (contact.numContacts() > 0) {
    const auto& c = contact.getContact(0);
    r.distance = -c.penetration_depth;
    r.nearest_point = p - c.penetration_depth * c.normal;  // normal points from the surface point to p
  } else {
    r.distance = 0.0;
    r.nearest_point = p;
  }
}

}  // namespace

CollisionWorld::CollisionWorld(const Scene& scene) : scene_(scene), impl_(std::make_unique<Impl>()) {
  impl_->probe = std::make_shared<fcl::Sphered>(0.0);
  std::vector<fcl::CollisionObjectd*> objects;
  const auto add = [&](Impl::Entry entry, std::shared_ptr<fcl::CollisionGeometryd> geom, const fcl::Transform3d& tf) {
    entry.object = std::make_unique<fcl::CollisionObjectd>(geom, tf);
    entry.object->computeAABB();
    entry.object->setUserData(reinterpret_cast<void*>(impl_->entries.size()));
    objects.push_back(entry.object.get());
    impl_->entries.push_back(std::move(entry));
  };
  for (std::size_t i = 0; i < scene_.obstacles.size(); ++i) {
    const Obstacle& o = scene_.obstacles[i];
    Impl::Entry entry;
    entry.obstacle = static_cast<int>(i);
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    if (const auto* b = std::get_if<Box>(&o)) {
      const Eigen::Vector3d size = b->max - b->min;
      tf.translation() = 0.5 * (b->min + b->max);
      entry.box = b;
      add(std::move(entry), std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), tf);
    } else if (const auto* s = std::get_if<Sphere>(&o)) {
      tf.translation() = s->center;
      entry.sphere = s;
      add(std::move(entry), std::make_shared<fcl::Sphered>(s->radius), tf);
    } else if (const auto* m = std::get_if<Mesh>(&o)) {
      // Vertices are in the world frame already.
      for (const auto& piece : connectedPieces(*m->geometry)) {
        auto part = std::make_shared<TriangleMesh>();
        std::map<int, int> local;
        for (const int t : piece) {
          Eigen::Vector3i tri;
          for (int k = 0; k < 3; ++k) {
            const int v = m->geometry->triangles[static_cast<std::size_t>(t)][k];
            const auto [it, added] = local.emplace(v, static_cast<int>(part->vertices.size()));
            if (added) part->vertices.push_back(m->geometry->vertices[static_cast<std::size_t>(v)]);
            tri[k] = it->second;
          }
          part->triangles.push_back(tri);
        }
        part->closed = closedSurface(part->triangles);
        Impl::Entry e;
        e.obstacle = static_cast<int>(i);
        e.mesh = part;
        if (part->closed) e.normals = std::make_unique<PseudoNormals>(*part);
        add(std::move(e), meshGeometry(*part), tf);
      }
    } else {
      const auto& map = std::get<Octomap>(o);
      entry.tree = std::static_pointer_cast<const octomap::OcTree>(map.map->tree);
      entry.octree = true;
      tf.translation() = map.position;
      auto geom = std::make_shared<fcl::OcTreed>(entry.tree);
      add(std::move(entry), geom, tf);
    }
  }
  impl_->manager.registerObjects(objects);
  impl_->manager.setup();
}

CollisionWorld::~CollisionWorld() = default;

// Signed distance of p to obstacle i alone.
DistanceResult CollisionWorld::Impl::signedDistance(std::size_t i, const Eigen::Vector3d& p,
                                                    fcl::CollisionObjectd& probe_object, bool nearest) const {
  const Entry& e = entries[i];
  DistanceResult r;
  if (e.box != nullptr) {
    r = boxDistance(*e.box, p);
  } else if (e.sphere != nullptr) {
    r = sphereDistance(*e.sphere, p);
  } else {
    fcl::DistanceRequestd distance_request;
    distance_request.enable_nearest_points = true;
    distance_request.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::DistanceResultd result;
    fcl::distance(&probe_object, e.object.get(), distance_request, result);
    if (e.mesh != nullptr) {
      signMeshDistance(*e.mesh, e.normals.get(), result, p, r);
    } else {
      r.distance = result.min_distance;
      r.nearest_point = result.nearest_points[1];
      if (e.octree && r.distance > 0.0) {
        if (nearest) nearestOccupiedCell(*e.tree, e.object->getTranslation(), p, r);
      } else if (r.distance <= 0.0) {
        penetration(probe_object, *e.object, p, r);
      }
    }
  }
  r.obstacle = e.obstacle;
  return r;
}

DistanceResult CollisionWorld::Impl::query(const Eigen::Vector3d& p, bool nearest) const {
  DistanceResult best{std::numeric_limits<double>::infinity(), Eigen::Vector3d::Zero(), -1};
  if (entries.empty()) return best;
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = p;
  // A local probe object keeps this const and safe to call from several threads at once.
  fcl::CollisionObjectd probe(this->probe, tf);
  probe.computeAABB();
  struct Query {
    const Impl* impl;
    bool nearest;
    fcl::CollisionObjectd* probe;
    Eigen::Vector3d p;
    DistanceResult best;
    void consider(const fcl::CollisionObjectd* object) {  // each leaf of the tree is visited once
      const auto i = reinterpret_cast<std::size_t>(object->getUserData());
      const DistanceResult d = impl->signedDistance(i, p, *probe, nearest);
      if (d.distance < best.distance) best = d;
    }
  } q{this, nearest, &probe, p, best};
  // Depth first through FCL's AABB tree, the nearer child first, skipping every box farther
  // than the best distance so far (squared distances, no square roots). Once p is found inside
  // an obstacle, only the boxes that hold p are visited: the most negative distance wins, as it
  // would in a walk over every obstacle.
  const auto& tree = manager.getTree();
  using Node = fcl::detail::NodeBase<fcl::AABBd>;
  const auto boxDistance2 = [&p](const fcl::AABBd& bv) {
    const Eigen::Vector3d out = (bv.min_ - p).cwiseMax(p - bv.max_).cwiseMax(0.0);
    return out.squaredNorm();
  };
  const auto farther = [&q](double d2) {
    return q.best.distance > 0 ? d2 >= q.best.distance * q.best.distance : d2 > 0;
  };
  // The stack lives on the call's stack (a balanced tree of a million obstacles is 20 deep);
  // a deeper, unbalanced tree spills into a vector.
  std::array<std::pair<const Node*, double>, 96> fixed;
  std::size_t top = 0;
  std::vector<std::pair<const Node*, double>> spill;
  const auto push = [&](const Node* node, double d2) {
    if (top < fixed.size()) {
      fixed[top++] = {node, d2};
    } else {
      spill.emplace_back(node, d2);
    }
  };
  push(tree.getRoot(), boxDistance2(tree.getRoot()->bv));
  while (top > 0) {
    std::pair<const Node*, double> next;
    if (!spill.empty()) {
      next = spill.back();
      spill.pop_back();
    } else {
      next = fixed[--top];
    }
    if (farther(next.second)) continue;
    const Node& node = *next.first;
    if (node.isLeaf()) {
      q.consider(static_cast<const fcl::CollisionObjectd*>(node.data));
      continue;
    }
    const Node* a = node.children[0];
    const Node* b = node.children[1];
    const double da = boxDistance2(a->bv), db = boxDistance2(b->bv);
    // The nearer child on top, so that it is visited first.
    if (da <= db) {
      push(b, db);
      push(a, da);
    } else {
      push(a, da);
      push(b, db);
    }
  }
  return q.best;
}

DistanceResult CollisionWorld::pointDistance(const Eigen::Vector3d& p) const { return impl_->query(p, true); }

double CollisionWorld::signedClearance(const Eigen::Vector3d& p) const {
  return impl_->query(p, false).distance - scene_.end_effector_radius;
}

DistanceResult CollisionWorld::clearance(const Eigen::Vector3d& p) const {
  // The signed distance of a ball is the point's signed distance minus the radius outside any
  // obstacle; inside one it is minus (depth + radius), as deep as the ball reaches.
  DistanceResult d = pointDistance(p);
  d.distance -= scene_.end_effector_radius;
  return d;
}

bool CollisionWorld::inCollision(const Eigen::Vector3d& p) const { return signedClearance(p) <= 0.0; }

bool CollisionWorld::isValid(const Eigen::Vector3d& p) const { return inWorkspace(p) && !inCollision(p); }

bool CollisionWorld::segmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tolerance) const {
  // Free balls of radius clearance(a) around a and clearance(b) around b lie in free space; if
  // they overlap along the segment, it is free. Otherwise split it. Every split either proves a
  // piece free or finds a point closer than `tolerance` to an obstacle (reported in collision).
  struct Piece {
    Eigen::Vector3d a, b;
    double da, db;
  };
  const double da = signedClearance(a);
  const double db = signedClearance(b);
  if (da <= 0 || db <= 0) return false;
  std::vector<Piece> stack{{a, b, da, db}};
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    const double length = (piece.b - piece.a).norm();
    if (piece.da + piece.db > length) continue;
    const Eigen::Vector3d mid = 0.5 * (piece.a + piece.b);
    const double dm = signedClearance(mid);
    if (dm <= tolerance) return false;
    stack.push_back({piece.a, mid, piece.da, dm});
    stack.push_back({mid, piece.b, dm, piece.db});
  }
  return true;
}

}  // namespace ompl_ddp::scene
