// Readers of the obstacle files a scene names: triangle meshes through assimp, octomaps through
// liboctomap. Every failure is a SceneError that names the file and says what is wrong with it.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <octomap/OcTree.h>

#include "ompl_ddp/scene/scene.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/util/format.h"
#include "mesh_import.h"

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

// liboctomap writes progress ("Reading binary octree type OcTree", " done.") to std::cout and
// its complaints to std::cerr: while it reads or writes, both go here instead, so that a
// program's output (e.g. `ddp plan --json`) stays clean; the complaints join the error message.
class OctomapOutput {
public:
  OctomapOutput() : out_(std::cout.rdbuf(text_.rdbuf())), err_(std::cerr.rdbuf(text_.rdbuf())) {}
  ~OctomapOutput() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  OctomapOutput(const OctomapOutput&) = delete;
  OctomapOutput& operator=(const OctomapOutput&) = delete;
  /// What it said, on one line, without the progress messages.
  std::string complaints() const {
    std::string said, last;
    std::istringstream lines(text_.str());
    for (std::string line; std::getline(lines, line);) {
      if (line.find("Reading") != std::string::npos || line.find("done.") != std::string::npos || line.empty()) continue;
      if (line == last) continue;
      said += (said.empty() ? "" : "; ") + line;
      last = line;
    }
    return said.empty() ? "" : " (octomap: " + said + ")";
  }

private:
  std::ostringstream text_;
  std::streambuf* out_;
  std::streambuf* err_;
};

std::string extensionOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find_first_of("/\\", dot) != std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Six times the signed volume of some triangles: positive when a closed piece faces outward.
double signedVolume6(const TriangleMesh& m, const std::vector<int>& piece) {
  double v = 0;
  for (const int i : piece) {
    const Eigen::Vector3i& t = m.triangles[static_cast<std::size_t>(i)];
    v += m.vertices[static_cast<std::size_t>(t[0])].dot(
        m.vertices[static_cast<std::size_t>(t[1])].cross(m.vertices[static_cast<std::size_t>(t[2])]));
  }
  return v;
}

