// Display-space painting (raster/canvas.hpp, thesis §6.2.1) on tiny in-code canvases:
// color syntax, brush footprints (areas, no gaps at any angle, the thesis' construction),
// shapes filled and outlined, eraser, paint bucket, eyedropper and the --ops list.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <set>

#include "raster/paint_ops.hpp"
#include "raster/selection.hpp"
#include "support/scratch.hpp"

namespace ibr {
namespace {

constexpr double kPi = std::numbers::pi;
using Mask = std::vector<std::uint8_t>;

std::size_t count(const Mask& m) {
  std::size_t n = 0;
  for (auto v : m) n += v != 0;
  return n;
}

// A canvas whose colors differ from pixel to pixel (so restoring them is a real check).
Canvas patterned_canvas(int w, int h) {
  Image img(w, h, 4, 1.f);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      img.at(i, j, 0) = float(i) / w;
      img.at(i, j, 1) = float(j) / h;
      img.at(i, j, 2) = float((i * 7 + j * 13) % 17) / 17.f;
    }
  }
  return make_canvas(img);
}

Canvas uniform_canvas(int w, int h, float v) {
  return make_canvas(Image(w, h, 3, v));
}

// Distance from (px, py) to the segment (x0, y0)-(x1, y1).
double segment_distance(double px, double py, double x0, double y0, double x1, double y1) {
  const double dx = x1 - x0, dy = y1 - y0, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((px - x0) * dx + (py - y0) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
}

// Which pixels `passable` lets a 4-connected walk from `seeds` reach.
Mask reach(int w, int h, const Mask& passable, const std::vector<std::size_t>& seeds) {
  Mask seen(passable.size(), 0);
  std::vector<std::size_t> stack;
  for (std::size_t s : seeds) {
    if (passable[s] && !seen[s]) seen[s] = 1, stack.push_back(s);
  }
  while (!stack.empty()) {
    const std::size_t p = stack.back();
    stack.pop_back();
    const int i = int(p % w), j = int(p / w);
    const std::size_t next[4] = {p - 1, p + 1, p - w, p + w};
    const bool ok[4] = {i > 0, i + 1 < w, j > 0, j + 1 < h};
    for (int k = 0; k < 4; ++k) {
      if (ok[k] && passable[next[k]] && !seen[next[k]]) seen[next[k]] = 1, stack.push_back(next[k]);
    }
  }
  return seen;
}

std::vector<std::size_t> border(int w, int h) {
  std::vector<std::size_t> b;
  for (int i = 0; i < w; ++i) b.push_back(i), b.push_back(std::size_t(h - 1) * w + i);
  for (int j = 0; j < h; ++j)
    b.push_back(std::size_t(j) * w), b.push_back(std::size_t(j) * w + w - 1);
  return b;
}

// The number of 8-connected (eight = true) or 4-connected components of `m`.
int components(int w, int h, const Mask& m, bool eight) {
  Mask seen(m.size(), 0);
  int n = 0;
  for (std::size_t s = 0; s < m.size(); ++s) {
    if (!m[s] || seen[s]) continue;
    ++n;
    std::vector<std::size_t> stack{s};
    seen[s] = 1;
    while (!stack.empty()) {
      const int i = int(stack.back() % w), j = int(stack.back() / w);
      stack.pop_back();
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if ((!eight && di != 0 && dj != 0) || (di == 0 && dj == 0)) continue;
          const int x = i + di, y = j + dj;
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          const std::size_t q = std::size_t(y) * w + x;
          if (m[q] && !seen[q]) seen[q] = 1, stack.push_back(q);
        }
      }
    }
  }
  return n;
}

TEST(ParseColor, HexIsSrgbDecoded) {
  auto red = parse_color("#ff0000");
  ASSERT_TRUE(red) << red.error().message;
  EXPECT_EQ(*red, glm::vec3(1, 0, 0));
  auto gray = parse_color("#808080");
  ASSERT_TRUE(gray);
  EXPECT_NEAR(gray->r, 0.2158, 1e-4);  // sRGB 128/255, decoded
  EXPECT_EQ(gray->r, srgb_to_linear(128.f / 255.f));
  EXPECT_EQ(gray->g, gray->r);
  auto upper = parse_color("#FF00ff");
  ASSERT_TRUE(upper);
  EXPECT_EQ(*upper, glm::vec3(1, 0, 1));
}

