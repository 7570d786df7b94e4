// What the image writers of this folder share: the check of the image they are given, and
// writing the encoded file.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string_view>

#include "nearfar/image/image.h"
#include "nearfar/util/error.h"

namespace nearfar {

// Throws Error naming `where` unless `image` has one of `channel_counts` channels, a positive
// width and height, and exactly width * height * channels pixel values. `writer` is the public
// function checking (e.g. "write_png"); the message starts with it.
void check_image_to_write(const Image& image, std::initializer_list<int> channel_counts,
                          std::string_view writer, const SourceLocation& where);

// Creates or replaces `path` with `bytes`. Throws Error naming the file when it cannot be opened
// for writing or the write fails.
void write_image_bytes(const std::filesystem::path& path, std::string_view bytes);

}  // namespace nearfar
