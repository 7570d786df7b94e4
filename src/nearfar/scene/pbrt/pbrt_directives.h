// Reading pbrt-v4 directives into a ParsedScene with pbrt-v4's graphics state: the current
// transform (with the start/end times of ActiveTransform; end-time transforms are ignored),
// Attribute/Transform blocks, named coordinate systems, the current material and area light,
// Attribute defaults, object definitions and instances, and Include/Import. Lights, rendering
// options and shapes are handed to their readers with that state.
//
// Unknown directives are warnings (their arguments skipped); malformed ones are Errors at the
// offending token.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nearfar/math/transform.h"
#include "nearfar/scene/pbrt/pbrt_import_context.h"
#include "nearfar/scene/pbrt/pbrt_parsed_scene.h"
#include "nearfar/scene/pbrt/pbrt_tokenizer.h"

namespace nearfar::pbrt {

class DirectiveReader {
 public:
  // Both are used, not copied: they must outlive the reader.
  DirectiveReader(ParsedScene& scene, ImportContext& context) : scene_(scene), context_(context) {}

  // `depth` counts the Includes that led here (too many is an Error: a cycle).
  void parse_file(const std::filesystem::path& path, int depth);
  // `file` names the text in locations.
  void parse_text(const std::string& text, const std::string& file, int depth);
  // Warns about attribute blocks and object definitions still open at the end of `source`.
  void check_closed(const std::string& source);

 private:
  struct GraphicsState {
    Transform ctm;  // world from object, at the shutter-open time
    bool reverse_orientation = false;
    MaterialRef material;
    std::optional<AreaLightState> area_light;
    std::map<std::string, ParamList> attributes;  // pbrt-v4's Attribute defaults per target
    bool transform_start_active = true, transform_end_active = true;
  };

  void directive(const Token& d, Tokenizer& tokens, int depth);
  // Each handles the directives of its kind, returning false for any other.
  bool graphics_state_directive(const Token& d, Tokenizer& tokens);
  bool transform_directive(const Token& d, Tokenizer& tokens);
  bool material_directive(const Token& d, Tokenizer& tokens);
  bool object_directive(const Token& d, Tokenizer& tokens);
  void include(const Token& d, Tokenizer& tokens, int depth);
  void skip_unknown(const Token& d, Tokenizer& tokens);

  void shape(const Token& d, Tokenizer& tokens);
  void texture(const Token& d, Tokenizer& tokens);
  void light_source(const Token& d, Tokenizer& tokens);
  void area_light_source(const Token& d, Tokenizer& tokens);

  // The CTM update of a transform directive, honouring ActiveTransform.
  void apply(const Transform& t, const Token& d);
  void set_ctm(const Transform& t, const Token& d);
  void motion_warning(const Token& d);
  // Adds the Attribute defaults of `target` ("shape", "light", ...) that `p` lacks.
  void add_attribute_defaults(const std::string& target, ParamList& p) const;

  ParsedScene& scene_;
  ImportContext& context_;
  GraphicsState gs_;
  std::vector<GraphicsState> gs_stack_;
  std::vector<std::pair<Transform, bool>> transform_stack_;  // TransformBegin/End
  std::map<std::string, Transform> named_coordinate_systems_;
  std::vector<ShapeRecord>* instance_ = nullptr;  // the definition being recorded, in scene_.instances
  std::string instance_name_;
};

}  // namespace nearfar::pbrt
