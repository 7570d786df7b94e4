#include "nearfar/math/fast_atan.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nearfar {
namespace {

TEST(FastAtan, MatchesAtan2OverTheUpperHalfPlaneToARelativeTwoPointFiveUlps) {
  double worst = 0;
  for (int i = 0; i <= 4000; ++i) {
    const double angle = M_PI * i / 4000.0;
    for (double radius : {1e-6, 1e-3, 1.0, 1e3}) {
      const float y = float(std::fabs(radius * std::sin(angle))), x = float(radius * std::cos(angle));
      const double exact = std::atan2(double(y), double(x));
      if (exact == 0) {
        EXPECT_EQ(atan2_upper(y, x), 0.0f);
        continue;
      }
      worst = std::max(worst, std::fabs(atan2_upper(y, x) - exact) / exact);
    }
  }
  EXPECT_LT(worst, 3e-7);
  std::printf("worst relative error %.3g\n", worst);
}

TEST(FastAtan, SmallAnglesAreRelativelyAccurate) {
  // The form factor of a distant piece sums angles of order 1e-4 whose sum cancels to 1e-8.
  for (float y : {1e-8f, 1e-6f, 1e-4f, 1e-2f}) EXPECT_NEAR(atan2_upper(y, 1.0f) / std::atan2(y, 1.0f), 1.0, 3e-7);
  EXPECT_FLOAT_EQ(atan2_upper(1, 0), float(M_PI / 2));
  EXPECT_FLOAT_EQ(atan2_upper(0, -1), float(M_PI));
  EXPECT_EQ(atan2_upper(0, 0), 0.0f);
}

}  // namespace
}  // namespace nearfar
