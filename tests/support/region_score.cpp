#include "support/region_score.hpp"

#include <cmath>

#include "warp/warp.hpp"

namespace ibr::testdata {

double region_psnr(const Image& got, const Image& truth, const std::vector<std::uint8_t>& region) {
  double se = 0;
  std::size_t n = 0;
  const auto q = [](float v) { return std::round(255 * linear_to_srgb(v)); };
  for (std::size_t p = 0; p < region.size(); ++p) {
    if (!region[p]) continue;
    const bool hole = got.pixels[p * 4 + 3] == 0;
    for (int k = 0; k < 3; ++k) {
      const double e = (hole ? 0.0 : q(got.pixels[p * 4 + k])) - q(truth.pixels[p * 3 + k]);
      se += e * e;
    }
    ++n;
  }
  if (n == 0) return NAN;
  return se == 0 ? INFINITY : 10 * std::log10(255.0 * 255.0 / (se / (3.0 * n)));
}

std::vector<std::uint8_t> seen_by_references(const Camera& view, const Image& bare_z,
                                             const std::vector<std::uint8_t>& region,
                                             std::span<const Camera> refs,
                                             std::span<const Image> ref_z, int own) {
  std::vector<std::uint8_t> out(region.size(), 0);
  for (std::size_t p = 0; p < region.size(); ++p) {
    if (!region[p] || !(bare_z.pixels[p] > 0)) continue;
    const glm::dvec3 x = world_point(view, pixel_center(int(p % view.width)),
                                     pixel_center(int(p / view.width)), 1.0 / bare_z.pixels[p]);
    for (std::size_t c = 0; c < refs.size() && !out[p]; ++c) {
      if (int(c) == own) continue;
      const Projected q = project(refs[c], x);
      const int i = int(std::floor(q.x)), j = int(std::floor(q.y));
      if (!q.in_front || i < 0 || j < 0 || i >= refs[c].width || j >= refs[c].height) continue;
      out[p] = std::abs(ref_z[c].at(i, j) - q.z) <= 0.005 * q.z;
    }
  }
  return out;
}

}  // namespace ibr::testdata
