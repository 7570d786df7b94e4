#include "nearfar/integrators/radiance_cache/record_io.h"

#include "nearfar/util/byte_io.h"

namespace nearfar {

namespace {
constexpr char kTag[4] = {'N', 'F', 'F', 'R'};

bool has_far_gradient(const FarFieldRecord& r) {
  for (const ShRgb& axis : r.gradient.d)
    for (const Rgb& c : axis.c)
      if (c.x != 0 || c.y != 0 || c.z != 0) return true;
  return false;
}
}  // namespace

std::string encode_far_field_records(const std::vector<FarFieldRecord>& records) {
  ByteWriter w(kTag, kFarFieldRecordFormat);
  w.put(uint64_t(records.size()));
  for (const FarFieldRecord& r : records) {
    w.put(r.position);
    w.put(r.normal);
    w.put(r.cluster_radius);
    w.put(r.radius);
    w.put(r.relative_error);
    w.put(r.radiance.c);
    // The gradient (far_gradients) only where it is not all zero: most renders have none.
    const bool has_gradient = has_far_gradient(r);
    w.put(uint8_t(has_gradient));
    if (has_gradient) w.put(r.gradient.d);
    w.put_vector(r.directions);
    w.put_vector(r.coverage);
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
    r.relative_error = in.get<float>();
    r.radiance.c = in.get<decltype(r.radiance.c)>();
    const auto has_gradient = in.get<uint8_t>();
    if (has_gradient > 1) throw Error(concat(what, ": corrupt record (gradient flag ", int(has_gradient), ")"));
    if (has_gradient) r.gradient.d = in.get<decltype(r.gradient.d)>();
    r.directions = in.get_vector<Rgb>();
    r.coverage = in.get_vector<float>();
    if (!r.coverage.empty() && r.coverage.size() != r.directions.size())
      throw Error(concat(what, ": corrupt record (", r.coverage.size(), " coverage cells for ", r.directions.size(), " map cells)"));
    r.first_point = in.get<uint32_t>();
    r.point_count = in.get<uint32_t>();
  }
  in.finish();
  return records;
}

}  // namespace nearfar