std::shared_ptr<const TriangleMesh> fromImported(const std::vector<detail::ImportedMesh>& imported,
                                                 const std::string& origin, const Eigen::Vector3d& position,
                                                 const Eigen::Quaterniond& orientation, const Eigen::Vector3d& scale) {
  auto mesh = std::make_shared<TriangleMesh>();
  // Vertices are welded by their exact coordinates within each of the file's meshes (OBJ
  // objects and groups, DAE geometries; an STL file is one): formats such as STL store every
  // triangle's corners separately, and the inside of a mesh is only defined once neighbours
  // share them. Parts the file keeps apart stay apart where their corners touch.
  const Eigen::Matrix3d rotation = orientation.normalized().toRotationMatrix();
  for (std::size_t m = 0; m < imported.size(); ++m) {
    const detail::ImportedMesh& im = imported[m];
    const std::size_t nv = im.xyz.size() / 3;
    std::map<std::array<float, 3>, int> index;
    std::vector<int> local(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      const std::array<float, 3> a = {im.xyz[3 * v], im.xyz[3 * v + 1], im.xyz[3 * v + 2]};
      if (!std::isfinite(a[0]) || !std::isfinite(a[1]) || !std::isfinite(a[2])) {
        throw SceneError(origin + ": vertex " + std::to_string(v) + " of mesh " + std::to_string(m) + " is not finite");
      }
      const auto [it, added] = index.try_emplace(a, static_cast<int>(mesh->vertices.size()));
      if (added) {
        const Eigen::Vector3d local_point(a[0], a[1], a[2]);
        mesh->vertices.push_back(position + rotation * local_point.cwiseProduct(scale));
      }
      local[v] = it->second;
    }
    for (std::size_t f = 0; 3 * f < im.triangles.size(); ++f) {
      const std::uint32_t* corner = &im.triangles[3 * f];
      if (corner[0] >= nv || corner[1] >= nv || corner[2] >= nv) {
        throw SceneError(origin + ": face " + std::to_string(f) + " of mesh " + std::to_string(m) + " names a missing vertex");
      }
      const Eigen::Vector3i t(local[corner[0]], local[corner[1]], local[corner[2]]);
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // degenerate after welding
      mesh->triangles.push_back(t);
    }
  }
  if (mesh->triangles.empty()) throw SceneError(origin + ": the mesh has no triangles");
  // Each closed piece is turned to face outward; the mesh is closed when every piece is.
  mesh->closed = true;
  for (const auto& piece : connectedPieces(*mesh)) {
    std::vector<Eigen::Vector3i> triangles;
    for (const int i : piece) triangles.push_back(mesh->triangles[static_cast<std::size_t>(i)]);
    if (!closedSurface(triangles)) {
      mesh->closed = false;
    } else if (signedVolume6(*mesh, piece) < 0) {
      for (const int i : piece) std::swap(mesh->triangles[static_cast<std::size_t>(i)][1], mesh->triangles[static_cast<std::size_t>(i)][2]);
    }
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

// liboctomap's readers trust the file: a node list that claims more levels than the tree has,
// or ends early, sends them into unbounded recursion. So the node list is walked here first,
// without recursion: every node within the tree's 16 levels, the list ending exactly at the
// end of the file. .bt: two bytes of eight 2-bit child codes per inner node (11 = the child
// has children, read next, depth first); .ot: a 4-byte value and a byte of child flags per node.
void checkOctomapNodes(const std::string& bytes, bool binary, const std::string& origin) {
  const std::string kind = binary ? ": not an octomap binary file (.bt)" : ": not an octomap file (.ot)";
  const std::string first = binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  // The header is read with the same stream operations as liboctomap's readHeader, so that the
  // node list is walked from where liboctomap will read it.
  std::istringstream s(bytes);
  std::string line;
  std::getline(s, line);
  if (line.compare(0, first.size(), first) != 0) throw SceneError(origin + kind + ": the first line is not \"" + first + "\"");
  bool data = false;
  std::string token;
  const auto skipLine = [&s] {
    char c = 0;
    do {
      c = static_cast<char>(s.get());
    } while (s.good() && c != '\n');
  };
  while (s.good() && !data) {
    s >> token;
    if (token == "data") {
      data = true;
      skipLine();
    } else if (token.compare(0, 1, "#") == 0) {
      skipLine();
    } else if (token == "id") {
      std::string id;
      s >> id;
    } else if (token == "res") {
      double res = 0;
      s >> res;
    } else if (token == "size") {
      unsigned size = 0;
      s >> size;
    } else {
      skipLine();
    }
  }
  if (!data || !s.good()) throw SceneError(origin + kind + ": no \"data\" line in the header");
  const auto start = s.tellg();
  if (start < 0) throw SceneError(origin + kind + ": no \"data\" line in the header");
  constexpr int kLevels = 16;
  std::size_t at = static_cast<std::size_t>(start);
  std::vector<int> pending{0};  // depths of the nodes still to read, last first
  while (!pending.empty()) {
    const int depth = pending.back();
    pending.pop_back();
    if (depth > kLevels) throw SceneError(origin + ": corrupt octomap: nodes below the tree's 16 levels");
    const std::size_t node_bytes = binary ? 2 : 5;
    if (at + node_bytes > bytes.size()) throw SceneError(origin + ": corrupt octomap: the node list ends early (at byte " + std::to_string(at) + ")");
    std::vector<int> children;
    if (binary) {
      for (int b = 0; b < 2; ++b) {
        const auto codes = static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(b)]);
        for (int i = 0; i < 4; ++i) {
          if (((codes >> (2 * i)) & 3u) == 3u) children.push_back(depth + 1);
        }
      }
    } else {
      const auto flags = static_cast<unsigned char>(bytes[at + 4]);
      for (int i = 0; i < 8; ++i) {
        if ((flags >> i) & 1u) children.push_back(depth + 1);
      }
    }
    at += node_bytes;
    pending.insert(pending.end(), children.begin(), children.end());
  }
  if (at != bytes.size()) {
    throw SceneError(origin + ": corrupt octomap: " + std::to_string(bytes.size() - at) + " bytes after the node list");
  }
}

// Formats whose header declares element counts (OFF, PLY): assimp allocates for the declared
// count before reading a byte of it, so a corrupt header asks for gigabytes. Every element takes
// at least a byte of the file: a count above the file's size is refused here.
void checkDeclaredCounts(const std::string& bytes, const std::string& format, const std::string& origin) {
  std::istringstream in(bytes.substr(0, std::min<std::size_t>(bytes.size(), 1 << 16)));
  const auto tooMany = [&](double count, const std::string& what) {
    if (!(count >= 0) || count > static_cast<double>(bytes.size())) {
      throw SceneError(origin + ": the header declares " + util::format("%.0f", count) + " " + what + " in a file of " +
                       std::to_string(bytes.size()) + " bytes");
    }
  };
  std::string line;
  if (format == "off") {
    // "OFF" (or a variant such as COFF, maybe with the counts on the same line), comments, "nv nf ne".
    std::string word;
    in >> word;
    if (word.find("OFF") == std::string::npos) return;
    double nv = 0, nf = 0;
    while (in.peek() == '\n' || in.peek() == ' ' || in.peek() == '\r' || in.peek() == '\t') in.get();
    while (in.peek() == '#') std::getline(in, line);
    if (in >> nv >> nf) {
      tooMany(nv, "vertices");
      tooMany(nf, "faces");
    }
  } else if (format == "ply") {
    // The header line by line, in the grammar of the format: assimp's PLY reader loops forever on
    // some malformed headers (found by fuzz/fuzz_mesh.cpp), so nothing else reaches it.
    const auto refuse = [&](const std::string& why) { throw SceneError(origin + ": not a PLY file: " + why); };
    if (!std::getline(in, line) || line.substr(0, 3) != "ply" || line.find_first_not_of(" \r", 3) != std::string::npos) {
      refuse("the first line is not \"ply\"");
    }
    static const std::set<std::string> types = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                                                "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
    bool format_seen = false, element_seen = false, ended = false;
    for (int n = 2; std::getline(in, line); ++n) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::istringstream words(line);
      std::string keyword;
      words >> keyword;
      const std::string at = "header line " + std::to_string(n) + " \"" + line.substr(0, 60) + "\"";
      std::vector<std::string> rest;
      for (std::string w; words >> w;) rest.push_back(w);
      if (keyword == "end_header" && rest.empty()) {
        ended = true;
        break;
      } else if (keyword == "format") {
        if (rest.size() != 2 || (rest[0] != "ascii" && rest[0] != "binary_little_endian" && rest[0] != "binary_big_endian") ||
            rest[1] != "1.0") {
          refuse(at + ": expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
        }
        format_seen = true;
      } else if (keyword == "comment" || keyword == "obj_info") {
      } else if (keyword == "element") {
        if (rest.size() != 2 || rest[1].find_first_not_of("0123456789") != std::string::npos) refuse(at + ": expected \"element NAME COUNT\"");
        tooMany(std::stod(rest[1]), rest[0] + " elements");
        element_seen = true;
      } else if (keyword == "property") {
        const bool scalar = rest.size() == 2 && types.count(rest[0]) > 0;
        const bool list = rest.size() == 4 && rest[0] == "list" && types.count(rest[1]) > 0 && types.count(rest[2]) > 0;
        if (!element_seen || !(scalar || list)) refuse(at + ": expected \"property TYPE NAME\" or \"property list TYPE TYPE NAME\" after an element");
      } else {
        refuse(at + ": unknown keyword");
      }
    }
    if (!format_seen || !ended) refuse("no \"format\" line or no \"end_header\"");
  }
}


}  // namespace

