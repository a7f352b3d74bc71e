// How well an edit gives back a region against ground truth (ibr-fill's tests and bench-fill):
// PSNR over a region's pixels, and the part of a region whose surface some reference
// photographed. Shared by bench-fill and tests/unit/test_fill.cpp.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "camera/camera.hpp"
#include "core/image.hpp"

namespace ibr::testdata {

// PSNR of 8-bit sRGB (as docs/performance.md's accuracy tables) of `got` (linear RGBA, a
// render; alpha 0 = hole, counted as black) against `truth` (linear RGB) over the pixels where
// `region` is nonzero. +Inf for no error, NaN for an empty region.
double region_psnr(const Image& got, const Image& truth, const std::vector<std::uint8_t>& region);

// Of `region` in `view` (whose surface without the removed object has display z `bare_z`, 0
// where none), the pixels whose surface some reference photographed: it projects into
// reference k (`refs[k]`, with `ref_z[k]` the z of what it saw) in front, at that reference's
// z within 0.5%. Reference `own` (-1: none) does not count.
std::vector<std::uint8_t> seen_by_references(const Camera& view, const Image& bare_z,
                                             const std::vector<std::uint8_t>& region,
                                             std::span<const Camera> refs,
                                             std::span<const Image> ref_z, int own);

}  // namespace ibr::testdata
