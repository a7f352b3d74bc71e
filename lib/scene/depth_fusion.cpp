// scene/depth_fusion.hpp (the papers it follows are cited there).
#include "scene/depth_fusion.hpp"

#include <algorithm>
#include <cmath>

#include "core/conventions.hpp"
#include "core/parallel.hpp"
#include "scene/scene_detail.hpp"

namespace ibr {
namespace {

// The variance of a depth z of a view with uncertainty u (DepthUncertainty::variance); an
// exact view's, (1e-6 z)².
double variance(const DepthUncertainty& u, double z) {
  return u.exact() ? 1e-12 * z * z : u.variance(z);
}

bool is_surface(float disparity) {
  return disparity > kSkyDisparity;
}

struct Counts {
  std::size_t pixels = 0, supported = 0, dropped = 0;
};

// What view j says of a point at z-depth `zj_point` projected to (x, y) in it: the supporting
// depth along view i's ray (z_i * z_j / zj_point) and its weight, or a violation. `color_i`:
// the point's color in view i (null: no color test).
struct Evidence {
  bool support = false, violation = false;
  double z = 0, weight = 0;
};

Evidence evidence(const FusionView& vj, const FusionView& vi, double x, double y, double zj_point,
                  double zi, const float* color_i) {
  Evidence e;
  const Image& d = *vj.disparity;
  if (!(x >= 0 && y >= 0 && x < d.width && y < d.height)) return e;
  // The 2 x 2 pixels whose centers surround (x, y), clamped to the image, and their bilinear
  // weights.
  const double fx = x - 0.5, fy = y - 0.5;
  const int i0 = std::clamp(int(std::floor(fx)), 0, d.width - 1);
  const int j0 = std::clamp(int(std::floor(fy)), 0, d.height - 1);
  const int i1 = std::min(i0 + 1, d.width - 1), j1 = std::min(j0 + 1, d.height - 1);
  const double u = std::clamp(fx - i0, 0.0, 1.0), v = std::clamp(fy - j0, 0.0, 1.0);
  const float around[4] = {d.at(i0, j0), d.at(i1, j0), d.at(i0, j1), d.at(i1, j1)};
  const int at[4][2] = {{i0, j0}, {i1, j0}, {i0, j1}, {i1, j1}};
  // (+1e-6: a pixel on the far edge of the footprint still counts when it alone agrees)
  const double bilinear[4] = {(1 - u) * (1 - v) + 1e-6, u * (1 - v) + 1e-6, (1 - u) * v + 1e-6,
                              u * v + 1e-6};
  const double tol_var = variance(vj.uncertainty, zj_point) + variance(vi.uncertainty, zj_point);
  const double tol = kFusionSigmas * std::sqrt(tol_var);
  // The view's depth there: the bilinear mean of those of the 4 within tol of the point (the
  // nearest alone would pull the estimate toward the point's own noise).
  bool any = false, all_behind = true;
  double sum = 0, sum_w = 0, rgb[3] = {0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    const float delta = around[k];
    if (!(delta > 0)) continue;  // no data there: says nothing
    any = true;
    if (!is_surface(delta)) continue;  // sky: nothing in front of the point there
    const double zj = 1.0 / delta;
    if (std::abs(zj - zj_point) <= tol) {
      sum += bilinear[k] * zj, sum_w += bilinear[k];
      if (vj.color) {
        const float* c = &vj.color->pixels[vj.color->index(at[k][0], at[k][1])];
        for (int ch = 0; ch < 3; ++ch) rgb[ch] += bilinear[k] * c[ch];
      }
    }
    all_behind = all_behind && zj > zj_point + tol;
  }
  // Photometric consistency (as COLMAP's fusion): agreeing depth of another color is another
  // surface within the noise (the plate's rim over the table behind it), and says nothing.
  if (sum_w > 0 && color_i && vj.color) {
    double gap = 0;
    for (int ch = 0; ch < 3; ++ch) {
      const double g = rgb[ch] / sum_w - color_i[ch];
      gap += g * g;
    }
    if (gap > kFusionColorGap * kFusionColorGap) return e;
  }
  if (sum_w > 0) {
    const double zj = sum / sum_w;
    e.support = true;
    e.z = zi * zj / zj_point;
    e.weight = 1.0 / variance(vj.uncertainty, zj);
  }
  e.violation = !e.support && any && all_behind;
  return e;
}

// View v's pixels with depth, tested against every other view (rows [j0, j1) into `out`).
void test_rows(std::span<const FusionView> views, std::size_t v,
               const std::vector<std::size_t>& others, const std::vector<glm::dmat4>& to_other,
               int j0, int j1, Image& out, Counts& c) {
  const FusionView& vi = views[v];
  const Image& d = *vi.disparity;
  for (int j = j0; j < j1; ++j) {
    for (int i = 0; i < d.width; ++i) {
      const float delta = d.at(i, j);
      if (!is_surface(delta)) continue;
      ++c.pixels;
      const double zi = 1.0 / delta;
      double sum_w = 1.0 / variance(vi.uncertainty, zi), sum = zi * sum_w;
      int supports = 0, violations = 0;
      const glm::dvec4 p(pixel_center(i), pixel_center(j), 1.0, double(delta));
      for (std::size_t n = 0; n < others.size(); ++n) {
        const Projected q = project_h(to_other[n], p);
        if (!q.in_front) continue;
        const Evidence e = evidence(views[others[n]], vi, q.x, q.y, q.z, zi,
                                    vi.color ? &vi.color->pixels[vi.color->index(i, j)] : nullptr);
        if (e.support) ++supports, sum += e.z * e.weight, sum_w += e.weight;
        if (e.violation) ++violations;
      }
      if (violations > supports) {
        out.at(i, j) = 0.f;
        ++c.dropped;
      } else {
        if (supports > 0) out.at(i, j) = static_cast<float>(sum_w / sum), ++c.supported;
      }
    }
  }
}

// The mean color of the neighbours `of` (indices into `at`), and its squared distance to c.
double color_gap(const Image& color, const float* c, const int (*at)[2], const int* of, int n) {
  double mean[3] = {0, 0, 0};
  for (int k = 0; k < n; ++k) {
    for (int ch = 0; ch < 3; ++ch) mean[ch] += color.at(at[of[k]][0], at[of[k]][1], ch) / n;
  }
  double gap = 0;
  for (int ch = 0; ch < 3; ++ch) gap += (mean[ch] - c[ch]) * (mean[ch] - c[ch]);
  return gap;
}

// One front of the fill of `in` into `out` (rows [j0, j1)); returns how many holes it filled.
// A hole takes the mean depth of its surface neighbours on the background side (within tol of
// the farthest), or, with `color`, of those on the front side (within tol of the nearest) where
// its color is nearer theirs (a pixel of the object in front, whose depth a sensor missed at
// the object's edge).
std::size_t fill_front_rows(const Image& in, const Image* color, const DepthUncertainty& u, int j0,
                            int j1, Image& out) {
  std::size_t filled = 0;
  for (int j = j0; j < j1; ++j) {
    for (int i = 0; i < in.width; ++i) {
      if (in.at(i, j) != 0.f) continue;
      double z[8];
      int at[8][2], n = 0;
      double far = 0, near = HUGE_VAL;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int x = i + di, y = j + dj;
          if ((di == 0 && dj == 0) || x < 0 || y < 0 || x >= in.width || y >= in.height) continue;
          const float delta = in.at(x, y);
          if (!is_surface(delta)) continue;
          z[n] = 1.0 / delta, at[n][0] = x, at[n][1] = y;
          far = std::max(far, z[n]), near = std::min(near, z[n]);
          ++n;
        }
      }
      if (n < 2) continue;
      const double tol = kFusionSigmas * std::sqrt(2 * variance(u, far));
      int back[8], front[8], nb = 0, nf = 0;
      for (int k = 0; k < n; ++k) {
        if (z[k] >= far - tol) back[nb++] = k;
        if (z[k] <= near + tol) front[nf++] = k;
      }
      const int* side = back;
      int m = nb;
      if (color && far - near > tol) {
        const float* c = &color->pixels[color->index(i, j)];
        if (color_gap(*color, c, at, front, nf) < 1.0 * color_gap(*color, c, at, back, nb))
          side = front, m = nf;
      }
      double sum = 0;
      for (int k = 0; k < m; ++k) sum += z[side[k]];
      out.at(i, j) = static_cast<float>(m / sum);
      ++filled;
    }
  }
  return filled;
}

