// Thesis §6.2.1, the drawing events of painting: box, circle/ellipse, polygon, shape, line and
// paintbrush tools built on Bresenham lines (a thick brush: discs at the endpoints joined by the
// lines between corresponding pixels of the two discs), the paint bucket (a flood fill), the
// eyedropper and the eraser (a brush painting the display's original colors back).
#include "edit/paint_canvas.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <sstream>

#include "edit/select.hpp"

namespace ibr {
namespace {

using Mask = std::vector<std::uint8_t>;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// ---- brush discs -------------------------------------------------------------------------

// The pixels of a disc as offsets from its anchor pixel: row top + k spans lo[k]..hi[k].
// Odd diameters are centered on the anchor's center, even ones on its top-left corner.
struct Disc {
  bool corner = false;
  int top = 0;
  std::vector<int> lo, hi;
  int reach = 0;  // largest |offset| of any pixel
};

double usable_brush(double brush) {
  if (!(brush >= 1)) return 1;  // also NaN
  return std::min(brush, kMaxBrush);
}

Disc make_disc(double brush) {
  const double d = usable_brush(brush), r = d / 2, r2 = r * r * (1 + 1e-12);
  Disc disc;
  disc.corner = std::llround(d) % 2 == 0;
  const double s = disc.corner ? 0.5 : 0.0;  // pixel a + o has center a + o + 0.5
  const int n = int(std::ceil(r)) + 1;
  bool first = true;
  for (int oy = -n; oy <= n; ++oy) {
    const double t = r2 - (oy + s) * (oy + s);
    if (t < 0) continue;
    const double h = std::sqrt(t);
    const int lo = int(std::ceil(-h - s)), hi = int(std::floor(h - s));
    if (lo > hi) continue;
    if (first) disc.top = oy, first = false;
    disc.lo.push_back(lo);
    disc.hi.push_back(hi);
    disc.reach = std::max({disc.reach, -lo, hi, std::abs(oy)});
  }
  return disc;
}

int anchor_of(double v, const Disc& disc) {
  return int(std::floor(disc.corner ? v + 0.5 : v));
}

// Clips the segment to [x_min, x_max] x [y_min, y_max] (Liang-Barsky); false if it misses.
bool clip_segment(double& x0, double& y0, double& x1, double& y1, double x_min, double y_min,
                  double x_max, double y_max) {
  const double dx = x1 - x0, dy = y1 - y0;
  if (!std::isfinite(dx) || !std::isfinite(dy)) return false;
  double t0 = 0, t1 = 1;
  auto edge = [&](double p, double q) {  // keeps p * t <= q
    if (p == 0) return q >= 0;
    const double t = q / p;
    if (p < 0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
    return true;
  };
  if (!edge(-dx, x0 - x_min) || !edge(dx, x_max - x0) || !edge(-dy, y0 - y_min) ||
      !edge(dy, y_max - y0)) {
    return false;
  }
  const double ax = x0 + t0 * dx, ay = y0 + t0 * dy, bx = x0 + t1 * dx, by = y0 + t1 * dy;
  x0 = std::clamp(ax, x_min, x_max), y0 = std::clamp(ay, y_min, y_max);
  x1 = std::clamp(bx, x_min, x_max), y1 = std::clamp(by, y_min, y_max);
  return true;
}

// Paints into `m` the union of the Bresenham lines from anchor0 + o to anchor1 + o over the
// disc's offsets o, which includes the discs at both ends. Row by row: the line's pixels in
// row y form one run [xlo(y), xhi(y)], so the union in target row Y is the union over the disc
// rows dj of [xlo(Y - dj) + lo(dj), xhi(Y - dj) + hi(dj)], and those intervals chain (each
// touches the next, the line being 8-connected and monotone), so it is one span.
struct StrokeRaster {
  int width, height;
  Mask& mask;
  const Disc& disc;
  bool have_last = false;
  int last_x = 0, last_y = 0;

  void segment(double x0, double y0, double x1, double y1) {
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1))
      return;
    const double m = disc.reach + 2.0;
    if (!clip_segment(x0, y0, x1, y1, -m, -m, width + m, height + m)) return;
    const int ax = anchor_of(x0, disc), ay = anchor_of(y0, disc);
    const int bx = anchor_of(x1, disc), by = anchor_of(y1, disc);
    // A point in the pixel just stamped (dense freehand input) adds nothing.
    const bool same = ax == bx && ay == by;
    if (same && have_last && ax == last_x && ay == last_y) return;
    have_last = true, last_x = bx, last_y = by;

    const int ly0 = std::min(ay, by), ly1 = std::max(ay, by);
    std::vector<int> xlo(std::size_t(ly1 - ly0 + 1), INT_MAX), xhi(xlo.size(), INT_MIN);
    for (auto [x, y] : bresenham_line(ax, ay, bx, by)) {
      xlo[y - ly0] = std::min(xlo[y - ly0], x);
      xhi[y - ly0] = std::max(xhi[y - ly0], x);
    }
    const int rows = int(disc.lo.size());
    const int d_first = disc.top, d_last = disc.top + rows - 1;
    const int y_first = std::max(0, ly0 + d_first), y_last = std::min(height - 1, ly1 + d_last);
    for (int Y = y_first; Y <= y_last; ++Y) {
      const int dj0 = std::max(d_first, Y - ly1), dj1 = std::min(d_last, Y - ly0);
      int lo = INT_MAX, hi = INT_MIN;
      for (int dj = dj0; dj <= dj1; ++dj) {
        const int k = dj - disc.top, row = Y - dj - ly0;
        lo = std::min(lo, xlo[row] + disc.lo[k]);
        hi = std::max(hi, xhi[row] + disc.hi[k]);
      }
      lo = std::max(lo, 0), hi = std::min(hi, width - 1);
      if (lo <= hi)
        std::memset(mask.data() + std::size_t(Y) * width + lo, 1, std::size_t(hi - lo + 1));
    }
  }
};

void paint_mask(Canvas& canvas, const Mask& m, const glm::vec3& c) {
  for (std::size_t p = 0; p < m.size(); ++p) {
    if (m[p]) canvas.color[p] = c, canvas.painted[p] = 1;
  }
}

std::vector<double> closed(std::vector<double> xy) {
  if (xy.size() >= 2) xy.insert(xy.end(), {xy[0], xy[1]});
  return xy;
}

// Filled polygon, even-odd on pixel centers with the predicate of add_polygon, by scanlines
// over an active edge list: O(points + rows + crossings) time, O(points) memory.
void fill_polygon(Mask& m, int width, int height, const std::vector<double>& xy) {
  const std::size_t n = xy.size() / 2;
  if (n < 3 || width <= 0 || height <= 0) return;
  struct Edge {
    double xa, ya, xb, yb;
    int j0, j1;  // rows whose centers it may cross
  };
  std::vector<Edge> edges;
  for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
    const double xa = xy[2 * a], ya = xy[2 * a + 1], xb = xy[2 * b], yb = xy[2 * b + 1];
    if (!(ya != yb) || !std::isfinite(xa) || !std::isfinite(ya) || !std::isfinite(xb) ||
        !std::isfinite(yb))
      continue;
    const double lo = std::clamp(std::min(ya, yb), -2.0, height + 2.0);
    const double hi = std::clamp(std::max(ya, yb), -2.0, height + 2.0);
    const int j0 = std::max(0, int(std::floor(lo - 0.5)) - 1);
    const int j1 = std::min(height - 1, int(std::ceil(hi - 0.5)) + 1);
    if (j0 <= j1) edges.push_back({xa, ya, xb, yb, j0, j1});
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& p, const Edge& q) { return p.j0 < q.j0; });
  std::vector<const Edge*> active;
  std::vector<double> xs;
  std::size_t next = 0;
  for (int j = 0; j < height; ++j) {
    while (next < edges.size() && edges[next].j0 <= j) active.push_back(&edges[next++]);
    std::erase_if(active, [j](const Edge* e) { return e->j1 < j; });
    const double y = j + 0.5;
    xs.clear();
    for (const Edge* e : active) {
      if ((e->ya > y) != (e->yb > y)) {
        const double x = (e->xb - e->xa) * (y - e->ya) / (e->yb - e->ya) + e->xa;
        xs.push_back(std::isnan(x) ? width + 1.0 : x);  // NaN only from overflowing inputs
      }
    }
    std::sort(xs.begin(), xs.end());
    // A center x is inside when an odd number of crossings lie right of it: x in [c1, c2), ...
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const double c0 = std::clamp(xs[k], -1.0, width + 1.0);
      const double c1 = std::clamp(xs[k + 1], -1.0, width + 1.0);
      int i0 = int(std::ceil(c0 - 0.5)), i1 = int(std::ceil(c1 - 0.5));
      while (i0 + 0.5 < c0) ++i0;
      while (i0 - 0.5 >= c0) --i0;
      while (i1 + 0.5 < c1) ++i1;
      while (i1 - 0.5 >= c1) --i1;  // i1: first center >= c1
      i0 = std::max(i0, 0), i1 = std::min(i1, width);
      if (i0 < i1) std::memset(m.data() + std::size_t(j) * width + i0, 1, std::size_t(i1 - i0));
    }
  }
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

