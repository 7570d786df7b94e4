// What every fuzz target shares: the rule for which outcomes are fine, and the fixed directory
// that loaders reading referenced files (a JSON scene naming an OBJ, a pbrt Include, a glTF
// buffer) see.
//
// A target feeds the input bytes to a loader's real entry point. The loader reporting the input
// through nearfar::Error is the expected outcome for a bad input; anything else (a crash, a
// sanitizer report, another exception escaping, an abort, a hang, an unbounded allocation) is a
// finding. The same target sources link either with libFuzzer (NEARFAR_BUILD_FUZZ, clang) or with
// replay_main.cpp, which runs them over the corpora as a ctest test (tests/fuzz/CMakeLists.txt).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "nearfar/util/error.h"

namespace nearfar::fuzz {

// A private per-process copy of tests/fuzz/data (small mesh, image and buffer files the corpora
// refer to by relative name), made on first use under the system temp directory and removed at
// exit. Inputs that must be files are written here too, so a target never writes into the source
// tree and concurrent fuzzing processes never share a file.
const std::filesystem::path& data_dir();

// Writes the input to data_dir() / name (replacing the previous input of that name) and returns
// the path.
std::filesystem::path write_input(const uint8_t* data, size_t size, const std::string& name);

inline std::string as_string(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// nearfar's memory budget for one input (util/memory_budget.h) in GB, set for the targets'
// process unless NEARFAR_MAX_MEMORY_GB is already set: below libFuzzer's malloc limit (run.sh:
// 2 GB), so that an input the budget should refuse is refused, and an allocation above the limit
// is a finding (a size that escaped the budget) rather than the budget's default of 3/4 of RAM.
inline constexpr const char* kFuzzMemoryBudgetGb = "1";
void limit_memory_budget();

// Runs `load`; a nearfar::Error is the loader rejecting the input, which is fine. Any other
// exception escapes, and libFuzzer (or replay_main) reports it as a crash.
template <typename F>
int expect_error_or_success(F&& load) {
  limit_memory_budget();
  try {
    load();
  } catch (const nearfar::Error&) {
  }
  return 0;
}

}  // namespace nearfar::fuzz

// The libFuzzer entry point each target defines.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
