// Exemplar inpainting (edit/inpaint.hpp) on tiny images built here: a hole in stripes is filled
// with the stripes, nothing but the targets changes (pixels neither source nor target are not
// read), the bytes do not depend on the thread count, the depth term fills a target from the
// surface at its disparity, and with no source patch that fits nothing is filled.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/glm.hpp>
#include <limits>
#include <utility>
#include <vector>

#include "core/image.hpp"
#include "core/thread_pool.hpp"
#include "edit/inpaint.hpp"

namespace ibr {
namespace {

const glm::vec3 kA(0.8f, 0.2f, 0.1f), kB(0.1f, 0.3f, 0.9f);

// A w x h RGB image, every pixel a source but the target box [x0, x1) x [y0, y1), disparity 1.
struct Case {
  Image color;
  std::vector<std::uint8_t> source, target;
  std::vector<float> disparity;
  Case(int w, int h, int x0, int y0, int x1, int y1)
      : color(w, h, 3),
        source(std::size_t(w) * h, 1),
        target(source.size(), 0),
        disparity(source.size(), 1.f) {
    for (int j = y0; j < y1; ++j) {
      for (int i = x0; i < x1; ++i) source[at(i, j)] = 0, target[at(i, j)] = 1;
    }
  }
  std::size_t at(int i, int j) const { return std::size_t(j) * color.width + i; }
  void set(int i, int j, glm::vec3 c) {
    for (int k = 0; k < 3; ++k) color.at(i, j, k) = c[k];
  }
  glm::vec3 get(int i, int j) const {
    return {color.at(i, j, 0), color.at(i, j, 1), color.at(i, j, 2)};
  }
  std::uint64_t run(std::vector<std::uint8_t>& filled, int threads = 2) {
    ThreadPool pool(threads);
    InpaintInput in;
    in.source = &source, in.target = &target, in.disparity = &disparity;
    return inpaint(color, in, filled, pool);
  }
};

// Horizontal stripes, `period` px: the first half of each period A, the rest B.
glm::vec3 stripe(int j, int period = 6) {
  return j % period < period / 2 ? kA : kB;
}

Case stripes(int period = 6) {
  Case c(60, 40, 25, 15, 35, 25);  // a 10 x 10 hole in the middle
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 60; ++i)
      c.set(i, j, c.target[c.at(i, j)] ? glm::vec3(-1) : stripe(j, period));
  }
  return c;
}

// Measured, exact of 100: 100 at periods 4 to 8 (the window's grid runs through the pixel's own
// row and column, so an even period is found in phase; before, with offsets -21, -19, ..., 21
// only, period 4 gave 22, 6 gave 88 and 8 gave 56).
TEST(Inpaint, FillsAHoleInStripesWithTheStripes) {
  for (const auto& [period, at_least] :
       {std::pair{4, 100}, std::pair{5, 100}, std::pair{6, 100}, std::pair{8, 100}}) {
    Case c = stripes(period);
    const Image before = c.color;
    std::vector<std::uint8_t> filled;
    EXPECT_EQ(c.run(filled), 100u) << period;
    int exact = 0, unfilled = 0;
    for (int j = 15; j < 25; ++j) {
      for (int i = 25; i < 35; ++i) {
        unfilled += filled[c.at(i, j)] != 1;
        exact += c.get(i, j) == stripe(j, period);
      }
    }
    EXPECT_EQ(unfilled, 0) << period;
    EXPECT_GE(exact, at_least) << period;
    for (std::size_t p = 0; p < c.target.size(); ++p) {
      if (c.target[p]) continue;
      ASSERT_EQ(filled[p], 0) << p;
      for (int k = 0; k < 3; ++k) ASSERT_EQ(c.color.pixels[3 * p + k], before.pixels[3 * p + k]);
    }
  }
}

