// The near field on its own: the pieces' form factors against the analytic form factor of the
// whole polygon, the visibility modes on stacked layers, and a closed box.
#include "nearfar/integrators/radiance_cache/near_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "nearfar/integrators/radiance_cache/far_irradiance.h"
#include "nearfar/math/equal_area.h"
#include "nearfar/math/form_factor.h"
#include "nearfar/math/rng.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::scene_from_json;

// A receiver floor at y = 0 and square panels of side `side` facing down at the given heights
// above the origin (rectangles are 2 x 2 before scaling, facing +z; rotated to face -y).
std::string panels_scene(const std::vector<std::pair<float, float>>& height_and_side) {
  std::string shapes =
      R"({"type": "rectangle", "transform": [{"scale": 4}, {"rotate": [-90, 1, 0, 0]}], "material": {"albedo": 0.5}})";
  for (auto [h, side] : height_and_side)
    shapes += R"(, {"type": "rectangle", "transform": [{"scale": )" + std::to_string(side / 2) +
              R"(}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, )" + std::to_string(h) +
              R"(, 0]}], "material": {"albedo": 0.5}})";
  return R"({"camera": {"origin": [0, 3, 3], "target": [0, 0, 0], "resolution": [8, 8]}, "shapes": [)" + shapes +
         R"(], "lights": [{"type": "directional", "direction": [0.3, -1, 0.2], "irradiance": 2}]})";
}

float panel_form_factor(float h, float side) {
  const float s = side / 2;
  const Vec3f v[4] = {{-s, h, -s}, {s, h, -s}, {s, h, s}, {-s, h, s}};
  return polygon_form_factor(Vec3f(0, 1e-4f, 0), Vec3f(0, 1, 0), v, 4);
}

NearFieldContribution near_term(const Scene& scene, float alpha, NearVisibility mode, int resolution = 16) {
  NearField near(scene, alpha, nullptr, PieceRadiance::kDirectOnly, 1, 1, NearFieldSettings{mode, resolution, 4096});
  RayCounters rays;
  return near.evaluate(Vec3f(0, 1e-4f, 0), Vec3f(0, 1, 0), nullptr, rays);
}

TEST(NearField, PiecesSumToThePolygonsFormFactor) {
  // One panel split into pieces (its triangles reach farther than alpha/2), all within alpha:
  // the pieces' form factors add up to the panel's, whatever the visibility mode (nothing
  // overlaps; raster must not let neighbours hide each other).
  auto scene = scene_from_json(panels_scene({{0.1f, 1.0f}}));
  const float exact = panel_form_factor(0.1f, 1.0f), alpha = 0.75f;
  const auto assumed = near_term(*scene, alpha, NearVisibility::kAssumed);
  EXPECT_GT(assumed.contributing, 4);
  EXPECT_NEAR(assumed.sum_f, exact, 1e-4f);
  EXPECT_NEAR(near_term(*scene, alpha, NearVisibility::kRaster).sum_f, exact, 0.01f * exact);
  // 4096 rays: noise ~ sqrt(F (1 - F) / 4096) ~ 0.005.
  EXPECT_NEAR(near_term(*scene, alpha, NearVisibility::kRays).sum_f, exact, 0.02f);
}

TEST(NearField, SmallDistantPiecesAddUpToThePanel) {
  // The panel 0.3 from the receiver cut into pieces of at most 1/100, 1/50 or 1/25 of the
  // scene's diagonal (512, 128, 32 pieces): the smallest all lie beyond kCentroidRuleDistance
  // corner reaches and take the centroid, the others lie mostly between kThreePointDistance and
  // that and take the three-point rule. Their sums stay the panel's exact form factor within
  // 0.5% and 0.02% (measured -0.145%, the centroid's bias, and +2.7e-5 / -6.2e-5; Lambert's
  // formula alone would give 0 to float rounding).
  auto scene = scene_from_json(panels_scene({{0.3f, 1.0f}}));
  const float exact = panel_form_factor(0.3f, 1.0f);
  for (const auto& [size, tolerance] :
       {std::pair{0.01f, 0.005f}, std::pair{0.02f, 0.0002f}, std::pair{0.04f, 0.0002f}}) {
    NearFieldSettings settings{NearVisibility::kAssumed, 16, 256};
    settings.piece_size_fraction = size;
    settings.cluster_distance = 0;  // the pieces themselves, not groups of them
    NearField near(*scene, 2.0f, nullptr, PieceRadiance::kDirectOnly, 1, 1, settings);
    RayCounters rays;
    const auto term = near.evaluate(Vec3f(0, 1e-4f, 0), Vec3f(0, 1, 0), nullptr, rays);
    EXPECT_GE(term.contributing, size < 0.015f ? 512 : 32) << size;
    EXPECT_NEAR(term.sum_f, exact, tolerance * exact) << size;
  }
}