// The views view v is tested against (kFusionNeighbours).
std::vector<std::size_t> neighbours(std::span<const FusionView> views, std::size_t v) {
  const Camera& c = *views[v].camera;
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t k = 0; k < views.size(); ++k) {
    const Camera& o = *views[k].camera;
    if (k == v || glm::dot(c.axis(), o.axis()) <= 0) continue;
    near.push_back({glm::length(o.eyep - c.eyep), k});
  }
  std::sort(near.begin(), near.end());
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < near.size() && k < kFusionNeighbours; ++k)
    out.push_back(near[k].second);
  return out;
}

}  // namespace

std::vector<Image> fuse_depths(std::span<const FusionView> views, ThreadPool& pool,
                               FusionStats* stats) {
  std::vector<Image> out;
  out.reserve(views.size());
  FusionStats total;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const FusionView& vi = views[v];
    out.push_back(*vi.disparity);
    if (vi.uncertainty.exact()) continue;
    const std::vector<std::size_t> others = neighbours(views, v);
    std::vector<glm::dmat4> to_other;
    for (std::size_t k : others)
      to_other.push_back(warp_matrix(*vi.camera, glm::dmat4(1.0), *views[k].camera));
    const int h = vi.disparity->height;
    const int bands = band_threads(pool, 0, h);
    std::vector<Counts> counts(bands);
    for_each_band(pool, h, bands, [&](int t, int j0, int j1) {
      test_rows(views, v, others, to_other, j0, j1, out[v], counts[t]);
    });
    for (const Counts& c : counts) {
      total.pixels += c.pixels, total.supported += c.supported, total.dropped += c.dropped;
    }
    for (int front = 0; front < kFusionFillFronts; ++front) {
      const Image in = out[v];
      std::vector<std::size_t> filled(bands, 0);
      for_each_band(pool, h, bands, [&](int t, int j0, int j1) {
        filled[t] = fill_front_rows(in, vi.color, vi.uncertainty, j0, j1, out[v]);
      });
      for (std::size_t f : filled) total.filled += f;
    }
  }
  if (stats) *stats = total;
  return out;
}

