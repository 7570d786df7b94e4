#include "nearfar/integrators/memory_estimate.h"

#include "nearfar/integrators/integrator.h"
#include "nearfar/util/memory_budget.h"

namespace nearfar {

double render_bytes_per_pixel(const Integrator& integrator, bool aovs) {
  double bytes = 4.0 * (3 + (aovs ? 7 : 0));
  const std::string name = integrator.name();
  if (name == "radiance_cache") bytes += 36 + 1 + 4 + 36 + 4;
  else if (name == "irradiance_cache" || name == "irradiance_cache_records") bytes += 48 + 1;
  return bytes;
}

void check_render_memory(const Integrator& integrator, size_t pixels, bool aovs, int width, int height) {
  check_memory(double(pixels) * render_bytes_per_pixel(integrator, aovs), SourceLocation{},
               concat("rendering ", width, "x", height, " pixels with ", integrator.name(),
                      aovs ? " and the albedo, normal and depth AOVs" : " (no AOVs)"));
}

}  // namespace nearfar
