// Mesh builder of the synthetic scenes: quad grids, boxes, surfaces of revolution (lathe,
// frustum, cylinder, sphere, torus, disk) with per-vertex, view-independent Lambert shading
// under one fixed light (see mesh_builder.hpp).
#include "synth/mesh_builder.hpp"

#include <algorithm>
#include <cmath>

namespace ibr::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

double radians(double deg) {
  return deg * kPi / 180.0;
}

}  // namespace

glm::dvec3 light_direction() {
  return glm::normalize(glm::dvec3(0.4, 1.0, 0.3));
}

glm::vec3 shade(const glm::vec3& albedo, const glm::dvec3& world_normal) {
  double lambert = std::max(0.0, glm::dot(world_normal, light_direction()));
  return albedo * static_cast<float>(0.25 + 0.75 * lambert);
}

glm::dmat4 translate(const glm::dvec3& t) {
  glm::dmat4 m(1.0);
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

glm::dmat4 scale(const glm::dvec3& s) {
  glm::dmat4 m(1.0);
  m[0][0] = s.x;
  m[1][1] = s.y;
  m[2][2] = s.z;
  return m;
}

glm::dmat4 rotate_x(double deg) {
  double c = std::cos(radians(deg)), s = std::sin(radians(deg));
  glm::dmat4 m(1.0);
  m[1] = glm::dvec4(0, c, s, 0);  // columns: y -> (0, c, s)
  m[2] = glm::dvec4(0, -s, c, 0);
  return m;
}

glm::dmat4 rotate_y(double deg) {
  double c = std::cos(radians(deg)), s = std::sin(radians(deg));
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(c, 0, -s, 0);  // x -> (c, 0, -s), z -> (s, 0, c)
  m[2] = glm::dvec4(s, 0, c, 0);
  return m;
}

glm::dmat4 rotate_z(double deg) {
  double c = std::cos(radians(deg)), s = std::sin(radians(deg));
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(c, s, 0, 0);
  m[1] = glm::dvec4(-s, c, 0, 0);
  return m;
}

Part Part::at(const glm::dmat4& local) const {
  Part p = *this;
  p.world_from_local = world_from_local * local;
  return p;
}

Part Part::colored(const glm::vec3& a, Pattern pat) const {
  Part p = *this;
  p.albedo = a;
  p.pattern = pat;
  return p;
}

PartWriter::PartWriter(Mesh& mesh, const Part& part)
    : mesh_(mesh),
      part_(part),
      normal_from_local_(glm::transpose(glm::inverse(glm::dmat3(part.world_from_local)))),
      mirrored_(glm::determinant(glm::dmat3(part.world_from_local)) < 0) {}

std::uint32_t PartWriter::vertex(const glm::dvec3& p, const glm::dvec3& n) {
  auto index = static_cast<std::uint32_t>(mesh_.positions.size());
  mesh_.positions.push_back(glm::dvec3(part_.world_from_local * glm::dvec4(p, 1.0)));
  glm::dvec3 nw = normal_from_local_ * n;
  double len = glm::length(nw);
  nw = len > 1e-300 ? nw / len : glm::dvec3(0.0);  // no normal: ambient only
  mesh_.colors.push_back(shade(part_.albedo, nw));
  mesh_.patterns.push_back(static_cast<std::uint8_t>(part_.pattern));
  mesh_.objects.push_back(part_.object);
  return index;
}

void PartWriter::triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  if (mirrored_) std::swap(b, c);
  mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
}

void add_quad_grid(Mesh& mesh, const Part& part, const glm::dvec3& origin, const glm::dvec3& edge_u,
                   const glm::dvec3& edge_v, int nu, int nv) {
  nu = std::max(nu, 1);
  nv = std::max(nv, 1);
  PartWriter w(mesh, part);
  glm::dvec3 n = glm::normalize(glm::cross(edge_u, edge_v));
  std::uint32_t first = 0;
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) {
      std::uint32_t v = w.vertex(origin + (double(i) / nu) * edge_u + (double(j) / nv) * edge_v, n);
      if (i == 0 && j == 0) first = v;
    }
  }
  auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      w.triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      w.triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
}

void add_box(Mesh& mesh, const Part& part, const glm::dvec3& lo, const glm::dvec3& hi,
             double max_cell) {
  glm::dvec3 d = hi - lo;
  auto cells = [&](const glm::dvec3& e) {
    return max_cell > 0 ? std::max(1, static_cast<int>(std::ceil(glm::length(e) / max_cell))) : 1;
  };
  auto face = [&](const glm::dvec3& o, const glm::dvec3& eu, const glm::dvec3& ev) {
    add_quad_grid(mesh, part, o, eu, ev, cells(eu), cells(ev));
  };
  glm::dvec3 ex(d.x, 0, 0), ey(0, d.y, 0), ez(0, 0, d.z);
  face({hi.x, lo.y, hi.z}, -ez, ey);  // +x
  face({lo.x, lo.y, lo.z}, ez, ey);   // -x
  face({lo.x, hi.y, hi.z}, ex, -ez);  // +y
  face({lo.x, lo.y, lo.z}, ex, ez);   // -y
  face({lo.x, lo.y, hi.z}, ex, ey);   // +z
  face({hi.x, lo.y, lo.z}, -ex, ey);  // -z
}

