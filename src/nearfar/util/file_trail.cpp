#include "nearfar/util/file_trail.h"

#include <algorithm>
#include <system_error>

namespace nearfar {
namespace {

// The live trails. Process-wide on purpose: a trail must see reads on threads it did not start
// (loaders read meshes in parallel); it holds no state of the reads themselves.
std::mutex& live_mutex() {
  static std::mutex m;
  return m;
}
std::vector<FileTrail*>& live_trails() {
  static std::vector<FileTrail*> trails;
  return trails;
}

}  // namespace

FileTrail::FileTrail() {
  std::lock_guard<std::mutex> lock(live_mutex());
  live_trails().push_back(this);
}

FileTrail::~FileTrail() {
  std::lock_guard<std::mutex> lock(live_mutex());
  auto& trails = live_trails();
  trails.erase(std::remove(trails.begin(), trails.end(), this), trails.end());
}

std::vector<std::filesystem::path> FileTrail::files() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return files_;
}

void note_file_read(const std::filesystem::path& path) {
  std::lock_guard<std::mutex> lock(live_mutex());
  if (live_trails().empty()) return;
  std::error_code ec;
  std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  if (ec) absolute = path;
  absolute = absolute.lexically_normal();
  for (FileTrail* trail : live_trails()) {
    std::lock_guard<std::mutex> trail_lock(trail->mutex_);
    if (std::find(trail->files_.begin(), trail->files_.end(), absolute) == trail->files_.end())
      trail->files_.push_back(absolute);
  }
}

}  // namespace nearfar
