// libFuzzer harness: the mesh reader (assimp behind readMeshBytes) must turn any bytes into
// triangles or a SceneError. The first byte picks the format named to assimp. Assimp itself runs
// in a child process (src/scene/mesh_import.h), whose coverage this fuzzer does not see: what is
// fuzzed is the checks before it, the reply's decoding and the mesh built from it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ompl_ddp/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const formats[] = {"stl", "obj", "ply", "off"};
  const std::string hint = formats[data[0] % 4];
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const auto mesh = ompl_ddp::scene::readMeshBytes(bytes, hint, "fuzz." + hint, 5.0);
    (void)ompl_ddp::scene::connectedPieces(*mesh);
  } catch (const ompl_ddp::scene::SceneError&) {
  }
  return 0;
}
