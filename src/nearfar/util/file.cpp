#include "nearfar/util/file.h"

#include <lzma.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "nearfar/util/error.h"
#include "nearfar/util/file_trail.h"
#include "nearfar/util/memory_budget.h"

namespace nearfar {
namespace {

std::string decompress_xz(const std::string& packed, const std::filesystem::path& path) {
  lzma_stream stream = LZMA_STREAM_INIT;
  if (lzma_stream_decoder(&stream, UINT64_MAX, LZMA_CONCATENATED) != LZMA_OK)
    throw Error(SourceLocation{path.string()}, "could not start the xz decoder");
  // The decoder's state is freed on every way out, the budget's Error included (LeakSanitizer
  // found the early return leaking it).
  struct EndStream {
    lzma_stream* s;
    ~EndStream() { lzma_end(s); }
  } end_stream{&stream};
  std::string out;
  out.resize(std::max<size_t>(packed.size() * 4, 1 << 16));
  stream.next_in = reinterpret_cast<const uint8_t*>(packed.data());
  stream.avail_in = packed.size();
  size_t produced = 0;
  lzma_ret ret = LZMA_OK;
  while (true) {
    if (produced == out.size()) {
      // An xz bomb (a small file that decompresses to more than any input should) is refused
      // before the buffer grows past the budget.
      check_memory(double(out.size()) * 2, SourceLocation{path.string()}, "decompressing this xz file");
      out.resize(out.size() * 2);
    }
    stream.next_out = reinterpret_cast<uint8_t*>(out.data()) + produced;
    stream.avail_out = out.size() - produced;
    ret = lzma_code(&stream, LZMA_FINISH);
    produced = out.size() - stream.avail_out;
    if (ret == LZMA_STREAM_END) break;
    if (ret != LZMA_OK && ret != LZMA_BUF_ERROR) break;
    if (ret == LZMA_BUF_ERROR && stream.avail_in == 0 && stream.avail_out != 0) break;
  }
  if (ret != LZMA_STREAM_END)
    throw Error(SourceLocation{path.string()},
                concat("not a valid or complete xz file (liblzma error ", int(ret), ")"));
  out.resize(produced);
  return out;
}

}  // namespace

std::string read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(SourceLocation{path.string()}, "cannot open file (missing or unreadable)");
  note_file_read(path);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(SourceLocation{path.string()}, "error while reading file");
  if (path.extension() == ".xz") return decompress_xz(bytes, path);
  return bytes;
}

std::string extension_without_xz(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  if (p.extension() == ".xz") p = p.stem();
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::filesystem::path resolve_path(const std::filesystem::path& base_dir,
                                   const std::filesystem::path& path) {
  if (path.is_absolute() || base_dir.empty()) return path;
  return base_dir / path;
}

}  // namespace nearfar
