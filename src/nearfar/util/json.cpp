#include "nearfar/util/json.h"

#include <iterator>
#include <vector>

namespace nearfar {
namespace {

// An input iterator over the text that counts the newlines it has consumed, so that the parser
// callback knows the current line.
class LineCountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  LineCountingIterator(const char* p, int* line) : p_(p), line_(line) {}
  reference operator*() const { return *p_; }
  LineCountingIterator& operator++() {
    if (*p_ == '\n') ++*line_;
    ++p_;
    return *this;
  }
  LineCountingIterator operator++(int) { auto old = *this; ++*this; return old; }
  bool operator==(const LineCountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const LineCountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  int* line_;
};

SourceLocation location_of_byte(const std::string& text, size_t byte, const std::string& file) {
  SourceLocation loc{file, 1, 1};
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') { ++loc.line; loc.column = 1; } else { ++loc.column; }
  }
  return loc;
}

}  // namespace

Json parse_json(const std::string& text, const std::string& file_name) {
  int line = 1;
  struct Frame { int line; Json lines = Json::object(); };
  std::vector<Frame> frames;
  auto callback = [&](int /*depth*/, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        frames.push_back(Frame{line});
        break;
      case Json::parse_event_t::key:
        if (parsed == kLinesKey || parsed == kObjectLineKey)
          throw Error(SourceLocation{file_name, line},
                      concat("the key ", json_text(parsed), " is reserved (nearfar's line numbers)"));
        if (!frames.empty()) frames.back().lines[parsed.get<std::string>()] = line;
        break;
      case Json::parse_event_t::object_end:
        if (!frames.empty()) {
          parsed[kLinesKey] = std::move(frames.back().lines);
          parsed[kObjectLineKey] = frames.back().line;
          frames.pop_back();
        }
        break;
      default:
        break;
    }
    return true;
  };
  try {
    LineCountingIterator begin(text.data(), &line), end(text.data() + text.size(), &line);
    return Json::parse(begin, end, callback, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's message starts "[json.exception.parse_error.101] parse error at line 1, ..."
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    const size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    throw Error(location_of_byte(text, byte, file_name), "malformed JSON: " + what);
  } catch (const Json::exception& e) {
    // Other parser failures (a number that overflows, say) carry no position; name the line
    // the parser had reached.
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    throw Error(SourceLocation{file_name, line}, "invalid JSON: " + what);
  }
}

SourceLocation location_of(const Json& object, const std::string& key, const std::string& file) {
  if (object.is_object()) {
    auto lines = object.find(kLinesKey);
    if (lines != object.end() && lines->is_object()) {
      auto it = lines->find(key);
      if (it != lines->end() && it->is_number_integer()) return SourceLocation{file, it->get<int>()};
    }
  }
  return location_of(object, file);
}

SourceLocation location_of(const Json& object, const std::string& file) {
  if (object.is_object()) {
    auto it = object.find(kObjectLineKey);
    if (it != object.end() && it->is_number_integer()) return SourceLocation{file, it->get<int>()};
  }
  return SourceLocation{file};
}

Json strip_locations(const Json& value) {
  if (value.is_object()) {
    Json out = Json::object();
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (it.key() == kLinesKey || it.key() == kObjectLineKey) continue;
      out[it.key()] = strip_locations(it.value());
    }
    return out;
  }
  if (value.is_array()) {
    Json out = Json::array();
    for (const auto& v : value) out.push_back(strip_locations(v));
    return out;
  }
  return value;
}

std::string json_text(const Json& value) {
  return value.dump(-1, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

std::string json_type_name(const Json& value) {
  if (value.is_number()) return "number";
  return value.type_name();
}

}  // namespace nearfar
