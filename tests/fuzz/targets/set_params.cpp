// Fuzz target: the CLI's --set key=value parsing and the integrator's checked reading of the
// result. The first byte picks the integrator (by index into the registry, modulo its size); the
// rest is split at newlines into the --set assignments, as the CLI receives them; then
// make_integrator reads and checks them (types, ranges, unknown keys with a hint).
#include <algorithm>
#include <string>
#include <vector>

#include "nearfar/integrators/registry.h"
#include "nearfar/util/params.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::vector<nearfar::IntegratorEntry> integrators = nearfar::list_integrators();
  if (size == 0) return 0;
  const std::string name = integrators[data[0] % integrators.size()].name;
  std::vector<std::string> assignments;
  const std::string rest = nearfar::fuzz::as_string(data + 1, size - 1);
  for (size_t start = 0; start <= rest.size();) {
    const size_t end = std::min(rest.find('\n', start), rest.size());
    assignments.push_back(rest.substr(start, end - start));
    start = end + 1;
  }
  return nearfar::fuzz::expect_error_or_success([&] {
    const nearfar::Json params = nearfar::parse_key_values(assignments);
    nearfar::make_integrator(name, params, "--set");
  });
}
