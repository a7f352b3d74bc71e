#include "camera/motion.hpp"

#include <algorithm>
#include <cmath>

namespace ibr {

glm::dmat3 camera_axes(const Camera& c) {
  const glm::dvec3 x = glm::normalize(c.P[0]);
  const glm::dvec3 z = c.axis();
  const glm::dvec3 y = glm::normalize(glm::cross(z, x));  // down, orthogonal even with skew
  return glm::dmat3(x, y, z);
}

glm::dmat4 translation_in_camera(const Camera& c, const glm::dvec3& t) {
  glm::dmat4 m(1.0);
  m[3] = glm::dvec4(camera_axes(c) * t, 1.0);
  return m;
}

glm::dmat4 rotation_about(const glm::dvec3& axis, double degrees, const glm::dvec3& pivot) {
  const glm::dvec3 u = glm::normalize(axis);
  const double a = degrees * 3.14159265358979323846 / 180.0, cs = std::cos(a), sn = std::sin(a);
  // Rodrigues: R = cos I + sin [u]x + (1 - cos) u u^T (right-handed about u).
  glm::dmat3 R(0.0);
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row)
      R[col][row] = (1 - cs) * u[row] * u[col] + (row == col ? cs : 0.0);
  }
  R[1][0] -= sn * u.z, R[2][0] += sn * u.y, R[0][1] += sn * u.z;
  R[2][1] -= sn * u.x, R[0][2] -= sn * u.y, R[1][2] += sn * u.x;
  glm::dmat4 m(R);
  m[3] = glm::dvec4(pivot - R * pivot, 1.0);
  return m;
}

glm::dmat4 rotation_in_camera(const Camera& c, char axis, double degrees, const glm::dvec3& pivot) {
  const glm::dmat3 ax = camera_axes(c);
  return rotation_about(ax[axis == 'x' ? 0 : axis == 'y' ? 1 : 2], degrees, pivot);
}

glm::dvec3 up_of_cameras(std::span<const Camera> cameras) {
  // Cameras held upright have horizontal x axes, however they pitch: up is the direction
  // least along them, the eigenvector of M = sum x x^T of the smallest eigenvalue, found by
  // power iteration on tr(M) I - M from the mean image-up (where the x axes are all alike, that
  // eigenvector is not determined, and the iteration stays near the mean image-up's part
  // across them).
  glm::dmat3 M(0.0);
  glm::dvec3 mean_up(0.0);
  for (const Camera& c : cameras) {
    const glm::dmat3 ax = camera_axes(c);
    M += glm::outerProduct(ax[0], ax[0]);
    mean_up -= ax[1];  // y is down in the image
  }
  if (!(glm::length(mean_up) > 0.5 * double(cameras.size()))) return glm::dvec3(0.0);
  const double trace = M[0][0] + M[1][1] + M[2][2];
  glm::dvec3 u = glm::normalize(mean_up);
  for (int k = 0; k < 500; ++k) u = glm::normalize(trace * u - M * u);
  return glm::dot(u, mean_up) < 0 ? -u : u;
}

glm::dmat4 scaling_about(double f, const glm::dvec3& pivot) {
  glm::dmat4 m(f);
  m[3] = glm::dvec4(pivot * (1.0 - f), 1.0);
  return m;
}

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
