#include "nearfar/util/memory_budget.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace nearfar {
namespace {

std::string gigabytes(double bytes) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1f GB", bytes / 1e9);
  return s;
}

// The variable's value in bytes; 0 when unset.
double variable_bytes() {
  const char* text = std::getenv(kMemoryBudgetVariable);
  if (!text || !*text) return 0;
  char* end = nullptr;
  const double gb = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(gb) || !(gb > 0))
    throw Error(concat(kMemoryBudgetVariable, "=", text, ": expected a positive number of GB (1e9 bytes)"));
  return gb * 1e9;
}

}  // namespace

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
}

double memory_budget_bytes() {
  if (const double set = variable_bytes(); set > 0) return set;
  const double physical = physical_memory_bytes();
  // Unknown RAM: a budget that refuses only the absurd (16 GB).
  return physical > 0 ? 0.75 * physical : 16e9;
}

std::string memory_budget_hint() {
  const double budget = memory_budget_bytes();
  const std::string source = variable_bytes() > 0
      ? concat("set by --max-memory or ", kMemoryBudgetVariable)
      : physical_memory_bytes() > 0 ? concat("3/4 of the machine's ", gigabytes(physical_memory_bytes()))
                                    : "the default when the machine's memory is unknown";
  return concat("the memory limit of ", gigabytes(budget), " (", source, "); raise it with --max-memory GB or ",
                kMemoryBudgetVariable, "=GB");
}

void check_memory(double bytes, const SourceLocation& where, const std::string& what) {
  if (bytes <= memory_budget_bytes()) return;
  throw Error(where, concat(what, " would need ", gigabytes(bytes), ", more than ", memory_budget_hint()));
}

}  // namespace nearfar
