// Framing a display camera: resizing keeps the eye, the axis and the horizontal field of view;
// magnifying scales du, dv by 1 / zoom about a display pixel.
#include "camera/framing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ibr {

Result<Camera> resized(const Camera& c, int width, int height) {
  if (width <= 0 || height <= 0) return fail("display size must be positive");
  const double s = double(c.width) / width;  // old pixels per new pixel (horizontal fov kept)
  glm::dvec3 center = c.ray(c.width / 2.0, c.height / 2.0);
  glm::dmat3 P(c.P[0] * s, c.P[1] * s,
               center - (width / 2.0) * s * c.P[0] - (height / 2.0) * s * c.P[1]);
  return camera_from_eyep_P(c.eyep, P, width, height);
}

Result<Camera> resized_keeping_aspect(const Camera& c, int width, int height) {
  if (width == 0 && height == 0) return c;
  const int w = width ? width : int(std::lround(double(c.width) * height / c.height));
  const int h = height ? height : int(std::lround(double(c.height) * width / c.width));
  return resized(c, std::max(w, 1), std::max(h, 1));
}

Result<Camera> magnified(const Camera& display, double x, double y, double zoom, int width,
                         int height) {
  if (!(zoom > 0) || !std::isfinite(zoom)) return fail("zoom must be positive");
  if (!(x >= 0 && x <= display.width && y >= 0 && y <= display.height)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%g,%g is outside the %dx%d display", x, y, display.width,
                  display.height);
    return fail(buf);
  }
  // New pixel (u, v) sees old (x + (u - width/2) / zoom, y + (v - height/2) / zoom).
  glm::dmat3 P = display.P;
  glm::dmat3 Pm(P[0] / zoom, P[1] / zoom,
                P[2] + (x - width / (2.0 * zoom)) * P[0] + (y - height / (2.0 * zoom)) * P[1]);
  return camera_from_eyep_P(display.eyep, Pm, width, height);
}

}  // namespace ibr
