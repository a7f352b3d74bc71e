// Appending primitives to a synth::Mesh: each part carries its object id, base albedo,
// Pattern and world_from_local transform; every vertex is shaded once, view-independently:
// color = albedo * (0.25 + 0.75 * max(0, n . L)), n the vertex's world normal and L the
// fixed light direction normalize(0.4, 1.0, 0.3). Triangles are counter-clockwise seen
// from outside (a mirroring transform flips them back). Local frames: y is up; surfaces of
// revolution turn about the local y axis.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "synth/synth.hpp"

namespace ibr::synth {

// The fixed light of every synthetic scene (unit vector, world space).
glm::dvec3 light_direction();
// albedo * (0.25 + 0.75 * max(0, n . L)) for a unit world normal n.
glm::vec3 shade(const glm::vec3& albedo, const glm::dvec3& world_normal);

// Transform helpers (matrices act on column vectors; angles in degrees, right-handed).
glm::dmat4 translate(const glm::dvec3& t);
glm::dmat4 scale(const glm::dvec3& s);
glm::dmat4 rotate_x(double deg);
glm::dmat4 rotate_y(double deg);
glm::dmat4 rotate_z(double deg);

struct Part {
  std::uint16_t object = 0;
  glm::vec3 albedo{0.8f};
  Pattern pattern = Pattern::kNone;
  glm::dmat4 world_from_local{1.0};

  // The same part with world_from_local * local (place a primitive inside this frame).
  Part at(const glm::dmat4& local) const;
  // The same part (and frame) in another color or pattern.
  Part colored(const glm::vec3& albedo, Pattern pattern = Pattern::kNone) const;
};

// Low-level writer of one part: vertices in local coordinates with local normals.
class PartWriter {
 public:
  PartWriter(Mesh& mesh, const Part& part);
  std::uint32_t vertex(const glm::dvec3& local_position, const glm::dvec3& local_normal);
  // A triangle counter-clockwise seen from outside in the local frame.
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c);

 private:
  Mesh& mesh_;
  Part part_;
  glm::dmat3 normal_from_local_;
  bool mirrored_;
};

// A parallelogram origin + s * edge_u + t * edge_v (s, t in [0, 1]) cut into nu x nv cells;
// its front (the outside) is the side cross(edge_u, edge_v) points to.
void add_quad_grid(Mesh& mesh, const Part& part, const glm::dvec3& origin, const glm::dvec3& edge_u,
                   const glm::dvec3& edge_v, int nu = 1, int nv = 1);

// Axis-aligned box [lo, hi] (local), flat-shaded faces, each face cut into cells of at most
// `max_cell` units (0: one cell per face).
void add_box(Mesh& mesh, const Part& part, const glm::dvec3& lo, const glm::dvec3& hi,
             double max_cell = 0.0);

// Surface of revolution about the local y axis of a profile of (r, y) points, r >= 0. The
// outside lies to the right of the profile's direction of travel in the (r right, y up)
// plane: a plate runs outward along its bottom, up the rim and back inward over its top.
// Without `normals` (unit (r, y) normals per point), adjacent segments meeting at under 40°
// share a smoothed normal and sharper corners stay creased. `closed` joins the last point to
// the first (a torus' circle). Points on the axis make fans, not degenerate triangles.
void add_lathe(Mesh& mesh, const Part& part, const std::vector<glm::dvec2>& profile,
               int segments = 32, bool closed = false, const std::vector<glm::dvec2>& normals = {});

// Frustum along local y from radius r0 at y0 to r1 at y1 (a cone when r1 = 0), with caps.
void add_frustum(Mesh& mesh, const Part& part, double r0, double y0, double r1, double y1,
                 int segments = 24, bool caps = true);
void add_cylinder(Mesh& mesh, const Part& part, double radius, double y0, double y1,
                  int segments = 24, bool caps = true);
// UV sphere about the local origin.
void add_sphere(Mesh& mesh, const Part& part, double radius, int slices = 24, int stacks = 16);
// Torus about the local y axis: tube of radius `minor` around a circle of radius `major`.
void add_torus(Mesh& mesh, const Part& part, double major, double minor, int segments = 32,
               int tube_segments = 12);
// Disk of `radius` in the local plane y = 0, facing +y.
void add_disk(Mesh& mesh, const Part& part, double radius, int segments = 24);

}  // namespace ibr::synth
