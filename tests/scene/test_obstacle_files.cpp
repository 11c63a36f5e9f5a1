// Mesh and octomap obstacles: the readers, their errors, and the collision world's signed
// distance through them and through the broadphase.
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "../support/run.h"
#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/scene/scene.h"
#include "ompl_ddp/scene/world.h"

using namespace ompl_ddp::scene;
using ompl_ddp::testing::TempDir;

namespace {

// A box [lo, hi] as OBJ text, faces outward (or all inward when `inward`).
std::string boxObj(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, bool inward = false) {
  std::string s;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d v((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    s += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  }
  // Outward quads (1-based corners), each split into two triangles.
  const int quads[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (const auto& q : quads) {
    const auto face = [&](int a, int b, int c) {
      s += inward ? "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(b) + "\n"
                  : "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
    };
    face(q[0], q[1], q[2]);
    face(q[0], q[2], q[3]);
  }
  return s;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

Scene emptyScene() {
  Scene s;
  s.name = "t";
  s.workspace_min = Eigen::Vector3d(-1, -1, -1);
  s.workspace_max = Eigen::Vector3d(1, 1, 1);
  return s;
}

double boxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d q = (p - 0.5 * (lo + hi)).cwiseAbs() - 0.5 * (hi - lo);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

std::string sceneWith(const std::string& obstacle) {
  return "name: t\nworkspace: {min: [-1, -1, -1], max: [1, 1, 1]}\nobstacles:\n  - " + obstacle + "\n";
}

std::string errorOf(const std::string& yaml, const std::string& origin) {
  try {
    parseScene(yaml, origin);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

// A closed mesh box is the box: the same signed distance and nearest point outside, on faces,
// edges and corners, and inside (negative, the depth to the nearest face), also when the file's
// faces point inward.
TEST(MeshObstacle, ClosedMeshHasTheBoxSignedDistance) {
  TempDir dir("mesh_box");
  const Eigen::Vector3d lo(-0.1, -0.2, -0.3), hi(0.1, 0.2, 0.3);
  for (const bool inward : {false, true}) {
    write(dir.file("box.obj"), boxObj(lo, hi, inward));
    const Scene s = parseScene(sceneWith("{type: mesh, file: box.obj}"), dir.file("scene.yaml"));
    const auto& mesh = *std::get<Mesh>(s.obstacles[0]).geometry;
    EXPECT_TRUE(mesh.closed);
    EXPECT_EQ(mesh.vertices.size(), 8u);
    EXPECT_EQ(mesh.triangles.size(), 12u);
    const CollisionWorld w(s);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    int inside = 0;
    for (int i = 0; i < 400; ++i) {
      const Eigen::Vector3d p(u(rng), u(rng), u(rng));
      const double expected = boxSignedDistance(p, lo, hi);
      const DistanceResult d = w.pointDistance(p);
      ASSERT_NEAR(d.distance, expected, 1e-6) << "inward " << inward << " p " << p.transpose();
      ASSERT_NEAR((p - d.nearest_point).norm(), std::abs(expected), 1e-6);
      inside += expected < 0;
    }
    EXPECT_GT(inside, 10);
  }
}

// An open mesh (one square) has no inside: its distance is never negative, and a segment
// through it is not free.
TEST(MeshObstacle, OpenMeshIsASurface) {
  TempDir dir("mesh_open");
  write(dir.file("square.obj"), "v -0.2 -0.2 0\nv 0.2 -0.2 0\nv 0.2 0.2 0\nv -0.2 0.2 0\nf 1 2 3\nf 1 3 4\n");
  const Scene s = parseScene(sceneWith("{type: mesh, file: square.obj}"), dir.file("scene.yaml"));
  EXPECT_FALSE(std::get<Mesh>(s.obstacles[0]).geometry->closed);
  const CollisionWorld w(s);
  // Within 1e-6: mesh files store single-precision vertices.
  EXPECT_NEAR(w.pointDistance({0.05, 0, 0.1}).distance, 0.1, 1e-6);
  EXPECT_NEAR(w.pointDistance({0.05, 0, -0.1}).distance, 0.1, 1e-6);
  EXPECT_NEAR(w.pointDistance({0.5, 0, 0}).distance, 0.3, 1e-6);
  EXPECT_FALSE(w.segmentFree({0, 0, 0.1}, {0, 0, -0.1}));
  EXPECT_TRUE(w.segmentFree({0.3, 0, 0.1}, {0.3, 0, -0.1}));
}

// Pose and scale: the file's box scaled about its origin, then turned and moved.
TEST(MeshObstacle, PoseAndScaleArePlacedInTheWorld) {
  TempDir dir("mesh_pose");
  write(dir.file("unit.obj"), boxObj({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}));
  const Scene s = parseScene(sceneWith("{type: mesh, file: unit.obj, position: [0.2, 0, 0], scale: [0.2, 0.4, 0.1],"
                                       " orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]}"),
                             dir.file("scene.yaml"));
  // A quarter turn about z: the box spans x in [0.0, 0.4] (its 0.4 along y), y in [-0.1, 0.1].
  const Box b = bounds(s.obstacles[0]);
  EXPECT_LT((b.min - Eigen::Vector3d(0.0, -0.1, -0.05)).norm(), 1e-6) << b.min.transpose();
  EXPECT_LT((b.max - Eigen::Vector3d(0.4, 0.1, 0.05)).norm(), 1e-6) << b.max.transpose();
  const CollisionWorld w(s);
  EXPECT_NEAR(w.pointDistance({0.2, 0.3, 0}).distance, 0.2, 1e-6);
  EXPECT_NEAR(w.pointDistance({0.2, 0, 0}).distance, -0.05, 1e-6);
}

TEST(MeshObstacle, StlAndPlyAreRead) {
  TempDir dir("mesh_formats");
  write(dir.file("tri.stl"),
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.1 0\nendloop\nendfacet\nendsolid t\n");
  write(dir.file("tri.ply"), "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n0.1 0 0\n0 0.1 0\n3 0 1 2\n");
  for (const char* f : {"tri.stl", "tri.ply"}) {
    const Scene s = parseScene(sceneWith(std::string("{type: mesh, file: ") + f + "}"), dir.file("scene.yaml"));
    EXPECT_EQ(std::get<Mesh>(s.obstacles[0]).geometry->triangles.size(), 1u) << f;
  }
}

TEST(MeshObstacle, BadFilesAndFieldsAreRefusedWithTheSceneFileTheLineAndTheReason) {
  TempDir dir("mesh_bad");
  write(dir.file("box.obj"), boxObj({-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}));
  write(dir.file("junk.stl"), "solid x\nthis is not an stl file\n");
  write(dir.file("empty.obj"), "# nothing\n");
  const std::string origin = dir.file("scene.yaml");
  EXPECT_EQ(errorOf(sceneWith("{type: mesh, file: absent.obj}"), origin),
            origin + ": line 4: obstacles[0].file: " + dir.file("absent.obj") + ": cannot open mesh file");
  const std::string junk = errorOf(sceneWith("{type: mesh, file: junk.stl}"), origin);
  EXPECT_EQ(junk.rfind(origin + ": line 4: obstacles[0].file: " + dir.file("junk.stl") + ": ", 0), 0u) << junk;
  EXPECT_GT(junk.size(), (origin + ": line 4: obstacles[0].file: " + dir.file("junk.stl") + ": ").size() + 5) << junk;
  EXPECT_NE(errorOf(sceneWith("{type: mesh, file: empty.obj}"), origin).find("empty.obj"), std::string::npos);
  // A header that declares more elements than the file has bytes (assimp would allocate for them).
  write(dir.file("huge.off"), "OFF\n4 111111111111 0\n0 0 0\n");
  EXPECT_EQ(errorOf(sceneWith("{type: mesh, file: huge.off}"), origin),
            origin + ": line 4: obstacles[0].file: " + dir.file("huge.off") +
                ": the header declares 111111111111 faces in a file of 27 bytes");
  write(dir.file("huge.ply"), "ply\nformat ascii 1.0\nelement vertex 99999999\nproperty float x\nend_header\n0\n");
  EXPECT_EQ(errorOf(sceneWith("{type: mesh, file: huge.ply}"), origin),
            origin + ": line 4: obstacles[0].file: " + dir.file("huge.ply") +
                ": the header declares 99999999 vertex elements in a file of 75 bytes");
  EXPECT_EQ(errorOf(sceneWith("{type: mesh, file: box.obj, scale: [1, 0, 1]}"), origin),
            origin + ": line 4: obstacles[0].scale: must be > 0, got 0");
  EXPECT_EQ(errorOf(sceneWith("{type: mesh, file: box.obj, size: 2}"), origin),
            origin + ": line 4: obstacles[0].size: unknown key (allowed: file, orientation, position, scale, type)");
  EXPECT_EQ(errorOf(sceneWith("{type: mesh, file: box.obj, position: [5, 5, 5]}"), origin).find(
                origin + ": line 4: obstacles[0]: lies outside the workspace along x"),
            0u);
  EXPECT_EQ(errorOf(sceneWith("{type: cone}"), origin),
            origin + ": line 4: obstacles[0].type: expected \"box\", \"sphere\", \"mesh\" or \"octomap\", got \"cone\"");
}

// Assimp aborts on this PLY (a vertex line with a fourth number shifts the face list; its
// triangulation step then fails an assertion, found by fuzz/fuzz_mesh.cpp). It runs in a child
// process, so the abort is an error for the file and this test goes on.
TEST(MeshObstacle, AFileTheImporterStopsOnIsAnErrorNotTheEndOfTheProgram) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n0.1 0 0\n0 0.1 0 3\n0 1 2\n";
  try {
    (void)ompl_ddp::scene::readMeshBytes(ply, "ply", "bad.ply");
    FAIL() << "read";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.ply: assimp stopped on it (signal 6, Aborted): ai_assert failure", 0), 0u)
        << e.what();
  }
  // The same file without the fourth number is read.
  const std::string good = ply.substr(0, ply.find("0 0.1 0 3")) + "0 0.1 0\n3 0 1 2\n";
  EXPECT_EQ(ompl_ddp::scene::readMeshBytes(good, "ply", "good.ply")->triangles.size(), 1u);
  // An import that does not finish in time is given up and its process killed.
  try {
    (void)ompl_ddp::scene::readMeshBytes(good, "ply", "good.ply", 1e-6);
    FAIL() << "read";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "good.ply: assimp did not finish reading it within 1e-06 s");
  }
}

namespace {

// An octomap whose occupied cells fill [lo, hi] (on the cell grid), written as .bt.
void writeBoxOctomap(const std::string& path, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double res) {
  octomap::OcTree tree(res);
  for (double x = lo.x() + 0.5 * res; x < hi.x(); x += res) {
    for (double y = lo.y() + 0.5 * res; y < hi.y(); y += res) {
      for (double z = lo.z() + 0.5 * res; z < hi.z(); z += res) tree.updateNode(octomap::point3d(x, y, z), true);
    }
  }
  tree.updateNode(octomap::point3d(0.5 + 0.5 * res, 0.5 + 0.5 * res, 0.5 + 0.5 * res), false);  // a free cell
  ASSERT_TRUE(tree.writeBinary(path));
}

}  // namespace

// An octomap of a grid-aligned box is the box outside it; inside, the distance is negative.
TEST(OctomapObstacle, OutsideItIsTheBoxOfItsCellsInsideNegative) {
  TempDir dir("octomap_box");
  const Eigen::Vector3d lo(-0.08, -0.04, 0.0), hi(0.08, 0.04, 0.08);
  writeBoxOctomap(dir.file("box.bt"), lo, hi, 0.02);
  const Scene s = parseScene(sceneWith("{type: octomap, file: box.bt, position: [0.1, 0, 0]}"), dir.file("scene.yaml"));
  const auto& map = *std::get<Octomap>(s.obstacles[0]).map;
  EXPECT_DOUBLE_EQ(map.resolution, 0.02);
  const Box b = bounds(s.obstacles[0]);
  EXPECT_TRUE(b.min.isApprox(lo + Eigen::Vector3d(0.1, 0, 0), 1e-6)) << b.min.transpose();
  EXPECT_TRUE(b.max.isApprox(hi + Eigen::Vector3d(0.1, 0, 0), 1e-6)) << b.max.transpose();
  const CollisionWorld w(s);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p(0.1 + u(rng), u(rng), u(rng));
    const double expected = boxSignedDistance(p, b.min, b.max);
    const DistanceResult d = w.pointDistance(p);
    if (expected > 1e-3) {
      ASSERT_NEAR(d.distance, expected, 1e-5) << p.transpose();
      ASSERT_NEAR((p - d.nearest_point).norm(), expected, 1e-5) << p.transpose();
    } else if (expected < -1e-3) {
      ASSERT_LT(d.distance, 0.0) << p.transpose();
      ASSERT_GE(d.distance, -0.5 * 0.02 - 1e-9) << "deeper than half a cell";
    }
  }
  EXPECT_FALSE(w.segmentFree({0.1, -0.2, 0.04}, {0.1, 0.2, 0.04}));
  EXPECT_TRUE(w.segmentFree({0.1, -0.2, 0.12}, {0.1, 0.2, 0.12}));
}

TEST(OctomapObstacle, BadFilesAreRefused) {
  TempDir dir("octomap_bad");
  write(dir.file("junk.bt"), "# Octomap OcTree binary file\nnonsense\n");
  write(dir.file("map.vox"), "x");
  const std::string origin = dir.file("scene.yaml");
  const std::string prefix = origin + ": line 4: obstacles[0].file: ";
  EXPECT_EQ(errorOf(sceneWith("{type: octomap, file: junk.bt}"), origin),
            prefix + dir.file("junk.bt") + ": not an octomap binary file (.bt): no \"data\" line in the header");
  // The node list is checked before liboctomap reads it (which recurses without a bound on a
  // list that claims more levels than the tree has, or ends early).
  const std::string table = ompl_ddp::util::readFile(ompl_ddp::testing::sourcePath("config/scenes/maps/table.bt"));
  write(dir.file("short.bt"), table.substr(0, table.size() - 3));
  EXPECT_EQ(errorOf(sceneWith("{type: octomap, file: short.bt}"), origin).find(prefix + dir.file("short.bt") +
                                                                              ": corrupt octomap: the node list ends early"),
            0u);
  write(dir.file("long.bt"), table + "xyz");
  EXPECT_EQ(errorOf(sceneWith("{type: octomap, file: long.bt}"), origin),
            prefix + dir.file("long.bt") + ": corrupt octomap: 3 bytes after the node list");
  write(dir.file("deep.bt"), table.substr(0, table.find("\ndata\n") + 6) + std::string(200, '\xff'));
  EXPECT_EQ(errorOf(sceneWith("{type: octomap, file: deep.bt}"), origin),
            prefix + dir.file("deep.bt") + ": corrupt octomap: nodes below the tree's 16 levels");
  EXPECT_EQ(errorOf(sceneWith("{type: octomap, file: map.vox}"), origin),
            prefix + dir.file("map.vox") + ": an octomap file ends in .bt (binary) or .ot, got \".vox\"");
  EXPECT_EQ(errorOf(sceneWith("{type: octomap, file: absent.bt}"), origin),
            prefix + dir.file("absent.bt") + ": cannot open octomap file");
  octomap::OcTree free_only(0.05);
  free_only.updateNode(octomap::point3d(0, 0, 0), false);
  ASSERT_TRUE(free_only.writeBinary(dir.file("free.bt")));
  EXPECT_EQ(errorOf(sceneWith("{type: octomap, file: free.bt}"), origin),
            prefix + dir.file("free.bt") + ": the octomap has no occupied cell");
}

// The broadphase answers as a walk over every obstacle would: random spheres and boxes,
// random points, the smallest per-obstacle signed distance.
TEST(World, BroadphaseAgreesWithEveryObstacleOneByOne) {
  Scene s = emptyScene();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.9, 0.9), r(0.005, 0.05);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d c(u(rng), u(rng), u(rng));
    if (i % 3 == 0) {
      const Eigen::Vector3d h(r(rng), r(rng), r(rng));
      s.obstacles.emplace_back(Box{c - h, c + h});
    } else {
      s.obstacles.emplace_back(Sphere{c, r(rng)});
    }
  }
  const CollisionWorld all(s);
  std::vector<std::unique_ptr<CollisionWorld>> single;
  for (const auto& o : s.obstacles) {
    Scene one = emptyScene();
    one.obstacles.push_back(o);
    single.push_back(std::make_unique<CollisionWorld>(one));
  }
  int inside = 0;
  for (int i = 0; i < 300; ++i) {
    // Half the points inside an obstacle (its centre nudged), half anywhere.
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (i % 2 == 0) p = 0.5 * (bounds(s.obstacles[static_cast<std::size_t>(i) % s.obstacles.size()]).min +
                               bounds(s.obstacles[static_cast<std::size_t>(i) % s.obstacles.size()]).max);
    double best = std::numeric_limits<double>::infinity();
    int best_i = -1;
    for (std::size_t k = 0; k < single.size(); ++k) {
      const double d = single[k]->pointDistance(p).distance;
      if (d < best) best = d, best_i = static_cast<int>(k);
    }
    const DistanceResult d = all.pointDistance(p);
    ASSERT_NEAR(d.distance, best, 1e-12) << p.transpose();
    ASSERT_EQ(d.obstacle, best_i) << p.transpose();
    inside += best < 0;
  }
  EXPECT_GT(inside, 100);
}

// The shipped table: five closed boxes whose corners touch. A point inside one part is inside,
// even where another part's surface, seen from outside, is nearer (the top just above a leg).
// Its octomap (ddp octomap) holds exactly the cells of the five boxes and answers like the mesh
// outside them.
TEST(MeshObstacle, ThePartsOfTheShippedTableEachHaveTheirInside) {
  const Scene table = loadScene(ompl_ddp::testing::sourcePath("config/scenes/table.yaml"));
  const auto& mesh = *std::get<Mesh>(table.obstacles[0]).geometry;
  EXPECT_TRUE(mesh.closed);
  EXPECT_EQ(connectedPieces(mesh).size(), 5u);
  const CollisionWorld w(table);
  EXPECT_NEAR(w.pointDistance({0.315, -0.095, 0.435}).distance, -0.005, 1e-6);  // top, above a leg
  EXPECT_NEAR(w.pointDistance({0.31, -0.09, 0.428}).distance, -0.002, 1e-6);    // leg, under the top
  EXPECT_NEAR(w.pointDistance({0.4, 0.0, 0.40}).distance, 0.03, 1e-6);          // under the top, between the legs
  TempDir dir("table_octomap");
  EXPECT_EQ(writeSceneOctomap(table, 0.01, dir.file("table.bt")), 1008u);  // top 20 x 20 x 2, legs 4 x 2 x 2 x 13
  Scene map_scene = table;
  map_scene.obstacles = {Octomap{"table.bt", dir.file("table.bt"), Eigen::Vector3d::Zero(),
                                 readOctomapFile(dir.file("table.bt"), Eigen::Vector3d::Zero())}};
  const CollisionWorld m(map_scene);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> x(0.3, 0.5), y(-0.25, 0.25), z(0.3, 0.6);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    const double d = w.pointDistance(p).distance;
    if (d > 1e-3) {
      ASSERT_NEAR(m.pointDistance(p).distance, d, 1e-5) << p.transpose();
    } else if (d < -1e-3) {
      ASSERT_LT(m.pointDistance(p).distance, 0) << p.transpose();
    }
  }
}
