#include "nearfar/image/jpeg_check.h"

#include <gtest/gtest.h>

#include <string>

namespace nearfar {
namespace {

const SourceLocation kWhere{"x.jpg"};

// SOI, one DHT segment holding one table of class/id `tc_th` with `counts`, then EOI.
std::string jpeg_with_table(unsigned tc_th, const std::string& counts, size_t symbols_written) {
  std::string table = std::string(1, char(tc_th)) + counts + std::string(symbols_written, '\x01');
  const size_t length = table.size() + 2;
  return std::string("\xFF\xD8\xFF\xC4", 4) + char(length >> 8) + char(length & 0xFF) + table +
         std::string("\xFF\xD9", 2);
}

std::string counts_adding_to(size_t total) {  // 16 counts, as even as possible
  std::string counts(16, '\0');
  for (size_t i = 0; i < 16; ++i) counts[i] = char(total / 16 + (i < total % 16));
  return counts;
}

TEST(JpegCheck, AcceptsTablesOfUpTo256Symbols) {
  EXPECT_NO_THROW(check_jpeg_huffman_tables(jpeg_with_table(0x00, counts_adding_to(12), 12), kWhere));
  EXPECT_NO_THROW(check_jpeg_huffman_tables(jpeg_with_table(0x13, counts_adding_to(256), 256), kWhere));
}

TEST(JpegCheck, RejectsMoreThan256Symbols) {
  // 257 symbols: the count that made stb_image v2.27 write size[257] and values[256].
  try {
    check_jpeg_huffman_tables(jpeg_with_table(0x10, counts_adding_to(257), 257), kWhere);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.jpg: malformed JPEG: Huffman table at byte 6 has 257 codes"),
              std::string::npos)
        << e.what();
  }
}

TEST(JpegCheck, RejectsBadClassOrIdAndTablesLongerThanTheirSegment) {
  EXPECT_THROW(check_jpeg_huffman_tables(jpeg_with_table(0x20, counts_adding_to(1), 1), kWhere), Error);
  EXPECT_THROW(check_jpeg_huffman_tables(jpeg_with_table(0x04, counts_adding_to(1), 1), kWhere), Error);
  // Counts announce 10 symbols, the segment holds 9.
  EXPECT_THROW(check_jpeg_huffman_tables(jpeg_with_table(0x00, counts_adding_to(10), 9), kWhere), Error);
}

TEST(JpegCheck, FindsTablesAfterEntropyCodedDataAndIgnoresOtherFormats) {
  // SOI, a scan header, entropy-coded bytes with a stuffed 0xFF00 and a restart marker, then a
  // bad table (as a progressive JPEG defines tables between scans).
  const std::string bad = jpeg_with_table(0x00, counts_adding_to(300), 300).substr(2);
  const std::string file = std::string("\xFF\xD8\xFF\xDA\x00\x02\x12\xFF\x00\x34\xFF\xD0\x56", 13) + bad;
  EXPECT_THROW(check_jpeg_huffman_tables(file, kWhere), Error);
  EXPECT_NO_THROW(check_jpeg_huffman_tables(std::string("\x89PNG\xFF\xC4\x00\x03\x00", 9), kWhere));
  // Fill bytes before SOI: stb_image still decodes the file as a JPEG.
  EXPECT_THROW(check_jpeg_huffman_tables(std::string(40, '\xFF') + jpeg_with_table(0x00, counts_adding_to(300), 300).substr(1), kWhere), Error);
}

}  // namespace
}  // namespace nearfar
