// nearfar rays as Embree rays, for the files of accel/ that call Embree (this header includes
// Embree: never include it outside accel/).
#pragma once

#include <embree3/rtcore.h>

#include "nearfar/accel/ray.h"

namespace nearfar {

// An Embree ray for `ray`: all masks, time 0.
inline RTCRay to_embree_ray(const Ray& ray) {
  RTCRay r;
  r.org_x = ray.origin.x; r.org_y = ray.origin.y; r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x; r.dir_y = ray.direction.y; r.dir_z = ray.direction.z;
  r.tnear = ray.tnear;
  r.tfar = ray.tfar;
  r.time = 0;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
  return r;
}

// The same with an empty hit, ready for rtcIntersect1.
inline RTCRayHit to_embree_ray_hit(const Ray& ray) {
  RTCRayHit rh;
  rh.ray = to_embree_ray(ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace nearfar
