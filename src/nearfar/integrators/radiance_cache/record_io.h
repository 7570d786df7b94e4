// FarFieldRecord (far_field.h) as bytes: what a distributed render broadcasts to its workers once
// the record fits are done (phases.h). Every field is written, in declaration order; a field
// added to FarFieldRecord must be added here too (and to record_io_test.cpp, which compares every
// field after a round trip), with kFarFieldRecordFormat raised.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "nearfar/integrators/radiance_cache/far_field.h"

namespace nearfar {

inline constexpr uint32_t kFarFieldRecordFormat = 4;  // 2: the gradient (far_gradient.h); 3: the maps' coverage; 4: relative_error

std::string encode_far_field_records(const std::vector<FarFieldRecord>& records);
// Throws Error naming `what` for a blob of another kind, version or byte order, or truncated.
std::vector<FarFieldRecord> decode_far_field_records(std::string_view bytes, const std::string& what);

}  // namespace nearfar