std::shared_ptr<const TriangleMesh> readMeshBytes(const std::string& bytes, const std::string& hint,
                                                  const std::string& origin, double timeout_s) {
  checkDeclaredCounts(bytes, hint, origin);
  return fromImported(detail::importMeshBytes(bytes, hint, origin, timeout_s), origin, Eigen::Vector3d::Zero(),
                      Eigen::Quaterniond::Identity(), Eigen::Vector3d::Ones());
}

std::shared_ptr<const TriangleMesh> readMeshFile(const std::string& path, const Eigen::Vector3d& position,
                                                 const Eigen::Quaterniond& orientation, const Eigen::Vector3d& scale,
                                                 double timeout_s) {
  // A missing or unreadable file in the project's words, not assimp's.
  checkDeclaredCounts(readBytes(path, "mesh"), extensionOf(path), path);
  return fromImported(detail::importMeshFile(path, timeout_s), path, position, orientation, scale);
}

std::shared_ptr<const OccupancyMap> readOctomapBytes(const std::string& bytes, bool binary, const std::string& origin,
                                                     const Eigen::Vector3d& position) {
  checkOctomapNodes(bytes, binary, origin);
  std::istringstream in(bytes);
  std::shared_ptr<octomap::OcTree> tree;
  if (binary) {
    tree = std::make_shared<octomap::OcTree>(0.1);
    OctomapOutput said;
    if (!tree->readBinary(in)) throw SceneError(origin + ": not an octomap binary file (.bt)" + said.complaints());
  } else {
    OctomapOutput said;
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
    if (!any) throw SceneError(origin + ": not an octomap file (.ot)" + said.complaints());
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

std::size_t writeSceneOctomap(const Scene& scene, double resolution, const std::string& path) {
  if (!(resolution > 0) || !std::isfinite(resolution)) throw SceneError(path + ": resolution must be > 0");
  // Cells on the octree's own grid (multiples of the resolution) that cover the workspace.
  const Eigen::Vector3i first = (scene.workspace_min / resolution).array().unaryExpr([](double v) { return std::floor(v + 1e-9); }).cast<int>();
  const Eigen::Vector3i last = (scene.workspace_max / resolution).array().unaryExpr([](double v) { return std::ceil(v - 1e-9); }).cast<int>();
  const Eigen::Vector3i cells = last - first;
  if (static_cast<double>(cells.x()) * cells.y() * cells.z() > 1e8) {
    throw SceneError(path + ": more than 1e8 cells at resolution " + std::to_string(resolution) + " m");
  }
  const CollisionWorld world(scene);
  octomap::OcTree tree(resolution);
  std::size_t occupied = 0;
  for (int i = 0; i < cells.x(); ++i) {
    for (int j = 0; j < cells.y(); ++j) {
      for (int k = 0; k < cells.z(); ++k) {
        const Eigen::Vector3d c = (first.cast<double>() + Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5)) * resolution;
        if (world.pointDistance(c).distance < 0.5 * resolution - 1e-5) {  // 10 um: float vertices
          tree.updateNode(octomap::point3d(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())), true);
          ++occupied;
        }
      }
    }
  }
  if (occupied == 0) throw SceneError(path + ": no obstacle fills a cell at resolution " + std::to_string(resolution) + " m");
  tree.prune();
  OctomapOutput said;
  if (!tree.writeBinary(path)) throw SceneError(path + ": cannot write octomap file" + said.complaints());
  return occupied;
}

}  // namespace ompl_ddp::scene
