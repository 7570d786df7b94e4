#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "nearfar/image/color.h"
#include "nearfar/image/image_io.h"
#include "nearfar/util/error.h"
#include "tests/file_helpers.h"

namespace nearfar {
namespace {

namespace fs = std::filesystem;

using ImageIo = testing::TempDirTest;

// An image whose every value differs and which is not symmetric, so orientation errors show.
Image test_image(int w, int h, int c, float offset = 0) {
  Image image(w, h, c);
  for (size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = offset + float(i) * 0.37f - 1.5f + (i % 5 == 0 ? 1e-7f : 0.0f);
  return image;
}

void write_text(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Expects `f` to throw nearfar::Error whose message names `path`.
template <typename F>
void expect_error_naming(const fs::path& path, F f) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown for " << path;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos)
        << e.what();
  }
}

// The values of one channel of an EXR, read with OpenEXR directly.
std::vector<float> exr_channel(const fs::path& path, const std::string& name, int w, int h) {
  Imf::InputFile file(path.string().c_str());
  EXPECT_EQ(file.header().channels().findChannel(name)->type, Imf::FLOAT) << name;
  EXPECT_EQ(file.header().compression(), Imf::ZIP_COMPRESSION);
  std::vector<float> values(size_t(w) * h);
  Imf::FrameBuffer frame;
  frame.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(values.data()),
                                sizeof(float), sizeof(float) * w));
  file.setFrameBuffer(frame);
  file.readPixels(0, h - 1);
  return values;
}

std::vector<float> channel_of(const Image& image, int c) {
  std::vector<float> values;
  for (size_t p = 0; p < size_t(image.width) * image.height; ++p)
    values.push_back(image.pixels[p * image.channels + c]);
  return values;
}

TEST(ImageColor, SrgbCurvesMatchKnownValues) {
  EXPECT_NEAR(linear_to_srgb(0.5f), 0.735357f, 1e-6);
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-6);
  EXPECT_EQ(linear_to_srgb(0.0f), 0.0f);
  EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_NEAR(linear_to_srgb(1.0f), 1.0f, 1e-6);
  EXPECT_NEAR(srgb_to_linear(1.0f), 1.0f, 1e-6);
  EXPECT_NEAR(linear_to_srgb(0.002f), 0.002f * 12.92f, 1e-7);  // linear segment
  EXPECT_NEAR(srgb_to_linear(0.04f), 0.04f / 12.92f, 1e-7);
  for (float v = 0; v <= 1.0f; v += 1.0f / 64)
    EXPECT_NEAR(srgb_to_linear(linear_to_srgb(v)), v, 1e-6) << v;
}

TEST_F(ImageIo, ExrRoundTripWithLayers) {
  const Image rgb = test_image(5, 3, 3);
  const Image albedo = test_image(5, 3, 3, 100);
  const Image depth = test_image(5, 3, 1, -1000);
  const fs::path path = file("layers.exr");
  write_exr(path, {ExrLayer{"", &rgb, {"R", "G", "B"}},
                   ExrLayer{"albedo", &albedo, {"R", "G", "B"}},
                   ExrLayer{"depth", &depth, {"Z"}}});
  EXPECT_EQ(exr_channel_names(path),
            (std::vector<std::string>{"B", "G", "R", "albedo.B", "albedo.G", "albedo.R",
                                      "depth.Z"}));
  const Image back = read_image(path);
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  ASSERT_EQ(back.channels, 3);
  EXPECT_EQ(back.pixels, rgb.pixels);
  const char* rgb_names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c)
    EXPECT_EQ(exr_channel(path, std::string("albedo.") + rgb_names[c], 5, 3),
              channel_of(albedo, c));
  EXPECT_EQ(exr_channel(path, "depth.Z", 5, 3), depth.pixels);
}

TEST_F(ImageIo, ExrGreyIsReplicatedAndLayersMustMatch) {
  const Image grey = test_image(4, 2, 1);
  const fs::path path = file("grey.exr");
  write_exr(path, grey);
  EXPECT_EQ(exr_channel_names(path), std::vector<std::string>{"Y"});
  const Image back = read_image(path);
  ASSERT_EQ(back.channels, 3);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(channel_of(back, c), grey.pixels);

  const Image small = test_image(2, 2, 3);
  expect_error_naming(path, [&] {
    write_exr(path, {ExrLayer{"", &grey, {"Y"}}, ExrLayer{"small", &small, {"R", "G", "B"}}});
  });
  expect_error_naming(path, [&] { write_exr(path, {ExrLayer{"", &small, {"R", "G"}}}); });
  expect_error_naming(path, [&] {
    write_exr(path, {ExrLayer{"a", &small, {"R", "G", "B"}},
                     ExrLayer{"a", &small, {"R", "G", "B"}}});
  });
}

