// What every stage of a pbrt import shares: where relative file names are found, and where
// warnings and approximations are collected.
#pragma once

#include <filesystem>
#include <string>

#include "nearfar/scene/import_diagnostics.h"
#include "nearfar/scene/pbrt/pbrt_params.h"

namespace nearfar::pbrt {

struct ImportContext {
  std::filesystem::path base_dir;  // the directory of the main scene file
  ImportDiagnostics diagnostics;

  // pbrt resolves a relative name against `base_dir`; when no such file exists, the file that
  // names it (`including_file`) is tried next (not pbrt's rule, but harmless). A name found
  // nowhere comes back as `base_dir / name`, so that messages say where pbrt looks.
  std::filesystem::path resolve(const std::string& name, const std::string& including_file) const;
  // One warning per parameter of `p` nobody read.
  void report_unused(const ParamList& p);
};

// Image formats nearfar reads (by extension, ignoring case and a trailing .xz).
bool supported_image(const std::filesystem::path& p);
std::string lowercase(std::string s);

}  // namespace nearfar::pbrt
