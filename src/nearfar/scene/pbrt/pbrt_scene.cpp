#include "nearfar/scene/pbrt/pbrt_scene.h"

#include "nearfar/scene/pbrt/pbrt_assembly.h"
#include "nearfar/scene/pbrt/pbrt_directives.h"
#include "nearfar/scene/pbrt/pbrt_import_context.h"
#include "nearfar/scene/pbrt/pbrt_parsed_scene.h"

namespace nearfar {
namespace {

// The pipeline: the directives fill a ParsedScene, the assembly turns it into the description;
// both report to one ImportContext. `read` feeds the reader its input.
template <typename Read>
SceneDescription import_pbrt(const std::filesystem::path& base_dir, const std::string& source, Read read) {
  pbrt::ImportContext context{base_dir, {}};
  pbrt::ParsedScene scene;
  pbrt::DirectiveReader reader(scene, context);
  read(reader);
  reader.check_closed(source);
  return pbrt::assemble_scene(scene, context, source);
}

}  // namespace

SceneDescription parse_pbrt_scene(const std::string& text, const std::string& file,
                                  const std::filesystem::path& base_dir) {
  return import_pbrt(base_dir, file, [&](pbrt::DirectiveReader& reader) { reader.parse_text(text, file, 0); });
}

SceneDescription load_pbrt_scene(const std::filesystem::path& path) {
  return import_pbrt(path.parent_path(), path.string(),
                     [&](pbrt::DirectiveReader& reader) { reader.parse_file(path, 0); });
}

}  // namespace nearfar
