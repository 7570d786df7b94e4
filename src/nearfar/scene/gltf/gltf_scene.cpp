#include "nearfar/scene/gltf/gltf_scene.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "nearfar/scene/import_diagnostics.h"
#include "nearfar/scene/loaders/mesh_validate.h"
#include "nearfar/scene/value_bounds.h"
#include "nearfar/util/file.h"
#include "nearfar/util/json.h"
#include "nearfar/util/memory_budget.h"

namespace nearfar {
namespace {

// Raw (still encoded) image files, by image index, captured instead of decoding them.
struct CapturedImages {
  std::map<int, std::string> bytes;
};

bool capture_image(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                   const unsigned char* bytes, int size, void* user) {
  static_cast<CapturedImages*>(user)->bytes[index] = std::string(reinterpret_cast<const char*>(bytes), size_t(size));
  image->as_is = true;
  return true;
}

std::string percent_decode(const std::string& s) {
  std::string r;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      r += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      r += s[i];
    }
  }
  return r;
}

uint32_t read_u32(const std::string& b, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // GLB is little-endian, as is every platform nearfar builds on
}

class GltfLoader {
 public:
  explicit GltfLoader(std::filesystem::path path) : path_(std::move(path)), file_(path_.string()) {}

  SceneDescription load() {
    const std::string bytes = read_file_bytes(path_);
    const bool binary = extension_without_xz(path_) == ".glb";
    // The JSON part, parsed first with nearfar's reader: syntax errors get a line, and later
    // errors can name the line of the object they are about.
    std::string json_text;
    if (binary) {
      if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0)
        throw Error(SourceLocation{file_}, "not a GLB file (no 'glTF' header)");
      const uint32_t total = read_u32(bytes, 8), json_length = read_u32(bytes, 12), type = read_u32(bytes, 16);
      if (total > bytes.size())
        throw Error(SourceLocation{file_}, concat("truncated GLB file: its header says ", total, " bytes, the file has ", bytes.size()));
      if (type != 0x4E4F534Au || 20 + uint64_t(json_length) > total)
        throw Error(SourceLocation{file_}, "malformed GLB file: the first chunk is not a complete JSON chunk");
      json_text = bytes.substr(20, json_length);
    } else {
      json_text = bytes;
    }
    doc_ = parse_json(json_text, file_);

    tinygltf::TinyGLTF reader;
    reader.SetImageLoader(&capture_image, &captured_);
    std::string err, warn;
    const std::string base_dir = path_.parent_path().string();
    const bool ok = binary
        ? reader.LoadBinaryFromMemory(&model_, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                      unsigned(bytes.size()), base_dir)
        : reader.LoadASCIIFromString(&model_, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir);
    if (!ok || !err.empty()) {
      const std::string message = trim(err.empty() ? warn : err);
      throw Error(locate_property(message), concat("glTF: ", message));
    }
    for (const std::string& line : split_lines(warn)) diagnostics_.approximate("reader warnings", line);

