// Rim interpolation (edit/rim_depth.hpp): per unknown pixel, the nearest known pixel in each of
// the four directions (Fehn 2004, "Depth-image-based rendering, compression and transmission
// for a new approach on 3D-TV", §4's background-side hole filling, along columns as well as
// rows).
#include "edit/rim_depth.hpp"

#include <algorithm>
#include <cmath>

namespace ibr {

namespace {

struct End {
  float value = 0;
  int distance = 0;  // 0: none in that direction
};

// The nearest known pixel before each pixel of a line of n pixels (its k-th pixel is image
// pixel at(k), out[slot(k)] its entry), scanning forward; a pixel neither known nor unknown
// stops the scan.
template <class At, class Slot>
void scan(int n, At at, Slot slot, const std::vector<float>& value,
          const std::vector<std::uint8_t>& unknown, const std::vector<std::uint8_t>& known,
          std::vector<End>& out) {
  int last = -1;
  for (int k = 0; k < n; ++k) {
    const std::size_t p = at(k);
    if (known[p]) {
      last = k;
    } else if (!unknown[p]) {
      last = -1;
    } else if (last >= 0) {
      out[slot(k)] = {value[at(last)], k - last};
    }
  }
}

bool same_surface(const End& a, const End& b) {
  return a.distance && b.distance &&
         std::abs(a.value - b.value) <= kRimSameSurface * std::max(a.value, b.value);
}

float between(const End& a, const End& b) {  // linear along the line
  return (a.value * b.distance + b.value * a.distance) / float(a.distance + b.distance);
}

}  // namespace

void depth_from_rim(int w, int h, std::vector<float>& value, std::vector<std::uint8_t>& unknown,
                    const std::vector<std::uint8_t>& known, const std::vector<float>& front,
                    std::vector<std::uint8_t>* enclosed, std::array<int, 4> window) {
  if (enclosed) enclosed->assign(value.size(), 0);
  // The window and one pixel around it: a scan from inside ends there at the latest.
  const int x0 = std::max(0, window[0] - 1), y0 = std::max(0, window[1] - 1);
  const int x1 = std::min(w, window[2] + 1), y1 = std::min(h, window[3] + 1);
  if (x1 <= x0 || y1 <= y0) return;
  const int ww = x1 - x0, wh = y1 - y0;
  const std::size_t n = std::size_t(ww) * wh;
  std::vector<End> left(n), right(n), up(n), down(n);
  for (int j = 0; j < wh; ++j) {
    const std::size_t row = std::size_t(y0 + j) * w + x0, slot = std::size_t(j) * ww;
    scan(
        ww, [&](int k) { return row + k; }, [&](int k) { return slot + k; }, value, unknown, known,
        left);
    scan(
        ww, [&](int k) { return row + (ww - 1 - k); }, [&](int k) { return slot + (ww - 1 - k); },
        value, unknown, known, right);
  }
  for (int i = 0; i < ww; ++i) {
    const auto at = [&](int k) { return std::size_t(y0 + k) * w + x0 + i; };
    const auto slot = [&](int k) { return std::size_t(k) * ww + i; };
    scan(wh, at, slot, value, unknown, known, up);
    scan(
        wh, [&](int k) { return at(wh - 1 - k); }, [&](int k) { return slot(wh - 1 - k); }, value,
        unknown, known, down);
  }
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t p = std::size_t(y0 + int(s / ww)) * w + x0 + int(s % ww);
    if (!unknown[p]) continue;
    End* const ends[4] = {&left[s], &right[s], &up[s], &down[s]};
    for (End* e : ends) {
      if (e->distance && e->value > front[p]) *e = End{};
    }
    const End &l = *ends[0], &r = *ends[1], &u = *ends[2], &d = *ends[3];
    const bool across = same_surface(l, r), along = same_surface(u, d);
    if (enclosed) (*enclosed)[p] = across || along;
    if (across && along) {  // both: the shorter span counts more
      const float a = between(l, r), b = between(u, d);
      const float sa = float(l.distance + r.distance), sb = float(u.distance + d.distance);
      value[p] = (a * sb + b * sa) / (sa + sb);
    } else if (across || along) {
      value[p] = across ? between(l, r) : between(u, d);
    } else {
      float farthest = 0;  // the background side: the smallest disparity of the ends found
      bool any = false;
      for (const End* e : ends) {
        if (!e->distance) continue;
        farthest = any ? std::min(farthest, e->value) : e->value;
        any = true;
      }
      if (any) {
        value[p] = farthest;
      } else {
        unknown[p] = 0;
      }
    }
  }
}

}  // namespace ibr
