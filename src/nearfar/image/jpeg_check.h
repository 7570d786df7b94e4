// A check of a JPEG file's Huffman tables before stb_image decodes it.
//
// stb_image v2.27 (Debian 12's libstb) trusts the 16 code-length counts of a DHT segment: a table
// whose counts add up to more than 256 symbols makes it write past its 257-entry size and
// 256-entry value arrays (found by the ldr fuzz target; stb 2.28 rejects it). Every DHT segment
// of the file is checked here, wherever it is (progressive JPEGs define tables between scans).
#pragma once

#include <string>

#include "nearfar/util/error.h"

namespace nearfar {

// Does nothing unless `bytes` starts with a JPEG SOI marker (FF D8, with any number of fill 0xFF
// before it, as stb_image accepts). Throws Error at `where`
// naming the byte offset for a DHT segment whose table class or id is out of range, whose table
// has more than 256 symbols, or whose tables do not fit its length or the file.
void check_jpeg_huffman_tables(const std::string& bytes, const SourceLocation& where);

}  // namespace nearfar
