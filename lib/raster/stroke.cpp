// Thesis §6.2.1's brush: a thick line is the discs at its ends joined by the Bresenham lines
// between corresponding pixels of the two discs, rasterized row by row as spans.
#include "raster/stroke.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <sstream>

namespace ibr {
namespace {

using Mask = std::vector<std::uint8_t>;

// ---- brush discs -------------------------------------------------------------------------

// The pixels of a disc as offsets from its anchor pixel: row top + k spans lo[k]..hi[k].
// Odd diameters are centered on the anchor's center, even ones on its top-left corner.
struct Disc {
  bool corner = false;
  int top = 0;
  std::vector<int> lo, hi;
  int reach = 0;  // largest |offset| of any pixel
};

double usable_brush(double brush) {
  if (!(brush >= 1)) return 1;  // also NaN
  return std::min(brush, kMaxBrush);
}

Disc make_disc(double brush) {
  const double d = usable_brush(brush), r = d / 2, r2 = r * r * (1 + 1e-12);
  Disc disc;
  disc.corner = std::llround(d) % 2 == 0;
  const double s = disc.corner ? 0.5 : 0.0;  // pixel a + o has center a + o + 0.5
  const int n = int(std::ceil(r)) + 1;
  bool first = true;
  for (int oy = -n; oy <= n; ++oy) {
    const double t = r2 - (oy + s) * (oy + s);
    if (t < 0) continue;
    const double h = std::sqrt(t);
    const int lo = int(std::ceil(-h - s)), hi = int(std::floor(h - s));
    if (lo > hi) continue;
    if (first) disc.top = oy, first = false;
    disc.lo.push_back(lo);
    disc.hi.push_back(hi);
    disc.reach = std::max({disc.reach, -lo, hi, std::abs(oy)});
  }
  return disc;
}

int anchor_of(double v, const Disc& disc) {
  return int(std::floor(disc.corner ? v + 0.5 : v));
}

// Clips the segment to [x_min, x_max] x [y_min, y_max] (Liang-Barsky); false if it misses.
bool clip_segment(double& x0, double& y0, double& x1, double& y1, double x_min, double y_min,
                  double x_max, double y_max) {
  const double dx = x1 - x0, dy = y1 - y0;
  if (!std::isfinite(dx) || !std::isfinite(dy)) return false;
  double t0 = 0, t1 = 1;
  auto edge = [&](double p, double q) {  // keeps p * t <= q
    if (p == 0) return q >= 0;
    const double t = q / p;
    if (p < 0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
    return true;
  };
  if (!edge(-dx, x0 - x_min) || !edge(dx, x_max - x0) || !edge(-dy, y0 - y_min) ||
      !edge(dy, y_max - y0)) {
    return false;
  }
  const double ax = x0 + t0 * dx, ay = y0 + t0 * dy, bx = x0 + t1 * dx, by = y0 + t1 * dy;
  x0 = std::clamp(ax, x_min, x_max), y0 = std::clamp(ay, y_min, y_max);
  x1 = std::clamp(bx, x_min, x_max), y1 = std::clamp(by, y_min, y_max);
  return true;
}

// Paints into `m` the union of the Bresenham lines from anchor0 + o to anchor1 + o over the
// disc's offsets o, which includes the discs at both ends. Row by row: the line's pixels in
// row y form one run [xlo(y), xhi(y)], so the union in target row Y is the union over the disc
// rows dj of [xlo(Y - dj) + lo(dj), xhi(Y - dj) + hi(dj)], and those intervals chain (each
// touches the next, the line being 8-connected and monotone), so it is one span.
struct StrokeRaster {
  int width, height;
  Mask& mask;
  const Disc& disc;
  bool have_last = false;
  int last_x = 0, last_y = 0;

  void segment(double x0, double y0, double x1, double y1) {
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1))
      return;
    const double m = disc.reach + 2.0;
    if (!clip_segment(x0, y0, x1, y1, -m, -m, width + m, height + m)) return;
    const int ax = anchor_of(x0, disc), ay = anchor_of(y0, disc);
    const int bx = anchor_of(x1, disc), by = anchor_of(y1, disc);
    // A point in the pixel just stamped (dense freehand input) adds nothing.
    const bool same = ax == bx && ay == by;
    if (same && have_last && ax == last_x && ay == last_y) return;
    have_last = true, last_x = bx, last_y = by;

    const int ly0 = std::min(ay, by), ly1 = std::max(ay, by);
    std::vector<int> xlo(std::size_t(ly1 - ly0 + 1), INT_MAX), xhi(xlo.size(), INT_MIN);
    for (auto [x, y] : bresenham_line(ax, ay, bx, by)) {
      xlo[y - ly0] = std::min(xlo[y - ly0], x);
      xhi[y - ly0] = std::max(xhi[y - ly0], x);
    }
    const int rows = int(disc.lo.size());
    const int d_first = disc.top, d_last = disc.top + rows - 1;
    const int y_first = std::max(0, ly0 + d_first), y_last = std::min(height - 1, ly1 + d_last);
    for (int Y = y_first; Y <= y_last; ++Y) {
      const int dj0 = std::max(d_first, Y - ly1), dj1 = std::min(d_last, Y - ly0);
      int lo = INT_MAX, hi = INT_MIN;
      for (int dj = dj0; dj <= dj1; ++dj) {
        const int k = dj - disc.top, row = Y - dj - ly0;
        lo = std::min(lo, xlo[row] + disc.lo[k]);
        hi = std::max(hi, xhi[row] + disc.hi[k]);
      }
      lo = std::max(lo, 0), hi = std::min(hi, width - 1);
      if (lo <= hi)
        std::memset(mask.data() + std::size_t(Y) * width + lo, 1, std::size_t(hi - lo + 1));
    }
  }
};

}  // namespace

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string brush_problem(double brush) {
  if (!(brush > 0)) return "must be > 0, got " + number_text(brush);
  if (brush > kMaxBrush) return "must be at most 4096 pixels, got " + number_text(brush);
  return {};
}