TEST(ParseColor, LinearTripletIsExact) {
  auto c = parse_color("0.5,0.25,1");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(*c, glm::vec3(0.5f, 0.25f, 1.f));
  auto spaced = parse_color(" 1, 0 ,0.125");
  ASSERT_TRUE(spaced) << spaced.error().message;
  EXPECT_EQ(*spaced, glm::vec3(1.f, 0.f, 0.125f));
}

// 8-bit values written as a linear triplet: refused, suggesting the linear and sRGB forms.
TEST(ParseColor, ComponentsAboveOneAreRefusedWithTheFix) {
  auto c = parse_color("255,0,0");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("\"255,0,0\": components are linear 0..1; did you mean 1,0,0 "
                                   "(linear) or #ff0000 (sRGB)?"),
            std::string::npos)
      << c.error().message;
  auto half = parse_color("128,64,1.5");
  ASSERT_FALSE(half);
  EXPECT_NE(half.error().message.find("did you mean 0.502,0.251,0.005882 (linear) or #804002"),
            std::string::npos)
      << half.error().message;
  auto huge = parse_color("1000,0,0");  // not bytes: no suggestion, the rule only
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.error().message.find("did you mean"), std::string::npos);
  EXPECT_NE(huge.error().message.find("#rrggbb gives sRGB 8-bit"), std::string::npos);
  EXPECT_TRUE(parse_color("1.0,1,0"));
}

TEST(ParseColor, RefusesOtherText) {
  for (const char* bad : {"", "red", "#12345", "#1234567", "#gg0000", "ff0000", "1,2", "1,2,3,4",
                          "1,-2,3", "nan,0,0", "inf,0,0", "1,,2", "1,2,3,", "0x1,0,0", "1;2;3",
                          "0,1e39,0"}) {  // past the largest float (fuzz/regressions/syntax)
    auto c = parse_color(bad);
    ASSERT_FALSE(c) << bad;
    const std::string quoted = std::string(1, '"').append(bad).append(1, '"');
    EXPECT_NE(c.error().message.find(quoted), std::string::npos) << c.error().message;
    EXPECT_NE(c.error().message.find("#rrggbb"), std::string::npos) << c.error().message;
    EXPECT_NE(c.error().message.find("r,g,b"), std::string::npos) << c.error().message;
  }
}

TEST(CheckStroke, RefusesBrushesAndStrokesOutOfRange) {
  EXPECT_TRUE(check_stroke({1, 2, 3, 4}, 8));
  EXPECT_TRUE(check_stroke({1, 2}, kMaxBrush));
  EXPECT_FALSE(check_stroke({1, 2}, 0));
  EXPECT_FALSE(check_stroke({1, 2}, std::nan("")));
  auto big = check_stroke({1, 2}, 5000);
  ASSERT_FALSE(big);
  EXPECT_NE(big.error().message.find("4096"), std::string::npos) << big.error().message;
  EXPECT_FALSE(check_stroke({1, 2, 3}, 1));
  EXPECT_FALSE(check_stroke({1, std::nan("")}, 1));
  auto many = check_stroke(std::vector<double>(2 * (kMaxStrokePoints + 1), 0.0), 1);
  ASSERT_FALSE(many);
  EXPECT_NE(many.error().message.find("1000001 points"), std::string::npos);
}

TEST(Bresenham, IncludesBothEndsAndIsEightConnected) {
  for (auto [x1, y1] : std::vector<std::pair<int, int>>{{7, 3}, {-5, 9}, {0, -4}, {6, 6}, {0, 0}}) {
    auto line = bresenham_line(2, 1, 2 + x1, 1 + y1);
    ASSERT_EQ(line.size(), std::size_t(std::max(std::abs(x1), std::abs(y1)) + 1));
    EXPECT_EQ(line.front(), std::make_pair(2, 1));
    EXPECT_EQ(line.back(), std::make_pair(2 + x1, 1 + y1));
    for (std::size_t k = 1; k < line.size(); ++k) {
      EXPECT_LE(std::abs(line[k].first - line[k - 1].first), 1);
      EXPECT_LE(std::abs(line[k].second - line[k - 1].second), 1);
    }
  }
}

