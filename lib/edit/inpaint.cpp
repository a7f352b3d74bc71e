// Exemplar inpainting (edit/inpaint.hpp): Efros and Leung 1999, in Criminisi et al. 2004's
// onion-peel order, with PatchMatch's (Barnes et al. 2009) propagated candidates.
#include "edit/inpaint.hpp"

#include <algorithm>
#include <limits>

#include "core/parallel.hpp"

namespace ibr {

namespace {

// Weight of the squared relative disparity difference against the mean squared color
// difference (linear RGB, summed over channels): 10% apart in depth costs as much as 0.1 of
// difference in every channel, so a surface fills from itself when its neighbour looks alike.
constexpr double kDepthWeight = 1.0;
constexpr int kDi[4] = {1, -1, 0, 0}, kDj[4] = {0, 0, 1, -1};

// The targets' box (x0, y0, x1, y1 exclusive) and, per pixel of it, the 4-neighbour distance
// of each target from the nearest non-target pixel that has a color (a source, or a pixel the
// caller filled already): 0 for non-targets, -1 for targets none reaches. Outside the box
// every pixel is a non-target.
struct Peel {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::vector<int> dist;
  // The box index of image pixel (i, j), or -1 outside the box.
  std::int64_t at(int i, int j) const {
    if (i < x0 || j < y0 || i >= x1 || j >= y1) return -1;
    return std::int64_t(j - y0) * (x1 - x0) + (i - x0);
  }
};

Peel peel_order(int w, int h, const std::vector<std::uint8_t>& source,
                const std::vector<std::uint8_t>& target) {
  Peel o{w, h, 0, 0, {}};
  for (std::size_t p = 0; p < target.size(); ++p) {
    if (!target[p]) continue;
    const int i = int(p % w), j = int(p / w);
    o.x0 = std::min(o.x0, i), o.y0 = std::min(o.y0, j);
    o.x1 = std::max(o.x1, i + 1), o.y1 = std::max(o.y1, j + 1);
  }
  if (o.x1 <= o.x0) return Peel{};
  o.dist.assign(std::size_t(o.x1 - o.x0) * (o.y1 - o.y0), 0);
  std::vector<std::size_t> ring;
  for (int j = o.y0; j < o.y1; ++j) {
    for (int i = o.x0; i < o.x1; ++i) {
      const std::size_t p = std::size_t(j) * w + i;
      if (!target[p]) continue;
      int& d = o.dist[std::size_t(o.at(i, j))];
      d = -1;
      for (int k = 0; k < 4; ++k) {
        const int a = i + kDi[k], b = j + kDj[k];
        if (a >= 0 && b >= 0 && a < w && b < h && source[std::size_t(b) * w + a]) d = 1;
      }
      if (d == 1) ring.push_back(p);
    }
  }
  for (int d = 1; !ring.empty(); ++d) {
    std::vector<std::size_t> next;
    for (std::size_t p : ring) {
      const int i = int(p % w), j = int(p / w);
      for (int k = 0; k < 4; ++k) {
        const std::int64_t q = o.at(i + kDi[k], j + kDj[k]);
        if (q < 0 || !target[std::size_t(j + kDj[k]) * w + (i + kDi[k])]) continue;
        if (o.dist[std::size_t(q)] < 0)
          o.dist[std::size_t(q)] = d + 1,
          next.push_back(std::size_t(j + kDj[k]) * w + (i + kDi[k]));
      }
    }
    ring = std::move(next);
  }
  return o;
}

}  // namespace

std::uint64_t inpaint(Image& color, const InpaintInput& in, std::vector<std::uint8_t>& filled,
                      ThreadPool& pool) {
  const int w = color.width, h = color.height, half = in.patch / 2;
  const std::vector<std::uint8_t>& source = *in.source;
  const std::vector<std::uint8_t>& target = *in.target;
  const std::vector<float>& disparity = *in.disparity;
  filled.assign(target.size(), 0);
  // Integral image of the sources: a center is valid when its whole patch is source.
  std::vector<std::uint32_t> sum(std::size_t(w + 1) * (h + 1), 0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      sum[std::size_t(j + 1) * (w + 1) + i + 1] =
          source[std::size_t(j) * w + i] + sum[std::size_t(j) * (w + 1) + i + 1] +
          sum[std::size_t(j + 1) * (w + 1) + i] - sum[std::size_t(j) * (w + 1) + i];
    }
  }
  const std::uint32_t full = std::uint32_t(in.patch * in.patch);
  auto center_ok = [&](int i, int j) {
    if (i - half < 0 || j - half < 0 || i + half >= w || j + half >= h) return false;
    const std::size_t x0 = i - half, x1 = i + half + 1, y0 = j - half, y1 = j + half + 1;
    return sum[y1 * (w + 1) + x1] - sum[y0 * (w + 1) + x1] - sum[y1 * (w + 1) + x0] +
               sum[y0 * (w + 1) + x0] ==
           full;
  };
  const Peel peel = peel_order(w, h, source, target);
  // Per box pixel: its ring (0: no target), and the source center the target took (-1: none).
  auto dist_of = [&](int i, int j) {
    const std::int64_t q = peel.at(i, j);
    return q < 0 ? 0 : peel.dist[std::size_t(q)];
  };
  int deepest = 0;
  for (int v : peel.dist) deepest = std::max(deepest, v);
  std::vector<std::vector<std::size_t>> rings(std::size_t(deepest) + 1);
  for (int j = peel.y0; j < peel.y1; ++j) {
    for (int i = peel.x0; i < peel.x1; ++i) {
      const int v = dist_of(i, j);
      if (v > 0) rings[std::size_t(v)].push_back(std::size_t(j) * w + i);
    }
  }
  std::vector<std::int64_t> chosen(peel.dist.size(), -1);
  float* rgb = color.pixels.data();
  const int ch = color.channels;
  const int radius0 = std::max(3 * in.patch, 20), stride0 = std::max(1, in.patch / 3);
  std::uint64_t count = 0;
  for (int d = 1; d <= deepest; ++d) {
    const std::vector<std::size_t>& ring = rings[std::size_t(d)];
    // Pixels with a color when ring d is filled: sources, and targets of rings before it.
    auto has_color = [&](int i, int j) {
      const std::size_t q = std::size_t(j) * w + i;
      const int v = dist_of(i, j);
      return source[q] || (target[q] && v > 0 && v < d && filled[q]);
    };
    for_each_task(pool, ring.size(), [&](std::size_t t) {
      const std::size_t p = ring[t];
      const int pi = int(p % w), pj = int(p / w);
      // The patch's pixels with a color (offsets from p, in row-major order): the same for
      // every candidate, so the cost is summed over them alone, and a candidate is dropped as
      // soon as its partial cost reaches the best one (the same choice as the full sums).
      std::vector<std::ptrdiff_t> known;
      for (int b = -half; b <= half; ++b) {
        for (int a = -half; a <= half; ++a) {
          const int x = pi + a, y = pj + b;
          if (x >= 0 && y >= 0 && x < w && y < h && has_color(x, y))
            known.push_back(std::ptrdiff_t(b) * w + a);
        }
      }
      const double inv_n = known.empty() ? 0.0 : 1.0 / double(known.size());
      double best = std::numeric_limits<double>::infinity();
      std::int64_t pick = -1;
      auto consider = [&](int si, int sj) {
        if (!center_ok(si, sj)) return;
        const std::size_t s = std::size_t(sj) * w + si;
        const double rel = (disparity[s] - disparity[p]) / disparity[p];
        const double depth_cost = kDepthWeight * rel * rel;
        double c = 0;
        for (std::ptrdiff_t o : known) {
          const std::size_t q = std::size_t(std::ptrdiff_t(p) + o),
                            r = std::size_t(std::ptrdiff_t(s) + o);
          for (int k = 0; k < 3; ++k) {
            const double e = rgb[q * ch + k] - rgb[r * ch + k];
            c += e * e;
          }
          if (c * inv_n + depth_cost >= best) return;
        }
        const double total = c * inv_n + depth_cost;
        if (total < best) best = total, pick = std::int64_t(s);
      };
      for (int k = 0; k < 4; ++k) {  // coherence: a filled neighbour's source, shifted
        const int a = pi + kDi[k], b = pj + kDj[k];
        if (a < 0 || b < 0 || a >= w || b >= h) continue;
        const int v = dist_of(a, b);
        const std::int64_t took = v > 0 && v < d ? chosen[std::size_t(peel.at(a, b))] : -1;
        if (took < 0) continue;
        consider(int(took % w) - kDi[k], int(took / w) - kDj[k]);
      }
      // The window's grid (through the pixel's own row and column, so a texture whose period
      // is a multiple of the stride is found in phase), always; widened while no source fits.
      for (int radius = radius0, stride = stride0;
           (radius == radius0 || pick < 0) && radius < 2 * std::max(w, h);
           radius *= 2, stride *= 2) {
        const int reach = radius - radius % stride;
        for (int b = -reach; b <= reach; b += stride) {
          for (int a = -reach; a <= reach; a += stride) consider(pi + a, pj + b);
        }
      }
      if (pick < 0) return;
      chosen[std::size_t(peel.at(pi, pj))] = pick;
      for (int k = 0; k < 3; ++k) rgb[p * ch + k] = rgb[std::size_t(pick) * ch + k];
    });
    for (std::size_t p : ring)
      filled[p] = chosen[std::size_t(peel.at(int(p % w), int(p / w)))] >= 0;
  }
  for (std::uint8_t f : filled) count += f;
  return count;
}

}  // namespace ibr
