// Fuzz target: the 8/16-bit image reader (stb_image: PNG, TGA, JPEG, BMP, ...; it detects the
// format from the bytes, so one corpus holds them all). read_ldr takes a path, so the input is
// written to a file first; the file name has no format extension on purpose.
#include "nearfar/image/image_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = nearfar::fuzz::write_input(data, size, "fuzz.image");
  return nearfar::fuzz::expect_error_or_success([&] { nearfar::read_ldr(path); });
}
