// Image-space steps after rasterization: supersampling's box filter and hole filling.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.hpp"

namespace ibr {

// Box-filters an N-times supersampled render in place: color is the mean of the covered
// samples, alpha the covered fraction; z and ids (4 per pixel) come from the nearest
// covered sample. z is required (holes are z == 0); ids may be empty.
void downsample(int n, Image& color, Image& z, std::vector<std::uint32_t>& ids);

// Nearest-background hole filling: holes (alpha 0) are filled front by front from their
// filled 8-neighbours, each taking the color and z of the neighbour farthest from the
// camera (largest z), so disocclusions are filled by what lies behind, not by the occluder.
// Filled pixels get alpha 1. Only the first `max_fronts` fronts are filled: a hole pixel
// farther than that (in 8-neighbour steps) from every covered pixel stays a hole.
// Deterministic.
void fill_holes(Image& color, Image& z, int max_fronts);

}  // namespace ibr
