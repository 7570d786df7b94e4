// A render cut into steps on two "processes" (two RenderJobs that share nothing but bytes) gives
// the image of render() bit for bit: tiles for path, the far-field steps for radiance_cache
// (radiance_cache/phases.h) and the pass barrier for irradiance_cache (irradiance_cache/phases.h).
#include <gtest/gtest.h>

#include <cstring>

#include "nearfar/integrators/irradiance_cache/phases.h"
#include "nearfar/integrators/radiance_cache/phases.h"
#include "nearfar/render/render_job.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::scene_from_json;

RenderSettings small_settings() {
  RenderSettings s;
  s.spp = 2;
  s.seed = 11;
  s.threads = 2;
  s.crop = std::array<int, 4>{3, 2, 37, 29};  // an odd window: bands and tiles do not line up
  return s;
}

// Renders the window in row bands alternating between the jobs and stitches them.
Image stitch(std::vector<RenderJob*> jobs, int band) {
  const auto& w = jobs[0]->image().window();
  Image out(w[2] - w[0], w[3] - w[1], 3);
  int turn = 0;
  for (int y = w[1]; y < w[3]; y += band, ++turn) {
    const std::array<int, 4> region{w[0], y, w[2], std::min(w[3], y + band)};
    const RegionPixels p = jobs[size_t(turn) % jobs.size()]->render(region, nullptr);
    EXPECT_EQ(p.pixels_done, size_t(p.image.width) * p.image.height);
    for (int yy = 0; yy < p.image.height; ++yy)
      for (int x = 0; x < p.image.width; ++x)
        for (int c = 0; c < 3; ++c) out.at(x, y - w[1] + yy, c) = p.image.at(x, yy, c);
  }
  return out;
}

void expect_identical(const Image& a, const Image& b) {
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)), 0);
}

Image reference(const Scene& scene, const std::string& name, const Json& params) {
  auto integrator = make_integrator(name, params, "<test>");
  return render(scene, *integrator, small_settings(), RenderControl{}).image;
}

TEST(RenderJob, TilesOfPathOnTwoJobsEqualRender) {
  auto scene = scene_from_json(testing::cornell_box_json(40, 30));
  const Json params{{"max_depth", 3}};
  RenderJob a(*scene, "path", params, small_settings()), b(*scene, "path", params, small_settings());
  a.prepare(nullptr);
  b.prepare(nullptr);
  expect_identical(stitch({&a, &b}, 5), reference(*scene, "path", params));
}

TEST(RenderJob, RadianceCachePhasesOnTwoJobsEqualRender) {
  auto scene = scene_from_json(testing::cornell_box_json(40, 30));
  const Json params{{"photons", 20000}, {"rays_per_record", 64}};
  RenderJob a(*scene, "radiance_cache", params, small_settings()), b(*scene, "radiance_cache", params, small_settings());
  auto& ia = dynamic_cast<RadianceCacheIntegrator&>(a.integrator());
  auto& ib = dynamic_cast<RadianceCacheIntegrator&>(b.integrator());
  PrepareContext ca = a.context(nullptr), cb = b.context(nullptr);
  a.run([&] { ia.prepare_gi_solution(*scene, ca); });
  b.run([&] { ib.prepare_gi_solution(*scene, cb); });
  // 1. Points in bands of 4 rows, alternately on a and b; 2. clustering on a; 3. fits alternately.
  std::vector<std::string> bands;
  for (int y = 0, i = 0; y < a.image().window_height(); y += 4, ++i)
    bands.push_back(collect_shading_points_rows(*scene, (i % 2 ? b : a).image(), y,
                                                std::min(a.image().window_height(), y + 4)));
  const ClusteredPoints clustered = cluster_into_chunks(ia, *scene, {bands.begin(), bands.end()}, 5);
  ASSERT_EQ(clustered.chunks.size(), 5u);
  std::vector<std::string> records;
  FarFieldStats total;
  for (size_t c = 0; c < clustered.chunks.size(); ++c) {
    const FittedChunk f = fit_chunk(c % 2 ? ib : ia, *scene, clustered.chunks[c], a.image().seed(), nullptr);
    records.push_back(f.records);
    total.rays += f.stats.rays;
    total.aborted_clusters += f.stats.aborted_clusters;
  }
  for (auto* job : {&a, &b}) {
    auto& integrator = dynamic_cast<RadianceCacheIntegrator&>(job->integrator());
    install_far_field(integrator, *scene, {records.begin(), records.end()}, total, clustered.shading_points,
                      clustered.pixel_footprint);
    PrepareContext c = job->context(nullptr);
    job->run([&] { integrator.prepare_near_field(*scene, c); });
  }
  expect_identical(stitch({&a, &b}, 7), reference(*scene, "radiance_cache", params));
  // The counters that describe the build are the single-process ones too.
  auto single = make_integrator("radiance_cache", params, "<test>");
  const RenderResult r = render(*scene, *single, small_settings(), RenderControl{});
  const Json mine = a.report();
  for (const char* key : {"radiance_cache.records", "radiance_cache.far_field_rays", "radiance_cache.shading_points",
                          "radiance_cache.clusters_split_by_near_hits", "radiance_cache.near_pieces"})
    EXPECT_EQ(mine["counters"][key], r.stats["counters"][key]) << key;
  EXPECT_EQ(mine["radiance_cache.record_positions"], r.stats["radiance_cache.record_positions"]);
}

