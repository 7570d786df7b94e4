// The near pieces' cell budget: sums below a cell's budget pass unchanged, stacked ones share it.
#include "nearfar/integrators/radiance_cache/near_cell_budget.h"

#include <gtest/gtest.h>

#include <initializer_list>
#include <utility>
#include <vector>

namespace nearfar {
namespace {

struct Fixture {
  static constexpr int kResolution = 8;
  std::vector<Rgb> map = std::vector<Rgb>(kResolution * kResolution, Rgb(2.0f));
  std::vector<float> budget = std::vector<float>(kResolution * kResolution, 0.0f);
  ShRgb sh;
  FarRadiance far{&sh, map.data(), kResolution};
  Vec3f w = normalize(Vec3f(0.2f, 1.0f, 0.1f));
  size_t cell = equal_area_cell(w, kResolution);
  Fixture() {
    budget[cell] = 0.1f;
    far.budget = budget.data();
  }
  // One query: pieces (pi F, light) towards w, then the clamped sums.
  NearCellBudget::Sums query(NearCellBudget& b, std::initializer_list<std::pair<float, float>> pieces) const {
    b.reset(budget.data(), kResolution);
    for (auto [pi_f, light] : pieces) b.add(w, pi_f, Rgb(light));
    return b.finish(far);
  }
};

TEST(NearCellBudget, PiecesWithinTheBudgetPassUnchanged) {
  Fixture f;
  NearCellBudget budget;
  const NearCellBudget::Sums sums = f.query(budget, {{0.04f, 0.3f}, {0.05f, 0.1f}});
  EXPECT_FLOAT_EQ(sums.hidden.x, 2.0f * 0.09f);  // L pi F
  EXPECT_FLOAT_EQ(sums.light.x, 0.4f);
  EXPECT_FLOAT_EQ(sums.sum_f, 0.09f * kInvPi);
}

TEST(NearCellBudget, StackedPiecesShareTheCell) {
  // Two pieces in one cell whose pi F sum to twice its budget: they hide the cell's far field
  // once (L W), and each counts half its light.
  Fixture f;
  NearCellBudget budget;
  NearCellBudget::Sums sums = f.query(budget, {{0.15f, 0.6f}, {0.05f, 0.2f}});
  EXPECT_FLOAT_EQ(sums.hidden.x, 2.0f * 0.1f);
  EXPECT_FLOAT_EQ(sums.light.x, 0.4f);
  EXPECT_FLOAT_EQ(sums.sum_f, 0.1f * kInvPi);
  // A cell without budget (below the horizon) hides nothing; reset() forgets the last query.
  budget.reset(f.budget.data(), Fixture::kResolution);
  budget.add(Vec3f(0, -1, 0), 0.2f, Rgb(1.0f));
  sums = budget.finish(f.far);
  EXPECT_EQ(sums.hidden.x, 0.0f);
  EXPECT_EQ(sums.light.x, 0.0f);
  EXPECT_EQ(sums.sum_f, 0.0f);
}

}  // namespace
}  // namespace nearfar
