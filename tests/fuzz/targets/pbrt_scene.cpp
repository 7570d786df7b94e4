// Fuzz target: the pbrt-v4 importer (tokenizer, directives, transforms, shapes, lights,
// materials, textures) from scene text to a SceneDescription. Include, PLY meshes and image
// files resolve against the fixed data directory (mesh.ply, mesh.obj, tex.png, env.pfm, ...).
#include "nearfar/scene/pbrt/pbrt_scene.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = nearfar::fuzz::as_string(data, size);
  return nearfar::fuzz::expect_error_or_success(
      [&] { nearfar::parse_pbrt_scene(text, "fuzz.pbrt", nearfar::fuzz::data_dir()); });
}
