// IrradianceRecord bytes: a round trip keeps every field bit for bit; damaged blobs fail clearly.
#include <gtest/gtest.h>

#include <cstring>

#include "nearfar/integrators/irradiance_cache/record_io.h"
#include "nearfar/util/error.h"

namespace nearfar {
namespace {

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(Vec3f a, Vec3f b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }

TEST(IrradianceRecordIo, RoundTripKeepsEveryField) {
  std::vector<IrradianceRecord> in(4);
  for (size_t i = 0; i < in.size(); ++i) {
    IrradianceRecord& r = in[i];
    const float f = float(i) + 0.3f;
    r.p = {f, 2 * f, -3 * f};
    r.n = {0, 1, 0};
    r.e = {f, 1e-38f * f, 7.0f};
    for (int c = 0; c < 3; ++c) {
      r.grad_r[c] = {f * c, -f, 0.5f};
      r.grad_t[c] = {-f * c, f, 1e3f * c};
    }
    r.r_geometric = 1.5f * f;
    r.r_min = 0.01f * f;
    r.r_max = 9.0f * f;
    r.r = 1.25f * f;
    r.footprint = 0.002f * f;
    r.pixel_x = uint32_t(640 + i);
    r.pixel_y = uint32_t(480 - i);
    r.pass = int(i) * 3;
    r.gradient_limited = i % 2 == 1;
  }
  const std::vector<IrradianceRecord> out = decode_irradiance_records(encode_irradiance_records(in), "test");
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_TRUE(same_bits(out[i].p, in[i].p));
    EXPECT_TRUE(same_bits(out[i].n, in[i].n));
    EXPECT_TRUE(same_bits(out[i].e, in[i].e));
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(same_bits(out[i].grad_r[c], in[i].grad_r[c])) << i << " " << c;
      EXPECT_TRUE(same_bits(out[i].grad_t[c], in[i].grad_t[c])) << i << " " << c;
    }
    EXPECT_TRUE(same_bits(out[i].r_geometric, in[i].r_geometric));
    EXPECT_TRUE(same_bits(out[i].r_min, in[i].r_min));
    EXPECT_TRUE(same_bits(out[i].r_max, in[i].r_max));
    EXPECT_TRUE(same_bits(out[i].r, in[i].r));
    EXPECT_TRUE(same_bits(out[i].footprint, in[i].footprint));
    EXPECT_EQ(out[i].pixel_x, in[i].pixel_x);
    EXPECT_EQ(out[i].pixel_y, in[i].pixel_y);
    EXPECT_EQ(out[i].pass, in[i].pass);
    EXPECT_EQ(out[i].gradient_limited, in[i].gradient_limited);
  }
}

TEST(IrradianceRecordIo, DamagedBlobsFail) {
  std::vector<IrradianceRecord> in(2);
  in[1].gradient_limited = true;
  const std::string bytes = encode_irradiance_records(in);
  EXPECT_THROW(decode_irradiance_records(bytes.substr(0, bytes.size() - 1), "x"), Error);
  EXPECT_THROW(decode_irradiance_records("NFFR" + bytes.substr(4), "x"), Error);
  std::string bad_flag = bytes;
  bad_flag.back() = char(2);
  try {
    decode_irradiance_records(bad_flag, "records of pass 2, band 0");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("records of pass 2, band 0: gradient_limited flag 2"), std::string::npos);
  }
}

}  // namespace
}  // namespace nearfar
