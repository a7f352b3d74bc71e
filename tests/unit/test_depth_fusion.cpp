// scene/depth_fusion.hpp on a tiny analytic scene: a wall 5 m away with a 1 m square 2 m in
// front of it, seen by three cameras 0.3 m apart; their exact disparity is ray-cast here, then
// degraded as a capture degrades it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "scene/depth_fusion.hpp"

namespace ibr {
namespace {

constexpr int kW = 96, kH = 72;

ThreadPool& pool() {
  static ThreadPool p(3);
  return p;
}

Camera camera_at(double x) {
  return *camera_from_look_at({{x, 0, 0}, {x, 0, -1}, {0, 1, 0}, 50.0}, kW, kH);
}

// The z-depth the ray of pixel (i, j) of `cam` meets: the square (|x|, |y| < 0.5 at z = -3)
// or the wall (z = -5).
double exact_z(const Camera& cam, int i, int j) {
  const glm::dvec3 d = cam.ray(pixel_center(i), pixel_center(j));
  const double t = (-3.0 - cam.eyep.z) / d.z;  // ray parameter at the square's plane
  const glm::dvec3 p = cam.eyep + t * d;
  return std::abs(p.x) < 0.5 && std::abs(p.y) < 0.5 ? 3.0 : 5.0;
}

Image exact_disparity(const Camera& cam) {
  Image d(kW, kH, 1);
  for (int j = 0; j < kH; ++j) {
    for (int i = 0; i < kW; ++i) d.at(i, j) = float(1.0 / exact_z(cam, i, j));
  }
  return d;
}

// A standard normal number from a counter (Box-Muller on two hashed uniforms): the same on
// every platform.
double normal(std::uint64_t k) {
  auto uniform = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return (double((x ^ (x >> 31)) >> 11) + 0.5) / 9007199254740992.0;
  };
  return std::sqrt(-2 * std::log(uniform(2 * k))) *
         std::cos(6.283185307179586 * uniform(2 * k + 1));
}

// Adds sigma = 0.25% of z to every pixel of view `v`.
Image noisy(const Image& d, int v) {
  Image out = d;
  for (std::size_t p = 0; p < out.pixels.size(); ++p) {
    const double z = 1.0 / d.pixels[p];
    out.pixels[p] = float(1.0 / (z * (1 + 0.0025 * normal(std::uint64_t(v) << 32 | p))));
  }
  return out;
}

struct Views {
  Camera cams[3] = {camera_at(-0.3), camera_at(0.0), camera_at(0.3)};
  Image disp[3];
  std::vector<FusionView> views(const DepthUncertainty& u) const {
    return {{&cams[0], &disp[0], nullptr, u},
            {&cams[1], &disp[1], nullptr, u},
            {&cams[2], &disp[2], nullptr, u}};
  }
};

const DepthUncertainty kMvs{0, 0.0025, 0, 0};

// Flying pixels (the middle of the square's depth and the wall's, just outside the square)
// lose their depth or get one of the two surfaces back; single-pixel holes on the wall and on
// the square are filled with that surface's depth.
TEST(DepthFusion, DropsFlyingPixelsAndFillsSmallHoles) {
  Views v;
  for (int k = 0; k < 3; ++k) v.disp[k] = exact_disparity(v.cams[k]);
  Image& d = v.disp[1];
  std::vector<std::pair<int, int>> flying, holes;
  for (int j = 20; j < kH - 20; j += 3) {
    for (int i = 1; i < kW - 1; ++i) {
      if (exact_z(v.cams[1], i, j) == 5.0 && exact_z(v.cams[1], i + 1, j) == 3.0) {
        d.at(i, j) = float(1.0 / 4.0);  // between the square (3 m) and the wall (5 m)
        flying.push_back({i, j});
      }
    }
  }
  for (auto [i, j] : {std::pair{5, 5}, {80, 60}, {48, 36}}) {
    d.at(i, j) = 0.f;
    holes.push_back({i, j});
  }
  ASSERT_GE(flying.size(), 5u) << "no flying pixel: the case tests nothing";
  FusionStats stats;
  const std::vector<Image> out = fuse_depths(v.views(kMvs), pool(), &stats);
  for (auto [i, j] : flying) {
    const float delta = out[1].at(i, j);
    EXPECT_TRUE(delta == 0.f || std::abs(1.0 / delta - 5.0) < 0.05 ||
                std::abs(1.0 / delta - 3.0) < 0.03)
        << "flying pixel (" << i << ", " << j << ") kept at " << 1.0 / delta << " m";
  }
  for (auto [i, j] : holes) {
    ASSERT_GT(out[1].at(i, j), 0.f) << "hole (" << i << ", " << j << ") not filled";
    EXPECT_NEAR(1.0 / out[1].at(i, j), exact_z(v.cams[1], i, j), 0.01) << i << ", " << j;
  }
  EXPECT_GE(stats.dropped, flying.size() / 2);
  EXPECT_GE(stats.filled, holes.size());
}

// Depth that the other views agree with is averaged with theirs: the noise of the fused depth
// is well below the input's; exact views stay bit for bit; the thread count changes nothing.
TEST(DepthFusion, AveragesAgreeingViewsAndKeepsExactOnes) {
  Views v;
  Image exact[3];
  for (int k = 0; k < 3; ++k) exact[k] = exact_disparity(v.cams[k]), v.disp[k] = noisy(exact[k], k);
  const std::vector<Image> out = fuse_depths(v.views(kMvs), pool());
  auto rms = [&](const Image& d) {  // relative depth error, away from the square's outline
    double se = 0;
    std::size_t n = 0;
    for (int j = 2; j < kH - 2; ++j) {
      for (int i = 2; i < kW - 2; ++i) {
        const double z = exact_z(v.cams[1], i, j);
        if (exact_z(v.cams[1], i - 2, j) != z || exact_z(v.cams[1], i + 2, j) != z) continue;
        if (!(d.at(i, j) > 0)) continue;
        const double e = (1.0 / d.at(i, j) - z) / z;
        se += e * e, ++n;
      }
    }
    return std::sqrt(se / double(n));
  };
  const double before = rms(v.disp[1]), after = rms(out[1]);
  EXPECT_NEAR(before, 0.0025, 0.0003);
  EXPECT_LT(after, 0.75 * before) << before << " -> " << after;

  ThreadPool one(1);
  const std::vector<Image> serial = fuse_depths(v.views(kMvs), one);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(serial[k].pixels, out[k].pixels) << k;

  std::vector<FusionView> mixed = v.views(kMvs);
  mixed[0].uncertainty = {};  // exact: evidence for the others, unchanged itself
  const std::vector<Image> m = fuse_depths(mixed, pool());
  EXPECT_EQ(m[0].pixels, v.disp[0].pixels);
  EXPECT_NE(m[1].pixels, v.disp[1].pixels);
}

// A view agrees only in the point's color: where the other views show another color at an
// agreeing depth (another surface within the noise), they do not support it, and its depth
// stays its own; in the same color they average it.
TEST(DepthFusion, SupportsNeedThePointsColor) {
  Views v;
  for (int k = 0; k < 3; ++k) v.disp[k] = noisy(exact_disparity(v.cams[k]), k);
  const Image grey(kW, kH, 3, 0.2f), white(kW, kH, 3, 0.9f);
  std::vector<FusionView> views = v.views(kMvs);
  views[0].color = &white, views[1].color = &grey, views[2].color = &white;
  FusionStats stats;
  const std::vector<Image> other = fuse_depths(views, pool(), &stats);
  views[1].color = &white;
  const std::vector<Image> same = fuse_depths(views, pool());
  std::size_t kept = 0, averaged = 0;
  for (std::size_t p = 0; p < v.disp[1].pixels.size(); ++p) {
    kept += other[1].pixels[p] == v.disp[1].pixels[p];
    averaged += same[1].pixels[p] != v.disp[1].pixels[p];
  }
  // (The few others: noise that the other views see through, dropped and filled again.)
  const std::size_t n = v.disp[1].pixels.size();
  EXPECT_GT(kept, n * 98 / 100) << "grey pixels took white pixels' depth";
  EXPECT_GT(averaged, n * 9 / 10);
}

}  // namespace
}  // namespace ibr