TEST(StrokeFootprint, DiscsCoverTheirArea) {
  // One point = one disc: brush 1 is one pixel wherever it lands.
  EXPECT_EQ(count(stroke_footprint(40, 40, {10.5, 10.5}, 1)), 1u);
  EXPECT_EQ(count(stroke_footprint(40, 40, {10.0, 10.0}, 1)), 1u);
  EXPECT_EQ(count(stroke_footprint(40, 40, {10.9, 3.2}, 0.3)), 1u);  // below 1 paints as 1
  // Brush 4 (even: centered on a pixel corner) and 9 (odd: on a pixel center): the lattice
  // points of the disc, close to pi r^2 and exactly brush wide and high.
  struct Case {
    double x, brush;
    std::size_t pixels;
    double within;
  };
  for (const Case& c : {Case{20.0, 4, 12, 0.06}, Case{20.5, 9, 69, 0.1}, Case{40.3, 41, 0, 0.02}}) {
    const Mask m = stroke_footprint(80, 80, {c.x, c.x}, c.brush);
    const double area = kPi * c.brush * c.brush / 4;
    if (c.pixels) {
      EXPECT_EQ(count(m), c.pixels) << c.brush;
    }
    EXPECT_NEAR(double(count(m)), area, c.within * area) << c.brush;
    int x0 = 80, x1 = -1, y0 = 80, y1 = -1;
    for (int j = 0; j < 80; ++j) {
      for (int i = 0; i < 80; ++i) {
        if (m[j * 80 + i])
          x0 = std::min(x0, i), x1 = std::max(x1, i), y0 = std::min(y0, j), y1 = std::max(y1, j);
      }
    }
    EXPECT_EQ(x1 - x0 + 1, int(c.brush));
    EXPECT_EQ(y1 - y0 + 1, int(c.brush));
  }
  // Clipped at the border: a disc half outside covers about half its area.
  EXPECT_NEAR(double(count(stroke_footprint(80, 80, {0.0, 40.0}, 20))), kPi * 100 / 2, 10.0);
  EXPECT_EQ(count(stroke_footprint(80, 80, {-50.0, 40.0}, 20)), 0u);
}

TEST(StrokeFootprint, LongHorizontalStrokeIsLengthTimesBrush) {
  for (double brush : {4.0, 8.0, 9.0, 15.0}) {
    const double y = std::lround(brush) % 2 ? 50.5 : 50.0;
    const Mask m = stroke_footprint(300, 100, {20, y, 120, y, 220, y}, brush);
    const double expected = 200 * brush + kPi * brush * brush / 4;  // plus the two half caps
    EXPECT_NEAR(double(count(m)), expected, 0.03 * expected) << brush;
  }
  // Far outside on one side: clipped, no wrap-around, no huge loop.
  const Mask m = stroke_footprint(300, 100, {-1e12, 50.5, 1e12, 50.5}, 3);
  EXPECT_EQ(count(m), 300u * 3);
}

TEST(StrokeFootprint, ThickLinesHaveNoGapsAtAnyAngle) {
  const int w = 120, h = 120;
  const double cx = 60.3, cy = 59.6, half = 35;
  for (double brush : {1.0, 2.0, 3.0, 5.0, 8.0, 13.0}) {
    const double r = brush / 2;
    for (double deg = 0; deg <= 180; deg += 2.5) {
      const double t = deg * kPi / 180;
      const double x0 = cx - half * std::cos(t), y0 = cy - half * std::sin(t);
      const double x1 = cx + half * std::cos(t), y1 = cy + half * std::sin(t);
      const Mask m = stroke_footprint(w, h, {x0, y0, x1, y1}, brush);
      // One piece (8-connected for a thin line, 4-connected for a thick one) without holes.
      EXPECT_EQ(components(w, h, m, brush < 2), 1) << brush << " " << deg;
      Mask free(m.size());
      for (std::size_t p = 0; p < m.size(); ++p) free[p] = !m[p];
      EXPECT_EQ(count(reach(w, h, free, border(w, h))), count(free)) << brush << " " << deg;
      // Solid along the segment, nothing far from it.
      std::size_t core_missing = 0, spill = 0;
      for (int j = 0; j < h; ++j) {
        for (int i = 0; i < w; ++i) {
          const double d = segment_distance(i + 0.5, j + 0.5, x0, y0, x1, y1);
          core_missing += d <= r - 1.5 && !m[j * w + i];
          spill += d > r + 1.5 && m[j * w + i];
        }
      }
      EXPECT_EQ(core_missing, 0u) << brush << " " << deg;
      EXPECT_EQ(spill, 0u) << brush << " " << deg;
    }
  }
}

