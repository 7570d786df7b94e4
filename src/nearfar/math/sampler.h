// The sampler every estimator draws from: one Owen-scrambled Sobol stream per (seed, pixel,
// sample) (sobol.h). An alias, so that integrators and transport code name the role, not the
// sequence.
#pragma once

#include "nearfar/math/sobol.h"

namespace nearfar {

using Sampler = SobolSampler;

}  // namespace nearfar