TEST_F(ImageIo, ExrReadsOffsetDataWindow) {
  const fs::path path = file("window.exr");
  const Imath::Box2i display({0, 0}, {9, 9}), data({2, 3}, {4, 4});  // 3x2 pixels
  std::vector<float> r = {1, 2, 3, 4, 5, 6}, g = {7, 8, 9, 10, 11, 12}, b(6, 0.5f);
  {
    Imf::Header header(display, data);
    Imf::FrameBuffer frame;
    const std::vector<float>* planes[3] = {&r, &g, &b};
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
      frame.insert(names[c], Imf::Slice::Make(Imf::FLOAT, planes[c]->data(), data));
    }
    Imf::OutputFile out(path.string().c_str(), header);
    out.setFrameBuffer(frame);
    out.writePixels(2);
  }
  const Image image = read_image(path);
  ASSERT_EQ(image.width, 3);
  ASSERT_EQ(image.height, 2);
  EXPECT_EQ(channel_of(image, 0), r);
  EXPECT_EQ(channel_of(image, 1), g);
  EXPECT_EQ(channel_of(image, 2), b);
}

TEST_F(ImageIo, PfmRoundTripIsExactAndKeepsOrientation) {
  Image rgb = test_image(3, 2, 3);
  rgb.at(0, 0, 0) = 42.0f;  // top-left marker
  rgb.at(1, 1, 2) = std::numeric_limits<float>::denorm_min();
  const fs::path path = file("rgb.pfm");
  write_pfm(path, rgb);
  const std::string bytes = read_text(path);
  ASSERT_EQ(bytes.substr(0, 12), "PF\n3 2\n-1.0\n");
  ASSERT_EQ(bytes.size(), 12 + 3 * 2 * 3 * sizeof(float));
  float first_stored;  // the first stored row is the bottom row
  std::memcpy(&first_stored, bytes.data() + 12, sizeof(float));
  EXPECT_EQ(first_stored, rgb.at(0, 1, 0));
  const Image back = read_image(path);
  ASSERT_EQ(back.width, 3);
  ASSERT_EQ(back.height, 2);
  EXPECT_EQ(back.pixels, rgb.pixels);
  EXPECT_EQ(back.at(0, 0, 0), 42.0f);

  const Image grey = test_image(2, 3, 1);
  write_pfm(file("grey.pfm"), grey);
  EXPECT_EQ(read_text(file("grey.pfm")).substr(0, 3), "Pf\n");
  const Image grey_back = read_image(file("grey.pfm"));
  ASSERT_EQ(grey_back.channels, 3);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(channel_of(grey_back, c), grey.pixels);
}

TEST_F(ImageIo, PfmReadsBigEndian) {
  // 1x2 grey, big-endian (positive scale): bottom row 1.0f, top row 2.0f.
  const std::string data("Pf\n1 2\n1.0\n\x3f\x80\x00\x00\x40\x00\x00\x00", 11 + 8);
  write_text(file("be.pfm"), data);
  const Image image = read_image(file("be.pfm"));
  EXPECT_EQ(image.at(0, 0, 0), 2.0f);
  EXPECT_EQ(image.at(0, 1, 1), 1.0f);
}

TEST_F(ImageIo, PngRoundTripWithinOneStep) {
  Image image(16, 16, 3);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      image.at(x, y, 0) = float(x) / 15;
      image.at(x, y, 1) = float(y) / 15;
      image.at(x, y, 2) = float(x * y) / 225;
    }
  image.at(0, 0, 0) = 0.214f;  // mid grey
  image.at(0, 0, 1) = 0.107f * 2;
  image.at(1, 0, 0) = 7.0f;  // clamped
  image.at(1, 0, 1) = std::numeric_limits<float>::quiet_NaN();
  image.at(1, 0, 2) = -1.0f;
  const fs::path path = file("rgb.png");
  write_png(path, image);
  const Image back = read_image(path);
  ASSERT_EQ(back.width, 16);
  ASSERT_EQ(back.height, 16);
  ASSERT_EQ(back.channels, 3);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) {
        if (y == 0 && x == 1) continue;
        const float got = linear_to_srgb(back.at(x, y, c));
        const float want = linear_to_srgb(image.at(x, y, c));
        EXPECT_NEAR(got, want, 0.5f / 255 + 1e-6f) << x << "," << y << "," << c;
        // Decoded values are exactly the sRGB EOTF of a byte.
        const float byte = std::round(got * 255);
        EXPECT_FLOAT_EQ(back.at(x, y, c), srgb_to_linear(byte / 255)) << x << "," << y;
      }
  const long mid_grey = std::lround(linear_to_srgb(back.at(0, 0, 0)) * 255);
  EXPECT_NEAR(mid_grey, 128, 1);
  EXPECT_NEAR(back.at(1, 0, 0), 1.0f, 1e-6);
  EXPECT_EQ(back.at(1, 0, 1), 0.0f);
  EXPECT_EQ(back.at(1, 0, 2), 0.0f);

  // +1 stop doubles the linear value before encoding.
  Image half = image;
  for (float& v : half.pixels) v *= 0.5f;
  write_png(file("half.png"), half, 1.0f);
  EXPECT_EQ(read_image(file("half.png")).pixels, back.pixels);
}

