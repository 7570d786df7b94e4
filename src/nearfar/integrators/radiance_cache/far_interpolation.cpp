#include "nearfar/integrators/radiance_cache/far_interpolation.h"

#include <algorithm>

namespace nearfar {

void TangentLinearWeights::add(Vec3f position, float cluster_radius, float w) {
  const Vec3f d = frame_.to_local(position - x_);
  sum_w_ += w;
  sum_x_ += double(w) * d.x;
  sum_y_ += double(w) * d.y;
  sum_xx_ += double(w) * d.x * d.x;
  sum_xy_ += double(w) * d.x * d.y;
  sum_yy_ += double(w) * d.y * d.y;
  sum_r2_ += double(w) * cluster_radius * cluster_radius;
}

void TangentLinearWeights::solve() {
  if (!(sum_w_ > 0)) return;
  const double mx = sum_x_ / sum_w_, my = sum_y_ / sum_w_;
  const double ridge = double(kRidge) * sum_r2_ / sum_w_;
  // S = weighted covariance of the offsets + ridge I; g = S^-1 mu.
  const double a = sum_xx_ / sum_w_ - mx * mx + ridge, b = sum_xy_ / sum_w_ - mx * my,
               c = sum_yy_ / sum_w_ - my * my + ridge;
  const double det = a * c - b * b;
  mu_x_ = float(mx);
  mu_y_ = float(my);
  if (!(det > 0)) return;  // every record at one point with zero radius: no slope to fit
  g_x_ = float((c * mx - b * my) / det);
  g_y_ = float((a * my - b * mx) / det);
}

float TangentLinearWeights::weight(Vec3f position, float w) const {
  const Vec3f d = frame_.to_local(position - x_);
  const float factor = 1.0f - ((d.x - mu_x_) * g_x_ + (d.y - mu_y_) * g_y_);
  return w * std::clamp(factor, 0.0f, kMaxFactor);
}

}  // namespace nearfar
