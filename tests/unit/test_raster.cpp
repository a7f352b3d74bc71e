// The shared polygon fill (raster/polygon_fill.hpp) on small in-code masks. What it checks:
//  - pixel-center sampling: a pixel is filled exactly when its center (i + 0.5, j + 0.5) is
//    inside, whatever part of its area the polygon covers;
//  - the fill rule on shared edges: two polygons sharing an edge through pixel centers fill
//    every center of their union exactly once (the center on a shared vertical edge goes to the
//    polygon on its right, on a diagonal to one of the two);
//  - self-intersecting polygons: even-odd (a pentagram's center and a bowtie's crossing);
//  - degenerate input: fewer than 3 points, zero area, horizontal edges, non-finite
//    coordinates, polygons off the raster, an empty raster: nothing filled and no other byte
//    touched;
//  - equality with the per-pixel, per-edge even-odd test on random polygons (the rule the
//    selections used before the fill was shared), ties on pixel centers included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "raster/polygon_fill.hpp"

namespace ibr {
namespace {

using Mask = std::vector<std::uint8_t>;

Mask filled(int w, int h, const std::vector<double>& xy) {
  Mask m(std::size_t(w) * h, 0);
  fill_polygon(m, w, h, xy);
  return m;
}

// The even-odd rule evaluated per pixel and per edge: the reference.
Mask reference(int w, int h, const std::vector<double>& xy) {
  Mask m(std::size_t(w) * h, 0);
  const std::size_t n = xy.size() / 2;
  if (n < 3) return m;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double x = i + 0.5, y = j + 0.5;
      bool in = false;
      for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
        const double xa = xy[2 * a], ya = xy[2 * a + 1], xb = xy[2 * b], yb = xy[2 * b + 1];
        if ((ya > y) != (yb > y) && x < (xb - xa) * (y - ya) / (yb - ya) + xa) in = !in;
      }
      m[std::size_t(j) * w + i] = in;
    }
  }
  return m;
}

std::size_t count(const Mask& m) {
  std::size_t n = 0;
  for (auto v : m) n += v;
  return n;
}

TEST(PolygonFill, SamplesPixelCenters) {
  // Covers most of pixels 1..3 in each axis but only the centers of 2..3 when shifted.
  Mask m = filled(6, 6, {1.4, 1.4, 3.6, 1.4, 3.6, 3.6, 1.4, 3.6});
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(m[j * 6 + i], i >= 1 && i <= 3 && j >= 1 && j <= 3) << i << "," << j;
  // Almost all of pixel (2, 2)'s area but not its center: nothing.
  EXPECT_EQ(count(filled(6, 6, {2.0, 2.0, 2.49, 2.0, 2.49, 3.0, 2.0, 3.0})), 0u);
  // A sliver through one center: that pixel only.
  m = filled(6, 6, {2.45, 0, 2.55, 0, 2.55, 6, 2.45, 6});
  EXPECT_EQ(count(m), 6u);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(m[j * 6 + 2], 1);
}

TEST(PolygonFill, SharedEdgesFillEachCenterOnce) {
  const int w = 8, h = 8;
  // A vertical edge at x = 2.5 through the centers of column 2: the right polygon has it.
  const Mask left = filled(w, h, {0, 0, 2.5, 0, 2.5, 8, 0, 8});
  const Mask right = filled(w, h, {2.5, 0, 8, 0, 8, 8, 2.5, 8});
  for (int j = 0; j < h; ++j) {
    EXPECT_EQ(left[j * w + 2], 0);
    EXPECT_EQ(right[j * w + 2], 1);
  }
  // A horizontal edge at y = 3.5 through the centers of row 3: exactly one of the two.
  const Mask top = filled(w, h, {0, 0, 8, 0, 8, 3.5, 0, 3.5});
  const Mask bottom = filled(w, h, {0, 3.5, 8, 3.5, 8, 8, 0, 8});
  // The square's diagonal through every center (i + 0.5, i + 0.5), split both ways round.
  const Mask lower = filled(w, h, {0, 0, 8, 8, 0, 8});
  const Mask upper = filled(w, h, {0, 0, 8, 0, 8, 8});
  for (std::size_t p = 0; p < left.size(); ++p) {
    EXPECT_EQ(left[p] + right[p], 1) << p;
    EXPECT_EQ(top[p] + bottom[p], 1) << p;
    EXPECT_EQ(lower[p] + upper[p], 1) << p;
  }
  // The diagonal's centers all went to one side: the edge is crossed from the left.
  for (int i = 0; i < w; ++i) EXPECT_EQ(lower[i * w + i] + upper[i * w + i], 1);
  // A fan of triangles round an inner point tiles the square: every center once.
  const double cx = 3.5, cy = 4.5;  // a pixel center, a vertex of every triangle
  const std::vector<double> ring = {0, 0, 4.5, 0, 8, 0, 8, 2.5, 8, 8, 3.5, 8, 0, 8, 0, 5.5};
  Mask sum(left.size(), 0);
  for (std::size_t k = 0; k < ring.size() / 2; ++k) {
    const std::size_t q = (k + 1) % (ring.size() / 2);
    const Mask t =
        filled(w, h, {cx, cy, ring[2 * k], ring[2 * k + 1], ring[2 * q], ring[2 * q + 1]});
    for (std::size_t p = 0; p < sum.size(); ++p) sum[p] += t[p];
  }
  for (std::size_t p = 0; p < sum.size(); ++p) EXPECT_EQ(sum[p], 1) << p;
}

