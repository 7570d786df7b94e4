#include "nearfar/integrators/radiance_cache/record_io.h"

#include "nearfar/util/byte_io.h"

namespace nearfar {

namespace {
constexpr char kTag[4] = {'N', 'F', 'F', 'R'};
}  // namespace

std::string encode_far_field_records(const std::vector<FarFieldRecord>& records) {
  ByteWriter w(kTag, kFarFieldRecordFormat);
  w.put(uint64_t(records.size()));
  for (const FarFieldRecord& r : records) {
    w.put(r.position);
    w.put(r.normal);
    w.put(r.cluster_radius);
    w.put(r.radius);
    w.put(r.radiance.c);
    w.put_vector(r.directions);
    w.put(r.first_point);
    w.put(r.point_count);
  }
  return w.take();
}

std::vector<FarFieldRecord> decode_far_field_records(std::string_view bytes, const std::string& what) {
  ByteReader in(bytes, kTag, kFarFieldRecordFormat, what);
  const auto n = in.get<uint64_t>();
  // The smallest record takes more than 64 bytes: a count beyond that is a corrupt blob.
  if (n > bytes.size() / 64) throw Error(concat(what, ": ", n, " records cannot fit in ", bytes.size(), " bytes"));
  std::vector<FarFieldRecord> records(n);
  for (FarFieldRecord& r : records) {
    r.position = in.get<Vec3f>();
    r.normal = in.get<Vec3f>();
    r.cluster_radius = in.get<float>();
    r.radius = in.get<float>();
    r.radiance.c = in.get<decltype(r.radiance.c)>();
    r.directions = in.get_vector<Rgb>();
    r.first_point = in.get<uint32_t>();
    r.point_count = in.get<uint32_t>();
  }
  in.finish();
  return records;
}

}  // namespace nearfar
