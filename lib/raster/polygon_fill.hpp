// The one polygon fill of the 2D raster code: selections (raster/selection.hpp), the paint
// tools' filled shapes (raster/canvas.hpp) and intelligent scissors (raster/scissors.hpp) all
// fill with it, so a polygon covers the same pixels whichever tool draws it.
#pragma once
#include <cstdint>
#include <vector>

namespace ibr {

// Sets to 1 the bytes of `mask` (width * height, row-major, in place; other bytes untouched)
// of the pixels whose centers (i + 0.5, j + 0.5) are inside the closed polygon xy = x0, y0,
// x1, y1, ... (display pixels, the frame of core/conventions.hpp), by the even-odd rule: a
// center is inside when an odd number of edges cross the horizontal ray to its right, an edge
// (a, b) crossing row y when (ya > y) != (yb > y), at x = (xb - xa)(y - ya) / (yb - ya) + xa,
// a crossing counting only when strictly right of the center. So of two polygons sharing an
// edge, a center on it belongs to exactly one (the one on its right); self-intersecting polygons
// fill the regions of odd winding; horizontal edges, fewer than 3 points, zero area and edges with
// a non-finite coordinate add nothing. Scanlines over an active edge list: O(points + rows +
// crossings) time, O(points) memory. The mask must hold width * height bytes.
void fill_polygon(std::vector<std::uint8_t>& mask, int width, int height,
                  const std::vector<double>& xy);

}  // namespace ibr
