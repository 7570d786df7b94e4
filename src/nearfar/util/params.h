// A typed, checked reader of one JSON object of parameters.
//
// Every get_*() records the key as known; check_unused() then fails on the first key the reader
// never asked for, naming its line and the closest known key ("did you mean ..."). Values of the
// wrong type or out of range fail at their line. Not thread-safe; one reader per object.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "nearfar/math/vec.h"
#include "nearfar/util/json.h"

namespace nearfar {

class Params {
 public:
  // `object` must outlive the reader. `context` names the object in messages ("camera").
  Params(const Json& object, std::string file, std::string context);

  bool has(const std::string& key) const;
  float get_float(const std::string& key, float default_value);
  float get_float(const std::string& key, float default_value, float min, float max);
  int get_int(const std::string& key, int default_value, int min, int max);
  bool get_bool(const std::string& key, bool default_value);
  std::string get_string(const std::string& key, const std::string& default_value);
  // A string that must be one of `choices`.
  std::string get_choice(const std::string& key, const std::string& default_value,
                         const std::vector<std::string>& choices);
  Vec3f get_vec3(const std::string& key, Vec3f default_value);
  // A colour: [r, g, b] or one number for grey; components must be >= 0.
  Rgb get_rgb(const std::string& key, Rgb default_value);
  std::vector<float> get_floats(const std::string& key, size_t count);  // exactly `count`
  std::vector<float> get_floats(const std::string& key);                // any length
  std::vector<uint32_t> get_indices(const std::string& key);
  // Required variants: fail when the key is absent.
  float require_float(const std::string& key);
  Vec3f require_vec3(const std::string& key);
  std::string require_string(const std::string& key);
  // The raw value (marks the key used); nullptr when absent.
  const Json* get_json(const std::string& key);
  // A reader of the nested object `key` (must be an object), or nullopt when absent.
  std::optional<Params> child(const std::string& key);

  void check_unused() const;
  [[noreturn]] void fail_at(const std::string& key, const std::string& message) const;
  SourceLocation where(const std::string& key) const;
  SourceLocation where() const;
  const std::string& file() const { return file_; }
  const std::string& context() const { return context_; }
  const Json& json() const { return *object_; }
  const std::set<std::string>& known_keys() const { return known_; }

 private:
  const Json* find(const std::string& key);  // marks known
  float number(const Json& v, const std::string& key) const;

  const Json* object_;
  std::string file_, context_;
  std::set<std::string> known_;
};

// Levenshtein distance, for "did you mean" hints.
size_t edit_distance(const std::string& a, const std::string& b);
// The closest of `candidates` to `word`, or "" when none is close (distance > max(2, len/3)).
std::string closest_match(const std::string& word, const std::set<std::string>& candidates);

// Parses "key=value" strings (the CLI's --set) into a JSON object; each value is read as JSON
// when it parses (numbers, booleans, arrays), else as a string. Fails on a missing '=' and on a key
// with a control character (the hidden location keys of json.h start with one).
Json parse_key_values(const std::vector<std::string>& assignments);

}  // namespace nearfar