TEST(StrokeFootprint, ThickLineIsTheUnionOfBresenhamLinesBetweenCorrespondingDiscPixels) {
  // The thesis' construction, done naively: the disc at each end, and a Bresenham line from
  // every pixel of the first disc to the corresponding pixel of the second.
  const int w = 100, h = 100;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(20, 80);
  for (double brush : {3.0, 6.0, 11.0}) {
    const double off = std::lround(brush) % 2 ? 0.5 : 0.0;  // pixel centers / pixel corners
    for (int trial = 0; trial < 20; ++trial) {
      const int ax = coord(rng), ay = coord(rng), bx = coord(rng), by = coord(rng);
      const Mask disc = stroke_footprint(w, h, {ax + off, ay + off}, brush);
      Mask naive(disc.size(), 0);
      for (std::size_t p = 0; p < disc.size(); ++p) {
        if (!disc[p]) continue;
        const int i = int(p % w), j = int(p / w);
        for (auto [x, y] : bresenham_line(i, j, i + bx - ax, j + by - ay)) naive[y * w + x] = 1;
      }
      EXPECT_EQ(stroke_footprint(w, h, {ax + off, ay + off, bx + off, by + off}, brush), naive)
          << brush << " (" << ax << "," << ay << ")-(" << bx << "," << by << ")";
    }
  }
}

TEST(Eraser, RestoresTheCanvasExactly) {
  Canvas canvas = patterned_canvas(64, 48);
  const Canvas before = canvas;
  const std::vector<double> stroke = {5.2, 5.7, 40.1, 30.3, 60.0, 10.0, 20.0, 44.0};
  paint_stroke(canvas, stroke, 7, {1, 0, 0});
  EXPECT_GT(count(canvas.painted), 300u);
  EXPECT_NE(canvas.color, before.color);
  erase_stroke(canvas, stroke, 7);
  EXPECT_EQ(canvas.color, before.color);
  EXPECT_EQ(count(canvas.painted), 0u);
  EXPECT_EQ(canvas.original, before.original);
  // A partial erase leaves the rest of the paint.
  paint_box(canvas, {0, 0, 64, 48}, {0, 1, 0});
  erase_stroke(canvas, {32, 24}, 10);
  const std::size_t erased = 64 * 48 - count(canvas.painted);
  EXPECT_EQ(erased, count(stroke_footprint(64, 48, {32, 24}, 10)));
  EXPECT_EQ(canvas.color[canvas.index(32, 24)], before.original[canvas.index(32, 24)]);
  EXPECT_EQ(canvas.color[canvas.index(2, 2)], glm::vec3(0, 1, 0));
}

TEST(Shapes, FilledCountsMatchTheirAreas) {
  Canvas canvas = uniform_canvas(120, 100, 0.2f);
  // Box: centers inside [10.2, 50.9] x [20.7, 40.1]: columns 10..50, rows 21..39.
  paint_box(canvas, {50.9, 40.1, 10.2, 20.7}, {1, 0, 0});
  EXPECT_EQ(count(canvas.painted), 41u * 19);
  EXPECT_NEAR(double(count(canvas.painted)), 40.7 * 19.4, 0.03 * 40.7 * 19.4);

  canvas = uniform_canvas(120, 100, 0.2f);
  paint_ellipse(canvas, {60.2, 50.1, 30, 20}, {1, 0, 0});
  EXPECT_NEAR(double(count(canvas.painted)), kPi * 600, 0.02 * kPi * 600);

  canvas = uniform_canvas(120, 100, 0.2f);
  paint_polygon(canvas, {10, 10, 110, 20, 40, 90}, {1, 0, 0});  // area 3850
  EXPECT_NEAR(double(count(canvas.painted)), 3850, 0.02 * 3850);
  EXPECT_EQ(canvas.color[canvas.index(50, 40)], glm::vec3(1, 0, 0));
  EXPECT_EQ(canvas.color[canvas.index(100, 80)], glm::vec3(0.2f));
}

TEST(Shapes, FilledPolygonsPaintWhatTheSelectionSelects) {
  // The same pixels as raster/selection.hpp's add_polygon (even-odd on pixel centers), for a
  // self-intersecting star, a random 40-gon partly off the canvas and a freehand "shape".
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20, 100);
  std::vector<double> random;
  for (int k = 0; k < 80; ++k) random.push_back(u(rng));
  std::vector<double> star, shape;
  for (int k = 0; k < 5; ++k) {
    const double t = 4 * kPi * k / 5;
    star.push_back(40 + 30 * std::sin(t)), star.push_back(35 - 30 * std::cos(t));
  }
  for (int k = 0; k < 300; ++k) {
    const double t = 2 * kPi * k / 300, r = 25 + 6 * std::sin(7 * t);
    shape.push_back(40.3 + r * std::cos(t)), shape.push_back(35.8 + r * std::sin(t));
  }
  for (const auto& xy : {star, random, shape}) {
    Canvas canvas = uniform_canvas(80, 70, 0.f);
    paint_polygon(canvas, xy, {1, 1, 1});
    Selection s{80, 70, Mask(80 * 70, 0)};
    add_polygon(s, xy);
    EXPECT_EQ(canvas.painted, s.selected);
    EXPECT_GT(count(canvas.painted), 100u);
  }
}

