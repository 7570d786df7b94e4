// Turning a ParsedScene into nearfar's SceneDescription, in a fixed order: object instances
// flattened (one copy of each shape per use); PLY files loaded and validated, once each and in
// parallel; the camera, with the whole scene mirrored when pbrt's image +x is the viewer's left;
// materials interpreted on first use (and the unused ones checked); pbrt-v4's imaging ratio
// (shutter * ISO / 100) applied to every emitter. `source` names the scene in messages; the
// description's warnings are the context's diagnostics.
#pragma once

#include <string>

#include "nearfar/scene/pbrt/pbrt_import_context.h"
#include "nearfar/scene/pbrt/pbrt_parsed_scene.h"
#include "nearfar/scene/scene_description.h"

namespace nearfar::pbrt {

// Consumes `scene` (its meshes are moved out). Error for an undefined object or material, an
// unreadable PLY file, a degenerate camera, or a scene with no shape left to render.
SceneDescription assemble_scene(ParsedScene& scene, ImportContext& context, const std::string& source);

}  // namespace nearfar::pbrt
