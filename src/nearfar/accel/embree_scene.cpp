#include "nearfar/accel/embree_scene.h"

#include <atomic>
#include <cstring>

#include "nearfar/accel/embree_ray.h"
#include "nearfar/util/error.h"

namespace nearfar {

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::atomic<int64_t> bytes{0};
};

namespace {

bool track_memory(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<std::atomic<int64_t>*>(user)->fetch_add(bytes);
  return true;
}

void report_error(void* /*user*/, RTCError code, const char* message) {
  // Errors during build surface through rtcGetDeviceError below; nothing to do here but keep
  // Embree from printing to stdout.
  (void)code;
  (void)message;
}

}  // namespace

EmbreeScene::EmbreeScene(const std::vector<Vec3f>& positions, const std::vector<uint32_t>& indices)
    : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw Error("Embree: could not create a device");
  rtcSetDeviceErrorFunction(impl_->device, report_error, nullptr);
  rtcSetDeviceMemoryMonitorFunction(impl_->device, track_memory, &impl_->bytes);
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);

  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree reads vertices with 16-byte loads: the buffer it allocates is padded for that.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                         RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                         positions.size()));
  auto* i = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                            RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
                                                            indices.size() / 3));
  if (!v || !i) throw Error("Embree: out of memory allocating geometry buffers");
  std::memcpy(v, positions.data(), positions.size() * sizeof(Vec3f));
  std::memcpy(i, indices.data(), indices.size() * sizeof(uint32_t));
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  const RTCError err = rtcGetDeviceError(impl_->device);
  if (err != RTC_ERROR_NONE) throw Error(concat("Embree: BVH build failed (error ", int(err), ")"));
}

EmbreeScene::~EmbreeScene() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

bool EmbreeScene::intersect(const Ray& ray, RayHit* hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = to_embree_ray_hit(ray);
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit->t = rh.ray.tfar;
  hit->triangle = rh.hit.primID;
  hit->b1 = rh.hit.u;
  hit->b2 = rh.hit.v;
  return true;
}

bool EmbreeScene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r = to_embree_ray(ray);
  rtcOccluded1(impl_->scene, &context, &r);
  return r.tfar < 0;  // Embree sets tfar = -inf on a hit
}

size_t EmbreeScene::memory_bytes() const { return size_t(std::max<int64_t>(0, impl_->bytes.load())); }

}  // namespace nearfar