TEST(RenderJob, IrradianceCachePassesOnTwoJobsEqualRender) {
  auto scene = scene_from_json(testing::cornell_box_json(40, 30));
  const Json params{{"photons", 20000}, {"rays", 64}, {"prime_stride", 8}};
  RenderJob a(*scene, "irradiance_cache", params, small_settings()), b(*scene, "irradiance_cache", params, small_settings());
  auto& ia = dynamic_cast<IrradianceCacheIntegrator&>(a.integrator());
  auto& ib = dynamic_cast<IrradianceCacheIntegrator&>(b.integrator());
  PrepareContext ca = a.context(nullptr), cb = b.context(nullptr);
  a.run([&] { ia.prepare_gi_solution(*scene, ca); });
  b.run([&] { ib.prepare_gi_solution(*scene, cb); });
  PrimingState pa(ia, *scene, a.image()), pb(ib, *scene, b.image());
  const int h = a.image().window_height(), band = 6;
  size_t prime_points = 0;
  uint64_t closest = 0, shadow = 0;
  for (int pass = 0; pass < pa.pass_count(); ++pass) {
    std::vector<std::string> blobs;
    for (int y = 0, i = 0; y < h; y += band, ++i) {
      PrimingState& state = (i + pass) % 2 ? pb : pa;  // bands change hands between passes
      const PrimingState::BandRecords r = state.pass_records(pass, y, std::min(h, y + band), nullptr);
      blobs.push_back(r.records);
      prime_points += r.candidates;
      closest += r.closest;
      shadow += r.shadow;
      if (pass == 0) {
        closest += r.point_closest;
        shadow += r.point_shadow;
      }
    }
    for (PrimingState* s : {&pa, &pb}) s->add_pass({blobs.begin(), blobs.end()});
  }
  // A restarted state catches up from the blobs alone: here b forgets and is not used again.
  pb.restart();
  EXPECT_EQ(pb.passes_added(), 0);
  pa.finish(prime_points, closest, shadow);
  expect_identical(stitch({&a}, 9), reference(*scene, "irradiance_cache", params));
  auto single = make_integrator("irradiance_cache", params, "<test>");
  const RenderResult r = render(*scene, *single, small_settings(), RenderControl{});
  const Json mine = a.report();
  // Not prime_rays: each job fills its own photon atlas texels, with shadow rays (direct=texel).
  for (const char* key : {"irradiance_cache.records", "irradiance_cache.prime_points",
                          "irradiance_cache.neighbour_clamps", "irradiance_cache.clamped_min"})
    EXPECT_EQ(mine["counters"][key], r.stats["counters"][key]) << key;
  EXPECT_EQ(mine["irradiance_cache.records_per_pass"], r.stats["irradiance_cache.records_per_pass"]);
}

}  // namespace
}  // namespace nearfar