std::string brush_problem(double brush) {
  if (!(brush > 0)) return "must be > 0, got " + num(brush);
  if (brush > kMaxBrush) return "must be at most 4096 pixels, got " + num(brush);
  return {};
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

Status check_stroke(const std::vector<double>& xy, double brush) {
  if (const std::string p = brush_problem(brush); !p.empty()) return fail("brush " + p);
  if (xy.size() % 2 != 0)
    return fail("a stroke needs x, y pairs, got " + std::to_string(xy.size()) + " numbers");
  if (xy.size() / 2 > kMaxStrokePoints) {
    return fail("a stroke of " + std::to_string(xy.size() / 2) + " points is more than " +
                std::to_string(kMaxStrokePoints));
  }
  for (double v : xy) {
    if (!std::isfinite(v)) return fail("a stroke coordinate is not finite");
  }
  return {};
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

std::vector<std::pair<int, int>> bresenham_line(int x0, int y0, int x1, int y1) {
  const long long dx = std::llabs((long long)x1 - x0), dy = -std::llabs((long long)y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  std::vector<std::pair<int, int>> line;
  line.reserve(std::size_t(std::max(dx, -dy)) + 1);
  long long err = dx + dy;
  for (int x = x0, y = y0;;) {
    line.emplace_back(x, y);
    if (x == x1 && y == y1) break;
    const long long e2 = 2 * err;
    if (e2 >= dy) err += dy, x += sx;
    if (e2 <= dx) err += dx, y += sy;
  }
  return line;
}

std::vector<std::uint8_t> stroke_footprint(int width, int height, const std::vector<double>& xy,
                                           double brush) {
  width = std::max(width, 0), height = std::max(height, 0);
  Mask mask(std::size_t(width) * height, 0);
  if (mask.empty() || xy.size() < 2) return mask;
  const Disc disc = make_disc(brush);
  StrokeRaster raster{width, height, mask, disc};
  if (xy.size() < 4) {
    raster.segment(xy[0], xy[1], xy[0], xy[1]);
    return mask;
  }
  for (std::size_t k = 0; k + 3 < xy.size(); k += 2)
    raster.segment(xy[k], xy[k + 1], xy[k + 2], xy[k + 3]);
  return mask;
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

void paint_box(Canvas& canvas, const std::vector<double>& b, const glm::vec3& c,
               std::optional<double> outline_brush) {
  if (b.size() != 4) return;
  if (outline_brush) {
    paint_stroke(canvas, {b[0], b[1], b[2], b[1], b[2], b[3], b[0], b[3], b[0], b[1]},
                 *outline_brush, c);
    return;
  }
  Selection s{canvas.width, canvas.height, Mask(canvas.color.size(), 0)};
  add_box(s, b);
  paint_mask(canvas, s.selected, c);
}

void paint_ellipse(Canvas& canvas, const std::vector<double>& e, const glm::vec3& c,
                   std::optional<double> outline_brush) {
  if (e.size() != 4 || !(e[2] > 0) || !(e[3] > 0)) return;
  if (outline_brush) {
    paint_stroke(canvas, ellipse_outline(e), *outline_brush, c);
    return;
  }
  Selection s{canvas.width, canvas.height, Mask(canvas.color.size(), 0)};
  add_ellipse(s, e);
  paint_mask(canvas, s.selected, c);
}

void paint_polygon(Canvas& canvas, const std::vector<double>& xy, const glm::vec3& c,
                   std::optional<double> outline_brush) {
  if (xy.size() < 6) return;
  if (outline_brush) {
    paint_stroke(canvas, closed(xy), *outline_brush, c);
    return;
  }
  Mask m(canvas.color.size(), 0);
  fill_polygon(m, canvas.width, canvas.height, xy);
  paint_mask(canvas, m, c);
}

Status paint_bucket(Canvas& canvas, double x, double y, double tolerance, const glm::vec3& c) {
  if (!(tolerance >= 0)) return fail("tolerance must be >= 0, got " + num(tolerance));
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

Result<std::vector<PaintOp>> parse_paint_ops(const Json& j, const std::string& source) {
  struct Spec {
    const char* name;
    PaintOpKind kind;
    std::vector<std::string> fields;
  };
  static const std::vector<Spec> specs = {
      {"stroke", PaintOpKind::kStroke, {"op", "points", "brush", "color"}},
      {"line", PaintOpKind::kLine, {"op", "points", "brush", "color"}},
      {"box", PaintOpKind::kBox, {"op", "box", "outline", "brush", "color"}},
      {"ellipse", PaintOpKind::kEllipse, {"op", "ellipse", "outline", "brush", "color"}},
      {"polygon", PaintOpKind::kPolygon, {"op", "points", "outline", "brush", "color"}},
      {"shape", PaintOpKind::kShape, {"op", "points", "outline", "brush", "color"}},
      {"bucket", PaintOpKind::kBucket, {"op", "at", "tolerance", "color"}},
      {"eyedrop", PaintOpKind::kEyedrop, {"op", "at"}},
      {"erase", PaintOpKind::kErase, {"op", "points", "brush"}},
  };
  try {
    JsonField root(j, source, "");
    std::vector<PaintOp> ops;
    for (std::size_t k = 0; k < root.size(); ++k) {
      const JsonField f = root.at(k);
      f.require_object();
      const JsonField name = f.at("op");
      const std::string op_name = name.string();
      const Spec* spec = nullptr;
      for (const Spec& s : specs) spec = op_name == s.name ? &s : spec;
      if (!spec) {
        name.error("unknown op \"" + op_name +
                   "\" (expected stroke, line, box, ellipse, polygon, shape, bucket, eyedrop or "
                   "erase)");
      }
      f.allow_only(spec->fields);
      PaintOp op;
      op.kind = spec->kind;
      op.where = f.where();
      switch (op.kind) {
        case PaintOpKind::kBox:
          op.xy = f.at("box").numbers(4);
          break;
        case PaintOpKind::kEllipse: {
          const JsonField e = f.at("ellipse");
          op.xy = e.numbers(4);
          if (!(op.xy[2] > 0 && op.xy[3] > 0)) e.error("the radii rx, ry must be > 0");
          break;
        }
        case PaintOpKind::kBucket:
        case PaintOpKind::kEyedrop:
          op.xy = f.at("at").numbers(2);
          break;
        default: {
          const JsonField pts = f.at("points");
          const std::size_t n = pts.size();
          const std::size_t min_points =
              op.kind == PaintOpKind::kPolygon || op.kind == PaintOpKind::kShape ? 3
              : op.kind == PaintOpKind::kLine                                    ? 2
                                                                                 : 1;
          if (op.kind == PaintOpKind::kLine && n != 2)
            pts.error("a line needs exactly 2 points, got " + std::to_string(n));
          if (n < min_points) {
            pts.error("needs at least " + std::to_string(min_points) + " point" +
                      (min_points > 1 ? "s" : "") + ", got " + std::to_string(n));
          }
          if (n > kMaxStrokePoints) {
            pts.error(std::to_string(n) + " points, more than " + std::to_string(kMaxStrokePoints));
          }
          op.xy.reserve(2 * n);
          for (std::size_t q = 0; q < n; ++q) {
            const std::vector<double> p = pts.at(q).numbers(2);
            op.xy.insert(op.xy.end(), p.begin(), p.end());
          }
        }
      }
      if (auto b = f.find("brush")) {
        const double v = b->number();
        if (const std::string p = brush_problem(v); !p.empty()) b->error(p);
        op.brush = v;
      }
      if (auto c = f.find("color")) {
        auto color = parse_color(c->string());
        if (!color) c->error(color.error().message);
        op.color = *color;
      }
      if (auto o = f.find("outline")) {
        if (!o->json().is_boolean()) o->error("expected true or false");
        op.outline = o->json().get<bool>();
      }
      if (auto t = f.find("tolerance")) {
        op.tolerance = t->number();
        if (!(op.tolerance >= 0)) t->error("must be >= 0, got " + num(op.tolerance));
      }
      ops.push_back(std::move(op));
    }
    return ops;
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

Result<std::vector<PaintOp>> read_paint_ops(const std::filesystem::path& path) {
  IBR_TRY(j, read_json_file(path));
  return parse_paint_ops(j, path == "-" ? "standard input" : path.string());
}

namespace {

// Where an op's "at" is: "ops.json: [3].at", or the command-line option itself ("--bucket").
std::string at_field(const std::string& where) {
  return where.rfind("--", 0) == 0 ? where : where + ".at";
}

}  // namespace

Status apply_paint_ops(Canvas& canvas, const std::vector<PaintOp>& ops, glm::vec3 color,
                       double brush) {
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const PaintOp& op = ops[k];
    const std::string where = op.where.empty() ? "ops[" + std::to_string(k) + "]" : op.where;
    if (op.color) color = *op.color;
    if (op.brush) brush = *op.brush;
    const std::size_t want = op.kind == PaintOpKind::kBox || op.kind == PaintOpKind::kEllipse ? 4
                             : op.kind == PaintOpKind::kBucket || op.kind == PaintOpKind::kEyedrop
                                 ? 2
                                 : 0;
    if (want ? op.xy.size() != want : op.xy.size() < 2) {
      return fail(where + ": expected " + (want ? std::to_string(want) + " numbers" : "points") +
                  ", got " + std::to_string(op.xy.size()) + " numbers");
    }
    const bool brushed = op.outline || op.kind == PaintOpKind::kStroke ||
                         op.kind == PaintOpKind::kLine || op.kind == PaintOpKind::kErase;
    if (brushed) {
      const std::vector<double> none;
      const bool points = want == 0;
      if (auto s = check_stroke(points ? op.xy : none, brush); !s)
        return fail_with(where, s.error());
    }
    const std::optional<double> outline =
        op.outline ? std::optional<double>(brush) : std::optional<double>();
    switch (op.kind) {
      case PaintOpKind::kStroke:
      case PaintOpKind::kLine:
        paint_stroke(canvas, op.xy, brush, color);
        break;
      case PaintOpKind::kErase:
        erase_stroke(canvas, op.xy, brush);
        break;
      case PaintOpKind::kBox:
        paint_box(canvas, op.xy, color, outline);
        break;
      case PaintOpKind::kEllipse:
        paint_ellipse(canvas, op.xy, color, outline);
        break;
      case PaintOpKind::kPolygon:
      case PaintOpKind::kShape:
        paint_polygon(canvas, op.xy, color, outline);
        break;
      case PaintOpKind::kBucket:
        if (!(op.tolerance >= 0))
          return fail(where + ".tolerance: must be >= 0, got " + num(op.tolerance));
        if (auto s = paint_bucket(canvas, op.xy[0], op.xy[1], op.tolerance, color); !s)
          return fail_with(at_field(where), s.error());
        break;
      case PaintOpKind::kEyedrop: {
        auto c = eyedrop(canvas, op.xy[0], op.xy[1]);
        if (!c) return fail_with(at_field(where), c.error());
        color = *c;
        break;
      }
    }
  }
  return {};
}

}  // namespace ibr