void add_lathe(Mesh& mesh, const Part& part, const std::vector<glm::dvec2>& profile, int segments,
               bool closed, const std::vector<glm::dvec2>& normals) {
  const int m = static_cast<int>(profile.size());
  if (m < 2) return;
  segments = std::max(segments, 3);
  const int nseg = closed ? m : m - 1;
  // Unit (r, y) normal of each profile segment: the outside is to the right of travel.
  std::vector<glm::dvec2> seg_n(nseg, glm::dvec2(0.0));
  std::vector<bool> valid(nseg, false);
  for (int s = 0; s < nseg; ++s) {
    glm::dvec2 t = profile[(s + 1) % m] - profile[s];
    double len = glm::length(t);
    if (len > 0) {
      seg_n[s] = glm::dvec2(t.y, -t.x) / len;
      valid[s] = true;
    }
  }
  const double cos_crease = std::cos(radians(40.0));
  // Normal at the end `end` (0 start, 1 end) of segment s: smoothed with its neighbour
  // when they meet at under 40 degrees.
  auto end_normal = [&](int s, int end) {
    int point = (s + end) % m;
    if (!normals.empty()) return normals[point];
    int nb = end == 0 ? s - 1 : s + 1;
    if (closed) nb = (nb + nseg) % nseg;
    if (nb < 0 || nb >= nseg || !valid[nb]) return seg_n[s];
    if (glm::dot(seg_n[s], seg_n[nb]) < cos_crease) return seg_n[s];
    return glm::normalize(seg_n[s] + seg_n[nb]);
  };
  PartWriter w(mesh, part);
  std::vector<double> cs(segments), sn(segments);
  for (int k = 0; k < segments; ++k) {
    double phi = 2.0 * kPi * k / segments;
    cs[k] = std::cos(phi);
    sn[k] = std::sin(phi);
  }
  // Angle phi maps (r, y) to (r cos phi, y, -r sin phi): counter-clockwise seen from outside.
  auto ring = [&](const glm::dvec2& p, const glm::dvec2& n) {
    std::uint32_t first = 0;
    for (int k = 0; k < segments; ++k) {
      std::uint32_t v =
          w.vertex({p.x * cs[k], p.y, -p.x * sn[k]}, {n.x * cs[k], n.y, -n.x * sn[k]});
      if (k == 0) first = v;
    }
    return first;
  };
  for (int s = 0; s < nseg; ++s) {
    if (!valid[s]) continue;
    const glm::dvec2& pa = profile[s];
    const glm::dvec2& pb = profile[(s + 1) % m];
    std::uint32_t a = ring(pa, end_normal(s, 0)), b = ring(pb, end_normal(s, 1));
    for (int k = 0; k < segments; ++k) {
      auto k1 = static_cast<std::uint32_t>((k + 1) % segments), k0 = static_cast<std::uint32_t>(k);
      if (pa.x > 0) w.triangle(a + k0, a + k1, b + k1);
      if (pb.x > 0) w.triangle(a + k0, b + k1, b + k0);
    }
  }
}

void add_frustum(Mesh& mesh, const Part& part, double r0, double y0, double r1, double y1,
                 int segments, bool caps) {
  std::vector<glm::dvec2> profile;
  if (caps) profile.push_back({0.0, y0});
  profile.push_back({r0, y0});
  profile.push_back({r1, y1});
  if (caps) profile.push_back({0.0, y1});
  add_lathe(mesh, part, profile, segments);
}

void add_cylinder(Mesh& mesh, const Part& part, double radius, double y0, double y1, int segments,
                  bool caps) {
  add_frustum(mesh, part, radius, y0, radius, y1, segments, caps);
}

void add_sphere(Mesh& mesh, const Part& part, double radius, int slices, int stacks) {
  stacks = std::max(stacks, 2);
  std::vector<glm::dvec2> profile, normals;
  for (int i = 0; i <= stacks; ++i) {
    double t = kPi * i / stacks;  // from the bottom pole up
    glm::dvec2 n(i == 0 || i == stacks ? 0.0 : std::sin(t), -std::cos(t));
    normals.push_back(n);
    profile.push_back(radius * n);
  }
  add_lathe(mesh, part, profile, slices, false, normals);
}

void add_torus(Mesh& mesh, const Part& part, double major, double minor, int segments,
               int tube_segments) {
  tube_segments = std::max(tube_segments, 3);
  std::vector<glm::dvec2> profile, normals;
  for (int i = 0; i < tube_segments; ++i) {
    double t = 2.0 * kPi * i / tube_segments;  // counter-clockwise: outside on the right
    glm::dvec2 n(std::cos(t), std::sin(t));
    normals.push_back(n);
    profile.push_back(glm::dvec2(major, 0.0) + minor * n);
  }
  add_lathe(mesh, part, profile, segments, true, normals);
}

void add_disk(Mesh& mesh, const Part& part, double radius, int segments) {
  add_lathe(mesh, part, {{radius, 0.0}, {0.0, 0.0}}, segments);
}

}  // namespace ibr::synth
