// libFuzzer harness: the octomap reader must turn any bytes into occupied cells or a
// SceneError. The first byte picks the format: even .bt (binary), odd .ot.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ompl_ddp/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    (void)ompl_ddp::scene::readOctomapBytes(bytes, data[0] % 2 == 0, "fuzz.bt");
  } catch (const ompl_ddp::scene::SceneError&) {
  }
  return 0;
}
