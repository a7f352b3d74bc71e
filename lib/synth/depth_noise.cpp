// synth/depth_noise.hpp. Per pixel, in order: at a depth edge, one uniform draw picks a hole,
// a flying pixel (t d + (1 - t) d', d' the neighbour across the largest jump, t uniform) or
// neither; then Gaussian noise of sigma(z) scales the value along its ray (range and z alike:
// both are proportional to the distance); then the step quantizes it; then dropout.
#include "synth/depth_noise.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

namespace ibr::synth {
namespace {

// SplitMix64's finalizer: a well-mixed 64-bit hash of a counter.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A uniform number in (0, 1) for draw `k` of pixel p of view `view`.
double uniform(std::uint64_t seed, std::uint32_t view, std::size_t p, unsigned k) {
  const std::uint64_t h = mix(mix(mix(seed) ^ view) ^ (std::uint64_t(p) << 3 | k));
  return (double(h >> 11) + 0.5) * 0x1.0p-53;
}

// A standard normal number (Box-Muller) from draws k and k + 1.
double normal(std::uint64_t seed, std::uint32_t view, std::size_t p, unsigned k) {
  const double u1 = uniform(seed, view, p, k), u2 = uniform(seed, view, p, k + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// A term of "a,b,c": a finite number >= 0.
bool term(std::string_view s, double& v) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v) && v >= 0;
}

}  // namespace

Result<DepthNoise> parse_depth_noise(std::string_view spec) {
  DepthNoise n;
  if (spec == "none") return n;
  n.flying = 0.3, n.edge_holes = 0.3, n.dropout = 0.005;
  if (spec == "mvs") {
    n.model.b = 0.0025;
    return n;
  }
  if (spec == "kinect") {
    n.model.c = 1.5e-3, n.model.step = 1e-3;
    n.flying = 0.5, n.edge_holes = 0.5, n.dropout = 0.01;
    return n;
  }
  std::vector<double> abc;
  bool ok = true;
  for (std::size_t at = 0; ok && at <= spec.size();) {
    const std::size_t comma = std::min(spec.find(',', at), spec.size());
    double v = 0;
    ok = term(spec.substr(at, comma - at), v);
    abc.push_back(v);
    at = comma + 1;
  }
  if (!ok || abc.size() != 3) {
    std::string msg = "'";  // (built step by step: g++ 12 warns, wrongly, on a + chain here)
    msg.append(spec);
    msg += "' is not a depth noise (none, mvs, kinect, or a,b,c: three numbers >= 0)";
    return fail(msg);
  }
  n.model.a = abc[0], n.model.b = abc[1], n.model.c = abc[2];
  return n;
}

Image noisy_depth(const Image& depth, const Camera& camera, DepthKind kind, const DepthNoise& noise,
                  std::uint32_t view) {
  Image out = depth;
  const int w = depth.width, h = depth.height;
  // z-depth of pixel p (0: no data): along the axis, |ray| = range / z (canonical P).
  std::vector<double> z(std::size_t(w) * h, 0.0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const std::size_t p = std::size_t(j) * w + i;
      const double d = depth.pixels[p];
      if (!(d > 0) || !std::isfinite(d)) continue;
      z[p] = kind == DepthKind::kZ ? d : d / glm::length(camera.ray(i + 0.5, j + 0.5));
    }
  }
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const std::size_t p = std::size_t(j) * w + i;
      if (z[p] <= 0) continue;
      float& v = out.pixels[p];
      // The neighbour across the largest relative jump, if it is an edge.
      std::size_t across = p;
      double jump = kDepthEdgeJump;
      const int di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
      for (int n = 0; n < 4; ++n) {
        const int x = i + di[n], y = j + dj[n];
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        const std::size_t q = std::size_t(y) * w + x;
        if (z[q] <= 0) continue;
        const double r = std::abs(z[q] - z[p]) / std::min(z[q], z[p]);
        if (r > jump) jump = r, across = q;
      }
      if (across != p) {
        const double u = uniform(noise.seed, view, p, 0);
        if (u < noise.edge_holes) {
          v = 0.f;
          continue;
        }
        if (u < noise.edge_holes + noise.flying) {
          const double t = uniform(noise.seed, view, p, 1);
          v = float(t * depth.pixels[p] + (1 - t) * depth.pixels[across]);
        }
      }
      const double zp = z[p] * (double(v) / depth.pixels[p]);
      double d = double(v) * (1.0 + noise.model.sigma(zp) * normal(noise.seed, view, p, 2) / zp);
      if (noise.model.step > 0) d = std::round(d / noise.model.step) * noise.model.step;
      v = d > 0 ? float(d) : 0.f;
      if (uniform(noise.seed, view, p, 4) < noise.dropout) v = 0.f;
    }
  }
  return out;
}

}  // namespace ibr::synth
