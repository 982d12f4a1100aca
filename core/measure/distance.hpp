#pragma once
/// The exact Euclidean distance transform (Felzenszwalb and Huttenlocher, "Distance Transforms of
/// Sampled Functions", Theory of Computing 8, 2012): for every pixel, the distance in pixels from
/// its center to the nearest seed pixel's center. Two 1D passes of the lower envelope of
/// parabolas, columns then rows; exact, O(w h).

#include <cstdint>
#include <vector>

namespace splat {

/// seeds: w * h flags. Pixels are +inf when there is no seed at all.
std::vector<float> distance_transform(const std::vector<uint8_t>& seeds, int w, int h);

}  // namespace splat