// Pixels neither source nor target hold NaN, three columns of them next to the hole: they
// are not read (a target patch over them would cost NaN for every candidate, and the pixel
// would stay unfilled; a source patch over them would copy NaN) and not written.
TEST(Inpaint, NeitherReadsNorWritesOtherPixels) {
  Case c = stripes();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int j = 0; j < 40; ++j) {
    for (int i = 22; i < 25; ++i) c.source[c.at(i, j)] = 0, c.set(i, j, glm::vec3(nan));
  }
  const Image before = c.color;
  std::vector<std::uint8_t> filled;
  EXPECT_EQ(c.run(filled), 100u);
  int other = 0;  // a color not copied from a source
  for (int j = 15; j < 25; ++j) {
    for (int i = 25; i < 35; ++i) other += c.get(i, j) != kA && c.get(i, j) != kB;
  }
  EXPECT_EQ(other, 0);
  for (std::size_t p = 0; p < c.target.size(); ++p) {
    if (c.target[p]) continue;
    ASSERT_EQ(std::memcmp(&c.color.pixels[3 * p], &before.pixels[3 * p], 3 * sizeof(float)), 0)
        << p;
  }
}

TEST(Inpaint, TheSameBytesWhateverTheThreadCount) {
  // Stripes with noise and a disc-shaped target: patches never match exactly, choices vary.
  Case one(60, 40, 0, 0, 0, 0);
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 60; ++i) {
      const std::uint32_t r = (std::uint32_t(i) * 73856093u) ^ (std::uint32_t(j) * 19349663u);
      one.set(i, j, stripe(j) + 0.05f * float(r % 1000) / 1000.f);
      const bool in = (i - 30) * (i - 30) + (j - 20) * (j - 20) < 64;
      one.source[one.at(i, j)] = !in, one.target[one.at(i, j)] = in;
      one.disparity[one.at(i, j)] = 1.f + 0.01f * float(i % 7);
    }
  }
  Case four = one;
  std::vector<std::uint8_t> f1, f4;
  const std::uint64_t n1 = one.run(f1, 1), n4 = four.run(f4, 4);
  EXPECT_EQ(n1, n4);
  EXPECT_EQ(n1, 193u);  // the whole disc
  EXPECT_EQ(f1, f4);
  EXPECT_EQ(one.color.pixels, four.color.pixels);
}

// Two sources side by side, A (0.5 grey) at disparity 1 left of column 30 and B (0.4 grey) at
// disparity 2 right of it, and a target box centered on the seam, equally near both. The depth
// term (1 for a relative difference of 1, 0.25 for 0.5) outweighs any color difference (at most
// 0.03), so the target's disparity alone decides: all A at 1, all B at 2.
// (Fails while inpaint.cpp searches the window's grid only when no neighbour's shifted source
// fits: at disparity 2, 7 pixels by the seam take A from a neighbour's shifted B source.)
TEST(Inpaint, FillsFromTheSurfaceAtTheTargetsDisparity) {
  const glm::vec3 a(0.5f), b(0.4f);
  for (const float d : {1.f, 2.f}) {
    Case c(60, 40, 25, 15, 35, 25);
    for (int j = 0; j < 40; ++j) {
      for (int i = 0; i < 60; ++i) {
        c.set(i, j, i < 30 ? a : b);
        c.disparity[c.at(i, j)] = c.target[c.at(i, j)] ? d : i < 30 ? 1.f : 2.f;
      }
    }
    std::vector<std::uint8_t> filled;
    EXPECT_EQ(c.run(filled), 100u);
    int wrong = 0;
    for (int j = 15; j < 25; ++j) {
      for (int i = 25; i < 35; ++i) wrong += c.get(i, j) != (d == 1.f ? a : b);
    }
    EXPECT_EQ(wrong, 0) << "target disparity " << d;
  }
}

TEST(Inpaint, NothingFilledWhereNoSourcePatchFits) {
  // No source at all.
  Case none = stripes();
  for (std::uint8_t& s : none.source) s = 0;
  const Image before = none.color;
  std::vector<std::uint8_t> filled;
  EXPECT_EQ(none.run(filled), 0u);
  EXPECT_EQ(filled, std::vector<std::uint8_t>(filled.size(), 0));
  EXPECT_EQ(none.color.pixels, before.pixels);
  // Sources only in a band 5 px high: the rim is next to them, yet no 7 x 7 patch fits.
  Case band = stripes();
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 60; ++i) band.source[band.at(i, j)] = j >= 10 && j < 15;
  }
  EXPECT_EQ(band.run(filled), 0u);
  EXPECT_EQ(filled, std::vector<std::uint8_t>(filled.size(), 0));
  EXPECT_EQ(band.color.pixels, before.pixels);
}

}  // namespace
}  // namespace ibr
