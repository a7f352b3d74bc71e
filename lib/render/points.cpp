// Point-mode rendering on the CPU: thesis §4.5's generalized rendering algorithm with a
// z-buffer, through warp/warp.hpp's splat (points.hpp).
#include "render/points.hpp"

#include <algorithm>
#include <cmath>

#include "core/timer.hpp"
#include "warp/warp.hpp"

namespace ibr {
namespace {

// The disparity actually drawn: off-mask pixels zeroed (a copy only when there is a mask).
const Image& drawn_disparity(const DrawItem& item, Image& scratch) {
  if (!item.mask) return item.data->disparity;
  scratch = item.data->disparity;
  for (std::size_t k = 0; k < scratch.pixels.size(); ++k) {
    if (!(*item.mask)[k]) scratch.pixels[k] = 0.f;
  }
  return scratch;
}

glm::vec3 shaded(const glm::vec3& c, std::uint32_t component, bool shade) {
  if (!shade) return c;
  float luma = 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
  return component_hue(component) * (0.3f + 0.7f * luma);
}

}  // namespace

glm::vec3 component_hue(std::uint32_t k) {
  double h = std::fmod(0.11 + 0.618033988749895 * k, 1.0) * 6.0;
  double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  glm::dvec3 c = h < 1   ? glm::dvec3(1, x, 0)
                 : h < 2 ? glm::dvec3(x, 1, 0)
                 : h < 3 ? glm::dvec3(0, 1, x)
                 : h < 4 ? glm::dvec3(0, x, 1)
                 : h < 5 ? glm::dvec3(x, 0, 1)
                         : glm::dvec3(1, 0, x);
  return glm::vec3(0.15 + 0.85 * c);
}

double angle_weight(const glm::dvec3& p, const glm::dvec3& ref_eye) {
  double c = glm::dot(glm::normalize(p - ref_eye), glm::normalize(p));
  return 1.0 / (0.01 + std::acos(std::clamp(c, -1.0, 1.0)));
}

namespace {

// A w x h x c image of zeros, from `images`.
Image take_cleared(ImagePool& images, int w, int h, int c) {
  Image img = images.take(w, h, c);
  std::fill(img.pixels.begin(), img.pixels.end(), 0.f);
  return img;
}

// The weighted blend's pass 2 over out.z (pass 1's z-buffer), one thread in a fixed order
// (sums do not depend on the thread count): every sample within kBlendAgreement of the
// z-buffer adds w * color; out.color's covered pixels become the weighted means.
void blend_weighted(const std::vector<DrawItem>& items, const std::vector<SplatJob>& jobs,
                    const Camera& display, const RenderSettings& s, ThreadPool& pool,
                    RenderResult& out) {
  const std::size_t n = std::size_t(display.width) * display.height;
  std::vector<double> acc(4 * n, 0.0);
  const double half = 0.5 * s.point_size;
  BigVector<float> xyz;
  for (std::size_t k = 0; k < items.size(); ++k) {
    warp_positions(jobs[k].A, *jobs[k].disparity, xyz, pool);
    const Image& color = items[k].colors();
    const glm::dvec3 ref_eye =
        glm::dvec3(items[k].world_from_object * glm::dvec4(items[k].info->camera.eyep, 1.0)) -
        display.eyep;
    for (std::size_t q = 0; q < xyz.size() / 3; ++q) {
      const float z = xyz[3 * q + 2];
      if (!(z > 0)) continue;
      const double x = xyz[3 * q], y = xyz[3 * q + 1];
      const double w = angle_weight(display.ray(x, y) * double(z), ref_eye);
      const glm::vec3 c =
          items[k].dim *
          shaded(glm::vec3(color.pixels[3 * q], color.pixels[3 * q + 1], color.pixels[3 * q + 2]),
                 items[k].component, s.shade_components);
      const int x0 = int(std::ceil(x - half - 0.5)), y0 = int(std::ceil(y - half - 0.5));
      for (int yy = std::max(0, y0); yy < std::min(display.height, y0 + s.point_size); ++yy) {
        for (int xx = std::max(0, x0); xx < std::min(display.width, x0 + s.point_size); ++xx) {
          const std::size_t p = std::size_t(yy) * display.width + xx;
          const float zbuf = out.z.pixels[p];
          if (!(zbuf > 0) || !(std::abs(z - zbuf) <= kBlendAgreement * zbuf)) continue;
          acc[4 * p] += w * c.x, acc[4 * p + 1] += w * c.y, acc[4 * p + 2] += w * c.z;
          acc[4 * p + 3] += w;
        }
      }
    }
  }
  for (std::size_t p = 0; p < n; ++p) {
    if (acc[4 * p + 3] > 0) {
      for (int c = 0; c < 3; ++c)
        out.color.pixels[4 * p + c] = float(acc[4 * p + c] / acc[4 * p + 3]);
    }
  }
}

}  // namespace

RenderResult render_points(const std::vector<DrawItem>& items, const Camera& display,
                           const RenderSettings& s, ImagePool& images, ThreadPool& pool) {
  RenderResult out;
  RenderStats& stats = out.stats;
  auto t0 = Clock::now();
  std::vector<Image> scratch(items.size());
  std::vector<SplatJob> jobs;
  std::vector<std::uint32_t> base;
  std::uint32_t next = 0;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Image& d = drawn_disparity(items[k], scratch[k]);
    jobs.push_back({warp_matrix(items[k].info->camera, items[k].world_from_object, display), &d});
    base.push_back(next);
    next += static_cast<std::uint32_t>(d.pixels.size());
    if (items[k].mask) {
      for (float v : d.pixels) stats.points_drawn += v > 0;
    } else {
      stats.points_drawn += items[k].data->valid_pixels;
    }
  }
  IdBuffer zb(display.width, display.height);
  splat_ids(jobs, base, s.point_size, zb, pool);
  stats.ms_raster = ms_since(t0);