TEST(Shapes, OutlinesAreRings) {
  Canvas canvas = uniform_canvas(100, 100, 0.2f);
  paint_ellipse(canvas, {50, 50, 30, 30}, {1, 0, 0}, 5.0);
  std::size_t inside = 0, outside = 0;
  for (int j = 0; j < 100; ++j) {
    for (int i = 0; i < 100; ++i) {
      const double d = std::hypot(i + 0.5 - 50, j + 0.5 - 50);
      inside += d < 30 - 4 && canvas.painted[canvas.index(i, j)];
      outside += d > 30 + 4 && canvas.painted[canvas.index(i, j)];
    }
  }
  EXPECT_EQ(inside, 0u);
  EXPECT_EQ(outside, 0u);
  // About the annulus 30 +- 2.5 (lattice discs run a little wide on diagonals).
  EXPECT_NEAR(double(count(canvas.painted)), 2 * kPi * 30 * 5, 0.1 * 2 * kPi * 30 * 5);
  EXPECT_EQ(components(100, 100, canvas.painted, false), 1);

  canvas = uniform_canvas(100, 100, 0.2f);
  paint_box(canvas, {20, 20, 80, 70}, {1, 0, 0}, 2.0);
  std::size_t interior = 0;
  for (int j = 23; j < 67; ++j) {
    for (int i = 23; i < 77; ++i) interior += canvas.painted[canvas.index(i, j)];
  }
  EXPECT_EQ(interior, 0u);
  EXPECT_NEAR(double(count(canvas.painted)), 2 * (60 + 50) * 2, 0.05 * 2 * (60 + 50) * 2);

  canvas = uniform_canvas(100, 100, 0.2f);
  paint_polygon(canvas, {10, 10, 90, 10, 50, 90}, {1, 0, 0}, 1.0);
  EXPECT_EQ(canvas.painted[canvas.index(50, 40)], 0);
  EXPECT_EQ(canvas.painted[canvas.index(10, 10)], 1);
  EXPECT_EQ(canvas.painted[canvas.index(50, 89)], 1);  // the closing edges are drawn too
  EXPECT_EQ(canvas.painted[canvas.index(30, 50)], 1);
}

TEST(Bucket, FillsTheInsideOfAClosedOutlineAndNothingOutside) {
  for (double ring_brush : {1.0, 3.0}) {  // a thin 8-connected ring stops a 4-connected fill
    Canvas canvas = uniform_canvas(100, 100, 0.5f);
    paint_ellipse(canvas, {50, 50, 25, 25}, {1, 0, 0}, ring_brush);
    const Mask ring = canvas.painted;
    const glm::vec3 blue(0, 0, 1);
    ASSERT_TRUE(paint_bucket(canvas, 50.5, 50.5, 0.05, blue));
    Mask open(ring.size(), 0);  // neither ring nor filled
    for (int j = 0; j < 100; ++j) {
      for (int i = 0; i < 100; ++i) {
        const std::size_t p = canvas.index(i, j);
        const double d = std::hypot(i + 0.5 - 50, j + 0.5 - 50);
        if (ring[p]) {
          EXPECT_EQ(canvas.color[p], glm::vec3(1, 0, 0));
          continue;
        }
        const bool filled = canvas.color[p] == blue;
        EXPECT_EQ(filled, bool(canvas.painted[p]));
        if (d <= 25 - ring_brush / 2 - 1) {
          EXPECT_TRUE(filled) << i << "," << j;
        }
        if (d >= 25 + ring_brush / 2 + 1) {
          EXPECT_FALSE(filled) << i << "," << j;
          EXPECT_EQ(canvas.color[p], glm::vec3(0.5f));
        }
        open[p] = !filled;
      }
    }
    // No unfilled pocket inside: every pixel neither ring nor filled connects to the border.
    EXPECT_EQ(count(reach(100, 100, open, border(100, 100))), count(open));
  }
}

