// Mesh loading and BVH build times on a generated displaced grid.
//
//   nearfar_bench_load [--triangles N] [--reps R] [--dir DIR] [--keep PATH] [--xz-preset P]
//                      [--json OUT]
//
// Generates a displaced grid of 2:1 quads (default 1000 x 500 quads = 1,000,000 triangles) with
// analytic per-vertex normals, writes it as binary PLY, ASCII PLY, OBJ (v + vn, "f a//a ..."),
// the same OBJ xz-compressed (.obj.xz, liblzma preset --xz-preset, default 6 as the xz tool) and
// an OBJ with texture coordinates (v + vt + vn, "f a/a/a ...") into DIR (default: a fresh folder
// under the system temp dir, removed at the end), then times nearfar::load_mesh for each file,
// its steps one by one (read and decompress, the OBJ text check, parse, validate_mesh), and the
// Embree BVH build (nearfar::EmbreeScene construction) on the loaded mesh, --reps times each
// (default 3); reports the best and the median.
// --keep PATH also writes the binary PLY to PATH (kept), for a benchmark scene.
#include <CLI/CLI.hpp>
#include <lzma.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bench_main.h"
#include "json_report.h"
#include "nearfar/accel/embree_scene.h"
#include "nearfar/scene/loaders/mesh_loader.h"
#include "nearfar/scene/loaders/mesh_validate.h"
#include "nearfar/scene/loaders/obj_check.h"
#include "nearfar/scene/loaders/obj_loader.h"
#include "nearfar/scene/loaders/ply_loader.h"
#include "nearfar/scene/mesh.h"
#include "nearfar/util/error.h"
#include "nearfar/util/file.h"
#include "nearfar/util/json.h"
#include "nearfar/util/timing.h"

namespace nearfar {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  size_t triangles = 1000000;
  int reps = 3;
  std::string dir, keep, json;
  uint32_t xz_preset = 6;
};

void add_options(CLI::App& app, Options& o) {
  app.description("Mesh load and BVH build times on a generated displaced grid.");
  add_number_option(app, "--triangles", o.triangles, "Triangles of the grid (about)", 4);
  add_number_option(app, "--reps", o.reps, "Repetitions of every timing", 1);
  app.add_option("--dir", o.dir, "Folder for the mesh files (default: a temporary one, removed)");
  app.add_option("--keep", o.keep, "Also write the binary PLY here (kept)");
  app.add_option("--xz-preset", o.xz_preset, "liblzma preset of the .obj.xz file")
      ->check(CLI::Range(0u, 9u))
      ->capture_default_str();
  app.add_option("--json", o.json, "Write the results to this JSON file");
}

// --- the mesh ----------------------------------------------------------------------------------

// Height field over x in [-2, 2], z in [-1, 1] (y up), with its gradient for the normals.
float height(float x, float z, float* dx, float* dz) {
  const float a = 0.15f, b = 0.04f;
  *dx = a * 3 * std::cos(3 * x) * std::cos(4 * z) + b * 11 * std::cos(11 * x + 7 * z);
  *dz = -a * 4 * std::sin(3 * x) * std::sin(4 * z) + b * 7 * std::cos(11 * x + 7 * z);
  return a * std::sin(3 * x) * std::cos(4 * z) + b * std::sin(11 * x + 7 * z);
}