TEST_F(ImageIo, Png16BitIsDecodedAsSrgb) {
  // 2x1 RGB 16-bit PNG: (65535, 0, 32768), (1000, 2000, 3000).
  const std::string png(
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52"
      "\x00\x00\x00\x02\x00\x00\x00\x01\x10\x02\x00\x00\x00\x2b\xd0\x34"
      "\x9e\x00\x00\x00\x15\x49\x44\x41\x54\x78\xda\x63\xf8\xff\x9f\x81"
      "\xa1\x81\x81\xf9\x05\xfb\x05\xee\x1d\x00\x22\xea\x05\x04\x97\x63"
      "\xac\x87\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82",
      78);
  const fs::path path = file("deep.png");
  write_text(path, png);
  const Image image = read_image(path);
  ASSERT_EQ(image.width, 2);
  ASSERT_EQ(image.height, 1);
  const float want[6] = {65535, 0, 32768, 1000, 2000, 3000};
  for (int i = 0; i < 6; ++i)
    EXPECT_FLOAT_EQ(image.pixels[i], srgb_to_linear(want[i] / 65535)) << i;
}

TEST_F(ImageIo, TgaIsDecodedAsSrgbAndTruncationIsAnError) {
  // Uncompressed 24-bit 2x1 TGA, top-left origin, pixels stored BGR: red (255,0,0), grey 128.
  std::string tga("\0\0\2\0\0\0\0\0\0\0\0\0\2\0\1\0\x18\x20", 18);
  tga += std::string("\0\0\xff\x80\x80\x80", 6);
  const fs::path path = file("two.tga");
  write_text(path, tga);
  const Image image = read_image(path);
  ASSERT_EQ(image.width, 2);
  ASSERT_EQ(image.height, 1);
  EXPECT_EQ(image.at(0, 0, 0), 1.0f);
  EXPECT_EQ(image.at(0, 0, 1), 0.0f);
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(image.at(1, 0, c), srgb_to_linear(128.0f / 255));
  write_text(path, tga.substr(0, tga.size() - 2));
  expect_error_naming(path, [&] { read_image(path); });
}

TEST_F(ImageIo, ErrorsNameTheFile) {
  for (const char* name : {"missing.png", "missing.exr", "missing.pfm", "missing.tga"}) {
    const fs::path path = file(name);
    expect_error_naming(path, [&] { read_image(path); });
  }

  const fs::path png = file("truncated.png");
  Image noise(64, 64, 3);
  for (size_t i = 0; i < noise.pixels.size(); ++i) noise.pixels[i] = float((i * 7919) % 256) / 255;
  write_png(png, noise);
  const std::string bytes = read_text(png);
  write_text(png, bytes.substr(0, bytes.size() / 2));
  expect_error_naming(png, [&] { read_image(png); });
  write_text(png, "not a png at all");
  expect_error_naming(png, [&] { read_image(png); });

  const fs::path exr = file("garbage.exr");
  write_text(exr, std::string("v/1\x01 this is not an OpenEXR file, just some bytes"));
  expect_error_naming(exr, [&] { read_image(exr); });
  expect_error_naming(exr, [&] { exr_channel_names(exr); });
  write_exr(exr, test_image(8, 8, 3));
  write_text(exr, read_text(exr).substr(0, 200));
  expect_error_naming(exr, [&] { read_image(exr); });

  const fs::path pfm = file("bad.pfm");
  for (const std::string& text :
       {std::string("P6\n1 1\n-1.0\n    "), std::string("PF\n-1 1\n-1.0\n"),
        std::string("PF\nx 1\n-1.0\n"), std::string("PF\n2 2\n0\n"),
        std::string("PF\n2 2\n-1.0\n\x01\x02\x03"), std::string("")}) {
    write_text(pfm, text);
    expect_error_naming(pfm, [&] { read_image(pfm); });
  }

  const fs::path unknown = file("picture.xyz");
  write_text(unknown, "data");
  expect_error_naming(unknown, [&] { read_image(unknown); });

  const fs::path nowhere = file("no_such_dir") / "out";
  const Image rgb = test_image(2, 2, 3);
  expect_error_naming(nowhere, [&] { write_png(nowhere.string() + ".png", rgb); });
  expect_error_naming(nowhere, [&] { write_pfm(nowhere.string() + ".pfm", rgb); });
  expect_error_naming(nowhere, [&] { write_exr(nowhere.string() + ".exr", rgb); });
  expect_error_naming(file("four.pfm"), [&] { write_pfm(file("four.pfm"), test_image(2, 2, 4)); });
  expect_error_naming(file("two.exr"), [&] { write_exr(file("two.exr"), test_image(2, 2, 2)); });

  // What no writer can hold: no pixels, or pixel storage that does not match the size.
  Image inconsistent = test_image(2, 2, 3);
  inconsistent.pixels.pop_back();
  for (const Image& bad : {Image(0, 0, 3), inconsistent}) {
    expect_error_naming(file("bad.png"), [&] { write_png(file("bad.png"), bad); });
    expect_error_naming(file("bad.pfm"), [&] { write_pfm(file("bad.pfm"), bad); });
    expect_error_naming(file("bad.exr"), [&] { write_exr(file("bad.exr"), bad); });
  }
}

