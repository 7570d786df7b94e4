// Statistics of one render: time per phase (seconds) and named counters. Filled at phase and
// tile boundaries (not in inner loops), so a mutex is cheap enough. Thread-safe.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

#include "nearfar/util/json.h"
#include "nearfar/util/timing.h"

namespace nearfar {

class Stats {
 public:
  void add_time(const std::string& phase, double seconds);
  void add(const std::string& counter, double value);
  void set(const std::string& key, Json value);
  double counter(const std::string& counter) const;
  // {"phases": {name: seconds}, "counters": {name: value}, ...set keys}
  Json to_json() const;
  // Human-readable summary, one "name  value" line each.
  std::string table() const;

 private:
  mutable std::mutex mutex_;
  Json data_ = Json{{"phases", Json::object()}, {"counters", Json::object()}};
};

// Adds the seconds between construction and destruction to `phase`.
class ScopedTimer {
 public:
  ScopedTimer(Stats& stats, std::string phase)
      : stats_(stats), phase_(std::move(phase)), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    stats_.add_time(phase_, seconds_since(start_));
  }

 private:
  Stats& stats_;
  std::string phase_;
  std::chrono::steady_clock::time_point start_;
};

// The same summary for statistics already exported with to_json().
std::string format_stats(const Json& stats);

// Resident memory of this process in bytes (Linux /proc), 0 when unknown.
size_t resident_memory_bytes();
size_t peak_resident_memory_bytes();

}  // namespace nearfar
