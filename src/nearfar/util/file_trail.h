// Which files a piece of code read: while a FileTrail is alive, every file that read_file_bytes
// (file.h) opens, on any thread, is recorded in it. A distributed render loads its scene once
// under a trail on the client and ships exactly those files to workers that do not share its file
// system (python/nearfar/distributed/). Trails are observers only: reading does not change when
// one is alive; trails alive at once (e.g. loads in several threads) each see every read.
#pragma once

#include <filesystem>
#include <mutex>
#include <vector>

namespace nearfar {

class FileTrail {
 public:
  FileTrail();
  ~FileTrail();
  FileTrail(const FileTrail&) = delete;
  FileTrail& operator=(const FileTrail&) = delete;

  // The files read so far, as absolute, lexically normal paths, each once, in first-read order.
  std::vector<std::filesystem::path> files() const;

 private:
  friend void note_file_read(const std::filesystem::path& path);
  mutable std::mutex mutex_;
  std::vector<std::filesystem::path> files_;
};

// Called by read_file_bytes for each file it opens.
void note_file_read(const std::filesystem::path& path);

}  // namespace nearfar
