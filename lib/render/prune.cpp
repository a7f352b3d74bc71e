// The pruner of prune.hpp (Boyce et al. 2021, MPEG Immersive Video's pruning of additional
// views against basic views by reprojected depth).
#include "render/prune.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "render/content_key.hpp"
#include "render/disk_cache.hpp"
#include "warp/warp.hpp"

namespace ibr {

InnerQuads inner_quads(const ItemTopology& t, int width, int height) {
  InnerQuads q;
  q.width = width;
  q.map.assign(t.kept.size(), 0);
  if (t.kept.size() != std::size_t(width) * height || width < 2 || height < 2) return q;
  // Erosion by one quad, separably: a row's runs of three, then three rows of those.
  const int qw = width - 1, qh = height - 1;
  BigVector<std::uint8_t> across(t.kept.size(), 0);
  for (int j = 0; j < qh; ++j) {
    const std::uint8_t* k = &t.kept[std::size_t(j) * width];
    std::uint8_t* o = &across[std::size_t(j) * width];
    for (int i = 1; i + 1 < qw; ++i) o[i] = std::uint8_t(k[i - 1] & k[i] & k[i + 1]);
  }
  for (int j = 1; j + 1 < qh; ++j) {
    const std::uint8_t *a = &across[std::size_t(j - 1) * width], *b = a + width, *c = b + width;
    std::uint8_t* o = &q.map[std::size_t(j) * width];
    for (int i = 0; i < qw; ++i) o[i] = std::uint8_t(a[i] & b[i] & c[i]);
  }
  q.sat = summed_area(q.map.data(), qw, qh, std::size_t(width));
  return q;
}

bool InnerQuads::all(int i0, int j0, int i1, int j1) const {
  const std::size_t s = std::size_t(width);  // (width - 1) + 1 entries per row
  const std::uint32_t n =
      sat[(j1 + 1) * s + i1 + 1] - sat[j0 * s + i1 + 1] - sat[(j1 + 1) * s + i0] + sat[j0 * s + i0];
  return n == std::uint32_t(i1 - i0 + 1) * std::uint32_t(j1 - j0 + 1);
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

PairCover pair_cover(const DrawItem& a, const InnerQuads& inner_a, const DrawItem& b,
                     const ItemTopology& tb) {
  const Image& db = b.data->disparity;
  const Image& da = a.data->disparity;
  const int wb = db.width, wa = da.width, ha = da.height;
  PairCover c;
  if (inner_a.map.size() != std::size_t(wa) * ha || inner_a.sat.empty()) return c;
  // b's pixels into a's image: both at the same transform, so it cancels.
  const glm::dmat4 M = warp_matrix(b.info->camera, glm::dmat4(1.0), a.info->camera);
  const float* d = da.pixels.data();
  // Declared depth noise (render.hpp: kAgreeSigmas): surfaces of a and b within the band the
  // z-test takes for one surface are one here too, in disparity (d disparity = dz / z²).
  const DepthUncertainty &ua = a.info->uncertainty, &ub = b.info->uncertainty;
  const bool noisy = !ua.exact() || !ub.exact();
  auto band = [&](double z) { return kAgreeSigmas * std::sqrt(ua.variance(z) + ub.variance(z)); };
  // Pixel (i, j) of b lands in front of a, in an inner quad of a, at a disparity that agrees
  // with a's mesh there (interpolated on the quad's triangle, split top-right to bottom-left as
  // mesh.hpp draws it) within kPruneTolerance, or the declared noise's band; (u, v): a's quad
  // coordinates of it.
  auto lands = [&](int i, int j, double& u, double& v) {
    const double own = db.pixels[std::size_t(j) * wb + i];
    if (!(own > 0)) return false;
    const glm::dvec4 h = M * glm::dvec4(i + 0.5, j + 0.5, 1.0, own);
    const double disp = h.w / h.z;  // 1 / z in a: > 0 in front
    if (!(disp > 0 && disp < HUGE_VAL)) return false;
    u = h.x / h.z - 0.5, v = h.y / h.z - 0.5;  // a's pixel centers on integers
    if (!(u >= 0 && v >= 0 && u < wa - 1 && v < ha - 1)) return false;
    const int qi = int(u), qj = int(v);
    const std::size_t q = std::size_t(qj) * wa + std::size_t(qi);
    if (!inner_a.map[q]) return false;
    const double fx = u - qi, fy = v - qj;
    const double tl = d[q], tr = d[q + 1], bl = d[q + wa], br = d[q + wa + 1];
    const double at = fx + fy <= 1 ? tl + fx * (tr - tl) + fy * (bl - tl)
                                   : br + (1 - fx) * (bl - br) + (1 - fy) * (tr - br);
    const double tolerance = kPruneTolerance * disp;
    return std::abs(at - disp) <=
           (noisy ? std::max(tolerance, band(1 / disp) * disp * disp) : tolerance);
  };
  // A quad or merged block of b (pixels [i0, i1] x [j0, j1], planar) is covered when its four
  // corners land (lands) and every quad of a in the box of where they land is inner: b's block
  // projects into a's image as the convex quad of its corners, inside that box, and a's mesh
  // is whole there (no border, so no other surface in front of it within the box).
  auto covered = [&](const std::array<std::uint16_t, 4>& k) {
    double u0 = HUGE_VAL, u1 = -HUGE_VAL, v0 = HUGE_VAL, v1 = -HUGE_VAL;
    for (const auto& [i, j] : {std::pair{k[0], k[1]}, std::pair{k[2], k[1]}, std::pair{k[0], k[3]},
                               std::pair{k[2], k[3]}}) {
      double u = 0, v = 0;
      if (!lands(i, j, u, v)) return false;
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    return inner_a.all(int(u0), int(v0), int(u1), int(v1));
  };
  for (int p = 0; p < 2; ++p) {
    const ItemTopology::Part& part = tb.parts[p];
    std::vector<std::uint8_t>& out = c.triangles[p];
    out.resize(part.blocks.size());
    for (std::size_t t = 0; t < part.blocks.size(); ++t) {
      // A block's two triangles are consecutive, and so are its seams (after every other
      // triangle, mesh.hpp): one test per run of equal bounds.
      out[t] = t > 0 && part.blocks[t] == part.blocks[t - 1] ? out[t - 1] : covered(part.blocks[t]);
    }
  }
  return c;
}

const InnerQuads& PruneCache::inner(const DrawItem& a, const ItemTopology& ta) {
  const InnerKey key{a.component, ta.content_key};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = inner_.find(key); it != inner_.end()) {
      it->second.used = true;
      return it->second.value;
    }
  }
  const Image& d = a.data->disparity;
  InnerQuads v = inner_quads(ta, d.width, d.height);
  std::lock_guard<std::mutex> lock(mutex_);
  auto& e = inner_.try_emplace(key, Entry<InnerQuads>{std::move(v)}).first->second;
  e.used = true;
  return e.value;
}

const PairCover* PruneCache::stored(const DrawItem& a, const ItemTopology& ta, const DrawItem& b,
                                    const ItemTopology& tb, const CacheFolder* folder) {
  const std::uint64_t ck = cover_key(ta.content_key, tb.content_key);
  const Key key{a.component, b.component, ck};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = covers_.find(key); it != covers_.end()) {
      it->second.used = true;
      // a's inner quads stay while its pairs are in use, for the pairs to come.
      if (auto in = inner_.find(InnerKey{a.component, ta.content_key}); in != inner_.end())
        in->second.used = true;
      return &it->second.value;
    }
  }
  if (!folder) return nullptr;
  std::optional<PairCover> c = folder->load_cover(ck);
  for (int p = 0; p < 2 && c; ++p) {
    if (c->triangles[p].size() != tb.parts[p].blocks.size()) c.reset();
  }
  if (!c) return nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  ++loads_;
  auto& e = covers_.try_emplace(key, Entry<PairCover>{std::move(*c)}).first->second;
  e.used = true;
  return &e.value;
}

