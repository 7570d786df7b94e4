// The irradiance cache's priming (integrator.h, prepare) cut into steps that a distributed
// render runs as pure tasks on several processes (python/nearfar/distributed/): each priming
// pass is spread over bands of window rows; a band's task returns the records its uncovered
// candidates make (record_io.h), and the pass barrier is the list of every band's records in
// band order, which each process adds to its own cache in that order (neighbour clamping
// included) before it runs a task of the next pass. Bands are consecutive rows, so band order is
// pixel order: the cache, and so the image, are exactly those of prepare() however the rows are
// cut and whoever runs them.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "nearfar/integrators/irradiance_cache/integrator.h"

namespace nearfar {

class ImageSampling;
class Scene;

// One process's priming state: its integrator (whose prepare_gi_solution has run), the prime
// points of the bands it has seen (traced once per band) and the passes added to its cache.
// Not thread-safe: one step at a time.
class PrimingState {
 public:
  PrimingState(IrradianceCacheIntegrator& integrator, const Scene& scene, const ImageSampling& image);

  int pass_count() const { return pass_count_; }
  int passes_added() const { return passes_added_; }

  struct BandRecords {
    std::string records;          // record_io.h, in pixel order
    size_t candidates = 0;        // the band's prime points considered by this pass
    uint64_t closest = 0, shadow = 0;  // rays of the gathers
    uint64_t point_closest = 0, point_shadow = 0;  // rays that found the band's prime points
  };
  // The records pass `pass` makes in window rows [y0, y1). The cache must hold exactly the
  // passes before it (add_pass, or restart()).
  BandRecords pass_records(int pass, int y0, int y1, const std::atomic<bool>* cancel);
  // Adds the next pass's records: every band's blob in band order.
  void add_pass(const std::vector<std::string_view>& band_records);
  // An empty cache (passes_added() == 0), e.g. before a pass is run again.
  void restart();
  // The integrator's priming counters, from the totals over all passes and bands.
  void finish(size_t prime_points, uint64_t closest, uint64_t shadow);

 private:
  struct Band {
    std::vector<IrradianceCacheIntegrator::PrimePoint> points;
    std::vector<uint8_t> valid;
    std::vector<std::vector<uint32_t>> candidates;  // per pass
    RayCounters rays;
  };
  const Band& band(int y0, int y1, const std::atomic<bool>* cancel);

  IrradianceCacheIntegrator& integrator_;
  const Scene& scene_;
  const ImageSampling& image_;
  int pass_count_ = 0, passes_added_ = 0;
  std::map<std::pair<int, int>, Band> bands_;
};

}  // namespace nearfar
