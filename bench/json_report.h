// Writing a bench program's results as JSON (bench/results/*.json when run by run_ray_bench.sh).
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "nearfar/util/error.h"
#include "nearfar/util/json.h"

namespace nearfar {

// Writes `results` to `path` (indented, creating its folder) and says so on stdout. Throws Error
// naming the file when it cannot be written.
inline void write_json_report(const std::string& path, const Json& results) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (!folder.empty()) std::filesystem::create_directories(folder);
  std::ofstream out(path);
  out << results.dump(2) << "\n";
  if (!out) throw Error(concat("cannot write ", path));
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace nearfar
