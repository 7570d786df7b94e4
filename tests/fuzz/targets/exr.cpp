// Fuzz target: the EXR reader (read_exr takes a path, so the input is written to a file first).
#include "nearfar/image/image_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = nearfar::fuzz::write_input(data, size, "fuzz.exr");
  return nearfar::fuzz::expect_error_or_success([&] { nearfar::read_exr(path); });
}
