// The depth of a hole from its rim (edit/rim_depth.hpp) on tiny grids built here: a plane comes
// back exactly, a row or column pair is used only where its ends lie on one surface (else the
// farther end), an end in front of `front` is not used, a pixel that sees no end keeps its value
// and is dropped from `unknown`, `enclosed` says which pixels lie between two points of one
// surface, and a window holding every unknown pixel gives the whole image's result.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "edit/rim_depth.hpp"

namespace ibr {
namespace {

// A w x h grid with the box [x0, x1) x [y0, y1) unknown and every other pixel known.
struct Grid {
  int w, h;
  std::vector<float> value, front;
  std::vector<std::uint8_t> unknown, known;
  Grid(int w_, int h_, int x0, int y0, int x1, int y1)
      : w(w_),
        h(h_),
        value(std::size_t(w_) * h_, 0.f),
        front(value.size(), 1e9f),
        unknown(value.size(), 0),
        known(value.size(), 1) {
    for (int j = y0; j < y1; ++j) {
      for (int i = x0; i < x1; ++i) unknown[at(i, j)] = 1, known[at(i, j)] = 0;
    }
  }
  std::size_t at(int i, int j) const { return std::size_t(j) * w + i; }
  std::vector<std::uint8_t> run(std::array<int, 4> window = {0, 0, 1 << 30, 1 << 30}) {
    std::vector<std::uint8_t> enclosed;
    depth_from_rim(w, h, value, unknown, known, front, &enclosed, window);
    return enclosed;
  }
};

// A 20 x 20 grid whose 10 x 10 hole [5, 15)^2 has rims left l, right r, top t, bottom b: the
// hole's rows end at columns 4 and 15, its columns at rows 4 and 15.
Grid box_with_rims(float l, float r, float t, float b) {
  Grid g(20, 20, 5, 5, 15, 15);
  for (int j = 0; j < 20; ++j) {
    for (int i = 0; i < 20; ++i) {
      if (g.known[g.at(i, j)]) g.value[g.at(i, j)] = i < 5 ? l : i >= 15 ? r : j < 5 ? t : b;
    }
  }
  return g;
}

TEST(RimDepth, AffineDisparityComesBackExactly) {
  Grid g(40, 30, 15, 11, 25, 19);  // a 10 x 8 hole in the middle
  auto plane = [](int i, int j) { return 0.2 + 0.001 * i + 0.002 * j; };
  for (int j = 0; j < 30; ++j) {
    for (int i = 0; i < 40; ++i)
      g.value[g.at(i, j)] = g.known[g.at(i, j)] ? float(plane(i, j)) : -1;
  }
  const std::vector<std::uint8_t> enclosed = g.run();
  for (int j = 0; j < 30; ++j) {
    for (int i = 0; i < 40; ++i) {
      const std::size_t p = g.at(i, j);
      EXPECT_NEAR(g.value[p], plane(i, j), 1e-6 * plane(i, j)) << i << ", " << j;
      const bool hole = i >= 15 && i < 25 && j >= 11 && j < 19;
      EXPECT_EQ(g.unknown[p], hole) << i << ", " << j;  // all filled: none dropped
      EXPECT_EQ(enclosed[p], hole) << i << ", " << j;   // both pairs on the plane
    }
  }
}

TEST(RimDepth, TakesTheAgreeingPairElseTheFartherEnd) {
  // Rows end on one far surface (0.2 both sides); columns on two near ones (0.5 above, 0.8
  // below: 0.3 apart, beyond kRimSameSurface * 0.8): the rows are used, 0.2 throughout.
  Grid g = box_with_rims(0.2f, 0.2f, 0.5f, 0.8f);
  std::vector<std::uint8_t> enclosed = g.run();
  for (int j = 5; j < 15; ++j) {
    for (int i = 5; i < 15; ++i) {
      EXPECT_FLOAT_EQ(g.value[g.at(i, j)], 0.2f) << i << ", " << j;
      EXPECT_EQ(enclosed[g.at(i, j)], 1) << i << ", " << j;
    }
  }
  // No pair agrees (0.3 and 0.2 are 33% apart): the farthest end, the right one, 0.2; the
  // pixels lie between no two points of one surface.
  g = box_with_rims(0.3f, 0.2f, 0.5f, 0.8f);
  enclosed = g.run();
  for (int j = 5; j < 15; ++j) {
    for (int i = 5; i < 15; ++i) {
      EXPECT_EQ(g.value[g.at(i, j)], 0.2f) << i << ", " << j;
      EXPECT_EQ(g.unknown[g.at(i, j)], 1) << i << ", " << j;
      EXPECT_EQ(enclosed[g.at(i, j)], 0) << i << ", " << j;
    }
  }
}

TEST(RimDepth, EndsInFrontOfFrontAreNotUsed) {
  // Right, top and bottom are an occluder at 0.6, left the wall at 0.2. With no limit the
  // column pair agrees: 0.6.
  Grid g = box_with_rims(0.2f, 0.6f, 0.6f, 0.6f);
  std::vector<std::uint8_t> enclosed = g.run();
  EXPECT_FLOAT_EQ(g.value[g.at(9, 9)], 0.6f);
  EXPECT_EQ(enclosed[g.at(9, 9)], 1);
  // front = 0.6 exactly: an end exceeding it is dropped, one equal to it is not.
  g = box_with_rims(0.2f, 0.6f, 0.6f, 0.6f);
  for (float& f : g.front) f = 0.6f;
  g.run();
  EXPECT_FLOAT_EQ(g.value[g.at(9, 9)], 0.6f);
  // front = 0.5 in the hole: only the left end is usable, 0.2, and no pair is whole.
  g = box_with_rims(0.2f, 0.6f, 0.6f, 0.6f);
  for (float& f : g.front) f = 0.5f;
  enclosed = g.run();
  for (int j = 5; j < 15; ++j) {
    for (int i = 5; i < 15; ++i) {
      EXPECT_EQ(g.value[g.at(i, j)], 0.2f) << i << ", " << j;
      EXPECT_EQ(enclosed[g.at(i, j)], 0) << i << ", " << j;
    }
  }
}

TEST(RimDepth, PixelsThatSeeNoEndKeepTheirValueAndAreDropped) {
  // One row of 12 in a 12 x 5 grid of walls: known 0.3 at column 0, unknown 1..4, a wall at 5,
  // unknown 6..11 up to the image's edge. Columns 6..11 see no end (the wall stops the scan).
  const int w = 12, h = 5;
  std::vector<float> value(w * h, 7.f), front(w * h, 1e9f);
  std::vector<std::uint8_t> unknown(w * h, 0), known(w * h, 0);
  const int row = 2 * w;
  known[row] = 1, value[row] = 0.3f;
  for (int i = 1; i < w; ++i) unknown[row + i] = i != 5;
  std::vector<std::uint8_t> enclosed;
  depth_from_rim(w, h, value, unknown, known, front, &enclosed);
  for (int i = 1; i < 5; ++i) {
    EXPECT_EQ(value[row + i], 0.3f) << i;
    EXPECT_EQ(unknown[row + i], 1) << i;
  }
  for (int i = 6; i < w; ++i) {
    EXPECT_EQ(value[row + i], 7.f) << i;
    EXPECT_EQ(unknown[row + i], 0) << i;
  }
  EXPECT_EQ(value[row + 5], 7.f);  // the wall is untouched
  // Every end found is one-sided: nothing is enclosed.
  EXPECT_EQ(enclosed, std::vector<std::uint8_t>(w * h, 0));
  // Every end in front of `front` (0.3 > 0.25): the same as none.
  std::vector<float> v2(w * h, 7.f);
  v2[row] = 0.3f;
  std::vector<std::uint8_t> u2(w * h, 0);
  for (int i = 1; i < 5; ++i) u2[row + i] = 1;
  depth_from_rim(w, h, v2, u2, known, std::vector<float>(w * h, 0.25f));
  EXPECT_EQ(u2, std::vector<std::uint8_t>(w * h, 0));
  EXPECT_EQ(v2[row + 1], 7.f);
}

TEST(RimDepth, AWindowHoldingTheUnknownGivesTheWholeImagesResult) {
  // A plane with a near block, walls, and a varying front: every rule takes part.
  Grid whole(40, 30, 12, 9, 27, 21);
  for (int j = 0; j < 30; ++j) {
    for (int i = 0; i < 40; ++i) {
      const std::size_t p = whole.at(i, j);
      whole.value[p] = whole.unknown[p]
                           ? -1.f
                           : 0.2f + 0.001f * i + 0.002f * j + (i > 20 && j > 15 ? 0.4f : 0.f);
      if ((i * 7 + j * 3) % 11 == 0 && !whole.unknown[p]) whole.known[p] = 0;  // walls
      whole.front[p] = i == 13 ? 0.01f : (i + j) % 3 == 0 ? 0.45f : 1e9f;      // 13: no end usable
    }
  }
  for (int i = 12; i < 19; ++i) whole.unknown[whole.at(i, 15)] = 0;  // a wall in the hole
  Grid part = whole;
  const std::vector<std::uint8_t> hole = whole.unknown;
  const std::vector<std::uint8_t> a = whole.run(), b = part.run({12, 9, 27, 21});
  EXPECT_EQ(whole.value, part.value);
  EXPECT_EQ(whole.unknown, part.unknown);
  EXPECT_EQ(a, b);
  // Not trivial: of the 173 hole pixels, column 13's 11 see no usable end and the rest got a
  // value, 72 of them between two ends of one surface.
  std::size_t filled = 0, dropped = 0, pairs = 0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    if (!hole[p]) continue;
    filled += whole.unknown[p] && whole.value[p] > 0;
    dropped += !whole.unknown[p] && whole.value[p] == -1.f && p % 40 == 13;
    pairs += a[p];
  }
  EXPECT_EQ(filled, 162u);
  EXPECT_EQ(dropped, 11u);
  EXPECT_EQ(pairs, 72u);
}

}  // namespace
}  // namespace ibr
