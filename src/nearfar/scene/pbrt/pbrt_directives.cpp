#include "nearfar/scene/pbrt/pbrt_directives.h"

#include "nearfar/scene/pbrt/pbrt_directive_args.h"
#include "nearfar/scene/pbrt/pbrt_lights.h"
#include "nearfar/scene/pbrt/pbrt_render_options.h"
#include "nearfar/scene/pbrt/pbrt_shapes.h"
#include "nearfar/scene/pbrt/pbrt_transforms.h"
#include "nearfar/scene/value_bounds.h"
#include "nearfar/util/file.h"

namespace nearfar::pbrt {

constexpr int kMaxIncludeDepth = 32;

void DirectiveReader::parse_file(const std::filesystem::path& path, int depth) {
  const std::string text = read_file_bytes(path);
  parse_text(text, path.string(), depth);
}

void DirectiveReader::parse_text(const std::string& text, const std::string& file, int depth) {
  Tokenizer tokens(text, file);
  for (;;) {
    Token t = tokens.next();
    if (t.is(Token::Kind::kEnd)) break;
    if (!t.is(Token::Kind::kWord))
      throw Error(t.where, concat("expected a directive (Shape, Material, ...), got ", describe(t)));
    directive(t, tokens, depth);
  }
}

void DirectiveReader::check_closed(const std::string& source) {
  if (!gs_stack_.empty())
    context_.diagnostics.warn(concat(source, ": ", gs_stack_.size(), " AttributeBegin without AttributeEnd at the end of the file"));
  if (instance_)
    context_.diagnostics.warn(concat(source, ": ObjectBegin \"", instance_name_, "\" without ObjectEnd at the end of the file"));
}

void DirectiveReader::directive(const Token& d, Tokenizer& tokens, int depth) {
  const std::string& n = d.text;
  if (graphics_state_directive(d, tokens) || transform_directive(d, tokens) || material_directive(d, tokens) ||
      object_directive(d, tokens))
    return;
  if (read_render_option(d, tokens, gs_.ctm, scene_.options, context_)) {
    if (n == "Camera") named_coordinate_systems_["camera"] = gs_.ctm.inverse();
  } else if (n == "Shape") {
    shape(d, tokens);
  } else if (n == "LightSource") {
    light_source(d, tokens);
  } else if (n == "AreaLightSource") {
    area_light_source(d, tokens);
  } else if (n == "Include" || n == "Import") {
    include(d, tokens, depth);
  } else {
    skip_unknown(d, tokens);
  }
}

bool DirectiveReader::graphics_state_directive(const Token& d, Tokenizer& tokens) {
  const std::string& n = d.text;
  if (n == "AttributeBegin") {
    gs_stack_.push_back(gs_);
  } else if (n == "AttributeEnd") {
    if (gs_stack_.empty()) {
      context_.diagnostics.warn_at(d.where, "AttributeEnd without a matching AttributeBegin; ignored");
      return true;
    }
    gs_ = gs_stack_.back();
    gs_stack_.pop_back();
  } else if (n == "Attribute") {
    const std::string target = read_string(tokens, d, "the target (shape, light, material, medium, texture)");
    if (target != "shape" && target != "light" && target != "material" && target != "medium" && target != "texture")
      throw Error(d.where, concat("Attribute: unknown target \"", target, "\"; expected shape, light, material, medium or texture"));
    ParamList p = read_params(tokens, d, concat("Attribute \"", target, "\""));
    add_attribute_defaults(target, p);
    gs_.attributes[target] = std::move(p);
  } else if (n == "ReverseOrientation") {
    gs_.reverse_orientation = !gs_.reverse_orientation;
  } else if (n == "MakeNamedMedium") {
    const std::string name = read_string(tokens, d, "the medium name");
    ParamList p = read_params(tokens, d, concat("MakeNamedMedium \"", name, "\""));
    for (const Param& q : p.params()) q.used = true;
    context_.diagnostics.approximate("participating media (ignored: nearfar renders surfaces in vacuum)",
                                     concat("\"", name, "\" at ", d.where.str()));
  } else if (n == "MediumInterface") {
    read_string(tokens, d, "the inside medium");
    if (tokens.peek().is(Token::Kind::kString)) tokens.next();
  } else {
    return false;
  }
  return true;
}

bool DirectiveReader::transform_directive(const Token& d, Tokenizer& tokens) {
  const std::string& n = d.text;
  if (n == "TransformBegin") {
    transform_stack_.push_back({gs_.ctm, true});
  } else if (n == "TransformEnd") {
    if (transform_stack_.empty()) {
      context_.diagnostics.warn_at(d.where, "TransformEnd without a matching TransformBegin; ignored");
      return true;
    }
    gs_.ctm = transform_stack_.back().first;
    transform_stack_.pop_back();
  } else if (n == "Identity") {
    set_ctm(Transform(), d);
  } else if (n == "Translate") {
    const auto v = read_numbers(tokens, d, 3);
    check_point({v[0], v[1], v[2]}, d.where, "Translate");
    apply(Transform::translate({v[0], v[1], v[2]}), d);
  } else if (n == "Scale") {
    const auto v = read_numbers(tokens, d, 3);
    if (v[0] == 0 || v[1] == 0 || v[2] == 0) throw Error(d.where, "Scale: a factor of 0 makes the transform singular");
    const Transform scale = Transform::scale({v[0], v[1], v[2]});
    check_transform(scale, d.where, "Scale");
    apply(scale, d);
  } else if (n == "Rotate") {
    const auto v = read_numbers(tokens, d, 4);
    check_direction(Vec3f(v[1], v[2], v[3]), d.where, "Rotate: the axis");
    apply(Transform::rotate(v[0], {v[1], v[2], v[3]}), d);
  } else if (n == "LookAt") {
    apply(look_at(read_numbers(tokens, d, 9), d), d);
  } else if (n == "Transform") {
    set_ctm(matrix_from(read_numbers(tokens, d, 16), d), d);
  } else if (n == "ConcatTransform") {
    apply(matrix_from(read_numbers(tokens, d, 16), d), d);
  } else if (n == "CoordinateSystem") {
    named_coordinate_systems_[read_string(tokens, d, "a name")] = gs_.ctm;
  } else if (n == "CoordSysTransform") {
    const std::string name = read_string(tokens, d, "a name");
    auto it = named_coordinate_systems_.find(name);
    if (it == named_coordinate_systems_.end())
      context_.diagnostics.warn_at(d.where, concat("CoordSysTransform: no coordinate system named \"", name, "\"; ignored"));
    else set_ctm(it->second, d);
  } else if (n == "ActiveTransform") {
    Token t = tokens.next();
    if (!t.is(Token::Kind::kWord) || (t.text != "StartTime" && t.text != "EndTime" && t.text != "All"))
      throw Error(t.is(Token::Kind::kEnd) ? d.where : t.where,
                  concat("ActiveTransform: expected StartTime, EndTime or All, got ", describe(t)));
    gs_.transform_start_active = t.text != "EndTime";
    gs_.transform_end_active = t.text != "StartTime";
  } else if (n == "TransformTimes") {
    read_numbers(tokens, d, 2);
  } else if (n == "WorldBegin") {
    gs_.ctm = Transform();
    named_coordinate_systems_["world"] = gs_.ctm;
  } else if (n == "WorldEnd") {
    // pbrt-v3; nothing to do.
  } else {
    return false;
  }
  return true;
}

bool DirectiveReader::material_directive(const Token& d, Tokenizer& tokens) {
  const std::string& n = d.text;
  if (n == "Material") {
    const std::string type = read_string(tokens, d, "the material type");
    MaterialRecord m{concat("Material \"", type, "\" at ", d.where.str()), type,
                     read_params(tokens, d, concat("Material \"", type, "\"")), d.where};
    add_attribute_defaults("material", m.params);
    scene_.anonymous_materials.push_back(std::move(m));
    gs_.material = MaterialRef{MaterialRef::Kind::kAnonymous, int(scene_.anonymous_materials.size()) - 1, "", d.where};
  } else if (n == "MakeNamedMaterial") {
    const std::string name = read_string(tokens, d, "the material name");
    ParamList p = read_params(tokens, d, concat("MakeNamedMaterial \"", name, "\""));
    add_attribute_defaults("material", p);
    const std::string type = p.get_string("type", "");
    if (type.empty()) throw Error(d.where, concat("MakeNamedMaterial \"", name, "\": \"string type\" is required"));
    if (scene_.named_materials.count(name)) context_.diagnostics.warn_at(d.where, concat("MakeNamedMaterial: \"", name, "\" redefined"));
    scene_.named_materials[name] = MaterialRecord{name, type, std::move(p), d.where};
  } else if (n == "NamedMaterial") {
    gs_.material = MaterialRef{MaterialRef::Kind::kNamed, -1, read_string(tokens, d, "the material name"), d.where};
  } else if (n == "Texture") {
    texture(d, tokens);
  } else {
    return false;
  }
  return true;
}

bool DirectiveReader::object_directive(const Token& d, Tokenizer& tokens) {
  const std::string& n = d.text;
  if (n == "ObjectBegin") {
    const std::string name = read_string(tokens, d, "the object name");
    if (instance_) throw Error(d.where, concat("ObjectBegin \"", name, "\" inside the definition of \"", instance_name_, "\""));
    gs_stack_.push_back(gs_);  // pbrt-v4: ObjectBegin implies AttributeBegin
    if (scene_.instances.count(name)) context_.diagnostics.warn_at(d.where, concat("ObjectBegin: \"", name, "\" redefined"));
    scene_.instances[name].clear();
    instance_ = &scene_.instances[name];
    instance_name_ = name;
  } else if (n == "ObjectEnd") {
    if (!instance_) {
      context_.diagnostics.warn_at(d.where, "ObjectEnd without ObjectBegin; ignored");
      return true;
    }
    instance_ = nullptr;
    if (!gs_stack_.empty()) {
      gs_ = gs_stack_.back();
      gs_stack_.pop_back();
    }
  } else if (n == "ObjectInstance") {
    const std::string name = read_string(tokens, d, "the object name");
    if (instance_) throw Error(d.where, "ObjectInstance inside an object definition (ObjectBegin) is not allowed");
    scene_.instance_uses.push_back({name, gs_.ctm, d.where});
  } else {
    return false;
  }
  return true;
}

void DirectiveReader::include(const Token& d, Tokenizer& tokens, int depth) {
  const std::string& n = d.text;
  const std::string name = read_string(tokens, d, "the file name");
  if (depth >= kMaxIncludeDepth)
    throw Error(d.where, concat(n, ": more than ", kMaxIncludeDepth, " nested includes (a cycle?)"));
  const std::filesystem::path path = context_.resolve(name, d.where.file);
  if (!std::filesystem::exists(path)) throw Error(d.where, concat(n, ": file not found: ", path.string()));
  if (lowercase(path.extension().string()) == ".gz")
    throw Error(d.where, concat(n, ": gzip-compressed pbrt files are not supported: ", path.string()));
  parse_file(path, depth + 1);
}

void DirectiveReader::skip_unknown(const Token& d, Tokenizer& tokens) {
  context_.diagnostics.warn_at(d.where, concat("unknown directive '", d.text, "' ignored"));
  // Skip its arguments: everything up to the next bare word that is not a boolean.
  for (;;) {
    const Token& t = tokens.peek();
    if (t.is(Token::Kind::kEnd)) break;
    if (t.is(Token::Kind::kWord) && t.text != "true" && t.text != "false") break;
    tokens.next();
  }
}

void DirectiveReader::texture(const Token& d, Tokenizer& tokens) {
  const std::string name = read_string(tokens, d, "the texture name");
  const std::string type = read_string(tokens, d, "the texture type (\"spectrum\" or \"float\")");
  const std::string cls = read_string(tokens, d, "the texture class (imagemap, scale, mix, ...)");
  if (type != "spectrum" && type != "float" && type != "color" && type != "rgb")
    throw Error(d.where, concat("Texture \"", name, "\": type \"", type, "\" must be \"spectrum\" or \"float\""));
  const bool spectrum = type != "float";
  TextureRecord t{name, spectrum ? "spectrum" : "float", cls,
                  read_params(tokens, d, concat("Texture \"", name, "\"")), d.where};
  add_attribute_defaults("texture", t.params);
  auto& table = spectrum ? scene_.spectrum_textures : scene_.float_textures;
  if (table.count(name)) context_.diagnostics.warn_at(d.where, concat("Texture \"", name, "\" redefined"));
  table[name] = std::move(t);
}

void DirectiveReader::area_light_source(const Token& d, Tokenizer& tokens) {
  const std::string type = read_string(tokens, d, "the area light type");
  ParamList p = read_params(tokens, d, concat("AreaLightSource \"", type, "\""));
  add_attribute_defaults("light", p);
  gs_.area_light = read_area_light(type, p, d.where, context_);
}

void DirectiveReader::light_source(const Token& d, Tokenizer& tokens) {
  const std::string type = read_string(tokens, d, "the light type");
  ParamList p = read_params(tokens, d, concat("LightSource \"", type, "\""));
  add_attribute_defaults("light", p);
  add_light_source(type, p, gs_.ctm, d.where, scene_, context_);
}

void DirectiveReader::shape(const Token& d, Tokenizer& tokens) {
  const std::string type = read_string(tokens, d, "the shape type");
  ParamList p = read_params(tokens, d, concat("Shape \"", type, "\""));
  add_attribute_defaults("shape", p);
  auto approximate = [&](const std::string& kind, const std::string& item) { context_.diagnostics.approximate(kind, item); };
  ShapeRecord r;
  r.where = d.where;
  r.to_world = gs_.ctm;
  r.material = gs_.material;
  r.reverse_orientation = gs_.reverse_orientation;
  r.name = concat(type, " at ", d.where.str());
  if (type == "trianglemesh") {
    r.mesh = make_trianglemesh(p, context_.diagnostics);
  } else if (type == "plymesh") {
    const std::string filename = p.get_string("filename", "");
    if (filename.empty()) {
      context_.diagnostics.warn_at(d.where, "Shape \"plymesh\" without \"string filename\"; skipped");
      context_.report_unused(p);
      return;
    }
    r.ply = context_.resolve(filename, d.where.file);
    if (!std::filesystem::exists(r.ply))
      throw Error(p.find_any("filename")->where, concat("Shape \"plymesh\": file not found: ", r.ply.string()));
    r.name = std::filesystem::path(filename).filename().string();
    if (p.has("displacement")) {
      p.ignore({"displacement", "edgelength"});
      approximate("displacement mapping (meshes are not displaced)", d.where.str());
    }
    p.ignore({"edgelength"});
  } else if (type == "bilinearmesh") {
    r.mesh = make_bilinearmesh(p, context_.diagnostics);
  } else if (type == "sphere") {
    r.mesh = make_sphere(p);
    r.tessellated = true;
  } else if (type == "disk") {
    r.mesh = make_disk(p);
    r.tessellated = true;
  } else if (type == "cylinder") {
    r.mesh = make_cylinder(p);
    r.tessellated = true;
  } else if (type == "loopsubdiv") {
    r.mesh = make_trianglemesh(p, context_.diagnostics);
    p.ignore({"levels"});
    approximate("Loop subdivision surfaces (their control mesh is rendered)", d.where.str());
  } else {
    for (const Param& q : p.params()) q.used = true;
    approximate("unsupported shapes (skipped)", concat("Shape \"", type, "\" at ", d.where.str()));
    return;
  }
  if (const Param* a = p.find("alpha", {"float", "texture"})) {
    if (a->type == "float" && !a->numbers.empty() && a->numbers[0] <= 0) {
      approximate("shapes with alpha 0 (invisible; skipped)", d.where.str());
      context_.report_unused(p);
      return;
    }
    if (!(a->type == "float" && !a->numbers.empty() && a->numbers[0] >= 1))
      approximate("alpha (cut-out) textures (the shapes are rendered opaque)", concat(r.name, " at ", d.where.str()));
  }
  context_.report_unused(p);
  if (gs_.area_light) {
    if (instance_) approximate("area lights inside object instances (ignored, as pbrt-v4 does)", d.where.str());
    else r.emission = gs_.area_light;
  }
  if (instance_) instance_->push_back(std::move(r));
  else scene_.shapes.push_back(std::move(r));
}

void DirectiveReader::apply(const Transform& t, const Token& d) {
  if (gs_.transform_start_active) {
    gs_.ctm = gs_.ctm * t;
    // Each factor may be in bounds while the product is not (Scale 1e9 twice).
    check_transform(gs_.ctm, d.where, concat(d.text, ": the current transform after it"));
  }
  if (!gs_.transform_start_active || !gs_.transform_end_active) motion_warning(d);
}

void DirectiveReader::set_ctm(const Transform& t, const Token& d) {
  if (gs_.transform_start_active) {
    check_transform(t, d.where, d.text);
    gs_.ctm = t;
  }
  if (!gs_.transform_start_active || !gs_.transform_end_active) motion_warning(d);
}

void DirectiveReader::motion_warning(const Token& d) {
  context_.diagnostics.approximate("motion blur (transforms at the shutter-close time are ignored)", d.where.str());
}

void DirectiveReader::add_attribute_defaults(const std::string& target, ParamList& p) const {
  auto it = gs_.attributes.find(target);
  if (it != gs_.attributes.end()) p.add_defaults(it->second);
}

}  // namespace nearfar::pbrt
