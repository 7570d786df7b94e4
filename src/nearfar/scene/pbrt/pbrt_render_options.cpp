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
  // pbrt-v4's film bounds: "pixelbounds" [x0 x1 y0 y1] clamped to the image (warned), else
  // "cropwindow" [x0 x1 y0 y1] in [0, 1] as pixels ceil(resolution * window); pixelbounds wins
  // when both are given (pbrt ignores the crop window then, with a warning). The render's image
  // is the bounded window, as pbrt's is, unless --crop overrides it.
  const Param* bounds = p.find("pixelbounds", {"integer"});
  if (bounds) {
    if (bounds->numbers.size() != 4) p.fail(*bounds, "expected 4 integers: x0 x1 y0 y1");
    const double x0 = bounds->numbers[0], x1 = bounds->numbers[1], y0 = bounds->numbers[2], y1 = bounds->numbers[3];
    if (x0 > x1 || y0 > y1) p.fail(*bounds, concat("degenerate pixel bounds [", x0, ", ", x1, "] x [", y0, ", ", y1, "]"));
    const int cx0 = int(std::clamp(x0, 0.0, double(width))), cx1 = int(std::clamp(x1, 0.0, double(width)));
    const int cy0 = int(std::clamp(y0, 0.0, double(height))), cy1 = int(std::clamp(y1, 0.0, double(height)));
    if (cx0 != x0 || cx1 != x1 || cy0 != y0 || cy1 != y1)
      context.diagnostics.warn_at(bounds->where, concat("Film: pixelbounds extend beyond the ", width, "x", height,
                                                        " image; clamped"));
    options.crop = std::array<int, 4>{cx0, cy0, cx1, cy1};
  }
  if (const Param* c = p.find("cropwindow", {"float"})) {
    if (c->numbers.size() != 4) p.fail(*c, "expected 4 numbers: x0 x1 y0 y1");
    if (bounds) {
      context.diagnostics.warn_at(c->where, "Film: \"cropwindow\" is ignored since \"pixelbounds\" is also given (as pbrt-v4 does)");
    } else {
      const double x0 = std::clamp(c->numbers[0], 0.0, 1.0), x1 = std::clamp(c->numbers[1], 0.0, 1.0);
      const double y0 = std::clamp(c->numbers[2], 0.0, 1.0), y1 = std::clamp(c->numbers[3], 0.0, 1.0);
      options.crop = std::array<int, 4>{int(std::ceil(width * std::min(x0, x1))), int(std::ceil(height * std::min(y0, y1))),
                                        int(std::ceil(width * std::max(x0, x1))), int(std::ceil(height * std::max(y0, y1)))};
    }
  }
  if (options.crop) {
    const auto& w = *options.crop;
    if (w[0] >= w[2] || w[1] >= w[3])
      throw Error(d.where, concat("Film: the crop window is empty (pixels ", w[0], ",", w[1], " to ", w[2], ",", w[3], ")"));
  }
  if (p.get_float("whitebalance", 0.0f) != 0) approximate("film white balance (not applied)", d.where.str());
  if (p.get_string("sensor", "cie1931") != "cie1931") approximate("camera sensor curves (CIE 1931 is used)", d.where.str());
  if (std::isfinite(p.get_float("maxcomponentvalue", INFINITY)))
    approximate("film sample clamping (maxcomponentvalue; not applied)", d.where.str());
  p.ignore({"filename", "diagonal", "savefp16", "writefp16"});
  context.report_unused(p);
}

// pbrt-v4's filters and their defaults: box (radius 0.5), gaussian (1.5, sigma 0.5), triangle
// (2; nearfar's tent), mitchell (2, B = C = 1/3), lanczos "sinc" (4, tau 3). nearfar's filters are
// isotropic with radius <= 16: different x and y radii use the larger one, warned.
void pixel_filter(const Token& d, Tokenizer& tokens, RenderOptions& options, ImportContext& context) {
  const std::string type = read_string(tokens, d, "the filter type");
  ParamList p = read_params(tokens, d, concat("PixelFilter \"", type, "\""));
  FilterDescription f;
  float default_radius = 0.5f;
  if (type == "box") {
    f.type = FilterType::kBox;
  } else if (type == "gaussian") {
    f.type = FilterType::kGaussian;
    default_radius = 1.5f;
    f.sigma = p.get_float("sigma", 0.5f);
    if (!(f.sigma > 0 && f.sigma <= 1e3f)) p.fail(*p.find_any("sigma"), concat("expected sigma in (0, 1000], got ", f.sigma));
  } else if (type == "triangle") {
    f.type = FilterType::kTent;
    default_radius = 2.0f;
  } else if (type == "mitchell") {
    f.type = FilterType::kMitchell;
    default_radius = 2.0f;
    const float b = p.get_float("B", 1.0f / 3.0f), c = p.get_float("C", 1.0f / 3.0f);
    if (std::fabs(b - 1.0f / 3.0f) > 1e-6f || std::fabs(c - 1.0f / 3.0f) > 1e-6f)
      context.diagnostics.approximate("Mitchell filter B and C other than 1/3 (1/3 is used)", d.where.str());
  } else if (type == "sinc") {
    f.type = FilterType::kLanczos;
    default_radius = 4.0f;
    if (std::fabs(p.get_float("tau", 3.0f) - 3.0f) > 1e-6f)
      context.diagnostics.approximate("Lanczos filter tau other than 3 (3 is used)", d.where.str());
  } else {
    throw Error(d.where, concat("PixelFilter: unknown filter \"", type, "\" (pbrt-v4 has box, gaussian, triangle, mitchell, sinc)"));
  }
  const float rx = p.get_float("xradius", default_radius), ry = p.get_float("yradius", default_radius);
  if (!(rx > 0) || !(ry > 0)) throw Error(d.where, concat("PixelFilter: radii must be > 0, got ", rx, " and ", ry));
  if (rx != ry)
    context.diagnostics.approximate("pixel filters with different x and y radii (the larger is used for both)",
                                    concat(d.where.str(), ": ", rx, " and ", ry));
  f.radius = std::max(rx, ry);
  if (f.radius > 16) {
    context.diagnostics.approximate("pixel filter radii above 16 pixels (16 is used)", concat(d.where.str(), ": ", f.radius));
    f.radius = 16;
  }
  options.filter = f;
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
    // pbrt-v4's maxdepth counts scattering events (0: emission seen directly), as nearfar's
    // max_depth does; its default is 5.
    const int max_depth = p.get_int("maxdepth", 5);
    if (max_depth < 0) p.fail(*p.find_any("maxdepth"), concat("expected maxdepth >= 0, got ", max_depth));
    options.max_depth = max_depth;
    for (const Param& q : p.params())
      if (!q.used) {
        q.used = true;
        context.diagnostics.approximate("pbrt integrator parameters other than maxdepth (not carried over)",
                                        concat("\"", q.type, " ", q.name, "\" at ", q.where.str()));
      }
    context.diagnostics.approximate(
        "the pbrt integrator type (nearfar renders with its own integrators; maxdepth is applied to those with max_depth)",
        concat("Integrator \"", type, "\" at ", d.where.str()));
  } else if (n == "PixelFilter") {
    pixel_filter(d, tokens, options, context);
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