TriangleMesh make_grid(int nx, int ny) {
  TriangleMesh m;
  m.positions.reserve(size_t(nx + 1) * (ny + 1));
  m.normals.reserve(size_t(nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const float x = 4.0f * float(i) / float(nx) - 2.0f, z = 2.0f * float(j) / float(ny) - 1.0f;
      float dx, dz;
      const float y = height(x, z, &dx, &dz);
      m.positions.push_back({x, y, z});
      const Vec3f n{-dx, 1.0f, -dz};
      m.normals.push_back(n / length(n));
    }
  auto vid = [&](int i, int j) { return uint32_t(j * (nx + 1) + i); };
  m.indices.reserve(size_t(6) * nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      // Counter-clockwise seen from +y.
      const uint32_t a = vid(i, j), b = vid(i + 1, j), c = vid(i + 1, j + 1), d = vid(i, j + 1);
      m.indices.insert(m.indices.end(), {a, c, b, a, d, c});
    }
  return m;
}

// --- writers -----------------------------------------------------------------------------------

void append_float(std::string& s, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void append_uint(std::string& s, uint32_t v) {
  char buf[16];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

std::string ply_header(const TriangleMesh& m, const char* format) {
  return concat("ply\nformat ", format, " 1.0\ncomment nearfar_bench_load displaced grid\n",
                "element vertex ", m.positions.size(),
                "\nproperty float x\nproperty float y\nproperty float z\n"
                "property float nx\nproperty float ny\nproperty float nz\n"
                "element face ", m.triangle_count(), "\nproperty list uchar int vertex_indices\nend_header\n");
}

std::string binary_ply(const TriangleMesh& m) {
  static_assert(std::endian::native == std::endian::little, "binary_little_endian writer");
  std::string s = ply_header(m, "binary_little_endian");
  const size_t header = s.size();
  s.resize(header + m.positions.size() * 24 + m.triangle_count() * 13);
  char* p = s.data() + header;
  for (size_t i = 0; i < m.positions.size(); ++i) {
    std::memcpy(p, &m.positions[i], 12);
    std::memcpy(p + 12, &m.normals[i], 12);
    p += 24;
  }
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    *p++ = 3;
    std::memcpy(p, &m.indices[3 * t], 12);  // uint32 indices < 2^31: the same bytes as int
    p += 12;
  }
  return s;
}

std::string ascii_ply(const TriangleMesh& m) {
  std::string s = ply_header(m, "ascii");
  s.reserve(m.positions.size() * 64 + m.triangle_count() * 24);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const Vec3f p = m.positions[i], n = m.normals[i];
    for (float v : {p.x, p.y, p.z, n.x, n.y, n.z}) {
      append_float(s, v);
      s += ' ';
    }
    s.back() = '\n';
  }
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    s += '3';
    for (int k = 0; k < 3; ++k) {
      s += ' ';
      append_uint(s, m.indices[3 * t + k]);
    }
    s += '\n';
  }
  return s;
}

// With `texcoords`, also "vt u v" per vertex (the grid's x and z mapped to [0, 1]) and faces
// "f a/a/a ..."; without, faces "f a//a ...".
std::string obj(const TriangleMesh& m, bool texcoords) {
  std::string s = "# nearfar_bench_load displaced grid\n";
  s.reserve(m.positions.size() * (texcoords ? 100 : 70) + m.triangle_count() * (texcoords ? 50 : 40));
  for (const Vec3f& p : m.positions) {
    s += 'v';
    for (float v : {p.x, p.y, p.z}) {
      s += ' ';
      append_float(s, v);
    }
    s += '\n';
  }
  if (texcoords)
    for (const Vec3f& p : m.positions) {
      s += "vt ";
      append_float(s, (p.x + 2.0f) / 4.0f);
      s += ' ';
      append_float(s, (p.z + 1.0f) / 2.0f);
      s += '\n';
    }
  for (const Vec3f& n : m.normals) {
    s += "vn";
    for (float v : {n.x, n.y, n.z}) {
      s += ' ';
      append_float(s, v);
    }
    s += '\n';
  }
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    s += 'f';
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = m.indices[3 * t + k] + 1;
      s += ' ';
      append_uint(s, i);
      s += texcoords ? "/" : "//";
      if (texcoords) {
        append_uint(s, i);
        s += '/';
      }
      append_uint(s, i);
    }
    s += '\n';
  }
  return s;
}

// xz with liblzma's multi-threaded encoder (the output is a standard .xz stream).
std::string xz(const std::string& in, uint32_t preset) {
  lzma_stream strm = LZMA_STREAM_INIT;
  lzma_mt mt{};
  mt.threads = std::max(1u, lzma_cputhreads());
  mt.preset = preset;
  mt.check = LZMA_CHECK_CRC64;
  if (lzma_stream_encoder_mt(&strm, &mt) != LZMA_OK) throw Error("xz: cannot start the encoder");
  std::string out(in.size() / 4 + 65536, '\0');
  strm.next_in = reinterpret_cast<const uint8_t*>(in.data());
  strm.avail_in = in.size();
  size_t done = 0;
  for (;;) {
    strm.next_out = reinterpret_cast<uint8_t*>(out.data()) + done;
    strm.avail_out = out.size() - done;
    const lzma_ret r = lzma_code(&strm, LZMA_FINISH);
    done = out.size() - strm.avail_out;
    if (r == LZMA_STREAM_END) break;
    if (r != LZMA_OK) {
      lzma_end(&strm);
      throw Error(concat("xz: encoder error ", int(r)));
    }
    if (strm.avail_out == 0) out.resize(out.size() * 2);
  }
  lzma_end(&strm);
  out.resize(done);
  return out;
}

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) throw Error(concat("cannot write ", path.string()));
}

