// Tessellation of the Utah teapot (M. Newell, 1975; the 32 bicubic Bezier patches of
// teapot_data.cpp): n x n quads per patch, normals from the patch derivatives, with the
// degenerate corners of the lid knob and bottom poles (where one derivative vanishes)
// given the normal of a point just inside the patch.
#include "synth/teapot.hpp"

#include <algorithm>
#include <vector>

namespace ibr::synth {
namespace {

struct Basis {
  double b[4], d[4];  // cubic Bernstein polynomials and their derivatives
};

Basis basis(double t) {
  double s = 1.0 - t;
  return {{s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t},
          {-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t}};
}

struct Eval {
  glm::dvec3 p, pu, pv;  // position and derivatives along u (within a row) and v (rows)
};

Eval evaluate(const std::array<glm::dvec3, 16>& cp, double u, double v) {
  Basis bu = basis(u), bv = basis(v);
  Eval e{glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      const glm::dvec3& c = cp[4 * j + i];
      e.p += bv.b[j] * bu.b[i] * c;
      e.pu += bv.b[j] * bu.d[i] * c;
      e.pv += bv.d[j] * bu.b[i] * c;
    }
  }
  return e;
}

// Outward unit normal cross(P_u, P_v); where it vanishes (a collapsed row of control points),
// the normal of a nearby interior point, else the direction from the teapot's middle.
glm::dvec3 patch_normal(const std::array<glm::dvec3, 16>& cp, double u, double v) {
  constexpr double kTiny = 1e-10, kStep = 1e-3;
  double du = u < 0.5 ? kStep : -kStep, dv = v < 0.5 ? kStep : -kStep;
  const double tries[4][2] = {{0, 0}, {0, dv}, {du, 0}, {du, dv}};
  for (const auto& t : tries) {
    Eval e = evaluate(cp, u + t[0], v + t[1]);
    glm::dvec3 n = glm::cross(e.pu, e.pv);
    if (glm::length(n) > kTiny) return glm::normalize(n);
  }
  return glm::normalize(evaluate(cp, u, v).p - glm::dvec3(0.0, 0.0, 0.5 * kTeapotDataHeight));
}

// Newell's z-up frame to y up: (x, y, z) -> (x, z, -y), a rotation.
glm::dvec3 y_up(const glm::dvec3& p) {
  return {p.x, p.z, -p.y};
}

}  // namespace

void add_teapot(Mesh& mesh, const TeapotParts& parts, double height, int n) {
  n = std::max(n, 1);
  const double s = height / kTeapotDataHeight;
  PartWriter writers[4] = {PartWriter(mesh, parts.body), PartWriter(mesh, parts.lid),
                           PartWriter(mesh, parts.handle), PartWriter(mesh, parts.spout)};
  const auto& verts = teapot_vertices();
  for (const TeapotPatch& patch : teapot_patches()) {
    std::array<glm::dvec3, 16> cp;
    for (int k = 0; k < 16; ++k) cp[k] = verts[patch.cp[k] - 1];
    PartWriter& w = writers[static_cast<int>(patch.part)];
    std::uint32_t first = 0;
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        double u = double(i) / n, v = double(j) / n;
        std::uint32_t idx = w.vertex(s * y_up(evaluate(cp, u, v).p), y_up(patch_normal(cp, u, v)));
        if (i == 0 && j == 0) first = idx;
      }
    }
    auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        w.triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        w.triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      }
    }
  }
}

}  // namespace ibr::synth
