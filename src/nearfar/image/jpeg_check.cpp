#include "nearfar/image/jpeg_check.h"

#include <cstddef>

namespace nearfar {
namespace {

constexpr unsigned kDht = 0xC4, kSoi = 0xD8, kEoi = 0xD9;

bool is_standalone(unsigned marker) {  // markers without a length: TEM, RST0-7, SOI, EOI
  return marker == 0x01 || (marker >= 0xD0 && marker <= kEoi);
}

// The tables of the DHT segment whose payload (after the two length bytes) is [begin, end).
void check_dht(const std::string& bytes, size_t begin, size_t end, const SourceLocation& where) {
  const auto byte = [&](size_t i) { return unsigned(static_cast<unsigned char>(bytes[i])); };
  size_t pos = begin;
  while (pos < end) {
    if (end - pos < 17)
      fail(where, "malformed JPEG: the Huffman table at byte ", pos, " is cut off by its segment's end");
    const unsigned table_class = byte(pos) >> 4, id = byte(pos) & 15;
    if (table_class > 1 || id > 3)
      fail(where, "malformed JPEG: Huffman table at byte ", pos, " has class ", table_class, " and id ",
           id, " (expected class 0 or 1, id 0 to 3)");
    size_t symbols = 0;
    for (size_t i = 1; i <= 16; ++i) symbols += byte(pos + i);
    if (symbols > 256)
      fail(where, "malformed JPEG: Huffman table at byte ", pos, " has ", symbols,
           " codes (at most 256)");
    if (end - pos - 17 < symbols)
      fail(where, "malformed JPEG: the Huffman table at byte ", pos, " has ", symbols,
           " symbols; its segment holds ", end - pos - 17);
    pos += 17 + symbols;
  }
}

}  // namespace

void check_jpeg_huffman_tables(const std::string& bytes, const SourceLocation& where) {
  const auto byte = [&](size_t i) { return unsigned(static_cast<unsigned char>(bytes[i])); };
  // stb_image takes a file for a JPEG when it starts with 0xFF, any number of fill 0xFF, then SOI.
  if (bytes.empty() || byte(0) != 0xFF) return;
  size_t soi = 1;
  while (soi < bytes.size() && byte(soi) == 0xFF) ++soi;
  if (soi >= bytes.size() || byte(soi) != kSoi) return;
  // A marker is 0xFF (any number of fill 0xFF) then a byte other than 0x00; inside entropy-coded
  // data 0xFF is always followed by 0x00 (a stuffed byte) or a restart marker, so scanning for
  // markers byte by byte finds every segment stb_image reads, and segments are skipped whole.
  size_t pos = soi + 1;
  while (pos + 1 < bytes.size()) {
    if (byte(pos) != 0xFF) { ++pos; continue; }
    size_t m = pos + 1;
    while (m < bytes.size() && byte(m) == 0xFF) ++m;
    if (m >= bytes.size()) return;
    const unsigned marker = byte(m);
    if (marker == 0x00 || is_standalone(marker)) {
      if (marker == kEoi) return;
      pos = m + 1;
      continue;
    }
    if (m + 2 >= bytes.size()) return;  // truncated: stb_image reports it
    const size_t length = size_t(byte(m + 1)) << 8 | byte(m + 2);  // includes its two bytes
    if (length < 2) return;                                         // stb_image rejects it
    const size_t payload = m + 3, end = m + 1 + length;
    if (marker == kDht) {
      if (end > bytes.size())
        fail(where, "truncated JPEG: the Huffman table segment at byte ", m - 1, " claims ", length,
             " bytes, the file has ", bytes.size() - m - 1, " left");
      check_dht(bytes, payload, end, where);
    }
    pos = end;
  }
}

}  // namespace nearfar
