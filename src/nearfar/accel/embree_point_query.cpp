#include "nearfar/accel/embree_point_query.h"

#include <algorithm>
#include <atomic>
#include <cstring>

#include "nearfar/accel/embree_ray.h"
#include "nearfar/util/error.h"

namespace nearfar {

static_assert(sizeof(Vec3f) == 3 * sizeof(float), "Embree's FLOAT3 vertex buffer is read as Vec3f");

namespace {

struct BoundingSphere {
  Vec3f centre;
  float reach;  // distance from the centroid to the farthest corner
};

}  // namespace

struct EmbreePointQuery::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // The triangles, read by the callback from Embree's own buffers (no second copy): valid while
  // the scene holds the geometry.
  const Vec3f* positions = nullptr;
  const uint32_t* indices = nullptr;
  std::vector<BoundingSphere> spheres;  // per triangle
  std::atomic<int64_t> embree_bytes{0};  // what the device holds (its memory monitor)
};

namespace {

// Embree's memory monitor: the device's allocations, in bytes (negative: freed).
bool count_embree_bytes(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<std::atomic<int64_t>*>(user)->fetch_add(int64_t(bytes), std::memory_order_relaxed);
  return true;
}

struct QueryState {
  const Vec3f* positions;
  const uint32_t* indices;
  const BoundingSphere* spheres;
  Vec3f p;
  float radius;
  EmbreePointQuery::Filter filter;
  const void* context;
  size_t within;
  std::vector<uint32_t>* out;
};

}  // namespace

Vec3f closest_point_on_triangle(Vec3f p, Vec3f a, Vec3f b, Vec3f c) {
  const Vec3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3f bp = p - b;
  const float d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3f cp = p - c;
  const float d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

namespace {

bool point_query_callback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<QueryState*>(args->userPtr);
  const uint32_t t = args->primID;
  const BoundingSphere s = state->spheres[t];
  const float d = length(s.centre - state->p);
  // The sphere decides outside a thin shell (1e-5 of the radius, which absorbs the rounding of d
  // and reach); inside the shell the exact distance does.
  if (d - s.reach > state->radius * (1 + 1e-5f)) return false;  // wholly beyond the radius
  if (d + s.reach > state->radius * (1 - 1e-5f)) {             // undecided: the exact distance
    const Vec3f* pos = state->positions;
    const uint32_t* idx = state->indices;
    const Vec3f q = closest_point_on_triangle(state->p, pos[idx[3 * t]], pos[idx[3 * t + 1]], pos[idx[3 * t + 2]]);
    if (length_squared(q - state->p) > state->radius * state->radius) return false;
  }
  ++state->within;
  if (!state->filter || state->filter(state->context, t)) state->out->push_back(t);
  return false;  // the query radius stays fixed
}

}  // namespace

EmbreePointQuery::EmbreePointQuery(const std::vector<Vec3f>& positions, const std::vector<uint32_t>& indices)
    : impl_(std::make_unique<Impl>()) {
  impl_->spheres.resize(indices.size() / 3);
  for (size_t t = 0; t < impl_->spheres.size(); ++t) {
    const Vec3f a = positions[indices[3 * t]], b = positions[indices[3 * t + 1]], c = positions[indices[3 * t + 2]];
    const Vec3f centre = (a + b + c) / 3.0f;
    const float reach = std::max({length(a - centre), length(b - centre), length(c - centre)});
    impl_->spheres[t] = {centre, reach};
  }
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw Error("Embree: could not create a device");
  rtcSetDeviceMemoryMonitorFunction(impl_->device, count_embree_bytes, &impl_->embree_bytes);
  impl_->scene = rtcNewScene(impl_->device);
  // Medium (binned SAH, no spatial splits): on the 0.96M pieces of the displaced floor it builds
  // in half the time of HIGH (0.37 s against 0.72 s on 2 cores) and answers the image phase's
  // queries as fast (1.84 s against 1.85 s; LOW, a Morton build, was no faster to build and
  // slower to query). The answers are exact and sorted whatever the tree.
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), positions.size()));
  auto* i = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(uint32_t), indices.size() / 3));
  if (!v || !i) throw Error("Embree: out of memory allocating point-query buffers");
  std::memcpy(v, positions.data(), positions.size() * sizeof(Vec3f));
  std::memcpy(i, indices.data(), indices.size() * sizeof(uint32_t));
  impl_->positions = reinterpret_cast<const Vec3f*>(v);
  impl_->indices = i;
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) throw Error("Embree: point-query BVH build failed");
}

EmbreePointQuery::~EmbreePointQuery() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

size_t EmbreePointQuery::triangles_within(Vec3f p, float radius, std::vector<uint32_t>* out, Filter filter,
                                          const void* context) const {
  out->clear();
  RTCPointQuery query;
  query.x = p.x;
  query.y = p.y;
  query.z = p.z;
  query.time = 0;
  query.radius = radius;
  RTCPointQueryContext query_context;
  rtcInitPointQueryContext(&query_context);
  QueryState state{impl_->positions, impl_->indices, impl_->spheres.data(), p, radius, filter, context, 0, out};
  rtcPointQuery(impl_->scene, &query, &query_context, point_query_callback, &state);
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
  return state.within;
}

const Vec3f* EmbreePointQuery::vertices() const { return impl_->positions; }

size_t EmbreePointQuery::memory_bytes() const {
  return impl_->spheres.capacity() * sizeof(BoundingSphere) +
         size_t(std::max<int64_t>(0, impl_->embree_bytes.load(std::memory_order_relaxed)));
}

bool EmbreePointQuery::first_hit(Vec3f origin, Vec3f direction, float tnear, float tfar, uint32_t* triangle,
                                 float* t) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  Ray ray;
  ray.origin = origin;
  ray.direction = direction;
  ray.tnear = tnear;
  ray.tfar = tfar;
  RTCRayHit rh = to_embree_ray_hit(ray);
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  *triangle = rh.hit.primID;
  *t = rh.ray.tfar;
  return true;
}

}  // namespace nearfar
