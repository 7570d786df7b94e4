#include "nearfar/integrators/registry.h"

#include <set>

#include "nearfar/integrators/gather.h"
#include "nearfar/integrators/irradiance_cache/integrator.h"
#include "nearfar/integrators/path.h"
#include "nearfar/integrators/photon_view.h"
#include "nearfar/integrators/radiance_cache/integrator.h"
#include "nearfar/integrators/radiance_cache/near_field_only.h"
#include "nearfar/gi/secondary_sources.h"
#include "nearfar/util/params.h"

namespace nearfar {
namespace {

using Factory = std::unique_ptr<Integrator> (*)(Params&);

struct Registered {
  const char* name;
  const char* summary;
  Factory make;
};

// Every integrator, in the order `--help` lists them.
const Registered kIntegrators[] = {
    {"path", "unbiased path tracing with NEE and MIS (the ground truth)",
     [](Params& p) -> std::unique_ptr<Integrator> {
       return std::make_unique<PathIntegrator>(read_path_settings(p));
     }},
    {"gather", "brute-force final gather: N cosine rays per shading point (secondary=photon|path)",
     [](Params& p) -> std::unique_ptr<Integrator> {
       return std::make_unique<GatherIntegrator>(read_gather_settings(p));
     }},
    {"irradiance_cache", "the baseline: Ward/Tabellion irradiance caching with gradients and a priming pass",
     [](Params& p) -> std::unique_ptr<Integrator> {
       return std::make_unique<IrradianceCacheIntegrator>(read_irradiance_cache_settings(p));
     }},
    {"irradiance_cache_records", "debug view: irradiance-cache record centres (dots) and reach (rings)",
     [](Params& p) -> std::unique_ptr<Integrator> {
       return std::make_unique<IrradianceCacheRecordsIntegrator>(read_irradiance_cache_settings(p));
     }},
    {"radiance_cache", "the method: far-field SH records + near-field form factors (Arikan et al. 2005)",
     [](Params& p) -> std::unique_ptr<Integrator> {
       return std::make_unique<RadianceCacheIntegrator>(read_radiance_cache_settings(p));
     }},
    {"near_field_only", "local illumination + near-field form factors, no gather rays (method.md 3.6)",
     [](Params& p) -> std::unique_ptr<Integrator> {
       return std::make_unique<NearFieldOnlyIntegrator>(read_near_field_only_settings(p));
     }},
    {"photon_view", "debug view: the photon map's radiance at the first hit (the GI solution)",
     [](Params& p) -> std::unique_ptr<Integrator> {
       SecondarySettings s = read_secondary_settings(p);
       if (s.source != "photon") p.fail_at("secondary", "photon_view shows the photon map; use secondary=photon");
       return std::make_unique<PhotonViewIntegrator>(s);
     }},
};

}  // namespace

std::vector<IntegratorEntry> list_integrators() {
  std::vector<IntegratorEntry> out;
  for (const auto& r : kIntegrators) out.push_back({r.name, r.summary});
  return out;
}

std::unique_ptr<Integrator> make_integrator(const std::string& name, const Json& params,
                                            const std::string& source) {
  for (const auto& r : kIntegrators) {
    if (name != r.name) continue;
    const Json object = params.is_null() ? Json::object() : params;
    Params reader(object, source, concat("integrator '", name, "'"));
    auto integrator = r.make(reader);
    reader.check_unused();
    return integrator;
  }
  std::set<std::string> names;
  std::string list;
  for (const auto& r : kIntegrators) {
    names.insert(r.name);
    list += (list.empty() ? "" : ", ") + std::string(r.name);
  }
  const std::string hint = closest_match(name, names);
  throw Error(concat("unknown integrator '", name, "'", hint.empty() ? "" : concat(" (did you mean '", hint, "'?)"),
                     "; available: ", list));
}

}  // namespace nearfar
