#include "nearfar/scene/pbrt/pbrt_spectrum_param.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "nearfar/scene/pbrt/pbrt_spectrum.h"

namespace nearfar::pbrt {

std::string format_rgb(Rgb c) { return concat("(", c.x, ", ", c.y, ", ", c.z, ")"); }

Rgb light_spectrum(const ParamList& p, const char* name, ImportContext& context) {
  const Param* param = p.find(name, {"rgb", "spectrum", "blackbody"});
  return param ? spectrum_rgb(p, *param, SpectrumUse::kIlluminant, context) : Rgb(1.0f);
}

Rgb spectrum_rgb(const ParamList& p, const Param& param, SpectrumUse use, ImportContext& context) {
  if (param.type == "rgb") {
    if (param.numbers.size() != 3) p.fail(param, concat("expected 3 numbers, got ", param.numbers.size()));
    Rgb c(float(param.numbers[0]), float(param.numbers[1]), float(param.numbers[2]));
    if (c.x < 0 || c.y < 0 || c.z < 0) p.fail(param, "RGB components must be >= 0");
    if (use == SpectrumUse::kAlbedo && max_component(c) > 1) {
      context.diagnostics.warn_at(param.where, concat(p.context(), ": \"rgb ", param.name, "\" ", format_rgb(c),
                                                      " has a component > 1; clamped to 1"));
      c = min(c, Rgb(1.0f));
    }
    return c;
  }
  if (param.type == "blackbody") {
    const double kelvin = param.numbers[0];
    if (!(kelvin > 0)) p.fail(param, "the temperature must be > 0 kelvin");
    Rgb c = blackbody_rgb(kelvin);
    if (param.numbers.size() == 2) c = c * float(param.numbers[1]);  // pbrt-v3's (T, scale)
    if (use == SpectrumUse::kAlbedo) c = c / std::max(1e-6f, max_component(c));
    return max(c, Rgb(0.0f));
  }
  // "spectrum": (lambda, value) pairs, a named spectrum, or a file of pairs.
  std::vector<double> pairs = param.numbers;
  if (!param.strings.empty()) {
    const std::string& name = param.strings[0];
    bool approx = false;
    if (auto illum = named_illuminant_rgb(name, &approx)) {
      if (approx) context.diagnostics.approximate("named illuminant spectra (their chromaticity only)", name);
      return *illum;
    }
    if (named_metal_f0(name) || named_glass_eta(name)) {
      // Optical constants: meaningful only for conductors and dielectrics (handled there).
      p.fail(param, concat("the named spectrum \"", name, "\" is an optical constant, not a colour"));
    }
    const auto path = context.resolve(name, param.where.file);
    std::ifstream in(path);
    if (!in) p.fail(param, concat("\"", name, "\" is neither a known named spectrum nor a readable file (", path.string(), ")"));
    std::string line;
    while (std::getline(in, line)) {
      const size_t hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream ls(line);
      double v;
      while (ls >> v) pairs.push_back(v);
      if (!ls.eof()) p.fail(param, concat("spectrum file ", path.string(), ": not a list of numbers"));
    }
    if (pairs.empty() || pairs.size() % 2) p.fail(param, concat("spectrum file ", path.string(), ": expected (wavelength, value) pairs"));
  }
  switch (use) {
    case SpectrumUse::kIlluminant: return emission_spectrum_rgb(pairs);
    case SpectrumUse::kAlbedo: return min(reflectance_spectrum_rgb(pairs), Rgb(1.0f));
    case SpectrumUse::kUnbounded:
      return Rgb(float(eval_piecewise(pairs, 630)), float(eval_piecewise(pairs, 532)), float(eval_piecewise(pairs, 465)));
  }
  return Rgb(0.0f);
}

}  // namespace nearfar::pbrt
