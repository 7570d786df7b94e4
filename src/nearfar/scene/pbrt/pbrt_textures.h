// pbrt-v4 textures reduced to what a nearfar material holds: a constant factor times an optional
// image. imagemap keeps its image; constant, scale, mix and directionmix combine their inputs
// where the result is still a factor times one image; checkerboard and bilerp become their mean,
// other classes a constant 0.5. Each approximation is reported with the texture's name and line.
#pragma once

#include <filesystem>
#include <string>

#include "nearfar/math/vec.h"
#include "nearfar/scene/pbrt/pbrt_import_context.h"
#include "nearfar/scene/pbrt/pbrt_parsed_scene.h"

namespace nearfar::pbrt {

struct TexValue {
  Rgb factor{1.0f};
  std::filesystem::path image;  // empty: the factor alone
};

class TextureReader {
 public:
  // Both are used, not copied: they must outlive the reader.
  TextureReader(const ParsedScene& scene, ImportContext& context) : scene_(scene), context_(context) {}

  // Parameter `name` of `p`: a named texture of the kind `spectrum` asks for, a constant
  // (spectrum: rgb, spectrum, blackbody or float; float: float), or `default_value` when absent.
  // `depth` counts the texture references followed so far (a cycle is an Error).
  TexValue param(const ParamList& p, const char* name, bool spectrum, Rgb default_value, int depth);

 private:
  TexValue named(const std::string& name, bool spectrum, const SourceLocation& where, int depth);
  TexValue value(const TextureRecord& t, int depth);
  TexValue imagemap(const TextureRecord& t, const std::string& label);

  const ParsedScene& scene_;
  ImportContext& context_;
};

}  // namespace nearfar::pbrt
