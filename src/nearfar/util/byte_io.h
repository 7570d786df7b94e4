// Plain binary encoding for the data a distributed render ships between processes (records,
// shading points): values are appended in the host's byte order and read back in the same order.
// Every blob starts with a 4-character tag, a format version and a byte-order mark, so that a blob
// of the wrong kind, version or byte order fails with a clear Error instead of garbage.
// Readers check every length against what is left and throw Error naming `what` and the offset.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "nearfar/util/error.h"

namespace nearfar {

class ByteWriter {
 public:
  ByteWriter(const char tag[4], uint32_t version) {
    out_.append(tag, 4);
    put(version);
    put(kByteOrderMark);
  }
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(uint64_t(values.size()));
    if (!values.empty()) out_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  std::string take() { return std::move(out_); }

  static constexpr uint32_t kByteOrderMark = 0x01020304u;

 private:
  std::string out_;
};

class ByteReader {
 public:
  // Checks the tag, the version and the byte order.
  ByteReader(std::string_view bytes, const char tag[4], uint32_t version, std::string what)
      : bytes_(bytes), what_(std::move(what)) {
    if (bytes_.size() < 12 || std::memcmp(bytes_.data(), tag, 4) != 0)
      throw Error(concat(what_, ": not a '", std::string(tag, 4), "' blob (", bytes_.size(), " bytes)"));
    pos_ = 4;
    const auto v = get<uint32_t>();
    if (v != version) throw Error(concat(what_, ": format version ", v, ", expected ", version));
    if (get<uint32_t>() != ByteWriter::kByteOrderMark)
      throw Error(concat(what_, ": written on a machine of the other byte order"));
  }
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<uint64_t>();
    if (n > (bytes_.size() - pos_) / sizeof(T))
      throw Error(concat(what_, ": a list of ", n, " entries at byte ", pos_, " runs past the end (",
                         bytes_.size(), " bytes)"));
    std::vector<T> values(n);
    if (n) std::memcpy(values.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return values;
  }
  // Throws unless every byte was read.
  void finish() const {
    if (pos_ != bytes_.size())
      throw Error(concat(what_, ": ", bytes_.size() - pos_, " unexpected byte(s) after the data at byte ", pos_));
  }

 private:
  void need(size_t n) const {
    if (bytes_.size() - pos_ < n)
      throw Error(concat(what_, ": truncated at byte ", pos_, " (", bytes_.size(), " bytes, ", n, " more needed)"));
  }
  std::string_view bytes_;
  size_t pos_ = 0;
  std::string what_;
};

}  // namespace nearfar