Status check_stroke(const std::vector<double>& xy, double brush) {
  if (const std::string p = brush_problem(brush); !p.empty()) return fail("brush " + p);
  if (xy.size() % 2 != 0)
    return fail("a stroke needs x, y pairs, got " + std::to_string(xy.size()) + " numbers");
  if (xy.size() / 2 > kMaxStrokePoints) {
    return fail("a stroke of " + std::to_string(xy.size() / 2) + " points is more than " +
                std::to_string(kMaxStrokePoints));
  }
  for (double v : xy) {
    if (!std::isfinite(v)) return fail("a stroke coordinate is not finite");
  }
  return {};
}

std::vector<std::pair<int, int>> bresenham_line(int x0, int y0, int x1, int y1) {
  const long long dx = std::llabs((long long)x1 - x0), dy = -std::llabs((long long)y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  std::vector<std::pair<int, int>> line;
  line.reserve(std::size_t(std::max(dx, -dy)) + 1);
  long long err = dx + dy;
  for (int x = x0, y = y0;;) {
    line.emplace_back(x, y);
    if (x == x1 && y == y1) break;
    const long long e2 = 2 * err;
    if (e2 >= dy) err += dy, x += sx;
    if (e2 <= dx) err += dx, y += sy;
  }
  return line;
}

std::vector<std::uint8_t> stroke_footprint(int width, int height, const std::vector<double>& xy,
                                           double brush) {
  width = std::max(width, 0), height = std::max(height, 0);
  Mask mask(std::size_t(width) * height, 0);
  if (mask.empty() || xy.size() < 2) return mask;
  const Disc disc = make_disc(brush);
  StrokeRaster raster{width, height, mask, disc};
  if (xy.size() < 4) {
    raster.segment(xy[0], xy[1], xy[0], xy[1]);
    return mask;
  }
  for (std::size_t k = 0; k + 3 < xy.size(); k += 2)
    raster.segment(xy[k], xy[k + 1], xy[k + 2], xy[k + 3]);
  return mask;
}

}  // namespace ibr
