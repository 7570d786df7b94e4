// 8/16-bit images through stb: read_ldr (any stb_image format) and write_png.
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "nearfar/image/color.h"
#include "nearfar/image/image_io.h"
#include "nearfar/image/jpeg_check.h"
#include "nearfar/image/image_writing.h"
#include "nearfar/util/error.h"
#include "nearfar/util/file.h"
#include "nearfar/util/memory_budget.h"

namespace nearfar {
namespace {

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

// stb_image input over bytes in memory that records whether the decoder asked for data past the
// end: stb substitutes zeros there (e.g. for a truncated TGA or BMP), which must be an error.
struct StbInput {
  const std::string& bytes;
  size_t pos = 0;
  bool read_past_end = false;

  static int read(void* self, char* out, int size) {
    auto& in = *static_cast<StbInput*>(self);
    const size_t n = std::min(size_t(size), in.bytes.size() - in.pos);
    if (n == 0) in.read_past_end = true;
    std::memcpy(out, in.bytes.data() + in.pos, n);
    in.pos += n;
    return int(n);
  }
  static void skip(void* self, int n) {  // n < 0 "ungets" bytes
    auto& in = *static_cast<StbInput*>(self);
    const auto target = int64_t(in.pos) + n;
    in.pos = size_t(std::clamp<int64_t>(target, 0, int64_t(in.bytes.size())));
  }
  static int eof(void* self) {
    const auto& in = *static_cast<StbInput*>(self);
    return in.pos >= in.bytes.size();
  }
  static constexpr stbi_io_callbacks callbacks{read, skip, eof};
};

// Decodes `bytes` to 3 interleaved channels of type T (uint8 or uint16) and maps each value v to
// srgb_to_linear(v / max).
template <typename T, typename Load>
Image decode(const std::string& bytes, Load load, float max, const SourceLocation& where) {
  int w = 0, h = 0, file_channels = 0;
  // The header's dimensions first: stb would allocate its output (and we the float image)
  // before noticing that the pixel data is missing.
  StbInput info{bytes};
  if (stbi_info_from_callbacks(&StbInput::callbacks, &info, &w, &h, &file_channels))
    check_memory(double(w) * double(h) * 3 * double(sizeof(T) + sizeof(float)), where,
                 concat("decoding this ", w, "x", h, " image"));
  StbInput input{bytes};
  std::unique_ptr<T, StbFree> data(
      load(&StbInput::callbacks, &input, &w, &h, &file_channels, 3));
  if (!data) {
    const char* reason = stbi_failure_reason();
    fail(where, "cannot decode image: ", reason ? reason : "unknown stb_image error");
  }
  if (input.read_past_end) fail(where, "truncated image: the pixel data ends early");
  Image image(w, h, 3);
  for (size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = srgb_to_linear(float(data.get()[i]) / max);
  return image;
}

// stb_image does not notice a short last row in an uncompressed TGA, so check the size the
// header implies (types 1-3: colour-mapped, true-colour, grey).
void check_uncompressed_tga_size(const std::string& bytes, const SourceLocation& where) {
  if (bytes.size() < 18) return;  // stb rejects it
  const auto byte = [&](size_t i) { return size_t(static_cast<unsigned char>(bytes[i])); };
  if (byte(2) < 1 || byte(2) > 3) return;
  const size_t palette = byte(1) ? (byte(5) | byte(6) << 8) * ((byte(7) + 7) / 8) : 0;
  const size_t pixels = (byte(12) | byte(13) << 8) * (byte(14) | byte(15) << 8);
  const size_t needed = 18 + byte(0) + palette + pixels * ((byte(16) + 7) / 8);
  if (bytes.size() < needed)
    fail(where, "truncated TGA: expected at least ", needed, " bytes, found ", bytes.size());
}

}  // namespace

Image read_ldr(const std::filesystem::path& path) {
  const SourceLocation where{path.string()};
  const std::string bytes = read_file_bytes(path);
  if (extension_without_xz(path) == ".tga") check_uncompressed_tga_size(bytes, where);
  check_jpeg_huffman_tables(bytes, where);
  StbInput probe{bytes};
  if (stbi_is_16_bit_from_callbacks(&StbInput::callbacks, &probe))
    return decode<stbi_us>(bytes, stbi_load_16_from_callbacks, 65535.0f, where);
  return decode<stbi_uc>(bytes, stbi_load_from_callbacks, 255.0f, where);
}

void write_png(const std::filesystem::path& path, const Image& image, float exposure_stops) {
  const SourceLocation where{path.string()};
  check_image_to_write(image, {1, 3}, "write_png", where);
  const float scale = std::exp2(exposure_stops);
  std::string rgb(size_t(image.width) * image.height * 3, '\0');
  for (size_t p = 0; p < size_t(image.width) * image.height; ++p) {
    for (int c = 0; c < 3; ++c) {
      float v = image.pixels[p * image.channels + (image.channels == 3 ? c : 0)] * scale;
      v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;  // NaN -> 0
      rgb[p * 3 + c] = char(uint8_t(std::lround(linear_to_srgb(v) * 255.0f)));
    }
  }
  std::string png;
  auto append = [](void* context, void* bytes, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(bytes), size_t(size));
  };
  if (!stbi_write_png_to_func(append, &png, image.width, image.height, 3, rgb.data(),
                              image.width * 3))
    fail(where, "cannot encode PNG");
  write_image_bytes(path, png);
}

}  // namespace nearfar
