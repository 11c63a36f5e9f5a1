// Readers of the obstacle files a scene names: triangle meshes through assimp, octomaps through
// liboctomap. Every failure is a SceneError that names the file and says what is wrong with it.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <octomap/OcTree.h>

#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::scene {

namespace {

std::string readBytes(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open " + what + " file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw SceneError(path + ": cannot read " + what + " file");
  return bytes.str();
}

std::string extensionOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find_first_of("/\\", dot) != std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Every undirected edge in exactly two triangles, once in each direction: a closed surface
// whose faces agree on a side.
bool closedAndConsistent(const std::vector<Eigen::Vector3i>& triangles) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      if (++directed[{t[k], t[(k + 1) % 3]}] > 1) return false;
    }
  }
  for (const auto& [edge, count] : directed) {
    if (directed.count({edge.second, edge.first}) == 0) return false;
  }
  return !triangles.empty();
}

// Six times the signed volume: positive when the faces of a closed mesh point outward.
double signedVolume6(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v;
}

std::shared_ptr<const TriangleMesh> fromAssimp(const aiScene* scene, const std::string& origin,
                                               const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                                               const Eigen::Vector3d& scale) {
  auto mesh = std::make_shared<TriangleMesh>();
  // Vertices are welded by their exact coordinates: formats such as STL store every triangle's
  // corners separately, and the inside of a mesh is only defined once neighbours share them.
  std::map<std::array<float, 3>, int> index;
  const Eigen::Matrix3d rotation = orientation.normalized().toRotationMatrix();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    std::vector<int> local(am->mNumVertices);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& a = am->mVertices[v];
      if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.z)) {
        throw SceneError(origin + ": vertex " + std::to_string(v) + " of mesh " + std::to_string(m) + " is not finite");
      }
      const auto [it, added] = index.try_emplace({a.x, a.y, a.z}, static_cast<int>(mesh->vertices.size()));
      if (added) {
        const Eigen::Vector3d local_point(a.x, a.y, a.z);
        mesh->vertices.push_back(position + rotation * local_point.cwiseProduct(scale));
      }
      local[v] = it->second;
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines bound nothing
      const Eigen::Vector3i t(local[face.mIndices[0]], local[face.mIndices[1]], local[face.mIndices[2]]);
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // degenerate after welding
      mesh->triangles.push_back(t);
    }
  }
  if (mesh->triangles.empty()) throw SceneError(origin + ": the mesh has no triangles");
  mesh->closed = closedAndConsistent(mesh->triangles);
  if (mesh->closed && signedVolume6(*mesh) < 0) {
    for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
  }
  mesh->min = mesh->max = mesh->vertices[static_cast<std::size_t>(mesh->triangles[0][0])];
  for (const auto& t : mesh->triangles) {
    for (int k = 0; k < 3; ++k) {
      mesh->min = mesh->min.cwiseMin(mesh->vertices[static_cast<std::size_t>(t[k])]);
      mesh->max = mesh->max.cwiseMax(mesh->vertices[static_cast<std::size_t>(t[k])]);
    }
  }
  return mesh;
}

constexpr unsigned kAssimpSteps = aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType;

}  // namespace

std::shared_ptr<const TriangleMesh> readMeshBytes(const std::string& bytes, const std::string& hint,
                                                  const std::string& origin) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kAssimpSteps, hint.c_str());
  if (scene == nullptr) throw SceneError(origin + ": " + importer.GetErrorString());
  return fromAssimp(scene, origin, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Ones());
}

std::shared_ptr<const TriangleMesh> readMeshFile(const std::string& path, const Eigen::Vector3d& position,
                                                 const Eigen::Quaterniond& orientation, const Eigen::Vector3d& scale) {
  readBytes(path, "mesh");  // a missing or unreadable file in the project's words, not assimp's
  Assimp::Importer importer;
  // From the file (not memory): formats such as OBJ and DAE may name further files beside it.
  const aiScene* scene = importer.ReadFile(path, kAssimpSteps);
  if (scene == nullptr) throw SceneError(path + ": " + importer.GetErrorString());
  return fromAssimp(scene, path, position, orientation, scale);
}

std::shared_ptr<const OccupancyMap> readOctomapBytes(const std::string& bytes, bool binary, const std::string& origin,
                                                     const Eigen::Vector3d& position) {
  std::istringstream in(bytes);
  std::shared_ptr<octomap::OcTree> tree;
  if (binary) {
    tree = std::make_shared<octomap::OcTree>(0.1);
    if (!tree->readBinary(in)) throw SceneError(origin + ": not an octomap binary file (.bt)");
  } else {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
    if (!any) throw SceneError(origin + ": not an octomap file (.ot)");
    auto* occupancy = dynamic_cast<octomap::OcTree*>(any.get());
    if (occupancy == nullptr) throw SceneError(origin + ": octomap of type " + any->getTreeType() + ", expected OcTree");
    any.release();
    tree.reset(occupancy);
  }
  auto map = std::make_shared<OccupancyMap>();
  map->resolution = tree->getResolution();
  if (!(map->resolution > 0) || !std::isfinite(map->resolution)) {
    throw SceneError(origin + ": octomap resolution must be positive, got " + std::to_string(map->resolution));
  }
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3d centre = position + Eigen::Vector3d(c.x(), c.y(), c.z());
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * it.getSize());
    map->cells.push_back(Box{centre - half, centre + half});
  }
  if (map->cells.empty()) throw SceneError(origin + ": the octomap has no occupied cell");
  map->min = map->cells.front().min;
  map->max = map->cells.front().max;
  for (const Box& b : map->cells) {
    map->min = map->min.cwiseMin(b.min);
    map->max = map->max.cwiseMax(b.max);
  }
  map->tree = std::shared_ptr<const octomap::OcTree>(std::move(tree));
  return map;
}

std::shared_ptr<const OccupancyMap> readOctomapFile(const std::string& path, const Eigen::Vector3d& position) {
  const std::string ext = extensionOf(path);
  if (ext != "bt" && ext != "ot") throw SceneError(path + ": an octomap file ends in .bt (binary) or .ot, got \"." + ext + "\"");
  return readOctomapBytes(readBytes(path, "octomap"), ext == "bt", path, position);
}

}  // namespace ompl_ddp::scene