TEST(NearField, GroupsAcrossTheAlphaSphereCountTheirShareWithinIt) {
  // A panel of small pieces facing the receiver from 0.3 away, cut by an alpha of 0.45 (its
  // corners lie 0.77 away): groups that straddle the alpha sphere count by their share within it
  // (kStraddleShift). Sum F and the light stay within 1% of every piece on its own (measured
  // -0.54%, 232 items against 1544 pieces; with groups wholly within alpha only, +0.58% and 826
  // items).
  auto scene = scene_from_json(panels_scene({{0.3f, 1.0f}}));
  auto field = [&](float cluster_distance) {
    NearFieldSettings settings{NearVisibility::kAssumed, 16, 256};
    settings.piece_size_fraction = 0.004f;
    settings.cluster_distance = cluster_distance;
    return std::make_unique<NearField>(*scene, 0.45f, nullptr, PieceRadiance::kDirectOnly, 1, 1, settings);
  };
  RayCounters rays;
  const auto flat = field(0)->evaluate(Vec3f(0, 1e-4f, 0), Vec3f(0, 1, 0), nullptr, rays);
  const auto grouped = field(kClusterDistance)->evaluate(Vec3f(0, 1e-4f, 0), Vec3f(0, 1, 0), nullptr, rays);
  EXPECT_GT(grouped.nodes, 20);
  EXPECT_LT(grouped.contributing, flat.contributing / 2);
  EXPECT_NEAR(grouped.sum_f, flat.sum_f, 0.01f * flat.sum_f);
  EXPECT_NEAR(grouped.irradiance.x, flat.irradiance.x, 0.01f * flat.irradiance.x);
}

TEST(NearField, SmallPiecesTakeFewerRadianceSamples) {
  // ceil(samples x area / full_area), between 1 and the full count (near_field.h).
  const float full = 4e-6f;
  EXPECT_EQ(piece_sample_count(full, full, 4), 4);
  EXPECT_EQ(piece_sample_count(10 * full, full, 4), 4);
  EXPECT_EQ(piece_sample_count(0.6f * full, full, 4), 3);
  EXPECT_EQ(piece_sample_count(0.5f * full, full, 4), 2);
  EXPECT_EQ(piece_sample_count(0.01f * full, full, 4), 1);
  EXPECT_EQ(piece_sample_count(0.0f, full, 4), 1);
  EXPECT_EQ(piece_sample_count(0.01f * full, full, 1), 1);
  EXPECT_EQ(piece_sample_count(0.3f * full, full, 64), 20);  // ceil(19.2)
  EXPECT_EQ(piece_sample_count(std::nanf(""), full, 4), 4);
  EXPECT_EQ(piece_sample_count(1e-9f, 0.0f, 4), 4);  // a scene of no extent: every sample
}

TEST(NearField, StackedPanelsCountTheFrontOneWithRasterOrRays) {
  // A panel at 0.2 in front of a larger one at 0.4 with the same angular size: assumed
  // visibility counts both (double counting); raster and rays only the front one.
  auto scene = scene_from_json(panels_scene({{0.2f, 0.3f}, {0.4f, 0.6f}}));
  const float front = panel_form_factor(0.2f, 0.3f), back = panel_form_factor(0.4f, 0.6f);
  const float alpha = 0.8f;
  EXPECT_NEAR(near_term(*scene, alpha, NearVisibility::kAssumed).sum_f, front + back, 1e-4f);
  const auto raster = near_term(*scene, alpha, NearVisibility::kRaster);
  EXPECT_NEAR(raster.sum_f, front, 0.08f * front);  // the outline's cells leak (near_visibility.h)
  EXPECT_NEAR(raster.unoccluded_f, front + back, 1e-4f);
  EXPECT_NEAR(near_term(*scene, alpha, NearVisibility::kRays).sum_f, front, 0.025f);
}

