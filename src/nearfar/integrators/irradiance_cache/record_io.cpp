#include "nearfar/integrators/irradiance_cache/record_io.h"

#include "nearfar/util/byte_io.h"

namespace nearfar {

namespace {
constexpr char kTag[4] = {'N', 'F', 'I', 'R'};
// A field added to IrradianceRecord changes its size: this fails until encode, decode and the
// round-trip test (record_io_test.cpp) know the new field; then update the size here.
static_assert(sizeof(IrradianceRecord) == 144,
              "IrradianceRecord changed: update record_io.cpp, record_io_test.cpp and this size");
}  // namespace

std::string encode_irradiance_records(const std::vector<IrradianceRecord>& records) {
  ByteWriter w(kTag, kIrradianceRecordFormat);
  w.put(uint64_t(records.size()));
  for (const IrradianceRecord& r : records) {
    w.put(r.p);
    w.put(r.n);
    w.put(r.e);
    w.put(r.grad_r);
    w.put(r.grad_t);
    w.put(r.r_geometric);
    w.put(r.r_min);
    w.put(r.r_max);
    w.put(r.r);
    w.put(r.footprint);
    w.put(r.pixel_x);
    w.put(r.pixel_y);
    w.put(int32_t(r.pass));
    w.put(uint8_t(r.gradient_limited ? 1 : 0));
  }
  return w.take();
}

std::vector<IrradianceRecord> decode_irradiance_records(std::string_view bytes, const std::string& what) {
  ByteReader in(bytes, kTag, kIrradianceRecordFormat, what);
  const auto n = in.get<uint64_t>();
  if (n > bytes.size() / 64) throw Error(concat(what, ": ", n, " records cannot fit in ", bytes.size(), " bytes"));
  std::vector<IrradianceRecord> records(n);
  for (IrradianceRecord& r : records) {
    r.p = in.get<Vec3f>();
    r.n = in.get<Vec3f>();
    r.e = in.get<Rgb>();
    for (Vec3f& g : r.grad_r) g = in.get<Vec3f>();
    for (Vec3f& g : r.grad_t) g = in.get<Vec3f>();
    r.r_geometric = in.get<float>();
    r.r_min = in.get<float>();
    r.r_max = in.get<float>();
    r.r = in.get<float>();
    r.footprint = in.get<float>();
    r.pixel_x = in.get<uint32_t>();
    r.pixel_y = in.get<uint32_t>();
    r.pass = in.get<int32_t>();
    const auto limited = in.get<uint8_t>();
    if (limited > 1) throw Error(concat(what, ": gradient_limited flag ", int(limited), ", expected 0 or 1"));
    r.gradient_limited = limited == 1;
  }
  in.finish();
  return records;
}

}  // namespace nearfar
