#include "nearfar/scene/pbrt/pbrt_materials.h"

#include <set>
#include <vector>

#include "nearfar/scene/pbrt/pbrt_spectrum.h"
#include "nearfar/scene/pbrt/pbrt_spectrum_param.h"
#include "nearfar/util/params.h"

namespace nearfar::pbrt {

std::string MaterialReader::key(const MaterialRef& ref) {
  return ref.kind == MaterialRef::Kind::kAnonymous ? concat("a", ref.index) : concat("n", ref.name);
}

int MaterialReader::index(const MaterialRef& ref, SceneDescription& out) {
  if (ref.kind == MaterialRef::Kind::kDefault) return kDefaultMaterial;
  const std::string k = key(ref);
  auto it = indices_.find(k);
  if (it != indices_.end()) return it->second;
  const MaterialRecord* m = find(ref);
  const MaterialValue v = value(*m, 0);
  int index = kInvisible;
  if (!v.invisible) {
    MaterialDescription d;
    d.name = m->name;
    d.albedo = v.albedo;
    d.albedo_texture = v.texture;
    d.where = m->where;
    index = int(out.materials.size());
    out.materials.push_back(std::move(d));
  }
  indices_[k] = index;
  return index;
}

void MaterialReader::check_unused() {
  for (size_t i = 0; i < scene_.anonymous_materials.size(); ++i)
    if (!indices_.count(concat("a", i))) value(scene_.anonymous_materials[i], 0);
  for (const auto& [name, m] : scene_.named_materials)
    if (!indices_.count(concat("n", name))) value(m, 0);
}

const MaterialRecord* MaterialReader::find(const MaterialRef& ref) const {
  if (ref.kind == MaterialRef::Kind::kAnonymous) return &scene_.anonymous_materials[size_t(ref.index)];
  if (ref.kind == MaterialRef::Kind::kNamed) {
    auto it = scene_.named_materials.find(ref.name);
    if (it == scene_.named_materials.end()) {
      std::set<std::string> names;
      for (const auto& [k, v] : scene_.named_materials) names.insert(k);
      const std::string hint = closest_match(ref.name, names);
      throw Error(ref.where, concat("NamedMaterial: no material named \"", ref.name, "\"",
                                    hint.empty() ? "" : concat(" (did you mean \"", hint, "\"?)")));
    }
    return &it->second;
  }
  return nullptr;
}

MaterialReader::MaterialValue MaterialReader::value(const MaterialRecord& m, int depth) {
  const ParamList& p = m.params;
  MaterialValue v;
  const std::string& type = m.type;
  const std::string label = concat(m.name, " (", type, ")");
  auto approximate = [&](const std::string& kind, const std::string& item) { context_.diagnostics.approximate(kind, item); };
  auto base_reflectance = [&](const char* name, Rgb default_value) {
    const TexValue t = textures_.param(p, name, true, default_value, depth);
    v.albedo = t.factor;
    v.texture = t.image;
  };
  p.ignore({"displacement", "normalmap", "type"});
  if (p.has("displacement") || p.has("normalmap")) approximate("bump and normal maps (ignored)", label);
  if (type == "diffuse") {
    base_reflectance("reflectance", Rgb(0.5f));
  } else if (type == "coateddiffuse") {
    base_reflectance("reflectance", Rgb(0.5f));
    p.ignore({"uroughness", "vroughness", "roughness", "thickness", "eta", "maxdepth", "nsamples", "g", "albedo",
              "remaproughness"});
    approximate("materials rendered as diffuse with their base reflectance", label);
  } else if (type == "diffusetransmission") {
    base_reflectance("reflectance", Rgb(0.25f));
    v.albedo = v.albedo * p.get_float("scale", 1.0f);
    p.ignore({"transmittance"});
    approximate("materials rendered as diffuse with their base reflectance", concat(label, ", transmission dropped"));
  } else if (type == "conductor" || type == "coatedconductor") {
    const std::string how = conductor(m, label, depth, v);
    approximate("materials rendered as diffuse with their base reflectance", concat(label, ": ", how, " ", format_rgb(v.albedo)));
  } else if (type == "dielectric" || type == "thindielectric") {
    p.ignore({"uroughness", "vroughness", "roughness", "remaproughness"});
    float eta = 1.5f;
    if (const Param* e = p.find("eta", {"float", "spectrum"})) {
      if (e->type == "float") eta = float(e->numbers.at(0));
      else if (!e->strings.empty() && named_glass_eta(e->strings[0])) eta = *named_glass_eta(e->strings[0]);
      else eta = spectrum_rgb(p, *e, SpectrumUse::kUnbounded, context_).y;
    }
    v.albedo = Rgb(dielectric_f0(eta));
    approximate("materials rendered as diffuse with their base reflectance",
                concat(label, ": normal-incidence Fresnel reflectance ", v.albedo.x, "; transmission dropped"));
  } else if (type == "mix") {
    v = mix(m, label, depth);
  } else if (type == "interface" || type == "none" || type.empty()) {
    v.invisible = true;
    approximate("interface materials (their shapes are invisible in pbrt; skipped)", label);
  } else if (type == "measured" || type == "hair" || type == "subsurface") {
    if (p.has("reflectance")) base_reflectance("reflectance", Rgb(0.5f));
    for (const Param& q : p.params()) q.used = true;
    approximate("materials rendered as diffuse with their base reflectance", concat(label, ": albedo ", format_rgb(v.albedo)));
  } else {
    throw Error(m.where, concat("unknown material type \"", type, "\" (pbrt-v4 has diffuse, coateddiffuse, conductor, ",
                                "coatedconductor, dielectric, thindielectric, diffusetransmission, measured, ",
                                "hair, subsurface, mix, interface)"));
  }
  context_.report_unused(p);
  return v;
}

std::string MaterialReader::conductor(const MaterialRecord& m, const std::string& label, int depth, MaterialValue& v) {
  const ParamList& p = m.params;
  const bool coated = m.type == "coatedconductor";
  const std::string eta_name = coated ? "conductor.eta" : "eta", k_name = coated ? "conductor.k" : "k";
  p.ignore({"uroughness", "vroughness", "roughness", "remaproughness", "conductor.uroughness",
            "conductor.vroughness", "conductor.roughness", "interface.uroughness", "interface.vroughness",
            "interface.roughness", "interface.eta", "thickness", "maxdepth", "nsamples", "g", "albedo"});
  if (p.has("reflectance")) {
    const TexValue t = textures_.param(p, "reflectance", true, Rgb(1.0f), depth);
    v.albedo = t.factor;
    v.texture = t.image;
    return "its reflectance";
  }
  const Param* eta = p.find(eta_name, {"spectrum", "rgb", "float", "texture"});
  const Param* k = p.find(k_name, {"spectrum", "rgb", "float", "texture"});
  auto named = [](const Param* q) { return q && q->type == "spectrum" && !q->strings.empty() ? q->strings[0] : std::string(); };
  const std::string eta_named = eta ? named(eta) : "metal-Cu-eta", k_named = k ? named(k) : "metal-Cu-k";
  if (!eta_named.empty() && named_metal_f0(eta_named)) {
    v.albedo = *named_metal_f0(eta_named);
    return concat("normal-incidence reflectance of ", eta_named.substr(0, eta_named.size() - 4));
  }
  auto value = [&](const Param* q, Rgb def) {
    if (!q) return def;
    if (q->type == "texture") {
      context_.diagnostics.approximate("conductors with textured eta/k (Cu is used)", label);
      return def;
    }
    if (q->type == "float") return Rgb(float(q->numbers.at(0)));
    if (q->type == "spectrum" && !q->strings.empty()) {
      if (auto f = named_glass_eta(q->strings[0])) return Rgb(*f);
      p.fail(*q, concat("unknown named spectrum \"", q->strings[0], "\""));
    }
    return spectrum_rgb(p, *q, SpectrumUse::kUnbounded, context_);
  };
  // Copper's optical constants at 630/532/465 nm when only one of the two is given.
  v.albedo = min(conductor_f0(value(eta, Rgb(0.27105f, 0.67693f, 1.31640f)), value(k, Rgb(3.60920f, 2.62480f, 2.29210f))),
                 Rgb(1.0f));
  return "normal-incidence Fresnel reflectance of eta, k";
}

MaterialReader::MaterialValue MaterialReader::mix(const MaterialRecord& m, const std::string& label, int depth) {
  const ParamList& p = m.params;
  const std::vector<std::string> names = p.get_strings("materials");
  if (names.size() != 2) throw Error(m.where, concat(label, ": \"string materials\" must name two materials"));
  const TexValue amount = textures_.param(p, "amount", false, Rgb(0.5f), depth);
  MaterialValue a, b;
  for (int i = 0; i < 2; ++i) {
    auto it = scene_.named_materials.find(names[size_t(i)]);
    if (it == scene_.named_materials.end()) throw Error(m.where, concat(label, ": no material named \"", names[size_t(i)], "\""));
    if (depth > 16) throw Error(m.where, concat(label, ": mix materials refer to each other in a cycle"));
    (i == 0 ? a : b) = value(it->second, depth + 1);
  }
  const float t = amount.image.empty() ? amount.factor.x : 0.5f;
  MaterialValue v;
  if (a.texture.empty() && b.texture.empty() && !a.invisible && !b.invisible) {
    v.albedo = a.albedo * (1 - t) + b.albedo * t;
  } else {
    v = t <= 0.5f ? a : b;
  }
  context_.diagnostics.approximate("mix materials (a constant mix of the two, or the dominant one)", label);
  return v;
}

}  // namespace nearfar::pbrt
