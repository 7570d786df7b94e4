#include "nearfar/scene/pbrt/pbrt_render_options.h"

#include <algorithm>
#include <cmath>

#include "nearfar/scene/pbrt/pbrt_directive_args.h"

namespace nearfar::pbrt {
namespace {

void camera(const Token& d, Tokenizer& tokens, const Transform& ctm, RenderOptions& options, ImportContext& context) {
  const std::string type = read_string(tokens, d, "the camera type");
  ParamList p = read_params(tokens, d, concat("Camera \"", type, "\""));
  if (type != "perspective")
    throw Error(d.where, concat("Camera \"", type, "\" is not supported (nearfar renders perspective cameras only)"));
  options.camera_where = d.where;
  options.camera_from_world = ctm;
  options.fov = p.get_float("fov", 90.0f);
  if (!(options.fov > 0 && options.fov < 180)) throw Error(d.where, concat("Camera: fov ", options.fov, " is outside (0, 180)"));
  options.frame_aspect = p.get_float("frameaspectratio", -1.0f);
  const float open = p.get_float("shutteropen", 0.0f), close = p.get_float("shutterclose", 1.0f);
  options.shutter = close - open;
  if (p.get_float("lensradius", 0.0f) > 0) {
    p.get_float("focaldistance", 1e6f);
    context.diagnostics.approximate("depth of field (a pinhole is used)", d.where.str());
  }
  if (p.has("screenwindow")) {
    p.ignore({"screenwindow"});
    context.diagnostics.approximate("the camera screen window (the full frame is used)", d.where.str());
  }
  context.report_unused(p);
}

void film(const Token& d, Tokenizer& tokens, RenderOptions& options, ImportContext& context) {
  auto approximate = [&](const std::string& kind, const std::string& item) { context.diagnostics.approximate(kind, item); };
  const std::string type = read_string(tokens, d, "the film type");
  ParamList p = read_params(tokens, d, concat("Film \"", type, "\""));
  if (type == "spectral") approximate("spectral film (rendered as RGB)", d.where.str());
  const int width = options.width = p.get_int("xresolution", 1280);
  const int height = options.height = p.get_int("yresolution", 720);
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw Error(d.where, concat("Film: resolution ", width, "x", height, " is outside [1, 16384]"));
  options.iso = p.get_float("iso", 100.0f);
  if (const Param* c = p.find("cropwindow", {"float"})) {
    if (c->numbers.size() != 4) p.fail(*c, "expected 4 numbers: x0 x1 y0 y1");
    const double x0 = std::clamp(c->numbers[0], 0.0, 1.0), x1 = std::clamp(c->numbers[1], 0.0, 1.0);
    const double y0 = std::clamp(c->numbers[2], 0.0, 1.0), y1 = std::clamp(c->numbers[3], 0.0, 1.0);
    // pbrt-v4: pixel bounds = ceil(resolution * window).
    const int px0 = int(std::ceil(width * std::min(x0, x1))), px1 = int(std::ceil(width * std::max(x0, x1)));
    const int py0 = int(std::ceil(height * std::min(y0, y1))), py1 = int(std::ceil(height * std::max(y0, y1)));
    approximate("the film crop window (nearfar renders the full frame; crop with --crop)",
                concat(d.where.str(), ": cropwindow = pixels --crop ", px0, ",", py0, ",", px1, ",", py1));
  }
  if (const Param* b = p.find("pixelbounds", {"integer"})) {
    if (b->numbers.size() != 4) p.fail(*b, "expected 4 integers: x0 x1 y0 y1");
    approximate("the film crop window (nearfar renders the full frame; crop with --crop)",
                concat(d.where.str(), ": pixelbounds = pixels --crop ", int(b->numbers[0]), ",", int(b->numbers[2]), ",",
                       int(b->numbers[1]), ",", int(b->numbers[3])));
  }
  if (p.get_float("whitebalance", 0.0f) != 0) approximate("film white balance (not applied)", d.where.str());
  if (p.get_string("sensor", "cie1931") != "cie1931") approximate("camera sensor curves (CIE 1931 is used)", d.where.str());
  if (std::isfinite(p.get_float("maxcomponentvalue", INFINITY)))
    approximate("film sample clamping (maxcomponentvalue; not applied)", d.where.str());
  p.ignore({"filename", "diagonal", "savefp16", "writefp16"});
  context.report_unused(p);
}

void sampler(const Token& d, Tokenizer& tokens, RenderOptions& options, ImportContext& context) {
  const std::string type = read_string(tokens, d, "the sampler type");
  ParamList p = read_params(tokens, d, concat("Sampler \"", type, "\""));
  if (type == "stratified") {
    options.spp = p.get_int("xsamples", 4) * p.get_int("ysamples", 4);
    p.ignore({"jitter"});
  } else {
    options.spp = p.get_int("pixelsamples", 16);
  }
  p.ignore({"seed", "randomization"});
  if (options.spp < 1) throw Error(d.where, "Sampler: the sample count must be >= 1");
  context.report_unused(p);
}

}  // namespace

bool read_render_option(const Token& d, Tokenizer& tokens, const Transform& ctm, RenderOptions& options,
                        ImportContext& context) {
  const std::string& n = d.text;
  if (n == "Camera") {
    camera(d, tokens, ctm, options, context);
  } else if (n == "Film") {
    film(d, tokens, options, context);
  } else if (n == "Sampler") {
    sampler(d, tokens, options, context);
  } else if (n == "Integrator") {
    const std::string type = read_string(tokens, d, "the integrator type");
    ParamList p = read_params(tokens, d, concat("Integrator \"", type, "\""));
    const int max_depth = p.get_int("maxdepth", 5);
    for (const Param& q : p.params()) q.used = true;  // none has a nearfar equivalent
    context.diagnostics.approximate(
        "the pbrt integrator (nearfar renders with its own; its parameters are not carried over)",
        concat("Integrator \"", type, "\" maxdepth ", max_depth, " (", d.where.str(),
               "; to match, render with --set max_depth=", max_depth, ")"));
  } else if (n == "PixelFilter") {
    const std::string type = read_string(tokens, d, "the filter type");
    ParamList p = read_params(tokens, d, concat("PixelFilter \"", type, "\""));
    for (const Param& q : p.params()) q.used = true;
    context.diagnostics.approximate("the pixel filter (nearfar uses its --filter, default box)",
                                    concat("PixelFilter \"", type, "\" at ", d.where.str()));
  } else if (n == "Accelerator") {
    const std::string type = read_string(tokens, d, "the accelerator type");
    ParamList p = read_params(tokens, d, concat("Accelerator \"", type, "\""));
    for (const Param& q : p.params()) q.used = true;  // nearfar always uses Embree
  } else if (n == "ColorSpace") {
    const std::string cs = read_string(tokens, d, "the colour space name");
    if (cs != "srgb")
      context.diagnostics.approximate("colour spaces other than sRGB (colours are read as linear sRGB)",
                                      concat("ColorSpace \"", cs, "\" at ", d.where.str()));
  } else if (n == "Option") {
    ParamList p = read_params(tokens, d, "Option");
    for (const Param& q : p.params()) {
      q.used = true;
      context.diagnostics.warn_at(q.where, concat("Option \"", q.type, " ", q.name, "\" has no effect in nearfar; ignored"));
    }
  } else {
    return false;
  }
  return true;
}

}  // namespace nearfar::pbrt
