#include "raster/selection.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "raster/polygon_fill.hpp"

namespace ibr {

std::size_t Selection::count() const {
  std::size_t n = 0;
  for (std::uint8_t v : selected) n += v != 0;
  return n;
}

Result<std::vector<double>> parse_numbers(const std::string& option, const std::string& text,
                                          std::size_t count) {
  const std::string want =
      count == 1 ? "a number" : std::to_string(count) + " comma-separated numbers";
  std::vector<double> v;
  // getline drops one trailing separator: "1,2," would read as "1,2".
  if (!text.empty() && text.back() == ',') {
    return fail(option + ": \"" + text + "\" is not " + want);
  }
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::istringstream num(item);
    double d;
    if (!(num >> d) || !(num >> std::ws).eof() || !std::isfinite(d)) {
      return fail(option + ": \"" + text + "\" is not " + want);
    }
    v.push_back(d);
  }
  if (v.size() != count) return fail(option + ": \"" + text + "\" is not " + want);
  return v;
}

Result<std::vector<double>> parse_points(const std::string& option, const std::string& text,
                                         std::size_t min_points) {
  std::vector<double> xy;
  if (!text.empty() && text.back() == ';') {  // getline would drop it, as in parse_numbers
    return fail(option + ": \"" + text + "\": expected \"x,y;x,y;...\"");
  }
  std::stringstream in(text);
  std::string point;
  while (std::getline(in, point, ';')) {
    auto p = parse_numbers(option, point, 2);
    if (!p) return fail(option + ": \"" + text + "\": expected \"x,y;x,y;...\"");
    xy.insert(xy.end(), p->begin(), p->end());
  }
  if (xy.size() / 2 < min_points) {
    return fail(option + ": needs at least " + std::to_string(min_points) + " points, got " +
                std::to_string(xy.size() / 2));
  }
  return xy;
}

void add_box(Selection& s, const std::vector<double>& b) {
  const double x0 = std::min(b[0], b[2]), x1 = std::max(b[0], b[2]);
  const double y0 = std::min(b[1], b[3]), y1 = std::max(b[1], b[3]);
  for (int j = 0; j < s.height; ++j) {
    for (int i = 0; i < s.width; ++i) {
      const double x = i + 0.5, y = j + 0.5;
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1) s.selected[std::size_t(j) * s.width + i] = 1;
    }
  }
}

void add_ellipse(Selection& s, const std::vector<double>& e) {
  for (int j = 0; j < s.height; ++j) {
    for (int i = 0; i < s.width; ++i) {
      const double dx = (i + 0.5 - e[0]) / e[2], dy = (j + 0.5 - e[1]) / e[3];
      if (dx * dx + dy * dy <= 1.0) s.selected[std::size_t(j) * s.width + i] = 1;
    }
  }
}

void add_polygon(Selection& s, const std::vector<double>& xy) {
  fill_polygon(s.selected, s.width, s.height, xy);
}

void add_polyline(Selection& s, const std::vector<double>& xy) {
  for (std::size_t k = 0; k + 3 < xy.size(); k += 2) {
    const double x0 = xy[k], y0 = xy[k + 1], x1 = xy[k + 2], y1 = xy[k + 3];
    const int steps = 1 + int(4.0 * std::max(std::abs(x1 - x0), std::abs(y1 - y0)));
    for (int t = 0; t <= steps; ++t) {
      const double x = x0 + (x1 - x0) * t / steps, y = y0 + (y1 - y0) * t / steps;
      if (x >= 0 && x < s.width && y >= 0 && y < s.height) {
        s.selected[std::size_t(int(y)) * s.width + std::size_t(int(x))] = 1;
      }
    }
  }
}

Status add_mask_file(Selection& s, const std::filesystem::path& path, const std::string& target) {
  IBR_TRY(img, read_image_raw(path));
  if (img.width != s.width || img.height != s.height) {
    return fail(path.string() + ": mask is " + std::to_string(img.width) + "x" +
                std::to_string(img.height) + ", " + target + " is " + std::to_string(s.width) +
                "x" + std::to_string(s.height));
  }
  // Alpha (the last of 2 or 4 channels) does not select: a render used as a mask is opaque.
  const int used = (img.channels == 2 || img.channels == 4) ? img.channels - 1 : img.channels;
  for (std::size_t p = 0; p < s.selected.size(); ++p) {
    for (int c = 0; c < used; ++c) {
      if (img.pixels[p * img.channels + c] != 0) s.selected[p] = 1;
    }
  }
  return {};
}

bool outside(const Selection& s, const std::vector<double>& xy) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t k = 0; k + 1 < xy.size(); k += 2) {
    x0 = std::min(x0, xy[k]), x1 = std::max(x1, xy[k]);
    y0 = std::min(y0, xy[k + 1]), y1 = std::max(y1, xy[k + 1]);
  }
  return x1 < 0 || y1 < 0 || x0 > s.width || y0 > s.height;
}

Error outside_view_error(const std::string& what, int width, int height, const std::string& view) {
  return Error{what + " lies outside the " + std::to_string(width) + "x" + std::to_string(height) +
               " display view \"" + view + "\""};
}

Status save_selection(const std::filesystem::path& path, const Selection& s) {
  Image img(s.width, s.height, 1);
  for (std::size_t p = 0; p < s.selected.size(); ++p) img.pixels[p] = s.selected[p] ? 1.f : 0.f;
  return write_image(path, img);
}

}  // namespace ibr
