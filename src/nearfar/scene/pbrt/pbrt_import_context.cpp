#include "nearfar/scene/pbrt/pbrt_import_context.h"

#include <cctype>
#include <set>

#include "nearfar/util/file.h"

namespace nearfar::pbrt {

std::filesystem::path ImportContext::resolve(const std::string& name, const std::string& including_file) const {
  const std::filesystem::path p(name);
  if (p.is_absolute()) return p;
  const std::filesystem::path main = base_dir / p;
  if (std::filesystem::exists(main)) return main;
  const std::filesystem::path local = std::filesystem::path(including_file).parent_path() / p;
  if (!including_file.empty() && std::filesystem::exists(local)) return local;
  return main;
}

void ImportContext::report_unused(const ParamList& p) {
  for (const auto& m : p.unused_messages()) diagnostics.warn(m);
}

bool supported_image(const std::filesystem::path& p) {
  static const std::set<std::string> exts = {".exr", ".pfm", ".png", ".tga", ".jpg", ".jpeg", ".bmp"};
  return exts.count(extension_without_xz(p)) > 0;
}

std::string lowercase(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace nearfar::pbrt
