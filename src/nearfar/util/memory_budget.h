// How much memory one input may make nearfar allocate: images (film and AOVs with the integrator's
// per-pixel arrays), textures and environment maps (by their header dimensions, before decoding),
// decompressed .xz files, and mesh counts that a file's size cannot back. Inputs above the budget
// are refused before anything is allocated, with a message that says the limit and how to raise it.
//
// The budget is the environment variable NEARFAR_MAX_MEMORY_GB (GB = 1e9 bytes, a positive
// number) when set, else 3/4 of the machine's physical memory. `nearfar render|info|convert
// --max-memory GB` sets that variable for its own process; from Python set
// os.environ["NEARFAR_MAX_MEMORY_GB"] before loading or rendering. The environment is read on
// every call (nothing is cached), so it is thread-safe as long as nobody changes the variable
// while another thread loads.
#pragma once

#include <cstddef>
#include <string>

#include "nearfar/util/error.h"

namespace nearfar {

inline constexpr const char* kMemoryBudgetVariable = "NEARFAR_MAX_MEMORY_GB";

// The budget in bytes. Throws Error when NEARFAR_MAX_MEMORY_GB is set but not a positive number.
double memory_budget_bytes();
// Physical memory in bytes (sysconf), 0 when unknown.
double physical_memory_bytes();
// "the memory limit is 17.2 GB (3/4 of the machine's 23.0 GB); raise it with --max-memory GB or
// NEARFAR_MAX_MEMORY_GB=GB", or "(set by --max-memory or NEARFAR_MAX_MEMORY_GB)" when the variable is set.
std::string memory_budget_hint();
// Throws Error(where, "<what> would need X GB, more than <hint>") when bytes > the budget.
void check_memory(double bytes, const SourceLocation& where, const std::string& what);

}  // namespace nearfar
