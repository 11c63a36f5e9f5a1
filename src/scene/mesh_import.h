// Assimp behind a process boundary. Assimp trusts its input: on malformed files its readers and
// post-processing steps have aborted, looped forever and allocated for counts no file holds
// (fuzz/fuzz_mesh.cpp found one after another). It therefore runs in a child process, so that
// a fault in it becomes a SceneError for the file instead of the end of the planner.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ompl_ddp::scene::detail {

/// One of a file's meshes as assimp gave it, placed by the file's node tree: x y z per vertex
/// and three vertex indices per triangle (points and lines left out). The indices are not
/// checked here.
struct ImportedMesh {
  std::vector<float> xyz;
  std::vector<std::uint32_t> triangles;
};

/// Imports a mesh file with assimp in a child process. Throws SceneError "<path>: <why>" when
/// assimp refuses the file, when it stops on it (a signal; the first line it printed is
/// quoted), or when it has not finished after `timeout_s` seconds (the child is killed).
std::vector<ImportedMesh> importMeshFile(const std::string& path, double timeout_s);
/// Same from bytes in memory; `hint` is the extension that names the format ("stl", "obj").
std::vector<ImportedMesh> importMeshBytes(const std::string& bytes, const std::string& hint,
                                          const std::string& origin, double timeout_s);

}  // namespace ompl_ddp::scene::detail
