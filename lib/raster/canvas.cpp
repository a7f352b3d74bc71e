// Thesis §6.2.1, the drawing events of painting: box, circle/ellipse, polygon, shape, line and
// paintbrush tools built on Bresenham lines (a thick brush: discs at the endpoints joined by the
// lines between corresponding pixels of the two discs), the paint bucket (a flood fill), the
// eyedropper and the eraser (a brush painting the display's original colors back).
#include "raster/canvas.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "raster/selection.hpp"

namespace ibr {
namespace {

using Mask = std::vector<std::uint8_t>;

void paint_mask(Canvas& canvas, const Mask& m, const glm::vec3& c) {
  for (std::size_t p = 0; p < m.size(); ++p) {
    if (m[p]) canvas.color[p] = c, canvas.painted[p] = 1;
  }
}

std::vector<double> closed(std::vector<double> xy) {
  if (xy.size() >= 2) xy.insert(xy.end(), {xy[0], xy[1]});
  return xy;
}

std::vector<double> ellipse_outline(const std::vector<double>& e) {
  const double r = std::max(std::abs(e[2]), std::abs(e[3]));
  // Chord sagitta r (1 - cos(pi / n)) <= 1/4 px.
  int n = 16;
  if (r > 0.25) {
    const double need = std::numbers::pi / std::acos(1 - 0.25 / r);
    n = int(std::clamp(std::ceil(need), 16.0, 65536.0));
  }
  std::vector<double> xy;
  xy.reserve(2 * std::size_t(n) + 2);
  for (int k = 0; k <= n; ++k) {
    const double t = 2 * std::numbers::pi * (k % n) / n;
    xy.push_back(e[0] + e[2] * std::cos(t));
    xy.push_back(e[1] + e[3] * std::sin(t));
  }
  return xy;
}

Result<std::size_t> pixel_at(const Canvas& canvas, double x, double y) {
  if (!(x >= 0 && x < canvas.width && y >= 0 && y < canvas.height)) {
    std::ostringstream what;
    what << "(" << x << ", " << y << ") is outside the " << canvas.width << "x" << canvas.height
         << " display";
    return fail(what.str());
  }
  return canvas.index(int(x), int(y));
}

glm::vec3 encoded(const glm::vec3& c) {
  return {linear_to_srgb(c.r), linear_to_srgb(c.g), linear_to_srgb(c.b)};
}

// "r,g,b" with a component above 1: almost surely 8-bit values (255,0,0) taken as linear.
// The error suggests the linear reading of those bytes and the #rrggbb form.
std::unexpected<Error> color_out_of_range(const std::string& text, glm::vec3 c) {
  std::string msg = "\"" + text + "\": components are linear 0..1";
  if (std::max({c[0], c[1], c[2]}) <= 255.f) {
    char fix[96];
    std::snprintf(fix, sizeof fix,
                  "; did you mean %.4g,%.4g,%.4g (linear) or #%02x%02x%02x (sRGB)?", c[0] / 255.0,
                  c[1] / 255.0, c[2] / 255.0, unsigned(std::lround(c[0])),
                  unsigned(std::lround(c[1])), unsigned(std::lround(c[2])));
    msg += fix;
  }
  return fail(msg + " (#rrggbb gives sRGB 8-bit)");
}

}  // namespace

Result<glm::vec3> parse_color(const std::string& text) {
  const auto bad = [&] {
    return fail("\"" + text +
                "\" is not a color: expected \"#rrggbb\" (sRGB, e.g. \"#ff8000\") or \"r,g,b\" "
                "(linear 0..1, e.g. \"1,0.5,0\")");
  };
  glm::vec3 c(0.f);
  if (!text.empty() && text[0] == '#') {
    if (text.size() != 7) return bad();
    for (int k = 0; k < 3; ++k) {
      int v = 0;
      for (int q = 0; q < 2; ++q) {
        const char ch = text[1 + 2 * k + q];
        const int digit = ch >= '0' && ch <= '9'   ? ch - '0'
                          : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10
                          : ch >= 'A' && ch <= 'F' ? ch - 'A' + 10
                                                   : -1;
        if (digit < 0) return bad();
        v = 16 * v + digit;
      }
      c[k] = srgb_to_linear(float(v) / 255.f);
    }
    return c;
  }
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = text.find(',', start);
    if ((k < 2) != (comma != std::string::npos)) return bad();
    std::size_t b = start, e = k < 2 ? comma : text.size();
    while (b < e && text[b] == ' ') ++b;
    while (e > b && text[e - 1] == ' ') --e;
    double v = 0;
    const auto [ptr, ec] = std::from_chars(text.data() + b, text.data() + e, v);
    // Colors are float: a value past the largest float would become infinite.
    if (b == e || ec != std::errc() || ptr != text.data() + e || !std::isfinite(v) || !(v >= 0) ||
        v > std::numeric_limits<float>::max())
      return bad();
    c[k] = float(v);
    start = comma + 1;
  }
  if (std::max({c[0], c[1], c[2]}) > 1.f) return color_out_of_range(text, c);
  return c;
}

