// IrradianceRecord (record.h) as bytes: what each priming pass of a distributed render sends to
// the pass barrier and on to every worker (phases.h). Every field is written, in declaration
// order; a field added to IrradianceRecord must be added here too (and to record_io_test.cpp,
// which compares every field after a round trip), with kIrradianceRecordFormat raised.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "nearfar/integrators/irradiance_cache/record.h"

namespace nearfar {

inline constexpr uint32_t kIrradianceRecordFormat = 1;

std::string encode_irradiance_records(const std::vector<IrradianceRecord>& records);
// Throws Error naming `what` for a blob of another kind, version or byte order, or truncated.
std::vector<IrradianceRecord> decode_irradiance_records(std::string_view bytes, const std::string& what);

}  // namespace nearfar
