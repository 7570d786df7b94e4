// pbrt-v4 materials reduced to nearfar's diffuse material: the base reflectance (or, for
// conductors and dielectrics, the normal-incidence Fresnel reflectance) becomes the albedo, with
// the reflectance texture's image when it has one; interface materials make their shapes
// invisible. Each approximation is reported with the material's name and line.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "nearfar/scene/pbrt/pbrt_import_context.h"
#include "nearfar/scene/pbrt/pbrt_parsed_scene.h"
#include "nearfar/scene/pbrt/pbrt_textures.h"
#include "nearfar/scene/scene_description.h"

namespace nearfar::pbrt {

class MaterialReader {
 public:
  // Material indices that are not into SceneDescription::materials.
  static constexpr int kDefaultMaterial = -1;  // nearfar's default, as ShapeDescription takes it
  static constexpr int kInvisible = -2;        // an interface material: the shape is skipped

  // Both are used, not copied: they must outlive the reader.
  MaterialReader(const ParsedScene& scene, ImportContext& context)
      : scene_(scene), context_(context), textures_(scene, context) {}

  // The description index of the material `ref` names, added to `out` the first time it is
  // asked for. Error for a NamedMaterial that was never made.
  int index(const MaterialRef& ref, SceneDescription& out);
  // Interprets every material index() was not asked for, as pbrt creates them all: their errors
  // and approximations are reported too.
  void check_unused();

 private:
  struct MaterialValue {
    Rgb albedo{0.5f};
    std::filesystem::path texture;
    bool invisible = false;
  };
  MaterialValue value(const MaterialRecord& m, int depth);
  // conductor and coatedconductor: the albedo, and how it was found (for the message).
  std::string conductor(const MaterialRecord& m, const std::string& label, int depth, MaterialValue& v);
  MaterialValue mix(const MaterialRecord& m, const std::string& label, int depth);
  const MaterialRecord* find(const MaterialRef& ref) const;
  static std::string key(const MaterialRef& ref);

  const ParsedScene& scene_;
  ImportContext& context_;
  TextureReader textures_;
  std::map<std::string, int> indices_;  // key() -> description index or kInvisible
};

}  // namespace nearfar::pbrt