TEST(NearField, StackedPanelsHideTheFarFieldOnceWithTheCellBudget) {
  // A panel at 0.2 over most of the receiver's hemisphere, in front of one at 0.4 with the same
  // angular size, under a far field of 1 in every cell of an 8 x 8 map, with the far
  // irradiance's cell weights as the budget (near_cell_budget.h): assumed visibility alone hides
  // pi (front + back), sum F 1.834; with the budget sum F 0.983 against the front panel's 0.917
  // (the cells along its outline, which it only partly covers, let some of the back one
  // through), and the far field hidden is pi sum F.
  auto scene = scene_from_json(panels_scene({{0.2f, 1.2f}, {0.4f, 2.4f}}));
  const float front = panel_form_factor(0.2f, 1.2f), back = panel_form_factor(0.4f, 2.4f);
  const int resolution = 8;
  const Vec3f x(0, 1e-4f, 0), n(0, 1, 0);
  std::vector<Rgb> map(size_t(resolution * resolution), Rgb(1.0f));
  std::vector<float> weights(map.size(), 0.0f);
  std::vector<MapIrradiance::Weight> sparse;
  MapIrradiance(resolution).weights(n, &sparse);
  for (const MapIrradiance::Weight& w : sparse) weights[w.cell] = w.weight;
  ShRgb sh;
  FarRadiance far{&sh, map.data(), resolution};
  NearField near(*scene, 2.0f, nullptr, PieceRadiance::kDirectOnly, 1, 1, NearFieldSettings{NearVisibility::kAssumed, 16, 256});
  RayCounters rays;
  const NearFieldContribution assumed = near.evaluate(x, n, &far, rays);
  EXPECT_NEAR(assumed.hidden.x, kPi * (front + back), 1e-3f);
  far.budget = weights.data();
  const NearFieldContribution budgeted = near.evaluate(x, n, &far, rays);
  EXPECT_NEAR(budgeted.hidden.x, kPi * budgeted.sum_f, 1e-4f);
  EXPECT_NEAR(budgeted.sum_f, front, 0.1f * front) << front << " " << back << " " << budgeted.sum_f;
  EXPECT_LE(budgeted.sum_f, 1.0f);
}

TEST(NearField, ClosedBoxCoversTheHemisphere) {
  // Inside a closed box with every wall within alpha the near pieces cover the whole
  // hemisphere: sum F = 1 in every mode (no wall hides another), and an extra panel inside does
  // not push it past 1 with raster visibility.
  auto box = [](bool inner) {
    std::string s = R"({"camera": {"origin": [0, 0.5, 0], "target": [0, 0, -1], "resolution": [8, 8]},
      "shapes": [{"type": "box", "inward": true, "transform": [{"scale": 0.5}, {"translate": [0, 0.5, 0]}], "material": {"albedo": 0.5}})";
    if (inner)
      s += R"(, {"type": "rectangle", "transform": [{"scale": 0.2}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 0.6, 0]}],
                 "material": {"albedo": 0.5}})";
    return s + R"(], "lights": [{"type": "point", "position": [0, 0.5, 0], "intensity": 1}]})";
  };
  auto scene = scene_from_json(box(false));
  NearField near(*scene, 2.0f, nullptr, PieceRadiance::kDirectOnly, 1, 1, {NearVisibility::kRaster, 16, 256});
  RayCounters rays;
  const Vec3f x(0, 1e-4f, 0), n(0, 1, 0);  // on the box's floor, facing in
  EXPECT_NEAR(near.evaluate(x, n, nullptr, rays).sum_f, 1.0f, 0.01f);
  auto with_panel = scene_from_json(box(true));
  for (NearVisibility mode : {NearVisibility::kAssumed, NearVisibility::kRaster}) {
    NearField field(*with_panel, 2.0f, nullptr, PieceRadiance::kDirectOnly, 1, 1, {mode, 16, 256});
    const float sum_f = field.evaluate(x, n, nullptr, rays).sum_f;
    if (mode == NearVisibility::kAssumed) EXPECT_GT(sum_f, 1.1f);
    else EXPECT_NEAR(sum_f, 1.0f, 0.01f);
  }
}

