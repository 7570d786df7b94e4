// A spectrum-typed parameter ("rgb", "blackbody" or "spectrum": pairs, a named spectrum or a
// file of pairs) as linear sRGB, for the use it is put to (see pbrt_spectrum.h for the
// conversions). Malformed values are Errors at the parameter.
#pragma once

#include <string>

#include "nearfar/math/vec.h"
#include "nearfar/scene/pbrt/pbrt_import_context.h"
#include "nearfar/scene/pbrt/pbrt_params.h"

namespace nearfar::pbrt {

// kAlbedo: clamped to [0, 1] (a warning for rgb values above 1); kIlluminant: normalised to
// luminance 1 as pbrt-v4 does for lights; kUnbounded: sampled at 630/532/465 nm (optical
// constants such as eta and k).
enum class SpectrumUse { kAlbedo, kIlluminant, kUnbounded };

Rgb spectrum_rgb(const ParamList& p, const Param& param, SpectrumUse use, ImportContext& context);
// A light's spectrum parameter `name` ("L", "I") as an illuminant; the colour space's white
// when absent.
Rgb light_spectrum(const ParamList& p, const char* name, ImportContext& context);

// "(r, g, b)", for messages.
std::string format_rgb(Rgb c);

}  // namespace nearfar::pbrt
