// The radiance cache's build pass (integrator.h, prepare) cut into steps that a distributed
// render runs as pure tasks on several processes (python/nearfar/distributed/), each step's
// input and output as bytes:
//   1. collect_shading_points_rows: the shading points of a band of window rows (any process);
//   2. cluster_into_chunks: all bands' points, in band order, clustered on one process and the
//      clusters grouped into chunks that each carry the points they use;
//   3. fit_chunk: a chunk's records (any process that has prepared the GI solution);
//   4. install_far_field: every chunk's records, in chunk order, set on each process's
//      integrator, which then builds its near field (prepare_near_field).
// The records, and so the image, are exactly those of prepare() however the bands and chunks
// are cut and whoever runs them: every step is deterministic, and the records are keyed and
// sorted by their smallest shading-point index (far_field.h).
// Blobs are in the host's byte order (util/byte_io.h); all processes must share it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "nearfar/integrators/radiance_cache/integrator.h"

namespace nearfar {

class ImageSampling;
class Scene;

// Step 1: the points of window rows [y0, y1), in pixel order, with each point's pixel footprint.
std::string collect_shading_points_rows(const Scene& scene, const ImageSampling& image, int y0, int y1);

struct ClusteredPoints {
  std::vector<std::string> chunks;  // step 3's inputs
  size_t shading_points = 0;
  double pixel_footprint = 0;  // the median, as collect_shading_points gives it
  size_t clusters = 0;
};
// Step 2. `bands`: step 1's blobs for consecutive row bands covering the window, in order.
// Clusters go to `chunk_count` chunks (fewer when there are fewer clusters) in order of their
// smallest index, balanced by point count.
ClusteredPoints cluster_into_chunks(const RadianceCacheIntegrator& integrator, const Scene& scene,
                                    const std::vector<std::string_view>& bands, int chunk_count);

struct FittedChunk {
  std::string records;  // record_io.h
  FarFieldStats stats;
};
// Step 3, on an integrator whose prepare_gi_solution has run. Stops early when `cancel` is set.
FittedChunk fit_chunk(const RadianceCacheIntegrator& integrator, const Scene& scene, std::string_view chunk,
                      uint64_t seed, const std::atomic<bool>* cancel);

// Step 4: the records of every chunk (step 3's blobs, in chunk order) with the summed counters.
void install_far_field(RadianceCacheIntegrator& integrator, const Scene& scene,
                       const std::vector<std::string_view>& chunk_records, const FarFieldStats& stats,
                       size_t shading_points, double pixel_footprint);

}  // namespace nearfar
