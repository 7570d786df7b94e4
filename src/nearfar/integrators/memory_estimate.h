// What a render allocates per pixel of its window, so that images that would not fit are refused
// before anything is allocated (util/memory_budget.h): the film (RGB float) and, with AOVs, albedo,
// normal and depth (7 floats more), plus the per-pixel arrays of the integrators' build passes:
//   radiance_cache     one shading point per pixel (p, n, ng: 36 bytes), a valid flag, a footprint,
//                      and the compacted points and footprints (record_placement.cpp): 81 bytes;
//   irradiance_cache   (and irradiance_cache_records) one priming point per pixel (p, n, ng,
//                      footprint, x, y: 48 bytes) and a valid flag: 49 bytes.
// The other integrators keep nothing per pixel. Samples per pixel do not matter: samples are
// accumulated in registers, never stored. Python's nearfar.render copies the image and AOVs
// into NumPy arrays once more (not counted here).
#pragma once

#include <cstddef>

namespace nearfar {

class Integrator;

// Bytes per window pixel of a render by `integrator` (see above).
double render_bytes_per_pixel(const Integrator& integrator, bool aovs);
// Throws Error (util/memory_budget.h's message: the limit and how to raise it) when a render of
// `pixels` window pixels would exceed the memory budget.
void check_render_memory(const Integrator& integrator, size_t pixels, bool aovs, int width, int height);

}  // namespace nearfar
