// PFM (portable float map): "PF" (RGB) or "Pf" (grey) header, width, height, scale; the sign of
// scale gives the byte order (negative: little-endian); rows stored bottom to top.
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "nearfar/image/image_io.h"
#include "nearfar/image/image_writing.h"
#include "nearfar/util/error.h"
#include "nearfar/util/file.h"

namespace nearfar {
namespace {

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// The next whitespace-delimited token from `pos`; empty at end of data.
std::string_view next_token(const std::string& bytes, size_t& pos) {
  while (pos < bytes.size() && is_space(bytes[pos])) ++pos;
  const size_t start = pos;
  while (pos < bytes.size() && !is_space(bytes[pos])) ++pos;
  return std::string_view(bytes).substr(start, pos - start);
}

template <typename T>
T parse_number(std::string_view token, const char* what, const SourceLocation& where) {
  T value{};
  auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size())
    fail(where, "bad PFM header: expected ", what, ", found '", token, "'");
  return value;
}

uint32_t byte_swap(uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

}  // namespace

Image read_pfm(const std::filesystem::path& path) {
  const SourceLocation where{path.string()};
  const std::string bytes = read_file_bytes(path);
  size_t pos = 0;
  const std::string_view magic = next_token(bytes, pos);
  if (magic != "PF" && magic != "Pf")
    fail(where, "bad PFM header: expected 'PF' or 'Pf', found '", magic.substr(0, 16), "'");
  const int channels = magic == "PF" ? 3 : 1;
  const int width = parse_number<int>(next_token(bytes, pos), "a width", where);
  const int height = parse_number<int>(next_token(bytes, pos), "a height", where);
  const float scale = parse_number<float>(next_token(bytes, pos), "a scale", where);
  if (width <= 0 || height <= 0)
    fail(where, "bad PFM header: width and height must be positive, got ", width, "x", height);
  if (scale == 0.0f || !std::isfinite(scale))
    fail(where, "bad PFM header: scale must be finite and non-zero, got ", scale);
  if (pos >= bytes.size() || !is_space(bytes[pos]))
    fail(where, "bad PFM header: expected a whitespace character after the scale");
  ++pos;  // exactly one whitespace character separates the header from the pixels
  const size_t row_floats = size_t(width) * channels;
  const size_t available = (bytes.size() - pos) / sizeof(float);
  if (available / row_floats < size_t(height))
    fail(where, "truncated PFM: expected ", row_floats * height * sizeof(float),
         " bytes of pixels, found ", bytes.size() - pos);
  const bool swap = (scale < 0) != (std::endian::native == std::endian::little);
  Image grey_or_rgb(width, height, channels);
  for (int y = 0; y < height; ++y) {
    const char* row = bytes.data() + pos + size_t(height - 1 - y) * row_floats * sizeof(float);
    for (size_t i = 0; i < row_floats; ++i) {
      uint32_t bits;
      std::memcpy(&bits, row + i * sizeof(float), sizeof(float));
      if (swap) bits = byte_swap(bits);
      grey_or_rgb.pixels[size_t(y) * row_floats + i] = std::bit_cast<float>(bits);
    }
  }
  if (channels == 3) return grey_or_rgb;
  Image rgb(width, height, 3);
  for (size_t p = 0; p < grey_or_rgb.pixels.size(); ++p)
    for (int c = 0; c < 3; ++c) rgb.pixels[p * 3 + c] = grey_or_rgb.pixels[p];
  return rgb;
}

void write_pfm(const std::filesystem::path& path, const Image& image) {
  const SourceLocation where{path.string()};
  check_image_to_write(image, {1, 3}, "write_pfm", where);
  std::string out = concat(image.channels == 3 ? "PF" : "Pf", "\n", image.width, " ",
                           image.height, "\n-1.0\n");
  const size_t row_floats = size_t(image.width) * image.channels;
  const size_t header = out.size();
  out.resize(header + row_floats * image.height * sizeof(float));
  for (int y = 0; y < image.height; ++y) {
    char* row = out.data() + header + size_t(image.height - 1 - y) * row_floats * sizeof(float);
    for (size_t i = 0; i < row_floats; ++i) {
      uint32_t bits = std::bit_cast<uint32_t>(image.pixels[size_t(y) * row_floats + i]);
      if constexpr (std::endian::native != std::endian::little) bits = byte_swap(bits);
      std::memcpy(row + i * sizeof(float), &bits, sizeof(float));
    }
  }
  write_image_bytes(path, out);
}

}  // namespace nearfar
