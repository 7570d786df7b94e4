// Fuzz target: the native JSON scene format, parsed (parse_json: syntax, line tracking) and read
// into a SceneDescription (parse_json_scene: every key checked, meshes named by the scene loaded
// from the fixed data directory). Images are read at Scene::build, which is not run here.
#include "nearfar/scene/json_scene.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = nearfar::fuzz::as_string(data, size);
  return nearfar::fuzz::expect_error_or_success([&] {
    const nearfar::Json root = nearfar::parse_json(text, "fuzz.json");
    nearfar::parse_json_scene(root, "fuzz.json", nearfar::fuzz::data_dir());
  });
}