// --- timing ------------------------------------------------------------------------------------

struct Timing {
  std::vector<double> runs;
  void measure(const std::function<void()>& fn) {
    const auto start = Clock::now();
    fn();
    runs.push_back(seconds_since(start));
  }
  double best() const { return *std::min_element(runs.begin(), runs.end()); }
  double median() const {
    std::vector<double> s = runs;
    std::sort(s.begin(), s.end());
    return s.size() % 2 ? s[s.size() / 2] : 0.5 * (s[s.size() / 2 - 1] + s[s.size() / 2]);
  }
  Json json() const { return Json{{"best_seconds", best()}, {"median_seconds", median()}, {"runs_seconds", runs}}; }
};

Timing time_it(int reps, const std::function<void()>& fn) {
  Timing t;
  for (int i = 0; i < reps; ++i) t.measure(fn);
  return t;
}

// load_mesh's steps, timed one by one. `parse` is load_obj / load_ply on the bytes; for OBJ it
// runs the text check again (load_obj checks before tinyobjloader parses), so the check alone
// says how much of the parse it is.
struct LoadSteps {
  Timing read;                  // read_file_bytes: the file, decompressed
  std::optional<Timing> check;  // check_obj_text (OBJ only)
  Timing parse, validate;

  Json json() const {
    return Json{{"read", read.json()},
                {"check", check ? check->json() : Json()},
                {"parse", parse.json()},
                {"validate", validate.json()}};
  }
};

LoadSteps time_load_steps(const fs::path& path, int reps) {
  LoadSteps steps;
  const bool is_obj = extension_without_xz(path) == ".obj";
  if (is_obj) steps.check.emplace();
  for (int i = 0; i < reps; ++i) {
    std::string bytes;
    TriangleMesh mesh;
    steps.read.measure([&] { bytes = read_file_bytes(path); });
    if (is_obj) steps.check->measure([&] { check_obj_text(bytes, path.string()); });
    steps.parse.measure([&] { mesh = is_obj ? load_obj(path, bytes) : load_ply(path, bytes); });
    steps.validate.measure([&] { validate_mesh(mesh, SourceLocation{path.string()}); });
  }
  return steps;
}

