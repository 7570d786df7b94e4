// OpenEXR reading (R,G,B or Y of the first part, over its data window) and multi-layer writing.
#include <OpenEXR/Iex.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <set>
#include <string>
#include <utility>

#include "nearfar/image/image_io.h"
#include "nearfar/image/image_writing.h"
#include "nearfar/util/error.h"
#include "nearfar/util/file.h"
#include "nearfar/util/memory_budget.h"

namespace nearfar {
namespace {

// An OpenEXR input stream over bytes in memory, named after the file they came from.
class MemoryIStream : public Imf::IStream {
 public:
  MemoryIStream(const std::filesystem::path& path, std::string bytes)
      : Imf::IStream(path.string().c_str()), bytes_(std::move(bytes)) {}
  bool read(char c[], int n) override {
    if (n < 0 || size_t(n) > bytes_.size() - pos_)
      throw Iex::InputExc("unexpected end of file");
    std::memcpy(c, bytes_.data() + pos_, size_t(n));
    pos_ += size_t(n);
    return pos_ < bytes_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = size_t(std::min<uint64_t>(pos, bytes_.size())); }

 private:
  std::string bytes_;
  size_t pos_ = 0;
};

// Runs `body` on an InputFile over the (possibly .xz-compressed) bytes of `path`; OpenEXR
// exceptions become Error naming the file.
template <typename Body>
auto with_exr_input(const std::filesystem::path& path, Body body) {
  const SourceLocation where{path.string()};
  MemoryIStream stream(path, read_file_bytes(path));
  try {
    Imf::InputFile file(stream);
    return body(file);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(where, "cannot read EXR: ", e.what());
  }
}

}  // namespace

Image read_exr(const std::filesystem::path& path) {
  return with_exr_input(path, [&](Imf::InputFile& file) {
    const Imath::Box2i window = file.header().dataWindow();
    const int64_t w = int64_t(window.max.x) - window.min.x + 1;
    const int64_t h = int64_t(window.max.y) - window.min.y + 1;
    if (w <= 0 || h <= 0 || w * h > (int64_t(1) << 31))
      fail(SourceLocation{path.string()}, "EXR data window is empty or too large (", w, "x", h,
           ")");
    check_memory(double(w) * double(h) * 3 * sizeof(float), SourceLocation{path.string()},
                 concat("reading this ", w, "x", h, " EXR"));
    const Imf::ChannelList& channels = file.header().channels();
    const bool rgb = channels.findChannel("R") && channels.findChannel("G") &&
                     channels.findChannel("B");
    if (!rgb && !channels.findChannel("Y")) {
      std::string found;
      for (auto it = channels.begin(); it != channels.end(); ++it)
        found += std::string(found.empty() ? "" : ", ") + it.name();
      fail(SourceLocation{path.string()}, "EXR has neither R,G,B nor Y channels (found: ",
           found.empty() ? "none" : found, ")");
    }
    Image image(int(w), int(h), 3);
    const size_t x_stride = 3 * sizeof(float), y_stride = size_t(w) * x_stride;
    Imf::FrameBuffer frame;
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < (rgb ? 3 : 1); ++c)
      frame.insert(rgb ? names[c] : "Y",
                   Imf::Slice::Make(Imf::FLOAT, image.pixels.data() + c, window, x_stride,
                                    y_stride));
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    if (!rgb)
      for (size_t p = 0; p < image.pixels.size(); p += 3)
        image.pixels[p + 1] = image.pixels[p + 2] = image.pixels[p];
    return image;
  });
}

std::vector<std::string> exr_channel_names(const std::filesystem::path& path) {
  return with_exr_input(path, [](Imf::InputFile& file) {
    std::vector<std::string> names;
    const Imf::ChannelList& channels = file.header().channels();
    for (auto it = channels.begin(); it != channels.end(); ++it) names.emplace_back(it.name());
    return names;
  });
}

void write_exr(const std::filesystem::path& path, const std::vector<ExrLayer>& layers) {
  const SourceLocation where{path.string()};
  if (layers.empty()) fail(where, "write_exr: no layers to write");
  const Image* first = layers.front().image;
  if (!first) fail(where, "write_exr: layer '", layers.front().name, "' has no image");
  if (first->width <= 0 || first->height <= 0)
    fail(where, "write_exr: empty image (", first->width, "x", first->height, ")");
  Imf::Header header(first->width, first->height);
  header.compression() = Imf::ZIP_COMPRESSION;
  Imf::FrameBuffer frame;
  std::set<std::string> used;
  for (const ExrLayer& layer : layers) {
    const Image* image = layer.image;
    if (!image) fail(where, "write_exr: layer '", layer.name, "' has no image");
    if (image->width != first->width || image->height != first->height)
      fail(where, "write_exr: layer '", layer.name, "' is ", image->width, "x", image->height,
           ", expected ", first->width, "x", first->height, " like the first layer");
    if (image->pixels.size() != size_t(image->width) * image->height * image->channels)
      fail(where, "write_exr: layer '", layer.name, "' has inconsistent pixel storage");
    if (layer.channel_names.size() != size_t(image->channels))
      fail(where, "write_exr: layer '", layer.name, "' has ", image->channels,
           " channels but ", layer.channel_names.size(), " channel names");
    const size_t x_stride = image->channels * sizeof(float);
    for (int c = 0; c < image->channels; ++c) {
      const std::string& channel = layer.channel_names[c];
      if (channel.empty())
        fail(where, "write_exr: layer '", layer.name, "' has an empty channel name");
      const std::string full = layer.name.empty() ? channel : layer.name + "." + channel;
      if (!used.insert(full).second) fail(where, "write_exr: duplicate channel '", full, "'");
      header.channels().insert(full, Imf::Channel(Imf::FLOAT));
      // OpenEXR only reads through the slice pointer when writing.
      char* base = const_cast<char*>(reinterpret_cast<const char*>(image->pixels.data() + c));
      frame.insert(full, Imf::Slice(Imf::FLOAT, base, x_stride, x_stride * image->width));
    }
  }
  Imf::StdOSStream stream;
  try {
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(frame);
    file.writePixels(first->height);
  } catch (const std::exception& e) {
    fail(where, "cannot write EXR: ", e.what());
  }
  write_image_bytes(path, stream.str());
}

void write_exr(const std::filesystem::path& path, const Image& image) {
  check_image_to_write(image, {1, 3, 4}, "write_exr", SourceLocation{path.string()});
  std::vector<std::string> names;
  switch (image.channels) {
    case 1: names = {"Y"}; break;
    case 3: names = {"R", "G", "B"}; break;
    default: names = {"R", "G", "B", "A"}; break;
  }
  write_exr(path, {ExrLayer{"", &image, names}});
}

}  // namespace nearfar
