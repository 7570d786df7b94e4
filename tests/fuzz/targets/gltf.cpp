// Fuzz target: glTF 2.0, text (.gltf) or binary (.glb): an input starting with the GLB magic
// "glTF" is loaded as fuzz.glb, any other as fuzz.gltf, so one corpus mutates between the two.
// load_gltf_scene takes a path, so the input is written into the fixed data directory, where
// external buffers and images (buffer.bin, tex.png) resolve.
#include <cstring>

#include "nearfar/scene/gltf/gltf_scene.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const auto path = nearfar::fuzz::write_input(data, size, glb ? "fuzz.glb" : "fuzz.gltf");
  return nearfar::fuzz::expect_error_or_success([&] { nearfar::load_gltf_scene(path); });
}
