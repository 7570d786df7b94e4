#include "tests/fuzz/fuzz_support.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <system_error>

#include "nearfar/util/memory_budget.h"

namespace nearfar::fuzz {
namespace {

struct DataDir {
  std::filesystem::path path;
  DataDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "nearfar_fuzz_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("fuzz: cannot create " + pattern);
    path = pattern;
    std::filesystem::copy(NEARFAR_FUZZ_DATA_DIR, path, std::filesystem::copy_options::recursive);
  }
  ~DataDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

const std::filesystem::path& data_dir() {
  // A function-local static: destroyed (and the directory removed) at normal exit. libFuzzer
  // exits through exit() after a run, and _exit() after a crash, which leaves the directory for
  // inspection.
  static const DataDir dir;
  return dir.path;
}

void limit_memory_budget() {
  static const bool once = (::setenv(kMemoryBudgetVariable, kFuzzMemoryBudgetGb, /*overwrite=*/0), true);
  (void)once;
}

std::filesystem::path write_input(const uint8_t* data, size_t size, const std::string& name) {
  const std::filesystem::path p = data_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  if (!out) throw std::runtime_error("fuzz: cannot write " + p.string());
  return p;
}

}  // namespace nearfar::fuzz
