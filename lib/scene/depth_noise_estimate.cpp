// scene/depth_noise_estimate.hpp.
#include "scene/depth_noise_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/parallel.hpp"
#include "scene/scene.hpp"

namespace ibr {
namespace {

// Each smooth window's (z at its center, sigma of its depth).
std::vector<std::pair<double, double>> window_sigmas(const Image& disparity) {
  std::vector<std::pair<double, double>> out;
  const int w = disparity.width, h = disparity.height;
  for (int j = 1; j + 1 < h; j += 3) {
    for (int i = 1; i + 1 < w; i += 3) {
      double d[9], lo = HUGE_VAL, hi = 0;
      bool ok = true;
      for (int v = -1; v <= 1 && ok; ++v) {
        for (int u = -1; u <= 1 && ok; ++u) {
          const double x = disparity.pixels[std::size_t(j + v) * w + (i + u)];
          ok = x > 0 && std::isfinite(x);
          d[(v + 1) * 3 + (u + 1)] = x;
          lo = std::min(lo, x), hi = std::max(hi, x);
        }
      }
      if (!ok || hi > 1.05 * lo) continue;
      // The plane c + a u + b v on the 3 x 3 grid: a = sum u d / 6, b = sum v d / 6.
      double c = 0, a = 0, b = 0;
      for (int k = 0; k < 9; ++k) {
        c += d[k] / 9, a += (k % 3 - 1) * d[k] / 6, b += (k / 3 - 1) * d[k] / 6;
      }
      double se = 0;
      for (int k = 0; k < 9; ++k) {
        const double r = d[k] - (c + a * (k % 3 - 1) + b * (k / 3 - 1));
        se += r * r;
      }
      const double z = 1.0 / c;
      out.push_back({z, std::sqrt(se / 6) * z * z});
    }
  }
  return out;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

DepthUncertainty estimate_depth_uncertainty(const Image& disparity) {
  std::vector<std::pair<double, double>> ws = window_sigmas(disparity);
  DepthUncertainty u;
  if (ws.size() < 50) return u;
  constexpr double kChi6Median = 0.944;  // median of chi(6) / sqrt(6): sample RMS / sigma
  std::sort(ws.begin(), ws.end());
  // Up to 8 bins of equal counts by depth, each at least 25 windows: (log z, log sigma).
  const std::size_t bins = std::clamp<std::size_t>(ws.size() / 25, 1, 8);
  std::vector<std::pair<double, double>> logs;
  for (std::size_t b = 0; b < bins; ++b) {
    std::vector<double> z, s;
    for (std::size_t k = ws.size() * b / bins; k < ws.size() * (b + 1) / bins; ++k) {
      z.push_back(ws[k].first), s.push_back(ws[k].second);
    }
    const double ms = median(s) / kChi6Median, mz = median(z);
    if (!(ms > 1e-5 * mz)) continue;  // exact there
    logs.push_back({std::log(mz), std::log(ms)});
  }
  if (logs.size() * 2 < bins) return u;  // mostly exact
  // The slope of log sigma on log z (1: linear in z, 2: quadratic); one bin: linear.
  double slope = 1;
  if (logs.size() > 1) {
    double mx = 0, my = 0, sxx = 0, sxy = 0;
    for (const auto& [x, y] : logs) mx += x / double(logs.size()), my += y / double(logs.size());
    for (const auto& [x, y] : logs) sxx += (x - mx) * (x - mx), sxy += (x - mx) * (y - my);
    if (sxx > 1e-6) slope = sxy / sxx;
  }
  std::vector<double> k;
  const int power = slope < 1.5 ? 1 : 2;
  for (const auto& [z, s] : ws) k.push_back(s / std::pow(z, power));
  const double coefficient = median(k) / kChi6Median;
  (power == 1 ? u.b : u.c) = coefficient;
  return u;
}

Result<int> declare_depth_noise(Json& manifest, const std::filesystem::path& manifest_path) {
  if (!manifest.contains("components") || !manifest["components"].is_array()) return 0;
  Json& components = manifest["components"];
  const std::filesystem::path base = manifest_path.parent_path();
  // Each component's depth file alone (no color, no fingerprint), on the hardware's threads.
  std::vector<Result<DepthUncertainty>> found(components.size(), DepthUncertainty{});
  ThreadPool pool;
  for_each_task(pool, components.size(), [&](std::size_t k) {
    const Json& c = components[k];
    if (c.contains("depth_uncertainty") || !c.contains("depth") || !c["depth"].is_string()) return;
    auto depth = read_depth_file(base / c["depth"].get<std::string>(),
                                 c.value("depth_channel", std::string()));
    if (!depth) {
      found[k] = std::unexpected(depth.error());
      return;
    }
    auto cam = camera_from_json(c.value("camera", Json()), depth->width, depth->height,
                                c.value("name", std::string("component")));
    if (!cam) {
      found[k] = std::unexpected(cam.error());
      return;
    }
    const DepthKind kind =
        c.value("depth_kind", std::string()) == "range" ? DepthKind::kRange : DepthKind::kZ;
    found[k] = estimate_depth_uncertainty(
        disparity_map(*cam, *depth, kind, c.value("depth_scale", 1.0), c.value("depth_max", 0.0)));
  });
  int set = 0;
  for (std::size_t k = 0; k < components.size(); ++k) {
    IBR_TRY(u, std::move(found[k]));
    if (u.exact()) continue;
    components[k]["depth_uncertainty"] = uncertainty_json(u);
    ++set;
  }
  return set;
}

}  // namespace ibr
