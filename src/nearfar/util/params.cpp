#include "nearfar/util/params.h"

#include <algorithm>
#include <cmath>

namespace nearfar {

Params::Params(const Json& object, std::string file, std::string context)
    : object_(&object), file_(std::move(file)), context_(std::move(context)) {
  if (!object.is_object())
    throw Error(location_of(object, file_), concat("'", context_, "' must be a JSON object, got ",
                                                   json_type_name(object)));
}

const Json* Params::find(const std::string& key) {
  known_.insert(key);
  auto it = object_->find(key);
  return it == object_->end() ? nullptr : &*it;
}

bool Params::has(const std::string& key) const { return object_->contains(key); }

SourceLocation Params::where(const std::string& key) const {
  return location_of(*object_, key, file_);
}
SourceLocation Params::where() const { return location_of(*object_, file_); }

void Params::fail_at(const std::string& key, const std::string& message) const {
  throw Error(where(key), concat(context_, ".", key, ": ", message));
}

float Params::number(const Json& v, const std::string& key) const {
  if (!v.is_number()) fail_at(key, concat("expected a number, got ", json_type_name(v)));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail_at(key, "expected a finite number");
  return float(d);
}

float Params::get_float(const std::string& key, float default_value) {
  const Json* v = find(key);
  return v ? number(*v, key) : default_value;
}

float Params::get_float(const std::string& key, float default_value, float min, float max) {
  const float f = get_float(key, default_value);
  if (f < min || f > max) fail_at(key, concat("expected a value in [", min, ", ", max, "], got ", f));
  return f;
}

int Params::get_int(const std::string& key, int default_value, int min, int max) {
  const Json* v = find(key);
  if (!v) return default_value;
  if (!v->is_number_integer() && !(v->is_number_float() && std::floor(v->get<double>()) == v->get<double>()))
    fail_at(key, concat("expected an integer, got ", json_text(*v)));
  const double d = v->get<double>();
  if (d < min || d > max) fail_at(key, concat("expected an integer in [", min, ", ", max, "], got ", json_text(*v)));
  return int(d);
}

bool Params::get_bool(const std::string& key, bool default_value) {
  const Json* v = find(key);
  if (!v) return default_value;
  if (!v->is_boolean()) fail_at(key, concat("expected true or false, got ", json_text(*v)));
  return v->get<bool>();
}

std::string Params::get_string(const std::string& key, const std::string& default_value) {
  const Json* v = find(key);
  if (!v) return default_value;
  if (!v->is_string()) fail_at(key, concat("expected a string, got ", json_type_name(*v)));
  return v->get<std::string>();
}

std::string Params::get_choice(const std::string& key, const std::string& default_value,
                               const std::vector<std::string>& choices) {
  const std::string s = get_string(key, default_value);
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    fail_at(key, concat("unknown value '", s, "'; expected one of: ", list));
  }
  return s;
}

std::vector<float> Params::get_floats(const std::string& key) {
  const Json* v = find(key);
  if (!v) return {};
  if (!v->is_array()) fail_at(key, concat("expected an array of numbers, got ", json_type_name(*v)));
  std::vector<float> out;
  out.reserve(v->size());
  for (const auto& e : *v) out.push_back(number(e, key));
  return out;
}

std::vector<float> Params::get_floats(const std::string& key, size_t count) {
  std::vector<float> out = get_floats(key);
  if (out.size() != count)
    fail_at(key, concat("expected ", count, " numbers, got ", out.size()));
  return out;
}

std::vector<uint32_t> Params::get_indices(const std::string& key) {
  const Json* v = find(key);
  if (!v) return {};
  if (!v->is_array()) fail_at(key, "expected an array of non-negative integers");
  std::vector<uint32_t> out;
  out.reserve(v->size());
  for (const auto& e : *v) {
    if (!e.is_number_integer() || e.get<int64_t>() < 0 || e.get<int64_t>() > int64_t(UINT32_MAX))
      fail_at(key, concat("expected non-negative integers, got ", json_text(e)));
    out.push_back(uint32_t(e.get<int64_t>()));
  }
  return out;
}

Vec3f Params::get_vec3(const std::string& key, Vec3f default_value) {
  if (!has(key)) { known_.insert(key); return default_value; }
  auto f = get_floats(key, 3);
  return {f[0], f[1], f[2]};
}

Rgb Params::get_rgb(const std::string& key, Rgb default_value) {
  const Json* v = find(key);
  if (!v) return default_value;
  Rgb c;
  if (v->is_number()) {
    c = Rgb(number(*v, key));
  } else {
    auto f = get_floats(key, 3);
    c = {f[0], f[1], f[2]};
  }
  if (c.x < 0 || c.y < 0 || c.z < 0) fail_at(key, "colour components must be >= 0");
  return c;
}

float Params::require_float(const std::string& key) {
  if (!has(key)) fail_at(key, "required number is missing");
  return get_float(key, 0);
}
Vec3f Params::require_vec3(const std::string& key) {
  if (!has(key)) fail_at(key, "required [x, y, z] is missing");
  return get_vec3(key, {});
}
std::string Params::require_string(const std::string& key) {
  if (!has(key)) fail_at(key, "required string is missing");
  return get_string(key, "");
}

const Json* Params::get_json(const std::string& key) { return find(key); }

std::optional<Params> Params::child(const std::string& key) {
  const Json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_object()) fail_at(key, concat("expected an object, got ", json_type_name(*v)));
  return Params(*v, file_, context_ + "." + key);
}

void Params::check_unused() const {
  for (auto it = object_->begin(); it != object_->end(); ++it) {
    const std::string& key = it.key();
    if (key == kLinesKey || key == kObjectLineKey || known_.count(key)) continue;
    std::string message = concat("unknown parameter '", key, "' in ", context_);
    const std::string hint = closest_match(key, known_);
    if (!hint.empty()) message += concat(" (did you mean '", hint, "'?)");
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    if (!list.empty()) message += concat("; known: ", list);
    throw Error(where(key), message);
  }
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string closest_match(const std::string& word, const std::set<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_distance) { best_distance = d; best = c; }
  }
  return best;
}

Json parse_key_values(const std::vector<std::string>& assignments) {
  Json out = Json::object();
  for (const auto& a : assignments) {
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(concat("--set: expected key=value, got '", a, "'"));
    const std::string key = a.substr(0, eq), value = a.substr(eq + 1);
    // No parameter name has a control character; the two hidden location keys start with one.
    if (std::any_of(key.begin(), key.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
      throw Error(concat("--set: the key ", json_text(Json(key)), " has a control character"));
    Json parsed = Json::parse(value, nullptr, /*allow_exceptions=*/false);
    out[key] = parsed.is_discarded() ? Json(value) : parsed;
  }
  return out;
}

}  // namespace nearfar
