// pbrt-v4 lights in nearfar's terms (units in pbrt_spectrum.h: 1 = 1 nit): AreaLightSource
// "diffuse" as the emission the following shapes get; LightSource distant, point, spot and
// infinite (constant or an image map) as nearfar lights and the environment; goniometric and
// projection lights are skipped. Errors name the directive's location `where`; the parameter
// lists already hold the "light" Attribute defaults.
#pragma once

#include <string>

#include "nearfar/math/transform.h"
#include "nearfar/scene/pbrt/pbrt_import_context.h"
#include "nearfar/scene/pbrt/pbrt_parsed_scene.h"

namespace nearfar::pbrt {

// AreaLightSource `type` (only "diffuse" exists): L, or the mean colour of "filename", times
// scale; twosided; power.
AreaLightState read_area_light(const std::string& type, const ParamList& p, const SourceLocation& where,
                               ImportContext& context);
// LightSource `type` under the current transform `ctm` (world from light), added to
// scene.lights or scene.environment. Two constant environments add up; of image ones only the
// first is kept.
void add_light_source(const std::string& type, const ParamList& p, const Transform& ctm, const SourceLocation& where,
                      ParsedScene& scene, ImportContext& context);

}  // namespace nearfar::pbrt