TEST(Bucket, ToleranceReadsInSrgbOnAGradient) {
  // Column i has the sRGB gray i/100 (decoded to linear on the canvas).
  Image img(101, 5, 3);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 101; ++i) {
      for (int c = 0; c < 3; ++c) img.at(i, j, c) = srgb_to_linear(i / 100.f);
    }
  }
  Canvas canvas = make_canvas(img);
  ASSERT_TRUE(paint_bucket(canvas, 50.5, 2.5, 0.105, {1, 0, 0}));
  for (int i = 0; i < 101; ++i) {
    EXPECT_EQ(canvas.painted[canvas.index(i, 0)], i >= 40 && i <= 60 ? 1 : 0) << i;
  }
  EXPECT_EQ(count(canvas.painted), 21u * 5);
  canvas = make_canvas(img);
  ASSERT_TRUE(paint_bucket(canvas, 50.5, 2.5, 0, {1, 0, 0}));
  EXPECT_EQ(count(canvas.painted), 5u);
  // Huge tolerance: everything; bad seeds and tolerances are errors.
  ASSERT_TRUE(paint_bucket(canvas, 0, 0, 1, {0, 1, 0}));
  EXPECT_EQ(count(canvas.painted), 101u * 5);
  auto out = paint_bucket(canvas, 101, 2, 0.1, {1, 0, 0});
  ASSERT_FALSE(out);
  EXPECT_NE(out.error().message.find("outside the 101x5 display"), std::string::npos)
      << out.error().message;
  EXPECT_FALSE(paint_bucket(canvas, 5, 2, -0.1, {1, 0, 0}));
  EXPECT_FALSE(paint_bucket(canvas, std::nan(""), 2, 0.1, {1, 0, 0}));
}

TEST(Bucket, FillsAWholeLargeCanvasIteratively) {
  Canvas canvas = uniform_canvas(1000, 1000, 0.3f);  // deep recursion would overflow here
  ASSERT_TRUE(paint_bucket(canvas, 999.5, 0.5, 0, {1, 1, 1}));
  EXPECT_EQ(count(canvas.painted), 1000u * 1000);
}

TEST(Eyedrop, PicksTheCurrentColor) {
  Canvas canvas = patterned_canvas(64, 48);
  auto c = eyedrop(canvas, 10.7, 20.2);
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, canvas.original[canvas.index(10, 20)]);
  paint_stroke(canvas, {10.5, 20.5}, 1, {0.25f, 0.5f, 2.f});
  EXPECT_EQ(*eyedrop(canvas, 10.7, 20.2), glm::vec3(0.25f, 0.5f, 2.f));
  for (auto [x, y] : std::vector<std::pair<double, double>>{{-0.1, 3}, {64, 3}, {3, 48}}) {
    auto bad = eyedrop(canvas, x, y);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("outside the 64x48 display"), std::string::npos);
  }
}

TEST(PaintOps, MalformedJsonFileGivesLineAndColumn) {
  const auto dir = testdata::scratch("paint_canvas");
  const auto path = dir / "ops.json";
  std::ofstream(path) << "[\n  {\"op\": \"stroke\",\n   \"points\": [[1, 2],]}\n]\n";
  auto ops = read_paint_ops(path);
  ASSERT_FALSE(ops);
  EXPECT_NE(ops.error().message.find(path.string() + ":3:"), std::string::npos)
      << ops.error().message;

  std::ofstream(path) << R"([{"op": "stroke", "points": [[1, 2]]}, {"op": "box", "box": [1]}])";
  ops = read_paint_ops(path);
  ASSERT_FALSE(ops);
  EXPECT_EQ(ops.error().message, path.string() + ": [1].box: expected 4 numbers, got 1");
}

