// pbrt-v4's scene-wide rendering options: Camera (perspective only), Film (resolution, cropwindow /
// pixelbounds), Sampler, Integrator (its maxdepth) and PixelFilter set RenderOptions; the
// integrator type, Accelerator, ColorSpace and Option have no nearfar equivalent and are reported
// as approximations or warnings.
#pragma once

#include "nearfar/math/transform.h"
#include "nearfar/scene/pbrt/pbrt_import_context.h"
#include "nearfar/scene/pbrt/pbrt_parsed_scene.h"
#include "nearfar/scene/pbrt/pbrt_tokenizer.h"

namespace nearfar::pbrt {

// Reads directive `d` and its arguments when it is one of the options above; false (nothing
// read) for any other directive. `ctm` is the current transform: a Camera's camera-from-world.
bool read_render_option(const Token& d, Tokenizer& tokens, const Transform& ctm, RenderOptions& options,
                        ImportContext& context);

}  // namespace nearfar::pbrt
