#include "nearfar/integrators/radiance_cache/phases.h"

#include <algorithm>

#include "nearfar/integrators/radiance_cache/record_io.h"
#include "nearfar/scene/image_sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/byte_io.h"

namespace nearfar {
namespace {

constexpr char kBandTag[4] = {'N', 'F', 'S', 'P'};
constexpr char kChunkTag[4] = {'N', 'F', 'C', 'C'};
constexpr uint32_t kFormat = 1;

}  // namespace

std::string collect_shading_points_rows(const Scene& scene, const ImageSampling& image, int y0, int y1) {
  const std::array<int, 4>& window = image.window();
  if (y0 < 0 || y1 > image.window_height() || y0 >= y1)
    throw Error(concat("shading-point rows ", y0, "..", y1, " must lie in 0..", image.window_height()));
  // The same points as the whole window's, restricted to these rows (pixel order is row-major).
  const ImageSampling rows(image.camera(), image.seed(),
                           std::array<int, 4>{window[0], window[1] + y0, window[2], window[1] + y1},
                           image.filter().type(), image.filter().radius(), image.filter().sigma());
  double unused = 0;
  std::vector<float> footprints;
  const std::vector<ShadingPoint> points = collect_shading_points(scene, rows, &unused, &footprints);
  ByteWriter w(kBandTag, kFormat);
  w.put_vector(points);
  w.put_vector(footprints);
  return w.take();
}

ClusteredPoints cluster_into_chunks(const RadianceCacheIntegrator& integrator, const Scene& scene,
                                    const std::vector<std::string_view>& bands, int chunk_count) {
  if (chunk_count < 1) throw Error(concat("chunk count must be >= 1, got ", chunk_count));
  std::vector<ShadingPoint> points;
  std::vector<float> sizes;
  for (size_t b = 0; b < bands.size(); ++b) {
    ByteReader in(bands[b], kBandTag, kFormat, concat("shading points of band ", b));
    const auto p = in.get_vector<ShadingPoint>();
    const auto f = in.get_vector<float>();
    in.finish();
    if (p.size() != f.size()) throw Error(concat("shading points of band ", b, ": ", p.size(), " points, ", f.size(), " footprints"));
    points.insert(points.end(), p.begin(), p.end());
    sizes.insert(sizes.end(), f.begin(), f.end());
  }
  ClusteredPoints out;
  out.shading_points = points.size();
  // The median exactly as collect_shading_points takes it (nth_element's value is unique).
  if (!sizes.empty()) {
    std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
    out.pixel_footprint = sizes[sizes.size() / 2];
  }
  const std::vector<std::vector<uint32_t>> clusters =
      cluster_shading_points(scene, integrator.source(), points, integrator.config(), integrator.alpha());
  out.clusters = clusters.size();
  const size_t chunks = std::min(clusters.size(), size_t(chunk_count));
  // Consecutive clusters (by smallest index: neighbours on screen) up to an equal share of the
  // points; each chunk takes at least one cluster and leaves one for each chunk after it.
  size_t next = 0, done_points = 0;
  for (size_t c = 0; c < chunks; ++c) {
    const size_t target = (points.size() * (c + 1)) / chunks;
    const size_t last = clusters.size() - (chunks - c - 1);  // this chunk may take clusters < last
    std::vector<uint32_t> offsets{0}, ids;
    std::vector<ShadingPoint> used;
    while (next < last && (offsets.size() == 1 || done_points < target || c + 1 == chunks)) {
      for (const uint32_t i : clusters[next]) {
        ids.push_back(i);
        used.push_back(points[i]);
      }
      done_points += clusters[next].size();
      offsets.push_back(uint32_t(ids.size()));
      ++next;
    }
    ByteWriter w(kChunkTag, kFormat);
    w.put(uint64_t(points.size()));
    w.put_vector(offsets);
    w.put_vector(ids);
    w.put_vector(used);
    out.chunks.push_back(w.take());
  }
  return out;
}

FittedChunk fit_chunk(const RadianceCacheIntegrator& integrator, const Scene& scene, std::string_view chunk,
                      uint64_t seed, const std::atomic<bool>* cancel) {
  ByteReader in(chunk, kChunkTag, kFormat, "cluster chunk");
  const auto total = in.get<uint64_t>();
  const auto offsets = in.get_vector<uint32_t>();
  const auto ids = in.get_vector<uint32_t>();
  const auto used = in.get_vector<ShadingPoint>();
  in.finish();
  if (offsets.empty() || offsets.front() != 0 || offsets.back() != ids.size() || used.size() != ids.size() ||
      !std::is_sorted(offsets.begin(), offsets.end()))
    throw Error("cluster chunk: inconsistent offsets, ids and points");
  // The fits read points by their index in the whole window: place them there.
  std::vector<ShadingPoint> points(total);
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] >= total) throw Error(concat("cluster chunk: point index ", ids[i], " >= ", total));
    points[ids[i]] = used[i];
  }
  std::vector<std::vector<uint32_t>> clusters(offsets.size() - 1);
  for (size_t c = 0; c + 1 < offsets.size(); ++c)
    clusters[c].assign(ids.begin() + offsets[c], ids.begin() + offsets[c + 1]);
  FittedChunk out;
  const std::vector<FarFieldRecord> records =
      build_far_field_records(scene, integrator.source(), points, clusters, integrator.config(), integrator.alpha(),
                              seed, cancel, &out.stats);
  out.records = encode_far_field_records(records);
  return out;
}

void install_far_field(RadianceCacheIntegrator& integrator, const Scene& scene,
                       const std::vector<std::string_view>& chunk_records, const FarFieldStats& stats,
                       size_t shading_points, double pixel_footprint) {
  std::vector<FarFieldRecord> records;
  for (size_t c = 0; c < chunk_records.size(); ++c) {
    std::vector<FarFieldRecord> part = decode_far_field_records(chunk_records[c], concat("records of chunk ", c));
    records.insert(records.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
  }
  // A cluster split by its fit gets records keyed past the next cluster's smallest index, so the
  // chunks' records interleave: sort as build_far_field does (first_point is unique).
  std::sort(records.begin(), records.end(),
            [](const FarFieldRecord& a, const FarFieldRecord& b) { return a.first_point < b.first_point; });
  integrator.set_far_field(std::move(records), stats, shading_points, pixel_footprint, scene.camera().pixel_angle());
}

}  // namespace nearfar
