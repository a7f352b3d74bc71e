#include "render/post.hpp"

#include <algorithm>

namespace ibr {

void downsample(int n, Image& color, Image& z, std::vector<std::uint32_t>& ids) {
  const int w = color.width / n, h = color.height / n;
  Image c(w, h, 4), zz(w, h, 1);
  std::vector<std::uint32_t> out_ids(ids.empty() ? 0 : std::size_t(w) * h * 4, ~0u);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      double sum[3] = {0, 0, 0};
      int covered = 0;
      float best = 0;
      std::size_t best_k = 0;
      for (int y = j * n; y < (j + 1) * n; ++y) {
        for (int x = i * n; x < (i + 1) * n; ++x) {
          if (color.at(x, y, 3) <= 0) continue;
          ++covered;
          for (int ch = 0; ch < 3; ++ch) sum[ch] += color.at(x, y, ch);
          float zv = z.at(x, y);
          if (zv > 0 && (best == 0 || zv < best))
            best = zv, best_k = std::size_t(y) * color.width + x;
        }
      }
      if (covered == 0) continue;
      for (int ch = 0; ch < 3; ++ch) c.at(i, j, ch) = float(sum[ch] / covered);
      c.at(i, j, 3) = float(covered) / float(n * n);
      zz.at(i, j) = best;
      if (!ids.empty() && best > 0) {
        std::copy_n(ids.begin() + 4 * best_k, 4, out_ids.begin() + 4 * (std::size_t(j) * w + i));
      }
    }
  }
  color = std::move(c);
  z = std::move(zz);
  ids = std::move(out_ids);
}

void fill_holes(Image& color, Image& z, int max_fronts) {
  const int w = color.width, h = color.height;
  auto filled = [&](int i, int j) { return color.at(i, j, 3) > 0; };
  std::vector<int> front;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      if (filled(i, j)) continue;
      bool edge = false;
      for (int dj = -1; dj <= 1 && !edge; ++dj) {
        for (int di = -1; di <= 1 && !edge; ++di) {
          int x = i + di, y = j + dj;
          edge = x >= 0 && x < w && y >= 0 && y < h && filled(x, y);
        }
      }
      if (edge) front.push_back(j * w + i);
    }
  }
  std::vector<char> queued(std::size_t(w) * h, 0);
  for (int k : front) queued[k] = 1;
  struct Fill {
    int k;
    float rgb[3];
    float z;
  };
  std::vector<Fill> fills;
  for (int fronts = 0; fronts < max_fronts && !front.empty(); ++fronts) {
    fills.clear();
    for (int k : front) {  // every fill of this front reads the state before the front
      int i = k % w, j = k / w, best = -1;
      float best_z = -1;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          int x = i + di, y = j + dj;
          if (x < 0 || x >= w || y < 0 || y >= h || !filled(x, y)) continue;
          float zv = z.at(x, y);
          if (zv > best_z) best_z = zv, best = y * w + x;
        }
      }
      if (best < 0) continue;
      Fill f{k,
             {color.pixels[4 * best], color.pixels[4 * best + 1], color.pixels[4 * best + 2]},
             best_z};
      fills.push_back(f);
    }
    std::vector<int> next;
    for (const Fill& f : fills) {
      for (int c = 0; c < 3; ++c) color.pixels[4 * f.k + c] = f.rgb[c];
      color.pixels[4 * f.k + 3] = 1.f;
      z.pixels[f.k] = f.z;
    }
    for (const Fill& f : fills) {
      int i = f.k % w, j = f.k / w;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          int x = i + di, y = j + dj;
          if (x < 0 || x >= w || y < 0 || y >= h || filled(x, y) || queued[y * w + x]) continue;
          queued[y * w + x] = 1;
          next.push_back(y * w + x);
        }
      }
    }
    std::sort(next.begin(), next.end());
    front = std::move(next);
  }
}

}  // namespace ibr