    SceneDescription out;
    out.source = file_;
    check_extensions();
    const std::vector<int> roots = scene_roots();
    for (int node : roots) visit(node, Transform(), 0, out);
    if (out.shapes.empty()) throw Error(SourceLocation{file_}, "the glTF scene has no triangles to render");
    finish_camera(out);
    out.warnings = diagnostics_.messages(file_);
    return out;
  }

 private:
  static std::string trim(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  }
  static std::vector<std::string> split_lines(const std::string& s) {
    std::vector<std::string> r;
    size_t start = 0;
    while (start < s.size()) {
      size_t end = s.find('\n', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) r.push_back(s.substr(start, end - start));
      start = end + 1;
    }
    return r;
  }

  // tinygltf's messages name the offending property in quotes ("'yfov' property is not a number
  // type"): the line of its first occurrence in the file, else just the file.
  SourceLocation locate_property(const std::string& message) const {
    const size_t a = message.find('\'');
    const size_t b = a == std::string::npos ? a : message.find('\'', a + 1);
    if (b == std::string::npos || b == a + 1) return SourceLocation{file_};
    const std::string key = message.substr(a + 1, b - a - 1);
    std::function<const Json*(const Json&)> find = [&](const Json& j) -> const Json* {
      if (j.is_object()) {
        if (j.contains(key)) return &j;
        for (auto it = j.begin(); it != j.end(); ++it)
          if (it.key()[0] != '\x01')
            if (const Json* r = find(it.value())) return r;
      } else if (j.is_array()) {
        for (const Json& e : j)
          if (const Json* r = find(e)) return r;
      }
      return nullptr;
    };
    const Json* owner = find(doc_);
    return owner ? location_of(*owner, key, file_) : SourceLocation{file_};
  }

  // The location of doc_[array][index], e.g. where("meshes", 2) -> file:line of that object.
  SourceLocation where(const char* array, int index) const {
    if (doc_.is_object() && doc_.contains(array) && doc_[array].is_array() && index >= 0 &&
        size_t(index) < doc_[array].size())
      return location_of(doc_[array][size_t(index)], file_);
    return SourceLocation{file_};
  }

  void check_extensions() {
    static const std::set<std::string> supported = {"KHR_lights_punctual", "KHR_materials_emissive_strength"};
    static const std::set<std::string> harmless = {"KHR_mesh_quantization", "KHR_materials_ior",
                                                   "KHR_materials_specular", "KHR_texture_transform"};
    for (const std::string& e : model_.extensionsUsed)
      if (!supported.count(e))
        diagnostics_.approximate(harmless.count(e) ? "extensions with no or little effect on a diffuse render (ignored)"
                                      : "unsupported extensions (ignored)", e);
  }

  std::vector<int> scene_roots() {
    if (!model_.scenes.empty()) {
      const int s = model_.defaultScene >= 0 ? model_.defaultScene : 0;
      if (size_t(s) >= model_.scenes.size()) throw Error(SourceLocation{file_}, concat("scene ", s, " does not exist"));
      if (model_.scenes.size() > 1) diagnostics_.approximate("scenes other than the default (not loaded)", concat(model_.scenes.size() - 1, " more"));
      return model_.scenes[size_t(s)].nodes;
    }
    // No scenes: every node that is nobody's child.
    std::vector<bool> is_child(model_.nodes.size(), false);
    for (const auto& n : model_.nodes)
      for (int c : n.children)
        if (c >= 0 && size_t(c) < is_child.size()) is_child[size_t(c)] = true;
    std::vector<int> roots;
    for (size_t i = 0; i < model_.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(int(i));
    return roots;
  }

  Transform local_transform(const tinygltf::Node& n, int index) const {
    if (n.matrix.size() == 16) {
      Mat4 m;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m.m[r][c] = float(n.matrix[size_t(c) * 4 + size_t(r)]);  // column-major
      Transform t;
      if (!Transform::from_matrix(m, &t)) throw Error(where("nodes", index), concat("nodes[", index, "]: singular matrix"));
      check_transform(t, where("nodes", index), concat("nodes[", index, "].matrix"));
      return t;
    }
    Transform t;
    if (n.scale.size() == 3) {
      if (n.scale[0] == 0 || n.scale[1] == 0 || n.scale[2] == 0)
        throw Error(where("nodes", index), concat("nodes[", index, "]: a scale of 0 is singular"));
      t = Transform::scale(Vec3f(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
    }
    if (n.rotation.size() == 4) {
      const double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
      const double len = std::sqrt(x * x + y * y + z * z + w * w);
      if (len > 0) {
        const double qx = x / len, qy = y / len, qz = z / len, qw = w / len;
        Mat4 r = Mat4::identity();
        r.m[0][0] = float(1 - 2 * (qy * qy + qz * qz));
        r.m[0][1] = float(2 * (qx * qy - qz * qw));
        r.m[0][2] = float(2 * (qx * qz + qy * qw));
        r.m[1][0] = float(2 * (qx * qy + qz * qw));
        r.m[1][1] = float(1 - 2 * (qx * qx + qz * qz));
        r.m[1][2] = float(2 * (qy * qz - qx * qw));
        r.m[2][0] = float(2 * (qx * qz - qy * qw));
        r.m[2][1] = float(2 * (qy * qz + qx * qw));
        r.m[2][2] = float(1 - 2 * (qx * qx + qy * qy));
        Transform rt;
        Transform::from_matrix(r, &rt);
        t = rt * t;
      }
    }
    if (n.translation.size() == 3) {
      const Vec3f v(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]));
      check_point(v, where("nodes", index), concat("nodes[", index, "].translation"));
      t = Transform::translate(v) * t;
    }
    check_transform(t, where("nodes", index), concat("nodes[", index, "] (scale, rotation, translation)"));
    return t;
  }

  void visit(int index, const Transform& parent, int depth, SceneDescription& out) {
    if (index < 0 || size_t(index) >= model_.nodes.size())
      throw Error(SourceLocation{file_}, concat("node index ", index, " does not exist"));
    if (depth > 256) throw Error(where("nodes", index), "the node hierarchy is deeper than 256 (a cycle?)");
    const tinygltf::Node& n = model_.nodes[size_t(index)];
    const Transform world = parent * local_transform(n, index);
    check_transform(world, where("nodes", index), concat("nodes[", index, "]: the world transform (with its parents')"));
    if (n.mesh >= 0) add_mesh(n.mesh, world, out, n.name.empty() ? concat("node ", index) : n.name);
    if (n.camera >= 0 && !camera_node_) {
      camera_node_ = true;
      camera_index_ = n.camera;
      camera_to_world_ = world;
    } else if (n.camera >= 0) {
      diagnostics_.approximate("cameras after the first (not used)", n.name.empty() ? concat("node ", index) : n.name);
    }
    auto lp = n.extensions.find("KHR_lights_punctual");
    if (lp != n.extensions.end() && lp->second.Has("light")) add_light(lp->second.Get("light").GetNumberAsInt(), world, index, out);
    if (n.skin >= 0 || !n.weights.empty()) diagnostics_.approximate("skins and morph targets (the rest pose is used)", concat("node ", index));
    for (int c : n.children) visit(c, world, depth + 1, out);
  }

  // Reads an accessor as `components` floats per element (normalised integers become [0,1] or
  // [-1,1]).
  std::vector<float> read_floats(int accessor_index, int components, const std::string& what) {
    const auto& a = accessor(accessor_index, what);
    if (tinygltf::GetNumComponentsInType(uint32_t(a.type)) != components)
      throw Error(where("accessors", accessor_index),
                  concat(what, ": accessor ", accessor_index, " has ", tinygltf::GetNumComponentsInType(uint32_t(a.type)),
                         " components per element, expected ", components));
    check_extent(a, accessor_index, what);
    std::vector<float> out(a.count * size_t(components), 0.0f);
    for_each_component(a, accessor_index, what, [&](size_t i, double v) { out[i] = float(v); });
    return out;
  }

  std::vector<uint32_t> read_indices(int accessor_index, size_t vertex_count, const std::string& what) {
    const auto& a = accessor(accessor_index, what);
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      throw Error(where("accessors", accessor_index), concat(what, ": indices must be unsigned integers"));
    check_extent(a, accessor_index, what);
    std::vector<uint32_t> out(a.count);
    for_each_component(a, accessor_index, what, [&](size_t i, double v) {
      if (v >= double(vertex_count))
        throw Error(where("accessors", accessor_index),
                    concat(what, ": index ", uint64_t(v), " (entry ", i, ") is outside [0, ", vertex_count, ")"));
      out[i] = uint32_t(v);
    });
    return out;
  }

  const tinygltf::Accessor& accessor(int index, const std::string& what) const {
    if (index < 0 || size_t(index) >= model_.accessors.size())
      throw Error(SourceLocation{file_}, concat(what, ": accessor ", index, " does not exist"));
    return model_.accessors[size_t(index)];
  }

  // Before anything is allocated for accessor `a`: its count must fit the buffer view it reads
  // (a buffer is at most the file, so a huge count in a small file fails here), and an accessor
  // without a buffer view (all zeros) must fit the memory budget.
  void check_extent(const tinygltf::Accessor& a, int index, const std::string& what) {
    const int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    const int size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (comps <= 0 || size <= 0) throw Error(where("accessors", index), concat(what, ": accessor ", index, " has an invalid type"));
    if (a.bufferView < 0) {
      check_memory(double(a.count) * comps * sizeof(float), where("accessors", index),
                   concat(what, ": accessor ", index, " (", a.count, " elements without a buffer view)"));
      return;
    }
    if (size_t(a.bufferView) >= model_.bufferViews.size())
      throw Error(where("accessors", index), concat(what, ": buffer view ", a.bufferView, " does not exist"));
    const auto& bv = model_.bufferViews[size_t(a.bufferView)];
    const int stride = a.ByteStride(bv);
    const size_t element = size_t(comps) * size_t(size);
    // count <= (byteLength - byteOffset - element) / stride + 1, without overflowing count * stride.
    if (stride <= 0 || a.byteOffset > bv.byteLength ||
        (a.count > 0 && (bv.byteLength - a.byteOffset < element ||
                         a.count - 1 > (bv.byteLength - a.byteOffset - element) / size_t(stride))))
      throw Error(where("accessors", index),
                  concat(what, ": accessor ", index, " (", a.count, " elements) reads past the end of its buffer view ",
                         a.bufferView, " (", bv.byteLength, " bytes; truncated or inconsistent file)"));
  }

  void for_each_component(const tinygltf::Accessor& a, int index, const std::string& what,
                          const std::function<void(size_t, double)>& f) {
    const int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    const int size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (comps <= 0 || size <= 0) throw Error(where("accessors", index), concat(what, ": accessor ", index, " has an invalid type"));
    if (a.sparse.isSparse) diagnostics_.approximate("sparse accessors (the sparse substitutions are not applied)", what);
    if (a.bufferView < 0) {  // all zeros
      for (size_t i = 0; i < a.count * size_t(comps); ++i) f(i, 0.0);
      return;
    }
    if (size_t(a.bufferView) >= model_.bufferViews.size())
      throw Error(where("accessors", index), concat(what, ": buffer view ", a.bufferView, " does not exist"));
    const auto& bv = model_.bufferViews[size_t(a.bufferView)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= model_.buffers.size())
      throw Error(where("bufferViews", a.bufferView), concat(what, ": buffer ", bv.buffer, " does not exist"));
    const auto& data = model_.buffers[size_t(bv.buffer)].data;
    const int stride = a.ByteStride(bv);
    if (stride <= 0) throw Error(where("bufferViews", a.bufferView), concat(what, ": invalid byte stride"));
    const size_t element = size_t(comps) * size_t(size);
    const size_t begin = bv.byteOffset + a.byteOffset;
    const size_t needed = a.count == 0 ? 0 : size_t(stride) * (a.count - 1) + element;
    if (a.byteOffset + needed > bv.byteLength || bv.byteOffset + bv.byteLength > data.size())
      throw Error(where("accessors", index),
                  concat(what, ": accessor ", index, " reads past the end of its buffer (truncated or inconsistent file)"));
    const unsigned char* base = data.data() + begin;
    for (size_t e = 0; e < a.count; ++e)
      for (int c = 0; c < comps; ++c) {
        const unsigned char* p = base + e * size_t(stride) + size_t(c) * size_t(size);
        double v = 0;
        switch (a.componentType) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT: { float x; std::memcpy(&x, p, 4); v = x; break; }
          case TINYGLTF_COMPONENT_TYPE_DOUBLE: { double x; std::memcpy(&x, p, 8); v = x; break; }
          case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t x; std::memcpy(&x, p, 1); v = a.normalized ? std::max(x / 127.0, -1.0) : x; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { uint8_t x; std::memcpy(&x, p, 1); v = a.normalized ? x / 255.0 : x; break; }
          case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t x; std::memcpy(&x, p, 2); v = a.normalized ? std::max(x / 32767.0, -1.0) : x; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t x; std::memcpy(&x, p, 2); v = a.normalized ? x / 65535.0 : x; break; }
          case TINYGLTF_COMPONENT_TYPE_INT: { int32_t x; std::memcpy(&x, p, 4); v = x; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t x; std::memcpy(&x, p, 4); v = x; break; }
          default: throw Error(where("accessors", index), concat(what, ": unknown component type ", a.componentType));
        }
        f(e * size_t(comps) + size_t(c), v);
      }
  }

  // The description index of glTF material `m` (created on first use), and its uv set.
  int material(int m, int* texcoord, SceneDescription& out) {
    *texcoord = 0;
    if (m < 0) {
      diagnostics_.approximate("primitives without a material (nearfar's default grey 0.5)", "");
      return -1;
    }
    if (size_t(m) >= model_.materials.size()) throw Error(SourceLocation{file_}, concat("material ", m, " does not exist"));
    const tinygltf::Material& mat = model_.materials[size_t(m)];
    const auto& pbr = mat.pbrMetallicRoughness;
    *texcoord = pbr.baseColorTexture.index >= 0 ? pbr.baseColorTexture.texCoord : 0;
    auto it = materials_.find(m);
    if (it != materials_.end()) return it->second;
    const std::string name = mat.name.empty() ? concat("material ", m) : mat.name;
    MaterialDescription d;
    d.name = name;
    d.where = where("materials", m);
    if (pbr.baseColorFactor.size() >= 3)
      d.albedo = Rgb(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2]));
    if (pbr.baseColorTexture.index >= 0) {
      d.albedo_texture = texture_file(pbr.baseColorTexture.index, name);
      if (!pbr.baseColorTexture.extensions.empty()) diagnostics_.approximate("texture transforms (ignored)", name);
    }
    if (pbr.metallicFactor > 0) diagnostics_.approximate("metallic-roughness surfaces (rendered diffuse with the base colour)", concat(name, " (metallic ", pbr.metallicFactor, ")"));
    if (mat.alphaMode != "OPAQUE") diagnostics_.approximate("alpha modes MASK and BLEND (rendered opaque)", name);
    if (mat.normalTexture.index >= 0) diagnostics_.approximate("normal maps (ignored)", name);
    const int index = int(out.materials.size());
    out.materials.push_back(std::move(d));
    materials_[m] = index;
    return index;
  }

  std::filesystem::path texture_file(int texture, const std::string& material_name) {
    if (texture < 0 || size_t(texture) >= model_.textures.size())
      throw Error(SourceLocation{file_}, concat("material ", material_name, ": texture ", texture, " does not exist"));
    const int source = model_.textures[size_t(texture)].source;
    if (source < 0 || size_t(source) >= model_.images.size())
      throw Error(SourceLocation{file_}, concat("texture ", texture, ": image ", source, " does not exist"));
    const tinygltf::Image& image = model_.images[size_t(source)];
    if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) {
      const auto p = path_.parent_path() / percent_decode(image.uri);
      if (std::filesystem::exists(p)) return p;
      diagnostics_.approximate("missing texture images (the base colour factor alone is used)", p.string());
      return {};
    }
    // Embedded (a buffer view or a data URI): write the encoded bytes to a cache file.
    auto it = captured_.bytes.find(source);
    if (it == captured_.bytes.end()) {
      diagnostics_.approximate("unreadable embedded images (the base colour factor alone is used)", concat("image ", source));
      return {};
    }
    const std::string& b = it->second;
    std::string ext;
    if (b.size() > 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) ext = ".png";
    else if (b.size() > 3 && static_cast<unsigned char>(b[0]) == 0xFF && static_cast<unsigned char>(b[1]) == 0xD8) ext = ".jpg";
    else if (b.size() > 2 && b[0] == 'B' && b[1] == 'M') ext = ".bmp";
    else {
      diagnostics_.approximate("embedded images in formats other than PNG, JPEG and BMP (the base colour factor alone is used)", concat("image ", source));
      return {};
    }
    // Named by the content, so repeated loads reuse the file and different scenes never clash.
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
    const auto dir = std::filesystem::temp_directory_path() / "nearfar-gltf-images";
    std::filesystem::create_directories(dir);
    char name[32];
    std::snprintf(name, sizeof name, "%016llx", static_cast<unsigned long long>(h));
    const auto file = dir / (std::string(name) + ext);
    if (!std::filesystem::exists(file) || std::filesystem::file_size(file) != b.size()) {
      std::ofstream o(file, std::ios::binary);
      o.write(b.data(), std::streamsize(b.size()));
      if (!o) throw Error(SourceLocation{file.string()}, "cannot write the embedded glTF image");
    }
    return file;
  }

  void add_mesh(int mesh_index, const Transform& world, SceneDescription& out, const std::string& node_name) {
    if (size_t(mesh_index) >= model_.meshes.size())
      throw Error(SourceLocation{file_}, concat("node ", node_name, ": mesh ", mesh_index, " does not exist"));
    const tinygltf::Mesh& mesh = model_.meshes[size_t(mesh_index)];
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = mesh.primitives[pi];
      const std::string what = concat("meshes[", mesh_index, "].primitives[", pi, "]");
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        diagnostics_.approximate("points and lines (skipped)", what);
        continue;
      }
      auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end()) throw Error(where("meshes", mesh_index), concat(what, ": no POSITION attribute"));
      int texcoord = 0;
      ShapeDescription s;
      s.name = concat(mesh.name.empty() ? concat("mesh ", mesh_index) : mesh.name, "/", pi);
      s.where = where("meshes", mesh_index);
      s.material = material(prim.material, &texcoord, out);
      const std::vector<float> pos = read_floats(pos_it->second, 3, what + ".POSITION");
      const size_t nv = pos.size() / 3;
      for (size_t i = 0; i < nv; ++i) {
        s.mesh.positions.push_back({pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]});
        if (const std::string problem = point_problem(s.mesh.positions.back()); !problem.empty())
          throw Error(where("accessors", pos_it->second),
                      concat(what, ".POSITION: accessor ", pos_it->second, ", vertex ", i, ": ", problem));
      }
      auto n_it = prim.attributes.find("NORMAL");
      if (n_it != prim.attributes.end()) {
        const std::vector<float> n = read_floats(n_it->second, 3, what + ".NORMAL");
        if (n.size() == pos.size())
          for (size_t i = 0; i < nv; ++i) s.mesh.normals.push_back({n[3 * i], n[3 * i + 1], n[3 * i + 2]});
      }
      auto uv_it = prim.attributes.find(concat("TEXCOORD_", texcoord));
      if (uv_it != prim.attributes.end()) {
        const std::vector<float> uv = read_floats(uv_it->second, 2, concat(what, ".TEXCOORD_", texcoord));
        if (uv.size() / 2 == nv)
          for (size_t i = 0; i < nv; ++i) s.mesh.uvs.push_back({uv[2 * i], 1.0f - uv[2 * i + 1]});  // glTF v runs down
      }
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) idx = read_indices(prim.indices, nv, what + ".indices");
      else for (size_t i = 0; i < nv; ++i) idx.push_back(uint32_t(i));
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (idx.size() % 3) throw Error(where("meshes", mesh_index), concat(what, ": ", idx.size(), " indices are not a multiple of 3"));
        s.mesh.indices = std::move(idx);
      } else {
        for (size_t i = 2; i < idx.size(); ++i) {
          if (mode == TINYGLTF_MODE_TRIANGLE_FAN) s.mesh.indices.insert(s.mesh.indices.end(), {idx[0], idx[i - 1], idx[i]});
          else if (i % 2 == 0) s.mesh.indices.insert(s.mesh.indices.end(), {idx[i - 2], idx[i - 1], idx[i]});
          else s.mesh.indices.insert(s.mesh.indices.end(), {idx[i - 1], idx[i - 2], idx[i]});
        }
      }
      if (!prim.targets.empty()) diagnostics_.approximate("morph targets (the base mesh is used)", what);
      if (s.mesh.indices.empty()) continue;
      const MeshValidation report = validate_mesh(s.mesh, s.where);
      if (report.degenerate_removed > 0)
        diagnostics_.add_warning(concat(s.where.str(), ": ", what, ": removed ", report.degenerate_removed, " degenerate triangle(s)"));
      if (prim.material >= 0) {
        const tinygltf::Material& mat = model_.materials[size_t(prim.material)];
        Rgb e(0.0f);
        if (mat.emissiveFactor.size() == 3)
          e = Rgb(float(mat.emissiveFactor[0]), float(mat.emissiveFactor[1]), float(mat.emissiveFactor[2]));
        auto strength = mat.extensions.find("KHR_materials_emissive_strength");
        if (strength != mat.extensions.end() && strength->second.Has("emissiveStrength"))
          e = e * float(strength->second.Get("emissiveStrength").GetNumberAsDouble());
        if (mat.emissiveTexture.index >= 0 && !is_black(e))
          diagnostics_.approximate("emissive textures (the emissive factor is emitted uniformly)", mat.name);
        check_radiometric(e, where("materials", prim.material), concat("materials[", prim.material, "]: emission"));
        s.emission = e;
        s.two_sided_emission = mat.doubleSided;
      }
      s.to_world = world;
      out.shapes.push_back(std::move(s));
    }
  }

  void add_light(int index, const Transform& world, int node, SceneDescription& out) {
    if (index < 0 || size_t(index) >= model_.lights.size())
      throw Error(where("nodes", node), concat("nodes[", node, "]: KHR_lights_punctual light ", index, " does not exist"));
    const tinygltf::Light& l = model_.lights[size_t(index)];
    Rgb color(1.0f);
    if (l.color.size() == 3) color = Rgb(float(l.color[0]), float(l.color[1]), float(l.color[2]));
    const Rgb value = color * float(l.intensity);
    LightDescription d;
    d.where = where("nodes", node);
    const std::string what = concat("nodes[", node, "]: KHR_lights_punctual light ", index);
    check_radiometric(value, d.where, what + ": color times intensity");
    const Vec3f axis = world.vector({0, 0, -1});  // punctual lights shine along their local -z
    check_direction(axis, d.where, what + ": direction (the node's -z)");
    check_point(world.point({0, 0, 0}), d.where, what + ": position");
    if (l.range > 0) diagnostics_.approximate("light ranges (lights are not cut off)", l.name.empty() ? concat("light ", index) : l.name);
    if (l.type == "directional") {
      d.type = LightDescription::Type::kDirectional;
      d.directional.direction = normalize(axis);
      d.directional.irradiance = value;
    } else if (l.type == "point") {
      d.type = LightDescription::Type::kPoint;
      d.point.position = world.point({0, 0, 0});
      d.point.intensity = value;
    } else if (l.type == "spot") {
      d.type = LightDescription::Type::kSpot;
      d.spot.position = world.point({0, 0, 0});
      d.spot.direction = normalize(axis);
      d.spot.intensity = value;
      const float outer = float(l.spot.outerConeAngle) * 180.0f / kPi, inner = float(l.spot.innerConeAngle) * 180.0f / kPi;
      d.spot.cone_angle_degrees = std::clamp(outer, 1e-3f, 180.0f);
      d.spot.cone_delta_degrees = std::clamp(outer - inner, 0.0f, d.spot.cone_angle_degrees);
      diagnostics_.approximate("spot light falloff (pbrt's smoothstep instead of glTF's squared linear ramp)",
                  l.name.empty() ? concat("light ", index) : l.name);
    } else {
      throw Error(where("nodes", node), concat("KHR_lights_punctual: unknown light type \"", l.type, "\""));
    }
    out.lights.push_back(d);
  }

  void finish_camera(SceneDescription& out) {
    CameraDescription& c = out.camera;
    c.width = 1280;
    c.height = 720;
    if (camera_node_ && size_t(camera_index_) < model_.cameras.size() && model_.cameras[size_t(camera_index_)].type == "perspective") {
      const auto& p = model_.cameras[size_t(camera_index_)].perspective;
      c.where = where("cameras", camera_index_);
      c.fov_y_degrees = float(p.yfov) * 180.0f / kPi;
      if (p.aspectRatio > 0) c.width = std::clamp(int(std::lround(720.0 * p.aspectRatio)), 1, 16384);
      c.origin = camera_to_world_.point({0, 0, 0});
      const Vec3f forward = normalize(camera_to_world_.vector({0, 0, -1}));
      c.up = normalize(camera_to_world_.vector({0, 1, 0}));
      c.target = c.origin + forward;
      if (dot(cross(forward, c.up), camera_to_world_.vector({1, 0, 0})) < 0)
        diagnostics_.approximate("mirroring camera transforms (the image is not mirrored)", "");
      check_camera(c, c.where, concat("cameras[", camera_index_, "] (yfov, and its node's transform)"));
      return;
    }
    if (camera_node_) diagnostics_.approximate("orthographic cameras (a default perspective view is used)", "");
    else diagnostics_.approximate("scenes without a camera (a default view of the whole scene from +z)", "");
    Bounds3f b;
    for (const auto& s : out.shapes)
      for (const Vec3f& p : s.mesh.positions) b.extend(s.to_world.point(p));
    const float radius = std::max(1e-3f, 0.5f * length(b.diagonal()));
    c.fov_y_degrees = 40;
    c.target = b.center();
    c.origin = b.center() + Vec3f(0, 0, radius / std::tan(20.0f * kPi / 180.0f) * 1.1f);
    c.up = Vec3f(0, 1, 0);
  }

  std::filesystem::path path_;
  std::string file_;
  Json doc_;
  tinygltf::Model model_;
  CapturedImages captured_;
  std::map<int, int> materials_;
  bool camera_node_ = false;
  int camera_index_ = -1;
  Transform camera_to_world_;
  ImportDiagnostics diagnostics_;
};

}  // namespace

SceneDescription load_gltf_scene(const std::filesystem::path& path) { return GltfLoader(path).load(); }

}  // namespace nearfar