Canvas make_canvas(const Image& display) {
  Canvas canvas;
  canvas.width = display.width, canvas.height = display.height;
  const std::size_t n = std::size_t(display.width) * display.height;
  canvas.original.resize(n);
  const int ch = display.channels;
  for (std::size_t p = 0; p < n && ch > 0; ++p) {
    const float* v = display.pixels.data() + p * ch;
    canvas.original[p] = ch >= 3 ? glm::vec3(v[0], v[1], v[2]) : glm::vec3(v[0]);
  }
  canvas.color = canvas.original;
  canvas.painted.assign(n, 0);
  return canvas;
}

void paint_stroke(Canvas& canvas, const std::vector<double>& xy, double brush, const glm::vec3& c) {
  paint_mask(canvas, stroke_footprint(canvas.width, canvas.height, xy, brush), c);
}

void erase_stroke(Canvas& canvas, const std::vector<double>& xy, double brush) {
  const Mask m = stroke_footprint(canvas.width, canvas.height, xy, brush);
  for (std::size_t p = 0; p < m.size(); ++p) {
    if (m[p]) canvas.color[p] = canvas.original[p], canvas.painted[p] = 0;
  }
}

namespace {

// A shape filled (outline empty: the pixels add_shape selects) or its boundary stroked.
void paint_shape(Canvas& canvas, const glm::vec3& c, std::optional<double> outline,
                 const std::vector<double>& boundary,
                 void (*add_shape)(Selection&, const std::vector<double>&),
                 const std::vector<double>& shape) {
  if (outline) {
    paint_stroke(canvas, boundary, *outline, c);
    return;
  }
  Selection s{canvas.width, canvas.height, Mask(canvas.color.size(), 0)};
  add_shape(s, shape);
  paint_mask(canvas, s.selected, c);
}

}  // namespace

void paint_box(Canvas& canvas, const std::vector<double>& b, const glm::vec3& c,
               std::optional<double> outline_brush) {
  if (b.size() != 4) return;
  paint_shape(canvas, c, outline_brush,
              {b[0], b[1], b[2], b[1], b[2], b[3], b[0], b[3], b[0], b[1]}, add_box, b);
}

void paint_ellipse(Canvas& canvas, const std::vector<double>& e, const glm::vec3& c,
                   std::optional<double> outline_brush) {
  if (e.size() != 4 || !(e[2] > 0) || !(e[3] > 0)) return;
  paint_shape(canvas, c, outline_brush, outline_brush ? ellipse_outline(e) : std::vector<double>{},
              add_ellipse, e);
}

void paint_polygon(Canvas& canvas, const std::vector<double>& xy, const glm::vec3& c,
                   std::optional<double> outline_brush) {
  if (xy.size() < 6) return;
  paint_shape(canvas, c, outline_brush, outline_brush ? closed(xy) : std::vector<double>{},
              add_polygon, xy);
}

Status paint_bucket(Canvas& canvas, double x, double y, double tolerance, const glm::vec3& c) {
  if (!(tolerance >= 0)) return fail("tolerance must be >= 0, got " + number_text(tolerance));
  IBR_TRY(seed, pixel_at(canvas, x, y));
  const glm::vec3 s = encoded(canvas.color[seed]);
  const int w = canvas.width, h = canvas.height;
  // 0: not looked at, 1: in the region (pushed), 2: looked at, outside. Pixels are tested
  // before any is recolored, against their current colors.
  Mask state(canvas.color.size(), 0);
  auto similar = [&](std::size_t p) {
    const glm::vec3 d = glm::abs(encoded(canvas.color[p]) - s);
    return d.r <= tolerance && d.g <= tolerance && d.b <= tolerance;
  };
  std::vector<std::size_t> stack{seed};
  state[seed] = 1;
  auto visit = [&](std::size_t q) {
    if (state[q]) return;
    state[q] = similar(q) ? 1 : 2;
    if (state[q] == 1) stack.push_back(q);
  };
  while (!stack.empty()) {
    const std::size_t p = stack.back();
    stack.pop_back();
    const int i = int(p % w), j = int(p / w);
    if (i > 0) visit(p - 1);
    if (i + 1 < w) visit(p + 1);
    if (j > 0) visit(p - w);
    if (j + 1 < h) visit(p + w);
  }
  for (std::size_t p = 0; p < state.size(); ++p) {
    if (state[p] == 1) canvas.color[p] = c, canvas.painted[p] = 1;
  }
  return {};
}

Result<glm::vec3> eyedrop(const Canvas& canvas, double x, double y) {
  IBR_TRY(p, pixel_at(canvas, x, y));
  return canvas.color[p];
}

}  // namespace ibr