TEST(NearField, HiddenFarFieldFollowsTheVisiblePieces) {
  // A constant far field of radiance 1 (SH c0 = sqrt(4 pi)): the pieces hide pi sum F v of it.
  auto scene = scene_from_json(panels_scene({{0.2f, 0.3f}, {0.4f, 0.6f}}));
  ShRgb far;
  far.c[0] = Rgb(std::sqrt(4 * kPi));
  NearField near(*scene, 0.8f, nullptr, PieceRadiance::kDirectOnly, 1, 1, {NearVisibility::kRaster, 16, 256});
  RayCounters rays;
  const FarRadiance far_radiance{&far};
  const auto c = near.evaluate(Vec3f(0, 1e-4f, 0), Vec3f(0, 1, 0), &far_radiance, rays);
  EXPECT_NEAR(c.hidden.x, kPi * c.sum_f, 1e-3f);
  EXPECT_NEAR(near.evaluate(Vec3f(0, 1e-4f, 0), Vec3f(0, 1, 0), nullptr, rays).hidden.x, 0.0f, 0.0f);
}

TEST(NearField, LargePiecesHideTheFarFieldOverTheirWholeExtent) {
  // A panel 0.1 above the receiver, 1 wide, in 8 pieces of form factor 0.12 each, over a far
  // field that is 1 in the map cells (8 x 8) whose centres have x > 0.35, 0 elsewhere. What the
  // pieces hide, against a quadrature of the panel: a piece's centroid stands for cells of both
  // values; the parts (near_split_form_factor) follow the cells.
  auto scene = scene_from_json(panels_scene({{0.1f, 1.0f}}));
  const int resolution = 8;
  std::vector<Rgb> map(size_t(resolution * resolution));
  for (int j = 0; j < resolution; ++j)
    for (int i = 0; i < resolution; ++i) {
      const Vec3f w = equal_area_square_to_sphere(Vec2f((i + 0.5f) / resolution, (j + 0.5f) / resolution));
      map[size_t(j * resolution + i)] = Rgb(w.x > 0.35f ? 1.0f : 0.0f);
    }
  ShRgb sh;
  const FarRadiance far{&sh, map.data(), resolution};
  const Vec3f x(0, 1e-4f, 0), n(0, 1, 0);
  double exact = 0;
  const int steps = 1000;
  const float h = 0.1f, side = 1.0f, dA = (side / steps) * (side / steps);
  for (int a = 0; a < steps; ++a)
    for (int b = 0; b < steps; ++b) {
      const Vec3f p(-0.5f + (a + 0.5f) * side / steps, h, -0.5f + (b + 0.5f) * side / steps);
      const Vec3f d = p - x;
      const float r2 = length_squared(d), cos_x = dot(n, d) / std::sqrt(r2);
      exact += double(far.towards(normalize(d)).x) * cos_x * cos_x / r2 * dA;  // pi L F, cos_p = cos_x
    }
  auto hidden = [&](float split) {
    NearFieldSettings settings{NearVisibility::kAssumed, 16, 256};
    settings.split_form_factor = split;
    NearField near(*scene, 0.75f, nullptr, PieceRadiance::kDirectOnly, 1, 1, settings);
    RayCounters rays;
    return near.evaluate(x, n, &far, rays).hidden.x;
  };
  const float centroids = hidden(1.0f), parts = hidden(0.02f);
  EXPECT_LT(std::fabs(parts - exact), 0.5 * std::fabs(centroids - exact)) << centroids << " " << parts << " " << exact;
  EXPECT_NEAR(parts, exact, 0.07 * exact);  // 5.2% (parts still straddle cells); the centroids: 10.6%
}

// A bumpy panel (a subdivided sphere cap would do; a box of many small pieces is simpler): many
// small pieces at various distances, so that the hierarchy draws some of them as disks.
std::string bumpy_scene() {
  return R"({"camera": {"origin": [0, 3, 3], "target": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [
      {"type": "rectangle", "transform": [{"scale": 4}, {"rotate": [-90, 1, 0, 0]}], "material": {"albedo": 0.5}},
      {"type": "sphere", "subdivisions": 5, "radius": 0.25, "center": [0.3, 0.35, 0.1], "material": {"albedo": 0.6}},
      {"type": "box", "transform": [{"scale": [0.2, 0.1, 0.3]}, {"rotate": [30, 0, 1, 0]}, {"translate": [-0.4, 0.1, -0.2]}],
       "material": {"albedo": 0.7}}],
    "lights": [{"type": "directional", "direction": [0.3, -1, 0.2], "irradiance": 2}]})";
}

