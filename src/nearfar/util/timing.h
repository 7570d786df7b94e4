// Wall-clock durations in seconds on the monotonic clock, for the phase timings in the render
// statistics and the tests' progress lines (never for anything that changes an image).
#pragma once

#include <chrono>

namespace nearfar {

using SteadyTime = std::chrono::steady_clock::time_point;

inline double seconds_between(SteadyTime start, SteadyTime end) {
  return std::chrono::duration<double>(end - start).count();
}

inline double seconds_since(SteadyTime start) {
  return seconds_between(start, std::chrono::steady_clock::now());
}

}  // namespace nearfar
