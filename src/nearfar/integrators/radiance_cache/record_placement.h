// Where the far-field records go (method.md 3.1), before any ray is traced: the shading points
// the image needs (the first hit of each pixel centre's camera ray), and the top-down 2-means
// clustering that groups them into records.
#pragma once

#include <cstdint>
#include <vector>

#include "nearfar/integrators/radiance_cache/settings.h"
#include "nearfar/math/vec.h"

namespace nearfar {

class ImageSampling;
class Scene;

struct ShadingPoint {
  Vec3f p;
  Vec3f n;   // shading normal facing the camera
  Vec3f ng;  // geometric normal facing the camera
};

// One shading point per pixel centre of the render window ("one per pixel is enough"), in pixel
// order; pixels that see no surface are skipped. *pixel_footprint receives the median
// world-space size of a pixel at the points (unchanged when there are none). Parallel and
// deterministic. `footprints`, when given, receives each point's pixel size (what the median is
// taken over; a distributed render collects the points per tile and takes it itself).
std::vector<ShadingPoint> collect_shading_points(const Scene& scene, const ImageSampling& image,
                                                 double* pixel_footprint,
                                                 std::vector<float>* footprints = nullptr);

// A cluster of shading points: centroid P, mean normal N (unit), radius r = max |P_i - P| and
// normal spread min N . n_i.
struct Cluster {
  Vec3f centroid, normal;
  float radius = 0;
  float min_cos = 1;
};

Cluster describe_cluster(const std::vector<ShadingPoint>& points, const std::vector<uint32_t>& ids);

// Whether a cluster must be split before it gets a record: r > max_radius, and/or (split_rule)
// its normal spread exceeds the limit (cos_spread = cos max_normal_spread).
bool should_split(const Cluster& cluster, float max_radius, float cos_spread, SplitRule rule);

// Splits `ids` in two by 2-means with the distance |P - Pc| + alpha (1 - N . Nc) and a few Lloyd
// iterations, seeded by the point farthest from the centroid and the point farthest from that.
// Identical points are split by halving the list. Both halves are non-empty when ids has >= 2.
void two_means(const std::vector<ShadingPoint>& points, const std::vector<uint32_t>& ids, float alpha,
               const Cluster& cluster, std::vector<uint32_t>* left, std::vector<uint32_t>* right);

}  // namespace nearfar
