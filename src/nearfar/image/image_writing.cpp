#include "nearfar/image/image_writing.h"

#include <algorithm>
#include <fstream>
#include <string>

namespace nearfar {
namespace {

// {1, 3, 4} -> "1-, 3- or 4-channel".
std::string channel_list(std::initializer_list<int> counts) {
  std::string s;
  size_t i = 0;
  for (int count : counts) {
    if (i > 0) s += i + 1 == counts.size() ? " or " : ", ";
    s += std::to_string(count) + "-";
    ++i;
  }
  return s + "channel";
}

}  // namespace

void check_image_to_write(const Image& image, std::initializer_list<int> channel_counts,
                          std::string_view writer, const SourceLocation& where) {
  if (std::find(channel_counts.begin(), channel_counts.end(), image.channels) ==
      channel_counts.end())
    fail(where, writer, " expects a ", channel_list(channel_counts), " image, got ",
         image.channels, " channels");
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != size_t(image.width) * image.height * image.channels)
    fail(where, writer, ": empty or inconsistent image (", image.width, "x", image.height, ")");
}

void write_image_bytes(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(SourceLocation{path.string()}, "cannot open file for writing");
  out.write(bytes.data(), std::streamsize(bytes.size()));
  out.close();
  if (!out) fail(SourceLocation{path.string()}, "error while writing file");
}

}  // namespace nearfar