const PairCover& PruneCache::get(const DrawItem& a, const ItemTopology& ta, const DrawItem& b,
                                 const ItemTopology& tb, const CacheFolder* folder) {
  return *obtain(a, ta, b, tb, folder, true);
}

const PairCover* PruneCache::try_get(const DrawItem& a, const ItemTopology& ta, const DrawItem& b,
                                     const ItemTopology& tb, const CacheFolder* folder) {
  return obtain(a, ta, b, tb, folder, false);
}

const PairCover* PruneCache::obtain(const DrawItem& a, const ItemTopology& ta, const DrawItem& b,
                                    const ItemTopology& tb, const CacheFolder* folder, bool wait) {
  if (const PairCover* c = stored(a, ta, b, tb, folder)) return c;
  const std::uint64_t ck = cover_key(ta.content_key, tb.content_key);
  std::optional<CacheClaim> claimed;
  if (folder) {
    claimed = wait ? std::optional(folder->claim(CacheKind::kCover, ck))
                   : folder->try_claim(CacheKind::kCover, ck);
    if (!claimed) return nullptr;
    // Stored by a process that held the claim before.
    if (const PairCover* c = stored(a, ta, b, tb, folder)) return c;
  }
  // Outside the lock: pairs build side by side.
  PairCover c = pair_cover(a, inner(a, ta), b, tb);
  c.key = ck;
  if (folder) folder->store_cover(ck, c);
  const Key key{a.component, b.component, ck};
  std::lock_guard<std::mutex> lock(mutex_);
  auto& e = covers_.try_emplace(key, Entry<PairCover>{std::move(c)}).first->second;
  e.used = true;
  return &e.value;
}

const std::vector<std::uint32_t>& PruneCache::survivors(
    const ItemTopology& t, int p, const std::vector<const PairCover*>& covers) {
  std::vector<std::uint64_t> keys;
  for (const PairCover* c : covers) keys.push_back(c->key);
  SurvivorKey key{t.content_key, p, std::move(keys)};
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = survivors_.find(key);
  if (it == survivors_.end()) {
    std::vector<std::uint32_t> out;
    const std::size_t n = t.parts[p].triangles.size() / 3;
    for (std::size_t q = 0; q < n; ++q) {
      bool gone = false;
      for (const PairCover* c : covers) gone = gone || c->triangles[p][q];
      if (!gone) out.push_back(std::uint32_t(q));
    }
    it =
        survivors_.emplace(std::move(key), Entry<std::vector<std::uint32_t>>{std::move(out)}).first;
  }
  it->second.used = true;
  return it->second.value;
}

void PruneCache::drop_unused() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto drop = [](auto& map) {
    std::erase_if(map, [](const auto& kv) { return !kv.second.used; });
    for (auto& [key, e] : map) e.used = false;
  };
  drop(covers_);
  drop(inner_);
  drop(survivors_);
}

}  // namespace ibr
