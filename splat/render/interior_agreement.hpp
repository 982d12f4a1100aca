#pragma once
/// Forward against backward mapping where they should agree: the interior of the backward
/// render's surface, its covered pixels more than a band from a coverage or depth edge (the
/// boundary band of `compare` and the studies; the forward's `interior_weight` stat counts the
/// same pixels). The figure of the level-of-detail goals, shared by the benchmark and the tests.

#include <cstdint>

#include "splat/scene/scene_render.hpp"

namespace splat {

struct InteriorAgreement {
  uint64_t pixels = 0;         ///< interior pixels
  double psnr = 0;             ///< forward vs backward over them, RGB (dB, peak 1)
  double max_error = 0;        ///< the largest channel difference there
  double weight_near_one = 0;  ///< the share of them whose forward weight is within 0.05 of 1
};

InteriorAgreement interior_agreement(const SceneRender& forward, const SceneRender& backward,
                                     double band_px = 4);

}  // namespace splat
