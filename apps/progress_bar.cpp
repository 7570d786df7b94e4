#include "progress_bar.h"

#include <unistd.h>

#include <cstdio>

#include "nearfar/util/timing.h"

namespace nearfar {

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), is_tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void ProgressBar::update(size_t done, size_t total) {
  if (!enabled_ || total == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const double fraction = double(done) / double(total);
  const int decile = int(fraction * 10);
  if (is_tty_) {
    if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
  } else if (decile == last_decile_) {
    return;
  }
  last_ = now;
  last_decile_ = decile;
  const double elapsed = seconds_between(start_, now);
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
  constexpr int kWidth = 30;
  const int filled = int(fraction * kWidth);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '-';
  bar[kWidth] = 0;
  std::fprintf(stderr, "%s%s [%s] %5.1f%%  %.1fs elapsed, ETA %.1fs%s", is_tty_ ? "\r" : "",
               label_.c_str(), bar, 100 * fraction, elapsed, eta, is_tty_ ? "  " : "\n");
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (enabled_ && is_tty_ && drawn_) std::fprintf(stderr, "\n");
}

}  // namespace nearfar
