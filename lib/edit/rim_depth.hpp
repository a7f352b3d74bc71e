// The depth of a hole from its rim (ibr-fill, edit/fill.hpp): each unknown pixel's generalized
// disparity interpolated from the nearest known pixels along its row and its column, taking a
// pair only where its two ends lie on one surface (disparities within kRimSameSurface of each
// other), and the farther end where no pair does — the background side, as depth-image-based
// rendering fills disocclusions (Fehn 2004; MPEG TMIV's inpainter). A plane's disparity is affine
// in the pixel coordinates (warp/warp.hpp), so linear interpolation between two of its points
// gives it back exactly; a membrane over the whole hole would instead blend the wall behind an
// object with the table in front of the wall.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace ibr {

constexpr double kRimSameSurface = 0.1;  // relative disparity difference of one surface's ends

// In place: `value` (w * h) at each pixel with `unknown` nonzero, from the pixels with `known`
// nonzero along its row and column (other pixels are walls: a scan stops at them). An end whose
// disparity exceeds `front[p]` (w * h) lies in front of what pixel p held, an occluder rather
// than the background, and is not used for p. Unknown pixels that see no usable end in any of
// the four directions keep their value and are marked 0 in `unknown`. With `enclosed` (w * h),
// 1 where the row's or the column's two ends lie on one surface (the pixel lies between two of
// its points), else 0. Only the pixels of `window` (x0, y0, x1, y1 exclusive; the whole image
// by default) may be unknown: the work is O(its area). The same result whatever the caller's
// thread count.
void depth_from_rim(int w, int h, std::vector<float>& value, std::vector<std::uint8_t>& unknown,
                    const std::vector<std::uint8_t>& known, const std::vector<float>& front,
                    std::vector<std::uint8_t>* enclosed = nullptr,
                    std::array<int, 4> window = {0, 0, 1 << 30, 1 << 30});

}  // namespace ibr