TEST(NearField, HierarchyMatchesTheFlatEvaluation) {
  // Without a solid-angle budget the hierarchy opens every node and the near field evaluates
  // every piece within alpha (near_hierarchy_test.cpp checks that cut piece by piece). With one,
  // groups of pieces become disks: their form factors stay within a few percent of their
  // pieces' (sum F here within 1% at 0.03 sr, 4% at 0.3 sr, measured), and a group is drawn only
  // if its pieces' radiance lies within 10% of its area-weighted mean (kNodeRadianceSpread), so
  // that the mean stands for what the receiver would weigh by form factor. Before that rule the
  // unevenly lit sphere read 31% bright at 0.1 sr and 85% at 0.3 sr; with it the near term's
  // light is within 2-4% at 0.03 sr and 3-7% at 0.1 and 0.3 sr (measured), budget 10%.
  auto scene = scene_from_json(bumpy_scene());
  const float alpha = 1.0f;
  auto term = [&](float solid_angle, Vec3f x) {
    NearFieldSettings settings{NearVisibility::kAssumed, 16, 256, solid_angle};
    settings.cluster_distance = 0;  // every piece on its own when there are no disks
    NearField near(*scene, alpha, nullptr, PieceRadiance::kDirectOnly, 1, 1, settings);
    RayCounters rays;
    return near.evaluate(x, Vec3f(0, 1, 0), nullptr, rays);
  };
  int drawn = 0;
  for (Vec3f x : {Vec3f(0, 1e-4f, 0), Vec3f(-0.1f, 1e-4f, 0.3f), Vec3f(0.6f, 1e-4f, -0.2f)}) {
    const auto flat = term(0.0f, x);
    EXPECT_EQ(flat.nodes, 0);
    EXPECT_GT(flat.contributing, 0);
    for (float solid_angle : {0.03f, 0.1f, 0.3f}) {
      const auto coarse = term(solid_angle, x);
      drawn += coarse.nodes;
      EXPECT_NEAR(coarse.sum_f, flat.sum_f, 0.05f * flat.sum_f) << solid_angle;
      EXPECT_NEAR(coarse.irradiance.x, flat.irradiance.x, 0.1f * flat.irradiance.x) << solid_angle;
    }
  }
  EXPECT_GT(drawn, 0);  // the budget is exercised
}

// A bumpy height field of 2 x 120 x 120 triangles over [-1, 1]^2 under a low sun, so that its
// pieces are small for alpha and unevenly lit (self-shadowed slopes).
float bump(float u, float v) { return 0.05f * std::sin(9 * u) * std::cos(7 * v) + 0.02f * std::sin(31 * u); }

std::string height_field_scene(int cells) {
  std::string positions, indices;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const float u = -1 + 2.0f * float(i) / float(cells), v = -1 + 2.0f * float(j) / float(cells);
      positions += (positions.empty() ? "" : ", ") + std::to_string(u) + ", " + std::to_string(bump(u, v)) + ", " +
                   std::to_string(v);
    }
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const int a = j * (cells + 1) + i, b = a + 1, c = a + cells + 1, d = c + 1;
      // Wound to face +y.
      indices += (indices.empty() ? "" : ", ") + std::to_string(a) + ", " + std::to_string(c) + ", " +
                 std::to_string(b) + ", " + std::to_string(b) + ", " + std::to_string(c) + ", " + std::to_string(d);
    }
  return R"({"camera": {"origin": [0, 3, 3], "target": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "triangles", "positions": [)" +
         positions + "], \"indices\": [" + indices + R"(], "material": {"albedo": 0.5}}],
    "lights": [{"type": "directional", "direction": [0.85, -0.45, 0.25], "irradiance": 2}]})";
}

