// Intelligent scissors: E. N. Mortensen, W. A. Barrett, "Intelligent Scissors for Image
// Composition", SIGGRAPH 1995 (thesis §5.1, docs/design.md §6.2). Least-cost 8-connected paths between
// consecutive seed points over a cost that is low on edges, closed back to the first seed; the
// selection is the closed path and its inside.
#pragma once

#include <vector>

#include "core/image.hpp"
#include "raster/selection.hpp"

namespace ibr {

// Link costs of the paper: l(p, q) = 0.43 fZ(q) + 0.43 fG(q) + 0.14 fD(p, q), with fZ the
// Laplacian zero-crossing cost (0 on a zero crossing of the Laplacian of a smoothed image,
// else 1), fG = 1 - G / max G the gradient magnitude cost and fD the gradient direction cost;
// a diagonal link's cost is weighted by its length, sqrt 2. `image` is the display render
// (luminance of its first three channels, sRGB-encoded, is used).
struct ScissorsCosts {
  int width = 0, height = 0;
  std::vector<float> fz, fg;  // per pixel
  std::vector<float> dx, dy;  // unit vector perpendicular to the gradient, per pixel
};
ScissorsCosts scissors_costs(const Image& image);

// The closed least-cost path through `seeds` (x0, y0, x1, y1, ...; display pixels, at least 2
// points), as pixel indices in order.
std::vector<int> scissors_path(const ScissorsCosts& costs, const std::vector<double>& seeds);

// Adds the closed path and its inside (even-odd on pixel centers) to the selection.
void add_scissors(Selection& s, const Image& image, const std::vector<double>& seeds);

}  // namespace ibr
