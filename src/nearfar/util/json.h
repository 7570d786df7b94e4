// JSON documents that remember where each value came from.
//
// parse_json() returns an nlohmann::json in which every object carries a hidden member
// kLinesKey = {"key": line, ...} (and kObjectLineKey: the line of its opening brace) so that later
// checks can name the line of a bad value. Malformed JSON throws Error with file, line and column,
// and so does a file that uses one of the two hidden names as a key. location_of() reads the
// hidden members only when they have the types parse_json gives them, so an object from
// elsewhere that happens to use those names gets no location rather than an exception.
// Objects built in code (Python dicts) have no hidden members; locations then name only the file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "nearfar/util/error.h"

namespace nearfar {

using Json = nlohmann::json;

inline constexpr const char* kLinesKey = "\x01lines";
inline constexpr const char* kObjectLineKey = "\x01line";

Json parse_json(const std::string& text, const std::string& file_name);

// Where `key` of `object` was written (the object's own line when the key has none recorded).
SourceLocation location_of(const Json& object, const std::string& key, const std::string& file);
SourceLocation location_of(const Json& object, const std::string& file);

// A copy without the hidden location members, for printing or writing back to disk.
Json strip_locations(const Json& value);

// A value as compact JSON text, for error messages. Never throws: bytes that are not UTF-8 (a
// --set value or a Python string can hold any) come out as U+FFFD, where dump() would throw.
std::string json_text(const Json& value);

// Type name of a JSON value for error messages: "number", "string", "array", ...
std::string json_type_name(const Json& value);

}  // namespace nearfar
