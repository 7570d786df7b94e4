#include "nearfar/scene/pbrt/pbrt_textures.h"

#include "nearfar/scene/pbrt/pbrt_spectrum_param.h"
#include "nearfar/util/file.h"

namespace nearfar::pbrt {

TexValue TextureReader::param(const ParamList& p, const char* name, bool spectrum, Rgb default_value, int depth) {
  const Param* param = spectrum ? p.find(name, {"texture", "rgb", "spectrum", "blackbody", "float"})
                                : p.find(name, {"texture", "float"});
  TexValue v;
  v.factor = default_value;
  if (!param) return v;
  if (param->type == "texture") {
    if (param->strings.size() != 1) p.fail(*param, "expected one texture name");
    return named(param->strings[0], spectrum, param->where, depth + 1);
  }
  if (param->type == "float") {
    if (param->numbers.size() != 1) p.fail(*param, "expected one value");
    v.factor = Rgb(float(param->numbers[0]));
    return v;
  }
  v.factor = spectrum_rgb(p, *param, SpectrumUse::kAlbedo, context_);
  return v;
}

TexValue TextureReader::named(const std::string& name, bool spectrum, const SourceLocation& where, int depth) {
  const auto& wanted = spectrum ? scene_.spectrum_textures : scene_.float_textures;
  const auto& other = spectrum ? scene_.float_textures : scene_.spectrum_textures;
  const char* wanted_kind = spectrum ? "spectrum" : "float";
  auto it = wanted.find(name);
  if (it == wanted.end()) {
    if (other.count(name))
      throw Error(where, concat("texture \"", name, "\" is a ", spectrum ? "float" : "spectrum", " texture; a ",
                                wanted_kind, " texture is needed here"));
    throw Error(where, concat("no ", wanted_kind, " texture named \"", name, "\""));
  }
  if (depth > 32) throw Error(where, concat("texture \"", name, "\": textures refer to each other in a cycle"));
  return value(it->second, depth);
}

TexValue TextureReader::imagemap(const TextureRecord& t, const std::string& label) {
  const ParamList& p = t.params;
  auto approx = [&](const std::string& kind) { context_.diagnostics.approximate(kind, label); };
  TexValue v;
  const std::string filename = p.get_string("filename", "");
  if (filename.empty()) throw Error(t.where, concat("Texture \"", t.name, "\": \"string filename\" is required"));
  const float scale = p.get_float("scale", 1.0f);
  if (p.get_bool("invert", false)) approx("inverted image textures (not inverted)");
  const std::string encoding = p.get_string("encoding", "sRGB");
  const auto path = context_.resolve(filename, t.where.file);
  if (!std::filesystem::exists(path)) {
    context_.diagnostics.warn_at(t.where, concat("Texture \"", t.name, "\": image \"", filename,
                                                 "\" not found; using the constant ", 0.5f * scale, " instead"));
    v.factor = Rgb(0.5f * scale);
  } else if (!supported_image(path)) {
    context_.diagnostics.warn_at(t.where, concat("Texture \"", t.name, "\": image format of \"", filename,
                                                 "\" not supported (EXR, PFM, PNG, TGA, JPEG, BMP); using the constant ",
                                                 0.5f * scale));
    v.factor = Rgb(0.5f * scale);
  } else {
    v.image = path;
    v.factor = Rgb(scale);
    const std::string ext = extension_without_xz(path);
    const bool is_float = ext == ".exr" || ext == ".pfm";
    if (!is_float && lowercase(encoding) != "srgb") approx("8-bit textures with a non-sRGB encoding (decoded as sRGB)");
  }
  if (p.get_float("uscale", 1) != 1 || p.get_float("vscale", 1) != 1 || p.get_float("udelta", 0) != 0 ||
      p.get_float("vdelta", 0) != 0)
    approx("texture coordinate scale/offset (ignored)");
  const std::string mapping = p.get_string("mapping", "uv");
  if (mapping != "uv") approx("non-uv texture mappings (uv is used)");
  const std::string wrap = p.get_string("wrap", "repeat");
  if (wrap != "repeat") approx("texture wrap modes other than repeat (repeat is used)");
  p.ignore({"filter", "maxanisotropy"});
  return v;
}

TexValue TextureReader::value(const TextureRecord& t, int depth) {
  const ParamList& p = t.params;
  const bool spectrum = t.type == "spectrum";
  const std::string label = concat("\"", t.name, "\" (", t.cls, ", ", t.where.str(), ")");
  auto approx = [&](const std::string& kind) { context_.diagnostics.approximate(kind, label); };
  TexValue v;
  if (t.cls == "imagemap") {
    v = imagemap(t, label);
  } else if (t.cls == "constant") {
    v = param(p, "value", spectrum, Rgb(1.0f), depth);
  } else if (t.cls == "scale") {
    const TexValue a = param(p, "tex", spectrum, Rgb(1.0f), depth);
    const TexValue b = param(p, "scale", false, Rgb(1.0f), depth);
    v.factor = a.factor * b.factor;
    v.image = a.image.empty() ? b.image : a.image;
    if (!a.image.empty() && !b.image.empty()) approx("products of two image textures (the second is dropped)");
  } else if (t.cls == "mix" || t.cls == "directionmix") {
    const TexValue a = param(p, "tex1", spectrum, Rgb(0.0f), depth);
    const TexValue b = param(p, "tex2", spectrum, Rgb(1.0f), depth);
    float amount = 0.5f;
    if (t.cls == "mix") {
      const TexValue m = param(p, "amount", false, Rgb(0.5f), depth);
      if (!m.image.empty()) approx("mix textures with a non-constant amount (0.5 is used)");
      else amount = m.factor.x;
    } else {
      p.ignore({"dir"});
      approx("direction-mix textures (an even mix)");
    }
    if (a.image.empty() && b.image.empty()) {
      v.factor = a.factor * (1 - amount) + b.factor * amount;
    } else if (a.image.empty() != b.image.empty() && (amount == 0 || amount == 1)) {
      v = amount == 0 ? a : b;
    } else {
      v = amount <= 0.5f ? a : b;
      approx("mixes involving image textures (the dominant input is used)");
    }
  } else if (t.cls == "checkerboard") {
    const TexValue a = param(p, "tex1", spectrum, Rgb(1.0f), depth);
    const TexValue b = param(p, "tex2", spectrum, Rgb(0.0f), depth);
    p.ignore({"dimension", "mapping", "uscale", "vscale", "udelta", "vdelta", "v1", "v2"});
    v = a.image.empty() && b.image.empty() ? TexValue{(a.factor + b.factor) * 0.5f, {}} : (a.image.empty() ? b : a);
    approx("checkerboard textures (the mean of the two)");
  } else if (t.cls == "bilerp") {
    Rgb sum(0.0f);
    for (const char* k : {"v00", "v01", "v10", "v11"}) sum += param(p, k, spectrum, Rgb(0.0f), depth).factor;
    v.factor = sum * 0.25f;
    approx("bilerp textures (the mean of the corners)");
  } else {
    for (const Param& q : p.params()) q.used = true;
    v.factor = Rgb(0.5f);
    approx("procedural textures (a constant 0.5)");
  }
  context_.report_unused(p);
  return v;
}

}  // namespace nearfar::pbrt