  t0 = Clock::now();
  const std::size_t n = zb.packed.size();
  out.color = take_cleared(images, display.width, display.height, 4);
  // z only where something reads it: the Z AOV, weighted blending, hole filling, supersampling.
  const bool need_z = s.aovs.z || s.blend == BlendMode::kWeighted ||
                      s.fill_holes != HoleFill::kNone || s.supersample > 1;
  if (need_z) out.z = take_cleared(images, display.width, display.height, 1);
  if (s.aovs.ids()) out.ids.assign(4 * n, ~0u);
  // Per item: its first id, colors, color factor and ids; ids of one item are contiguous.
  struct Source {
    std::uint32_t base;
    const float* colors;
    float dim;
    std::uint32_t component, layer;
  };
  std::vector<Source> sources;
  for (std::size_t k = 0; k < items.size(); ++k) {
    sources.push_back({base[k], items[k].colors().pixels.data(), items[k].dim, items[k].component,
                       items[k].layer});
  }
  // Resolve ids to colors, pixels in two halves on the pool (each pixel written once: any
  // thread count gives the same bytes).
  // (No pixel is filled when there is no item, so last_source is then never read.)
  auto resolve = [&, last_source = sources.empty() ? nullptr : &sources.back()](std::size_t p0,
                                                                                std::size_t p1) {
    const std::uint64_t* packed = zb.packed.data();
    float* color = out.color.pixels.data();
    float* z = need_z ? out.z.pixels.data() : nullptr;
    std::uint32_t* ids = s.aovs.ids() ? out.ids.data() : nullptr;
    const bool shade = s.shade_components;
    auto source_of = [&](std::uint32_t id) {  // a handful of items: a backward scan
      const Source* src = last_source;
      while (id < src->base) --src;
      return src;
    };
    constexpr std::size_t kAhead = 16;  // the reference colors are read out of order: prefetch
    for (std::size_t p = p0; p < p1; ++p) {
      if (p + kAhead < p1 && packed[p + kAhead] != 0) {
        const std::uint32_t ahead = ~std::uint32_t(packed[p + kAhead]);
        const Source* src = source_of(ahead);
        __builtin_prefetch(src->colors + 3 * std::size_t(ahead - src->base));
      }
      if (packed[p] == 0) continue;
      const std::uint32_t id = ~std::uint32_t(packed[p]);
      const Source* src = source_of(id);
      const std::uint32_t pixel = id - src->base;
      const float* c = src->colors + 3 * std::size_t(pixel);
      float* dst = color + 4 * p;
      const float f = src->dim;
      if (shade) {
        const glm::vec3 h = shaded(glm::vec3(c[0], c[1], c[2]), src->component, true);
        dst[0] = f * h.x, dst[1] = f * h.y, dst[2] = f * h.z;
      } else {
        dst[0] = f * c[0], dst[1] = f * c[1], dst[2] = f * c[2];
      }
      dst[3] = 1.f;
      if (z) z[p] = 1.f / zb.disparity(p);
      if (ids) ids[4 * p] = src->component, ids[4 * p + 1] = pixel, ids[4 * p + 2] = src->layer;
    }
  };
  pool.run(2, [&](std::size_t half) { resolve(half * (n / 2), half ? n : n / 2); });
  if (s.blend == BlendMode::kWeighted) blend_weighted(items, jobs, display, s, pool, out);
  stats.ms_readback = ms_since(t0);
  return out;
}

}  // namespace ibr