Result<SceneFusion> fuse_scene_depths(const Scene& scene, ThreadPool& pool) {
  const std::size_t n = scene.components.size();
  std::vector<Result<Image>> raw(n, fail(""));
  std::vector<Image> disparity(n), color(n);
  for_each_task(pool, n, [&](std::size_t k) {
    const ComponentInfo& info = scene.components[k];
    if (info.skipped) {
      raw[k] = fail(info.name + ": a skipped component cannot be fused");
      return;
    }
    if (info.packed()) {
      Image stored;
      if (auto r = detail::read_packed_pixels(info, true, nullptr, color[k], stored); !r) {
        raw[k] = std::unexpected(r.error());
        return;
      }
      raw[k] = std::move(stored);
    } else {
      auto c = read_color_image(info.color_path);
      raw[k] = c ? read_depth_file(info.depth_path, info.depth_channel) : Result<Image>(fail(""));
      if (!c) raw[k] = std::unexpected(c.error());
      if (c) color[k] = std::move(*c);
    }
    const int w = info.camera.width, h = info.camera.height;
    if (raw[k] && (raw[k]->width != w || raw[k]->height != h || color[k].width != w ||
                   color[k].height != h)) {
      raw[k] = fail(info.name + ": color and depth sizes differ from the camera's");
    }
    if (raw[k]) {
      disparity[k] =
          disparity_map(info.camera, *raw[k], info.depth_kind, info.depth_scale, info.depth_max);
    }
  });
  SceneFusion out;
  std::vector<FusionView> views(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!raw[k]) return std::unexpected(raw[k].error());
    const ComponentInfo& info = scene.components[k];
    views[k] = {&info.camera, &disparity[k], &color[k], info.uncertainty};
  }
  std::vector<Image> fused = fuse_depths(views, pool, &out.stats);
  for (std::size_t k = 0; k < n; ++k) {
    const ComponentInfo& info = scene.components[k];
    Image stored = std::move(*raw[k]);
    out.fused.push_back(!info.uncertainty.exact());
    if (out.fused.back()) {
      for (int j = 0; j < stored.height; ++j) {
        for (int i = 0; i < stored.width; ++i) {
          const float delta = fused[k].at(i, j);
          if (is_sky(delta)) continue;  // the stored sky value stays
          const double ray = info.depth_kind == DepthKind::kZ
                                 ? 1.0
                                 : glm::length(info.camera.ray(pixel_center(i), pixel_center(j)));
          stored.at(i, j) = delta > 0 ? static_cast<float>(ray / delta / info.depth_scale) : 0.f;
        }
      }
    }
    out.stored.push_back(std::move(stored));
  }
  return out;
}

}  // namespace ibr
