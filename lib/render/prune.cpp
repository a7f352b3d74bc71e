// The pruner of prune.hpp (Boyce et al. 2021, MPEG Immersive Video's pruning of additional
// views against basic views by reprojected depth).
#include "render/prune.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/parallel.hpp"
#include "warp/warp.hpp"

namespace ibr {
namespace {

// Per pixel of b (j * width + i): nonzero where it reprojects into a kept quad of a, away
// from a's mesh border, with a disparity that agrees within kPruneTolerance (prune.hpp).
std::vector<std::uint8_t> covered_pixels(const DrawItem& a, const std::vector<std::uint8_t>& inner,
                                         const DrawItem& b, int threads) {
  const Image& db = b.data->disparity;
  const Image& da = a.data->disparity;
  const int wb = db.width, hb = db.height, wa = da.width, ha = da.height;
  std::vector<std::uint8_t> out(std::size_t(wb) * hb, 0);
  if (inner.size() != std::size_t(wa) * ha) return out;
  // b's pixels into a's image: both at the same transform, so it cancels.
  const glm::dmat4 M = warp_matrix(b.info->camera, glm::dmat4(1.0), a.info->camera);
  const float* d = da.pixels.data();
  for_each_band(hb, band_threads(threads, hb, 16), [&](int, int j0, int j1) {
    for_each_warped_pixel(M, db, 0, wb, j0, j1, [&](int i, int j, double x, double y, double disp) {
      // a's quad under (x, y): pixel centers at k + 0.5; its triangle split top-right to
      // bottom-left (mesh.hpp), on which the mesh interpolates disparity linearly.
      const double u = x - 0.5, v = y - 0.5;
      if (!(u >= 0 && v >= 0 && u < wa - 1 && v < ha - 1)) return;
      const int qi = int(u), qj = int(v);
      const std::size_t q = std::size_t(qj) * wa + std::size_t(qi);
      if (!inner[q]) return;
      const double fx = u - qi, fy = v - qj;
      const double tl = d[q], tr = d[q + 1], bl = d[q + wa], br = d[q + wa + 1];
      const double at = fx + fy <= 1 ? tl + fx * (tr - tl) + fy * (bl - tl)
                                     : br + (1 - fx) * (bl - br) + (1 - fy) * (tr - br);
      if (std::abs(at - disp) <= kPruneTolerance * disp) out[std::size_t(j) * wb + i] = 1;
    });
  });
  return out;
}

}  // namespace

std::vector<std::uint8_t> inner_quads(const ItemTopology& t, int width, int height) {
  // Kept quads whose eight neighbours are kept too: a pixel of another reference landing in
  // one lies a quad inside this mesh, so that reference's quads around it do not reach past
  // this mesh's border (its kept quads make a staircase there, which they may cut across).
  std::vector<std::uint8_t> inner(t.kept.size(), 0);
  if (t.kept.size() != std::size_t(width) * height) return inner;
  for (int j = 1; j < height - 2; ++j) {
    for (int i = 1; i < width - 2; ++i) {
      bool all = true;
      for (int v = -1; v <= 1 && all; ++v) {
        const std::uint8_t* row = &t.kept[std::size_t(j + v) * width + i - 1];
        all = row[0] && row[1] && row[2];
      }
      inner[std::size_t(j) * width + i] = all;
    }
  }
  return inner;
}

bool may_prune(const DrawItem& a, const DrawItem& b) {
  return a.world_from_object == b.world_from_object && a.layer == b.layer && a.dim == b.dim &&
         a.row_begin == 0 && b.row_begin == 0 && a.row_end < 0 && b.row_end < 0 && a.data != b.data;
}

std::vector<int> prune_order(const std::vector<DrawItem>& items, const Camera& display) {
  std::vector<double> distance(items.size());
  for (std::size_t k = 0; k < items.size(); ++k) {
    const glm::dvec3 eye =
        glm::dvec3(items[k].world_from_object * glm::dvec4(items[k].info->camera.eyep, 1.0));
    distance[k] = glm::length(eye - display.eyep);
  }
  std::vector<int> by(items.size());
  std::iota(by.begin(), by.end(), 0);
  std::stable_sort(by.begin(), by.end(), [&](int x, int y) { return distance[x] < distance[y]; });
  std::vector<int> rank(items.size());
  for (std::size_t r = 0; r < by.size(); ++r) rank[by[r]] = int(r);
  return rank;
}

PairCover pair_cover(const DrawItem& a, const std::vector<std::uint8_t>& inner_a, const DrawItem& b,
                     const ItemTopology& tb, int threads) {
  const std::vector<std::uint8_t> px = covered_pixels(a, inner_a, b, threads);
  const int w = b.data->disparity.width, h = b.data->disparity.height;
  const std::vector<std::uint32_t> sat = summed_area(px.data(), w, h, std::size_t(w));
  // Pixels [i0, i1] x [j0, j1] all covered.
  auto all = [&](int i0, int j0, int i1, int j1) {
    const std::size_t s = std::size_t(w) + 1;
    const std::uint32_t n = sat[(j1 + 1) * s + i1 + 1] - sat[j0 * s + i1 + 1] -
                            sat[(j1 + 1) * s + i0] + sat[j0 * s + i0];
    return n == std::uint32_t(i1 - i0 + 1) * std::uint32_t(j1 - j0 + 1);
  };
  PairCover c;
  for (int p = 0; p < 2; ++p) {
    const ItemTopology::Part& part = tb.parts[p];
    c.triangles[p].resize(part.blocks.size());
    for (std::size_t t = 0; t < part.blocks.size(); ++t) {
      const std::array<std::uint16_t, 4>& k = part.blocks[t];  // pixels [i0, i1] x [j0, j1]
      c.triangles[p][t] = all(k[0], k[1], k[2], k[3]);
    }
  }
  return c;
}

const std::vector<std::uint8_t>& PruneCache::inner(const DrawItem& a, const ItemTopology& ta) {
  const InnerKey key{a.data, a.mask, &ta};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = inner_.find(key); it != inner_.end()) return it->second;
  }
  const Image& d = a.data->disparity;
  std::vector<std::uint8_t> v = inner_quads(ta, d.width, d.height);
  std::lock_guard<std::mutex> lock(mutex_);
  return inner_.try_emplace(key, std::move(v)).first->second;
}

const PairCover& PruneCache::get(const DrawItem& a, const ItemTopology& ta, const DrawItem& b,
                                 const ItemTopology& tb, int threads) {
  const Key key{a.data, a.mask, &ta, b.data, b.mask, &tb};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = covers_.find(key); it != covers_.end()) return it->second;
  }
  // Outside the lock: pairs build side by side.
  PairCover c = pair_cover(a, inner(a, ta), b, tb, threads);
  std::lock_guard<std::mutex> lock(mutex_);
  return covers_.try_emplace(key, std::move(c)).first->second;
}

}  // namespace ibr