TEST(NearField, ClustersMatchTheFlatEvaluation) {
  // With assumed visibility, hierarchy nodes at least kClusterDistance radii away that every
  // piece faces count as one point (near_field.h): exact in the pieces' own cosines and
  // radiances, approximate in their distances and receiver cosines; so do grazing ones
  // (kGrazingClusterBound), clamped as a whole, and ones that straddle the alpha sphere, by their
  // share within it (kStraddleShift). Against every piece on its own, over 40 receivers on the
  // field, sum F and the near term's light stay within 2% each (measured at 4 radii: worst 1.5%
  // and 1.1%, mean -0.08% and -0.03%; with neither the grazing nor the straddling groups 0.73%
  // and 1.08%, mean +0.15% and +0.23%; at 8 radii 0.23% and 0.35%; at 3 radii 1.2% and 1.3%).
  auto scene = scene_from_json(height_field_scene(120));
  const float alpha = 0.6f;
  auto field = [&](float cluster_distance) {
    NearFieldSettings settings{NearVisibility::kAssumed, 16, 256};
    settings.cluster_distance = cluster_distance;
    return std::make_unique<NearField>(*scene, alpha, nullptr, PieceRadiance::kDirectOnly, 1, 1, settings);
  };
  const auto flat = field(0), grouped = field(kClusterDistance);
  Pcg32 rng(7, 3);
  int nodes = 0, pieces_flat = 0, items_grouped = 0;
  for (int q = 0; q < 40; ++q) {
    const float u = 1.4f * rng.next_float() - 0.7f, v = 1.4f * rng.next_float() - 0.7f, h = 1e-3f;
    const Vec3f n = normalize(Vec3f(-(bump(u + h, v) - bump(u - h, v)) / (2 * h), 1,
                                    -(bump(u, v + h) - bump(u, v - h)) / (2 * h)));
    const Vec3f x = Vec3f(u, bump(u, v), v) + n * 1e-4f;
    RayCounters rays;
    const auto a = flat->evaluate(x, n, nullptr, rays), b = grouped->evaluate(x, n, nullptr, rays);
    ASSERT_GT(a.sum_f, 0.0f) << "query " << q;
    EXPECT_EQ(a.nodes, 0);
    nodes += b.nodes;
    pieces_flat += a.contributing;
    items_grouped += b.contributing;
    EXPECT_NEAR(b.sum_f, a.sum_f, 0.02f * a.sum_f) << "query " << q;
    EXPECT_NEAR(b.irradiance.x, a.irradiance.x, 0.02f * a.irradiance.x) << "query " << q;
  }
  // Groups are taken (1350 here, 817 with neither the grazing nor the straddling ones), each in
  // place of its pieces (83k pieces -> 60k items).
  EXPECT_GT(nodes, 400);
  EXPECT_LT(items_grouped, pieces_flat * 0.9);
}

TEST(NearField, GroupSumsDoNotDependOnTheQueryOrder) {
  // The groups' sums are filled lazily, by whichever query reaches a node first, from its
  // pieces or its children: a function of the pieces alone. Two fields asked the same receivers
  // in opposite orders give bit-identical terms (and so images at any thread count).
  auto scene = scene_from_json(height_field_scene(120));
  auto field = [&] {
    return std::make_unique<NearField>(*scene, 0.6f, nullptr, PieceRadiance::kDirectOnly, 1, 1,
                                       NearFieldSettings{NearVisibility::kAssumed, 16, 256});
  };
  const auto forward = field(), backward = field();
  std::vector<std::pair<Vec3f, Vec3f>> receivers;
  Pcg32 rng(5, 1);
  for (int q = 0; q < 30; ++q) {
    const float u = 1.4f * rng.next_float() - 0.7f, v = 1.4f * rng.next_float() - 0.7f, h = 1e-3f;
    const Vec3f n = normalize(Vec3f(-(bump(u + h, v) - bump(u - h, v)) / (2 * h), 1,
                                    -(bump(u, v + h) - bump(u, v - h)) / (2 * h)));
    receivers.emplace_back(Vec3f(u, bump(u, v), v) + n * 1e-4f, n);
  }
  RayCounters rays;
  std::vector<NearFieldContribution> a(receivers.size()), b(receivers.size());
  for (size_t i = 0; i < receivers.size(); ++i) a[i] = forward->evaluate(receivers[i].first, receivers[i].second, nullptr, rays);
  for (size_t i = receivers.size(); i-- > 0;) b[i] = backward->evaluate(receivers[i].first, receivers[i].second, nullptr, rays);
  int nodes = 0;
  for (size_t i = 0; i < receivers.size(); ++i) {
    EXPECT_EQ(a[i].sum_f, b[i].sum_f) << i;
    EXPECT_EQ(a[i].irradiance.x, b[i].irradiance.x) << i;
    EXPECT_EQ(a[i].irradiance.z, b[i].irradiance.z) << i;
    nodes += a[i].nodes;
  }
  EXPECT_GT(nodes, 100);  // groups were taken
}

}  // namespace
}  // namespace nearfar
