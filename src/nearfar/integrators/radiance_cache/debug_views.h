// The radiance cache's debug views (parameter `view`): what the far field, the near field and
// the records look like on their own.
#pragma once

#include <vector>

#include "nearfar/integrators/radiance_cache/far_field.h"
#include "nearfar/integrators/radiance_cache/near_field.h"
#include "nearfar/integrators/radiance_cache/settings.h"

namespace nearfar {

// The irradiance a view shows in place of E_indirect: E_far (far), the near term's own light
// (near), or sum F as a grey level (sum_f). Only for those three views.
Rgb view_irradiance(RadianceCacheView view, Rgb e_far, const NearFieldContribution& near);

// The radiance a view shows at a shading point with albedo `albedo`: rho/pi E for far and near,
// E itself (sum F) for sum_f. Only for those three views.
Rgb view_radiance(RadianceCacheView view, Rgb albedo, Rgb e);

// The records view at point p with normal n: dimmed albedo, record centres as bright dots,
// influence spheres as thin rings (sizes in units of the world-space pixel footprint).
Rgb records_view(const std::vector<FarFieldRecord>& records, Vec3f p, Vec3f n, Rgb albedo, double pixel_footprint);

}  // namespace nearfar
