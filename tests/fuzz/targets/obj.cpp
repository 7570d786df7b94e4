// Fuzz target: Wavefront OBJ, as load_mesh reads it: load_obj on the bytes, then validate_mesh.
#include "nearfar/scene/loaders/mesh_validate.h"
#include "nearfar/scene/loaders/obj_loader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = nearfar::fuzz::as_string(data, size);
  return nearfar::fuzz::expect_error_or_success([&] {
    nearfar::TriangleMesh mesh = nearfar::load_obj("fuzz.obj", bytes);
    nearfar::validate_mesh(mesh, nearfar::SourceLocation{"fuzz.obj"});
  });
}
