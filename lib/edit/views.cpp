#include "edit/views.hpp"

#include <algorithm>

#include "edit/layers.hpp"

namespace ibr {

Camera moved_camera(const Camera& c, const glm::dmat4& m) {
  Camera out = c;
  const glm::dmat3 R(m);
  out.eyep = glm::dvec3(m * glm::dvec4(c.eyep, 1.0));
  out.P = R * c.P;
  return out;
}

Camera panned(const Camera& c, double dx, double dy) {
  return moved_camera(c, translation_in_camera(c, {dx, dy, 0.0}));
}

Camera dollied(const Camera& c, double d) {
  return moved_camera(c, translation_in_camera(c, {0.0, 0.0, d}));
}

Camera orbited(const Camera& c, double az, double el, const glm::dvec3& pivot) {
  const Camera a = moved_camera(c, rotation_in_camera(c, 'y', az, pivot));
  return moved_camera(a, rotation_in_camera(a, 'x', el, pivot));
}

Camera spun(const Camera& c, double deg) {
  return moved_camera(c, rotation_in_camera(c, 'y', deg, c.eyep));
}

Camera twisted(const Camera& c, double deg) {
  return moved_camera(c, rotation_in_camera(c, 'z', deg, c.eyep));
}

Result<Camera> looking_at(const Camera& c, const glm::dvec3& target) {
  const glm::dvec3 dir = target - c.eyep;
  if (!(glm::length(dir) > 1e-9 * std::max(1.0, glm::length(c.eyep)))) {
    return fail("look-at: the target is the eye");
  }
  const glm::dmat3 old = camera_axes(c);
  const glm::dvec3 z = glm::normalize(dir);
  glm::dvec3 x = glm::cross(old[1], z);
  if (!(glm::length(x) > 1e-9)) x = glm::cross(z, old[2]);  // looking along the old y axis
  x = glm::normalize(x);
  const glm::dvec3 y = glm::cross(z, x);
  const glm::dmat3 R = glm::dmat3(x, y, z) * glm::transpose(old);  // old axes -> new axes
  glm::dmat4 m(R);
  m[3] = glm::dvec4(c.eyep - R * c.eyep, 1.0);
  return moved_camera(c, m);
}

}  // namespace ibr