// Reads a scene image when present: positive size, 3 channels, finite non-negative values.
void check_real_file(const std::string& name) {
  if (!fs::exists(name)) GTEST_SKIP() << name << " is absent";
  const Image image = read_image(name);
  std::cout << "[          ] " << name << ": " << image.width << "x" << image.height << "x"
            << image.channels << "\n";
  EXPECT_GT(image.width, 0);
  EXPECT_GT(image.height, 0);
  EXPECT_EQ(image.channels, 3);
  size_t bad = 0;
  for (float v : image.pixels) bad += !(std::isfinite(v) && v >= 0);
  EXPECT_EQ(bad, 0u) << name;
}

TEST(ImageRealFiles, Exr) {
  check_real_file(std::string(NEARFAR_SOURCE_DIR) + "/../shared/scenes/cornell-box/bitterli-pbrt-v4/TungstenRender.exr");
}
TEST(ImageRealFiles, Pfm) {
  check_real_file(std::string(NEARFAR_SOURCE_DIR) + "/../shared/scenes/breakfast-room/textures/Skydome.pfm");
}
TEST(ImageRealFiles, Tga) {
  check_real_file(std::string(NEARFAR_SOURCE_DIR) + "/../shared/scenes/breakfast-room/textures/Tiles.tga");
}

}  // namespace
}  // namespace nearfar

namespace nearfar {
namespace {

// A PNG header claiming `side` x `side` RGB pixels, with no pixel data.
std::string png_header(uint32_t side) {
  std::string png("\x89PNG\r\n\x1a\n", 8);
  const auto be32 = [&](uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) png.push_back(char((v >> s) & 0xFF));
  };
  be32(13);
  png += "IHDR";
  be32(side);
  be32(side);
  png += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB, no interlace
  be32(0);                                       // CRC (stb_image does not check it)
  be32(0);
  png += "IEND";
  be32(0);
  return png;
}

// Huge headers are refused before stb_image or nearfar allocate anything: 65536^2 by stb_image
// itself (its header check caps w * h * channels at 2^30), 16384^2 (4 GB as 8-bit and float) by
// the memory budget from the header's dimensions.
class HugeImageTest : public testing::TempDirTest {};

TEST_F(HugeImageTest, HugePngHeadersAreRefusedBeforeDecoding) {
  setenv("NEARFAR_MAX_MEMORY_GB", "1", 1);
  const auto message = [&](uint32_t side) {
    try {
      read_image(write("huge.png", png_header(side)));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(65536).find("huge.png: cannot decode image: Image too large to decode"), std::string::npos)
      << message(65536);
  EXPECT_NE(message(16384).find("huge.png: decoding this 16384x16384 image would need 4.0 GB, more than the memory "
                                "limit of 1.0 GB (set by --max-memory or NEARFAR_MAX_MEMORY_GB); raise it with --max-memory"),
            std::string::npos)
      << message(16384);
  unsetenv("NEARFAR_MAX_MEMORY_GB");
}

}  // namespace
}  // namespace nearfar