TEST(PolygonFill, SelfIntersectingIsEvenOdd) {
  const int w = 21, h = 21;
  // A pentagram: the points of a star joined every second one; its center pentagon is
  // wound twice, so even-odd leaves it empty while the five tips are filled.
  std::vector<double> star;
  for (int k = 0; k < 5; ++k) {
    const double t = -std::numbers::pi / 2 + 2 * std::numbers::pi * (2 * k % 5) / 5;
    star.push_back(10.5 + 10 * std::cos(t));
    star.push_back(10.5 + 10 * std::sin(t));
  }
  const Mask m = filled(w, h, star);
  EXPECT_EQ(m[10 * w + 10], 0);  // the center
  EXPECT_EQ(m[3 * w + 10], 1);   // inside the top tip
  EXPECT_EQ(m, reference(w, h, star));
  // A bowtie: two triangles meeting at (10.5, 10.5); both filled, the outside empty.
  const std::vector<double> bowtie = {0.5, 0.5, 20.5, 20.5, 20.5, 0.5, 0.5, 20.5};
  const Mask b = filled(w, h, bowtie);
  EXPECT_EQ(b[10 * w + 3], 1);
  EXPECT_EQ(b[10 * w + 17], 1);
  EXPECT_EQ(b[3 * w + 10], 0);
  EXPECT_EQ(b, reference(w, h, bowtie));
  // A square traced twice: wound twice, even-odd empty.
  EXPECT_EQ(count(filled(w, h, {1, 1, 9, 1, 9, 9, 1, 9, 1, 1, 9, 1, 9, 9, 1, 9})), 0u);
}

TEST(PolygonFill, DegenerateInputFillsNothingAndKeepsOtherBytes) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<double>> cases = {
      {},
      {1, 1},
      {1, 1, 5, 5},                      // two points
      {1, 1, 3, 3, 5, 5},                // collinear: zero area
      {2, 2, 2, 2, 2, 2, 2, 2},          // one point repeated
      {0, 2.5, 8, 2.5, 4, 2.5},          // horizontal edges only
      {-9, -9, -1, -9, -1, -1, -9, -1},  // off the raster
      {20, 1, 30, 1, 30, 7, 20, 7},      // off the raster, right
      {1, 1, nan, 1, 7, 7},              // a NaN: its two edges are skipped
      {1, 1, 7, 1, inf, 7},              // an infinity: the same
  };
  for (const auto& xy : cases) {
    Mask m(64, 0);
    m[0] = 7, m[63] = 9;  // bytes already set stay as they are
    fill_polygon(m, 8, 8, xy);
    Mask want(64, 0);
    want[0] = 7, want[63] = 9;
    EXPECT_EQ(m, want) << xy.size() << " numbers";
  }
  Mask empty;
  fill_polygon(empty, 0, 0, {0, 0, 4, 0, 4, 4});
  EXPECT_TRUE(empty.empty());
  // Only the set bytes change: an earlier fill stays.
  Mask m = filled(8, 8, {0, 0, 2, 0, 2, 2, 0, 2});
  fill_polygon(m, 8, 8, {6, 6, 8, 6, 8, 8, 6, 8});
  EXPECT_EQ(count(m), 8u);
}

TEST(PolygonFill, MatchesThePerPixelEvenOddRule) {
  std::mt19937 rng(12345);
  // Coordinates on a quarter-pixel grid, some beyond the raster: crossings land exactly on
  // pixel centers and on vertices often.
  std::uniform_int_distribution<int> points(3, 12);
  for (int trial = 0; trial < 2000; ++trial) {
    const int w = 1 + trial % 17, h = 1 + (trial / 17) % 13;
    std::uniform_int_distribution<int> x4(-8, 4 * w + 8), y4(-8, 4 * h + 8);
    std::vector<double> xy;
    const int n = points(rng);
    for (int k = 0; k < n; ++k) {
      xy.push_back(x4(rng) / 4.0);
      xy.push_back(y4(rng) / 4.0);
    }
    ASSERT_EQ(filled(w, h, xy), reference(w, h, xy)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace ibr