TEST(PaintOps, BadOpsNameTheirIndexAndField) {
  struct Case {
    const char* json;
    const char* message;
  };
  const Case cases[] = {
      {R"({"op": "stroke"})", "ops.json: expected an array, got object"},
      {R"([3])", "ops.json: [0]: expected an object, got number"},
      {R"([{"op": "stroke", "points": [[1, 2]]}, {"op": "box", "box": [0, 0, 1, 1]},
           {"op": "stroke", "points": [[1, 2]], "brush": -1}])",
       "ops.json: [2].brush: must be > 0"},
      {R"([{"op": "stroke", "points": [[1, 2]], "brush": 5000}])",
       "ops.json: [0].brush: must be at most 4096 pixels"},
      {R"([{"op": "stroke", "points": [[1, 2]], "brush": "8"}])",
       "ops.json: [0].brush: expected a number, got string"},
      {R"([{"points": [[1, 2]]}])", "ops.json: [0]: missing \"op\""},
      {R"([{"op": "spray"}])", "ops.json: [0].op: unknown op \"spray\""},
      {R"([{"op": "stroke", "points": [[1, 2]], "colour": "#ff0000"}])",
       "ops.json: [0]: unknown field \"colour\""},
      {R"([{"op": "eyedrop", "at": [1, 1], "color": "#ff0000"}])",
       "ops.json: [0]: unknown field \"color\""},
      {R"([{"op": "box", "box": [0, 0, 1, 1], "color": "#12345"}])",
       "ops.json: [0].color: \"#12345\" is not a color"},
      {R"([{"op": "stroke", "points": []}])",
       "ops.json: [0].points: needs at least 1 point, got 0"},
      {R"([{"op": "polygon", "points": [[0, 0], [1, 1]]}])",
       "ops.json: [0].points: needs at least 3 points, got 2"},
      {R"([{"op": "shape", "points": [[0, 0], [1, 1]]}])",
       "ops.json: [0].points: needs at least 3 points, got 2"},
      {R"([{"op": "line", "points": [[0, 0], [1, 1], [2, 2]]}])",
       "ops.json: [0].points: a line needs exactly 2 points, got 3"},
      {R"([{"op": "erase", "points": [[1, "a"]]}])",
       "ops.json: [0].points[0][1]: expected a number, got string"},
      {R"([{"op": "box", "box": [0, 0, 1, 1], "outline": 1}])",
       "ops.json: [0].outline: expected true or false"},
      {R"([{"op": "ellipse", "ellipse": [5, 5, 0, 3]}])", "ops.json: [0].ellipse: the radii"},
      {R"([{"op": "bucket", "at": [1, 1], "tolerance": -0.1}])",
       "ops.json: [0].tolerance: must be >= 0"},
      {R"([{"op": "bucket", "at": [1]}])", "ops.json: [0].at: expected 2 numbers, got 1"},
  };
  for (const Case& c : cases) {
    auto j = parse_json(c.json, "ops.json");
    ASSERT_TRUE(j) << j.error().message;
    auto ops = parse_paint_ops(*j, "ops.json");
    ASSERT_FALSE(ops) << c.json;
    EXPECT_EQ(ops.error().message.rfind(c.message, 0), 0u)
        << "got: " << ops.error().message << "\nwanted: " << c.message;
  }
  // Non-finite numbers: JSON text cannot hold one (parse_json refuses 1e999, naming the file
  // and the number), a document built in code can.
  auto overflow = parse_json(R"([{"op": "stroke", "points": [[1, 1e999]]}])", "ops.json");
  ASSERT_FALSE(overflow);
  EXPECT_EQ(overflow.error().message.rfind("ops.json", 0), 0u);
  EXPECT_NE(overflow.error().message.find("1e999"), std::string::npos);
  Json nan = Json::array({Json{{"op", "stroke"}, {"points", {{1.0, std::nan("")}}}}});
  auto nan_ops = parse_paint_ops(nan, "ops.json");
  ASSERT_FALSE(nan_ops);
  EXPECT_EQ(nan_ops.error().message, "ops.json: [0].points[0][1]: number is not finite");
  // Too many points (refused before the points are read).
  Json big = Json::array({Json{{"op", "stroke"}, {"points", Json::array()}}});
  big[0]["points"].get_ref<Json::array_t&>().resize(kMaxStrokePoints + 1);
  auto ops = parse_paint_ops(big, "ops.json");
  ASSERT_FALSE(ops);
  EXPECT_EQ(ops.error().message, "ops.json: [0].points: 1000001 points, more than 1000000");
}

Result<std::vector<PaintOp>> ops_from(const char* text) {
  IBR_TRY(j, parse_json(text, "ops.json"));
  return parse_paint_ops(j, "ops.json");
}

