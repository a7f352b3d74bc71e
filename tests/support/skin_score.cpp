#include "support/skin_score.hpp"

#include <algorithm>
#include <unordered_set>

#include "render/mesh.hpp"

namespace ibr::testdata {

SkinScore score_skin_test(const std::vector<DrawItem>& items, const std::vector<Image>& objects,
                          double threshold) {
  SkinScore s;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const DrawItem& item = items[k];
    const Image& obj = objects[k];
    RenderStats st;
    const ItemMesh mesh = build_mesh(item, threshold, st);
    // A kept quad's two triangles, its top-left pixel the least of the first one's corners.
    std::unordered_set<std::uint32_t> kept;
    for (std::size_t q = 0; q < mesh.triangles.size(); q += 6) {
      kept.insert(std::min({mesh.triangles[q], mesh.triangles[q + 1], mesh.triangles[q + 2]}));
    }
    const Image& d = item.data->depth;
    const int w = d.width;
    for (int j = 0; j + 1 < d.height; ++j) {
      for (int i = 0; i + 1 < w; ++i) {
        const std::size_t a = std::size_t(j) * w + i, px[4] = {a, a + 1, a + w, a + w + 1};
        float lo = 1e30f, hi = 0;
        bool valid = true, same = true;
        for (std::size_t p : px) {
          valid &= item.data->disparity.pixels[p] > 0;
          lo = std::min(lo, d.pixels[p]), hi = std::max(hi, d.pixels[p]);
          same &= obj.pixels[p] == obj.pixels[a];
        }
        if (!valid) continue;
        const bool removed = !kept.count(std::uint32_t(a));
        if (!same && hi > 1.05f * lo) {
          ++s.skins;
          s.skins_removed += removed;
        } else if (same) {
          ++s.surfaces;
          s.surfaces_removed += removed;
        }
      }
    }
  }
  return s;
}

}  // namespace ibr::testdata
