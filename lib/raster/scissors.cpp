#include "raster/scissors.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace ibr {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<float> luminance(const Image& img) {
  std::vector<float> l(std::size_t(img.width) * img.height);
  for (std::size_t p = 0; p < l.size(); ++p) {
    const float* px = &img.pixels[p * img.channels];
    const float lin =
        img.channels >= 3 ? 0.2126f * px[0] + 0.7152f * px[1] + 0.0722f * px[2] : px[0];
    l[p] = linear_to_srgb(lin);  // edges as a person sees them
  }
  return l;
}

std::vector<float> blur(const std::vector<float>& v, int w, int h) {  // 1-2-1 twice: sigma ~1
  std::vector<float> a(v.size()), b(v.size());
  auto at = [&](const std::vector<float>& s, int x, int y) {
    return s[std::size_t(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)];
  };
  const std::vector<float>* src = &v;
  for (int pass = 0; pass < 2; ++pass) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x)
        a[std::size_t(y) * w + x] =
            0.25f * at(*src, x - 1, y) + 0.5f * at(*src, x, y) + 0.25f * at(*src, x + 1, y);
    }
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x)
        b[std::size_t(y) * w + x] =
            0.25f * at(a, x, y - 1) + 0.5f * at(a, x, y) + 0.25f * at(a, x, y + 1);
    }
    src = &b;
  }
  return b;
}

}  // namespace

ScissorsCosts scissors_costs(const Image& image) {
  const int w = image.width, h = image.height;
  ScissorsCosts c{w, h, {}, {}, {}, {}};
  const std::vector<float> s = blur(luminance(image), w, h);
  auto at = [&](int x, int y) {
    return s[std::size_t(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)];
  };
  const std::size_t n = std::size_t(w) * h;
  std::vector<float> lap(n), g(n);
  c.dx.resize(n), c.dy.resize(n), c.fz.assign(n, 1.f), c.fg.resize(n);
  float gmax = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      lap[p] = at(x - 1, y) + at(x + 1, y) + at(x, y - 1) + at(x, y + 1) - 4 * at(x, y);
      const float ix = (at(x + 1, y - 1) + 2 * at(x + 1, y) + at(x + 1, y + 1)) -
                       (at(x - 1, y - 1) + 2 * at(x - 1, y) + at(x - 1, y + 1));
      const float iy = (at(x - 1, y + 1) + 2 * at(x, y + 1) + at(x + 1, y + 1)) -
                       (at(x - 1, y - 1) + 2 * at(x, y - 1) + at(x + 1, y - 1));
      g[p] = std::sqrt(ix * ix + iy * iy);
      gmax = std::max(gmax, g[p]);
      const float len = g[p] > 0 ? g[p] : 1.f;
      c.dx[p] = iy / len, c.dy[p] = -ix / len;  // perpendicular to the gradient
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      c.fg[p] = gmax > 0 ? 1.f - g[p] / gmax : 1.f;
      // Zero crossing: the pixel of a sign-changing pair that is closer to zero.
      for (const auto& [ox, oy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        const int qx = x + ox, qy = y + oy;
        if (qx >= w || qy >= h) continue;
        const std::size_t q = std::size_t(qy) * w + qx;
        if ((lap[p] > 0) != (lap[q] > 0)) c.fz[std::abs(lap[p]) <= std::abs(lap[q]) ? p : q] = 0.f;
      }
    }
  }
  return c;
}

std::vector<int> scissors_path(const ScissorsCosts& c, const std::vector<double>& seeds) {
  const int w = c.width, h = c.height;
  const std::size_t n = std::size_t(w) * h;
  auto index = [&](double x, double y) {
    return std::clamp(int(y), 0, h - 1) * w + std::clamp(int(x), 0, w - 1);
  };
  std::vector<int> path;
  const std::size_t k = seeds.size() / 2;
  std::vector<double> dist(n);
  std::vector<int> prev(n);
  for (std::size_t s = 0; s < k; ++s) {
    const int from = index(seeds[2 * s], seeds[2 * s + 1]);
    const int to = index(seeds[2 * ((s + 1) % k)], seeds[2 * ((s + 1) % k) + 1]);
    std::fill(dist.begin(), dist.end(), HUGE_VAL);
    std::fill(prev.begin(), prev.end(), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;  // ties: lower index
    dist[from] = 0;
    queue.push({0.0, from});
    while (!queue.empty()) {
      const auto [d, p] = queue.top();
      queue.pop();
      if (d > dist[p]) continue;
      if (p == to) break;
      const int px = p % w, py = p / w;
      for (int oy = -1; oy <= 1; ++oy) {
        for (int ox = -1; ox <= 1; ++ox) {
          if (!ox && !oy) continue;
          const int qx = px + ox, qy = py + oy;
          if (qx < 0 || qx >= w || qy < 0 || qy >= h) continue;
          const int q = qy * w + qx;
          const double len = (ox && oy) ? std::sqrt(2.0) : 1.0;
          // Gradient direction cost with the link L(p, q) oriented along D'(p) (the paper).
          double lx = ox / len, ly = oy / len;
          if (c.dx[p] * lx + c.dy[p] * ly < 0) lx = -lx, ly = -ly;
          const double dp = std::clamp(c.dx[p] * lx + c.dy[p] * ly, -1.0, 1.0);
          const double dq = std::clamp(lx * c.dx[q] + ly * c.dy[q], -1.0, 1.0);
          const double fd = (2.0 / (3.0 * kPi)) * (std::acos(dp) + std::acos(dq));
          const double cost = (0.43 * c.fz[q] + 0.43 * c.fg[q] + 0.14 * fd) * len;
          if (d + cost < dist[q]) {
            dist[q] = d + cost;
            prev[q] = p;
            queue.push({dist[q], q});
          }
        }
      }
    }
    std::vector<int> leg;
    for (int p = to; p >= 0 && p != from; p = prev[p]) leg.push_back(p);
    leg.push_back(from);
    std::reverse(leg.begin(), leg.end());
    path.insert(path.end(), leg.begin(), leg.end() - 1);  // the next leg starts at `to`
  }
  return path;
}

void add_scissors(Selection& s, const Image& image, const std::vector<double>& seeds) {
  const std::vector<int> path = scissors_path(scissors_costs(image), seeds);
  std::vector<double> xy;
  for (int p : path) {
    xy.push_back(p % s.width + 0.5);
    xy.push_back(p / s.width + 0.5);
    s.selected[std::size_t(p)] = 1;
  }
  if (path.size() >= 3) add_polygon(s, xy);
}

}  // namespace ibr