int run(const Options& o) {
  const int ny = std::max(1, int(std::lround(std::sqrt(double(o.triangles) / 4.0))));
  const int nx = 2 * ny;
  auto start = Clock::now();
  const TriangleMesh mesh = make_grid(nx, ny);
  std::printf("mesh       %d x %d quads: %zu triangles, %zu vertices with normals (%.2f s)\n", nx, ny,
              mesh.triangle_count(), mesh.positions.size(), seconds_since(start));

  const bool own_dir = o.dir.empty();
  const fs::path dir = own_dir ? fs::temp_directory_path() / concat("nearfar_bench_load_", ::getpid()) : fs::path(o.dir);
  fs::create_directories(dir);

  struct File {
    std::string format;
    fs::path path;
    size_t bytes = 0;
    double write_seconds = 0;
    Timing load;
    LoadSteps steps;
  };
  std::vector<File> files;
  auto add = [&](const std::string& format, const std::string& name, const std::function<std::string()>& make) {
    const auto t0 = Clock::now();
    const std::string bytes = make();
    File f{format, dir / name, bytes.size(), 0, {}};
    write_file(f.path, bytes);
    f.write_seconds = seconds_since(t0);
    std::printf("wrote      %-16s %8.1f MB (%.2f s)\n", f.path.filename().string().c_str(), double(f.bytes) / 1e6,
                f.write_seconds);
    std::fflush(stdout);
    files.push_back(f);
    return bytes;
  };
  const std::string bin = add("binary PLY", "grid.ply", [&] { return binary_ply(mesh); });
  if (!o.keep.empty()) {
    if (fs::path(o.keep).has_parent_path()) fs::create_directories(fs::path(o.keep).parent_path());
    write_file(o.keep, bin);
    std::printf("kept       %s\n", o.keep.c_str());
  }
  add("ASCII PLY", "grid_ascii.ply", [&] { return ascii_ply(mesh); });
  const std::string obj_text = add("OBJ", "grid.obj", [&] { return obj(mesh, false); });
  add(concat("OBJ.xz (-", o.xz_preset, ")"), "grid.obj.xz", [&] { return xz(obj_text, o.xz_preset); });
  add("OBJ v/vt/vn", "grid_uv.obj", [&] { return obj(mesh, true); });

  for (File& f : files) {
    size_t triangles = 0;
    MeshValidation report;
    f.load = time_it(o.reps, [&] { triangles = load_mesh(f.path, &report).triangle_count(); });
    if (triangles != mesh.triangle_count() || report.degenerate_removed != 0)
      throw Error(concat(f.path.string(), ": loaded ", triangles, " triangles (", report.degenerate_removed,
                         " degenerate removed), expected ", mesh.triangle_count()));
    f.steps = time_load_steps(f.path, o.reps);
    std::printf("loaded     %-16s best %.3f s\n", f.format.c_str(), f.load.best());
    std::fflush(stdout);
  }
  const TriangleMesh loaded = load_mesh(files[0].path);
  size_t bvh_bytes = 0;
  const Timing bvh = time_it(o.reps, [&] {
    EmbreeScene accel(loaded.positions, loaded.indices);
    bvh_bytes = accel.memory_bytes();
  });

  std::printf("\n%-18s %10s %10s %10s %12s\n", "load_mesh", "MB", "best s", "median s", "Mtris/s");
  for (const File& f : files)
    std::printf("%-18s %10.1f %10.3f %10.3f %12.2f\n", f.format.c_str(), double(f.bytes) / 1e6, f.load.best(),
                f.load.median(), double(mesh.triangle_count()) / f.load.best() * 1e-6);
  std::printf("%-18s %10.1f %10.3f %10.3f %12.2f\n", "Embree BVH build", double(bvh_bytes) / 1e6, bvh.best(),
              bvh.median(), double(mesh.triangle_count()) / bvh.best() * 1e-6);
  std::printf("(%d repetitions; BVH: nearfar::EmbreeScene, RTC_BUILD_QUALITY_HIGH, MB = Embree memory)\n", o.reps);

  std::printf("\n%-18s %10s %10s %10s %10s\n", "load_mesh steps", "read s", "check s", "parse s", "validate s");
  for (const File& f : files) {
    char check[32] = "-";
    if (f.steps.check) std::snprintf(check, sizeof check, "%.3f", f.steps.check->best());
    std::printf("%-18s %10.3f %10s %10.3f %10.3f\n", f.format.c_str(), f.steps.read.best(), check,
                f.steps.parse.best(), f.steps.validate.best());
  }
  std::printf("(best of %d; read includes decompression; an OBJ's parse includes its check)\n", o.reps);

  if (!o.json.empty()) {
    Json formats = Json::array();
    for (const File& f : files) {
      Json j = f.load.json();
      j["format"] = f.format;
      j["file"] = f.path.filename().string();
      j["bytes"] = f.bytes;
      j["write_seconds"] = f.write_seconds;
      j["steps"] = f.steps.json();
      formats.push_back(j);
    }
    Json b = bvh.json();
    b["embree_bytes"] = bvh_bytes;
    const Json j = {{"triangles", mesh.triangle_count()}, {"vertices", mesh.positions.size()},
                    {"grid", {nx, ny}},                    {"reps", o.reps},
                    {"load_mesh", formats},                {"bvh_build", b},
                    {"xz_preset", o.xz_preset}};
    write_json_report(o.json, j);
  }
  if (own_dir) fs::remove_all(dir);
  return 0;
}

}  // namespace
}  // namespace nearfar

int main(int argc, char** argv) {
  return nearfar::bench_main<nearfar::Options>(argc, argv, nearfar::add_options, nearfar::run);
}
