// Even-odd polygon fill on pixel centers by scanlines over an active edge list (the contract
// is in raster/polygon_fill.hpp).
#include "raster/polygon_fill.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ibr {

void fill_polygon(std::vector<std::uint8_t>& m, int width, int height,
                  const std::vector<double>& xy) {
  const std::size_t n = xy.size() / 2;
  if (n < 3 || width <= 0 || height <= 0) return;
  struct Edge {
    double xa, ya, xb, yb;
    int j0, j1;  // rows whose centers it may cross
  };
  std::vector<Edge> edges;
  for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
    const double xa = xy[2 * a], ya = xy[2 * a + 1], xb = xy[2 * b], yb = xy[2 * b + 1];
    if (!(ya != yb) || !std::isfinite(xa) || !std::isfinite(ya) || !std::isfinite(xb) ||
        !std::isfinite(yb))
      continue;
    const double lo = std::clamp(std::min(ya, yb), -2.0, height + 2.0);
    const double hi = std::clamp(std::max(ya, yb), -2.0, height + 2.0);
    const int j0 = std::max(0, int(std::floor(lo - 0.5)) - 1);
    const int j1 = std::min(height - 1, int(std::ceil(hi - 0.5)) + 1);
    if (j0 <= j1) edges.push_back({xa, ya, xb, yb, j0, j1});
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& p, const Edge& q) { return p.j0 < q.j0; });
  std::vector<const Edge*> active;
  std::vector<double> xs;
  std::size_t next = 0;
  for (int j = 0; j < height; ++j) {
    while (next < edges.size() && edges[next].j0 <= j) active.push_back(&edges[next++]);
    std::erase_if(active, [j](const Edge* e) { return e->j1 < j; });
    const double y = j + 0.5;
    xs.clear();
    for (const Edge* e : active) {
      if ((e->ya > y) != (e->yb > y)) {
        const double x = (e->xb - e->xa) * (y - e->ya) / (e->yb - e->ya) + e->xa;
        xs.push_back(std::isnan(x) ? width + 1.0 : x);  // NaN only from overflowing inputs
      }
    }
    std::sort(xs.begin(), xs.end());
    // A center x is inside when an odd number of crossings lie right of it: x in [c1, c2), ...
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const double c0 = std::clamp(xs[k], -1.0, width + 1.0);
      const double c1 = std::clamp(xs[k + 1], -1.0, width + 1.0);
      int i0 = int(std::ceil(c0 - 0.5)), i1 = int(std::ceil(c1 - 0.5));
      while (i0 + 0.5 < c0) ++i0;
      while (i0 - 0.5 >= c0) --i0;
      while (i1 + 0.5 < c1) ++i1;
      while (i1 - 0.5 >= c1) --i1;  // i1: first center >= c1
      i0 = std::max(i0, 0), i1 = std::min(i1, width);
      if (i0 < i1) std::memset(m.data() + std::size_t(j) * width + i0, 1, std::size_t(i1 - i0));
    }
  }
}

}  // namespace ibr