TEST(PaintOps, ParseEveryOp) {
  auto ops = ops_from(R"([
    {"op": "stroke", "points": [[1, 2], [3, 4]], "brush": 8, "color": "#ff0000"},
    {"op": "line", "points": [[0, 0], [5, 5]]},
    {"op": "box", "box": [0, 0, 4, 4], "outline": false},
    {"op": "ellipse", "ellipse": [5, 5, 2, 3], "outline": true, "brush": 2},
    {"op": "polygon", "points": [[0, 0], [4, 0], [0, 4]]},
    {"op": "shape", "points": [[0, 0], [4, 0], [4, 4], [0, 4]], "color": "0,1,0.5"},
    {"op": "bucket", "at": [2, 2], "tolerance": 0.05},
    {"op": "eyedrop", "at": [1, 1]},
    {"op": "erase", "points": [[1, 2]], "brush": 8}])");
  ASSERT_TRUE(ops) << ops.error().message;
  ASSERT_EQ(ops->size(), 9u);
  const PaintOp& s = (*ops)[0];
  EXPECT_EQ(s.kind, PaintOpKind::kStroke);
  EXPECT_EQ(s.xy, (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(s.brush, 8.0);
  EXPECT_EQ(s.color, glm::vec3(1, 0, 0));
  EXPECT_EQ(s.where, "ops.json: [0]");
  EXPECT_EQ((*ops)[1].kind, PaintOpKind::kLine);
  EXPECT_FALSE((*ops)[1].brush);
  EXPECT_FALSE((*ops)[1].color);
  EXPECT_EQ((*ops)[3].kind, PaintOpKind::kEllipse);
  EXPECT_TRUE((*ops)[3].outline);
  EXPECT_EQ((*ops)[5].kind, PaintOpKind::kShape);
  EXPECT_EQ((*ops)[5].color, glm::vec3(0, 1, 0.5f));
  EXPECT_EQ((*ops)[6].tolerance, 0.05);
  EXPECT_EQ((*ops)[7].kind, PaintOpKind::kEyedrop);
  EXPECT_EQ((*ops)[8].kind, PaintOpKind::kErase);
}

TEST(PaintOps, ApplyInOrder) {
  // Paint then erase the same stroke in one list: nothing left.
  Canvas canvas = patterned_canvas(64, 48);
  const Canvas before = canvas;
  auto ops = ops_from(R"([
    {"op": "stroke", "points": [[5, 5], [50, 40]], "brush": 6, "color": "#00ff00"},
    {"op": "erase", "points": [[5, 5], [50, 40]]}])");
  ASSERT_TRUE(ops) << ops.error().message;
  ASSERT_TRUE(apply_paint_ops(canvas, *ops, {1, 0, 0}, 3));
  EXPECT_EQ(count(canvas.painted), 0u);  // the erase used the stroke's brush, still current
  EXPECT_EQ(canvas.color, before.color);

  // Defaults from the command line; a color given in an op stays current; eyedrop picks one.
  canvas = uniform_canvas(64, 48, 0.f);
  ops = ops_from(R"([
    {"op": "box", "box": [0, 0, 8, 8]},
    {"op": "box", "box": [10, 0, 18, 8], "color": "0,1,0"},
    {"op": "box", "box": [20, 0, 28, 8]},
    {"op": "eyedrop", "at": [4, 4]},
    {"op": "stroke", "points": [[40, 30]]},
    {"op": "bucket", "at": [60, 45]}])");
  ASSERT_TRUE(ops) << ops.error().message;
  ASSERT_TRUE(apply_paint_ops(canvas, *ops, {0, 0, 1}, 5));
  EXPECT_EQ(canvas.color[canvas.index(4, 4)], glm::vec3(0, 0, 1));
  EXPECT_EQ(canvas.color[canvas.index(14, 4)], glm::vec3(0, 1, 0));
  EXPECT_EQ(canvas.color[canvas.index(24, 4)], glm::vec3(0, 1, 0));
  EXPECT_EQ(canvas.color[canvas.index(40, 30)], glm::vec3(0, 0, 1));  // the eyedropped blue
  EXPECT_EQ(canvas.color[canvas.index(60, 45)], glm::vec3(0, 0, 1));  // the bucket, blue too
  EXPECT_EQ(count(canvas.painted), 64u * 48);  // the bucket took all the black that was left

  // An op that fails when applied names itself; the ops before it stay applied.
  canvas = uniform_canvas(64, 48, 0.f);
  ops = ops_from(R"([{"op": "box", "box": [0, 0, 8, 8]}, {"op": "bucket", "at": [500, 5]}])");
  ASSERT_TRUE(ops);
  auto s = apply_paint_ops(canvas, *ops, {1, 1, 1}, 5);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "ops.json: [1].at: (500, 5) is outside the 64x48 display");
  EXPECT_EQ(canvas.painted[0], 1);
  ops = ops_from(R"([{"op": "stroke", "points": [[1, 1]]}])");
  s = apply_paint_ops(canvas, *ops, {1, 1, 1}, 0);  // a bad default brush
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "ops.json: [0]: brush must be > 0, got 0");
}

}  // namespace
}  // namespace ibr
