// Scene files: the workspace, the obstacles (boxes, spheres, triangle meshes from STL/OBJ/PLY/DAE
// files, octomaps from .bt/.ot files) and named start/goal queries, read from YAML in the format
// documented in docs/SCENES.md ("Scene files"). Every error names the file, the field and the offending value.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ompl_ddp/geometry/pose.h"

namespace ompl_ddp::scene {

/// An axis-aligned box, corners in metres (max > min on every axis in a valid scene).
struct Box {
  Eigen::Vector3d min{Eigen::Vector3d::Zero()};
  Eigen::Vector3d max{Eigen::Vector3d::Zero()};
};

struct Sphere {
  Eigen::Vector3d center{Eigen::Vector3d::Zero()};
  double radius{0.0};  ///< metres, > 0 in a valid scene
};

/// Triangles in the world frame (the obstacle's pose and scale applied).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices; each closed piece faces outward
  /// Every connected piece is a closed surface (closedSurface): the mesh bounds volumes, whose
  /// inside the collision world reports at negative distances. An open piece is a surface
  /// without inside.
  bool closed{false};
  Eigen::Vector3d min{Eigen::Vector3d::Zero()};  ///< bounds
  Eigen::Vector3d max{Eigen::Vector3d::Zero()};
};

/// A triangle mesh read from a file through assimp, placed by a pose and scaled (about its
/// file's origin, before the pose).
struct Mesh {
  std::string file;  ///< as written in the scene file
  std::string path;  ///< the file opened (relative names are taken from the scene file's folder)
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d scale{Eigen::Vector3d::Ones()};
  std::shared_ptr<const TriangleMesh> geometry;
};

/// The occupied cells of an octomap in the world frame.
struct OccupancyMap {
  double resolution{0.0};  ///< smallest cell, metres
  std::vector<Box> cells;  ///< occupied leaves (pruned leaves are larger than one cell)
  std::shared_ptr<const void> tree;  ///< the octomap::OcTree it was read into (for the collision world)
  Eigen::Vector3d min{Eigen::Vector3d::Zero()};  ///< bounds of the occupied cells
  Eigen::Vector3d max{Eigen::Vector3d::Zero()};
};

/// An octomap read from a .bt (binary) or .ot (full) file, shifted by `position`.
struct Octomap {
  std::string file;
  std::string path;
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  std::shared_ptr<const OccupancyMap> map;
};

using Obstacle = std::variant<Box, Sphere, Mesh, Octomap>;

/// The axis-aligned bounds of an obstacle.
Box bounds(const Obstacle& obstacle);
/// The triangles of a mesh grouped into connected pieces (triangles that share a vertex).
std::vector<std::vector<int>> connectedPieces(const TriangleMesh& mesh);
/// Every edge in exactly two of the triangles, once in each direction: a closed surface whose
/// faces agree on a side.
bool closedSurface(const std::vector<Eigen::Vector3i>& triangles);
/// "box", "sphere", "mesh" or "octomap".
const char* typeName(const Obstacle& obstacle);

struct Query {
  std::string name;
  geometry::Pose start;
  geometry::Pose goal;
};

struct Scene {
  std::string name;
  std::string source;  ///< file it was read from ("<string>" when parsed from text)
  Eigen::Vector3d workspace_min{Eigen::Vector3d::Zero()};
  Eigen::Vector3d workspace_max{Eigen::Vector3d::Zero()};
  double end_effector_radius{0.0};
  Eigen::Quaterniond default_orientation{Eigen::Quaterniond::Identity()};
  std::vector<Obstacle> obstacles;
  std::vector<Query> queries;

  bool inWorkspace(const Eigen::Vector3d& p) const;
  /// FNV-1a hash of the geometry (workspace, end-effector radius, obstacles), not of names or
  /// queries: two scenes with the same hash collide the same way. Stored in data sets and
  /// checkpoints to catch a model used in the wrong scene.
  std::uint64_t geometryHash() const;
  /// The query of that name; throws std::invalid_argument listing the known names.
  const Query& query(const std::string& name) const;
};

/// Thrown for every invalid scene; what() is "<file>: <field>: <problem>".
class SceneError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Reads and validates a scene file. Queries whose start or goal lies outside the workspace or
/// inside an obstacle are refused too.
Scene loadScene(const std::string& path);
/// Same from YAML text; `origin` names the source in error messages, and relative mesh and
/// octomap file names are taken from its folder (the working directory for "<string>").
Scene parseScene(const std::string& yaml_text, const std::string& origin = "<string>");

/// How long a mesh file may take to import before it is given up (10^5 triangles take well under
/// a second).
inline constexpr double kMeshImportSeconds = 60.0;
/// Reads a mesh file (anything assimp reads: STL, OBJ, PLY, DAE, ...) into world-frame triangles:
/// scaled, then turned and moved by the pose; identical vertices joined, faces turned outward
/// when the mesh is closed. Throws SceneError "<path>: <assimp's message>". Assimp runs in a child
/// process: when it stops on the file (a signal) or has not finished after `timeout_s` seconds,
/// that is the SceneError, and this process goes on.
std::shared_ptr<const TriangleMesh> readMeshFile(const std::string& path, const Eigen::Vector3d& position,
                                                 const Eigen::Quaterniond& orientation, const Eigen::Vector3d& scale,
                                                 double timeout_s = kMeshImportSeconds);
/// Same from bytes in memory; `hint` is the file extension that names the format ("stl", "obj").
std::shared_ptr<const TriangleMesh> readMeshBytes(const std::string& bytes, const std::string& hint,
                                                  const std::string& origin, double timeout_s = kMeshImportSeconds);
/// Reads an octomap file (.bt or .ot), shifted by `position`. Throws SceneError.
std::shared_ptr<const OccupancyMap> readOctomapFile(const std::string& path, const Eigen::Vector3d& position);
/// Writes the obstacles of a scene as an octomap (.bt) of cells of `resolution` metres over the
/// workspace: a cell is occupied when the obstacles come closer to its centre than half a cell
/// (exact for boxes on the cell grid, a little fuller elsewhere, so thin parts never vanish).
/// Returns the number of occupied cells. Throws SceneError when it cannot write the file.
std::size_t writeSceneOctomap(const Scene& scene, double resolution, const std::string& path);
/// Same from bytes; `binary` for the .bt format, else .ot.
std::shared_ptr<const OccupancyMap> readOctomapBytes(const std::string& bytes, bool binary, const std::string& origin,
                                                     const Eigen::Vector3d& position = Eigen::Vector3d::Zero());

/// "0x" + 16 hex digits.
std::string formatHash(std::uint64_t hash);

}  // namespace ompl_ddp::scene
