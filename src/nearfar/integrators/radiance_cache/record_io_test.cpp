// FarFieldRecord bytes: a round trip keeps every field bit for bit; damaged blobs fail clearly.
#include <gtest/gtest.h>

#include <cstring>

#include "nearfar/integrators/radiance_cache/record_io.h"
#include "nearfar/util/error.h"

namespace nearfar {
namespace {

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(Vec3f a, Vec3f b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }

std::vector<FarFieldRecord> sample_records() {
  std::vector<FarFieldRecord> records(3);
  for (size_t i = 0; i < records.size(); ++i) {
    FarFieldRecord& r = records[i];
    const float f = float(i) + 0.1f;
    r.position = {f, -2 * f, 1e-30f * f};
    r.normal = {0.6f, 0.0f, -0.8f};
    r.cluster_radius = 0.25f * f;
    r.radius = 3.5f * f;
    r.relative_error = 0.01f * f;
    for (int k = 0; k < kShCoefficients; ++k) r.radiance.c[size_t(k)] = {f * k, -f / (k + 1), 1e-7f * k};
    if (i == 1) {
      r.directions = {{1, 2, 3}, {4, 5, 6}, {-0.0f, 7e-40f, 8}, {9, 10, 11}};  // 7e-40: a denormal
      r.coverage = {1.0f, 0.0f, 0.25f, 6e-40f};
    }
    if (i == 2)
      for (int k = 0; k < kShCoefficients; ++k) r.gradient.d[size_t(k % 3)].c[size_t(k)] = {f * k, -0.5f, 3e-39f};
    r.first_point = uint32_t(10 * i + 7);
    r.point_count = uint32_t(1000 + i);
  }
  return records;
}

TEST(FarFieldRecordIo, RoundTripKeepsEveryField) {
  const std::vector<FarFieldRecord> in = sample_records();
  const std::vector<FarFieldRecord> out = decode_far_field_records(encode_far_field_records(in), "test");
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_TRUE(same_bits(out[i].position, in[i].position)) << i;
    EXPECT_TRUE(same_bits(out[i].normal, in[i].normal)) << i;
    EXPECT_TRUE(same_bits(out[i].cluster_radius, in[i].cluster_radius)) << i;
    EXPECT_TRUE(same_bits(out[i].radius, in[i].radius)) << i;
    EXPECT_TRUE(same_bits(out[i].relative_error, in[i].relative_error)) << i;
    for (int k = 0; k < kShCoefficients; ++k)
      EXPECT_TRUE(same_bits(out[i].radiance.c[size_t(k)], in[i].radiance.c[size_t(k)])) << i << " " << k;
    ASSERT_EQ(out[i].directions.size(), in[i].directions.size()) << i;
    for (size_t d = 0; d < in[i].directions.size(); ++d)
      EXPECT_TRUE(same_bits(out[i].directions[d], in[i].directions[d])) << i << " " << d;
    ASSERT_EQ(out[i].coverage.size(), in[i].coverage.size()) << i;
    for (size_t d = 0; d < in[i].coverage.size(); ++d)
      EXPECT_TRUE(same_bits(out[i].coverage[d], in[i].coverage[d])) << i << " " << d;
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < kShCoefficients; ++k)
        EXPECT_TRUE(same_bits(out[i].gradient.d[size_t(a)].c[size_t(k)], in[i].gradient.d[size_t(a)].c[size_t(k)]))
            << i << " " << a << " " << k;
    EXPECT_EQ(out[i].first_point, in[i].first_point);
    EXPECT_EQ(out[i].point_count, in[i].point_count);
  }
  EXPECT_TRUE(decode_far_field_records(encode_far_field_records({}), "empty").empty());
}

TEST(FarFieldRecordIo, DamagedBlobsFailNamingTheBlob) {
  const std::string bytes = encode_far_field_records(sample_records());
  auto message = [](const std::string& b) {
    try {
      decode_far_field_records(b, "records of chunk 3");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(bytes.substr(0, bytes.size() - 5)).find("records of chunk 3: truncated"), std::string::npos);
  EXPECT_NE(message(bytes + "x").find("unexpected byte"), std::string::npos);
  EXPECT_NE(message("NFIR" + bytes.substr(4)).find("not a 'NFFR' blob"), std::string::npos);
  std::string other_version = bytes;
  other_version[4] = char(99);
  EXPECT_NE(message(other_version).find("format version 99"), std::string::npos);
  std::string swapped = bytes;
  std::swap(swapped[8], swapped[11]);
  EXPECT_NE(message(swapped).find("other byte order"), std::string::npos);
}

}  // namespace
}  // namespace nearfar
