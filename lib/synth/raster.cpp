// Rasterizing synthetic meshes for ground truth (see raster.hpp). Positions reach the GPU
// relative to the camera eye, composed in double on the CPU (docs/design.md §10).
#include "synth/raster.hpp"

#include <cstdio>

#include "gl/framebuffer.hpp"
#include "gl/gl.hpp"
#include "gl/program.hpp"

namespace ibr::synth {
namespace {

constexpr const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 rel_position;   // world position - camera eye
layout(location = 1) in vec3 color;
layout(location = 2) in vec3 world_position; // for procedural patterns
layout(location = 3) in uvec2 pattern_object;
uniform mat3 image_from_rel;                 // P^-1 (conventions.hpp)
uniform vec2 display_size;
out vec3 v_color;
out vec3 v_world;
flat out uvec2 v_pattern_object;
void main() {
  vec3 q = image_from_rel * rel_position;    // (a, b, c): c = z
  float z = q.z;
  vec2 ndc = 2.0 * (q.xy / z) / display_size - 1.0;
  v_color = color;
  v_world = world_position;
  v_pattern_object = pattern_object;
  gl_Position = vec4(ndc * z, NEAR_Z, z);
}
)";

constexpr const char* kFragment = R"(#version 450 core
in vec3 v_color;
in vec3 v_world;
flat in uvec2 v_pattern_object;
layout(location = 0) out vec4 out_color;
layout(location = 1) out uvec4 out_ids;
void main() {
  vec3 c = v_color;
  uint pattern = v_pattern_object.x;
  if (pattern == 1u) {          // checker of 0.5-unit squares in x-z
    ivec2 cell = ivec2(floor(v_world.xz * 2.0));
    c *= ((cell.x + cell.y) & 1) == 0 ? 1.0 : 0.35;
  } else if (pattern == 2u) {   // stripes along y, period 0.1
    c *= fract(v_world.y * 10.0) < 0.5 ? 1.0 : 0.6;
  } else if (pattern == 3u) {   // wood rings around the y axis, period 0.05
    c *= 0.75 + 0.25 * fract(length(v_world.xz) * 20.0);
  }
  out_color = vec4(c, 1.0);
  out_ids = uvec4(v_pattern_object.y, 0u, 0u, 0u);
}
)";

}  // namespace

Result<Raster> rasterize(const Scene& scene, const Camera& camera, gl::Context&) {
  const Mesh& m = scene.mesh;
  char near_z[64];
  std::snprintf(near_z, sizeof near_z, "#define NEAR_Z %.9e\n", double(gl::kNearZ));
  IBR_TRY(prog, gl::build_program(kVertex, kFragment, near_z));
  IBR_TRY(fb, gl::Framebuffer::create(camera.width, camera.height, true));
  const std::size_t n = m.positions.size();
  std::vector<float> attrs(9 * n);
  std::vector<std::uint32_t> ids(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    glm::dvec3 rel = m.positions[k] - camera.eyep;
    float* a = &attrs[9 * k];
    a[0] = float(rel.x), a[1] = float(rel.y), a[2] = float(rel.z);
    a[3] = m.colors[k].x, a[4] = m.colors[k].y, a[5] = m.colors[k].z;
    a[6] = float(m.positions[k].x), a[7] = float(m.positions[k].y), a[8] = float(m.positions[k].z);
    ids[2 * k] = m.patterns[k];
    ids[2 * k + 1] = m.objects[k];
  }
  GLuint vao, vbo[2], ibo;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(2, vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
  glBufferData(GL_ARRAY_BUFFER, attrs.size() * sizeof(float), attrs.data(), GL_STATIC_DRAW);
  for (int a = 0; a < 3; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float),
                          reinterpret_cast<void*>(std::size_t(3 * a) * sizeof(float)));
  }
  glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
  glBufferData(GL_ARRAY_BUFFER, ids.size() * sizeof(std::uint32_t), ids.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(3);
  glVertexAttribIPointer(3, 2, GL_UNSIGNED_INT, 2 * sizeof(std::uint32_t), nullptr);
  glGenBuffers(1, &ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, m.indices.size() * sizeof(std::uint32_t), m.indices.data(),
               GL_STATIC_DRAW);

  fb.bind_and_clear();
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glUseProgram(prog.id());
  glm::mat3 inv(glm::inverse(camera.P));
  glUniformMatrix3fv(prog.uniform("image_from_rel"), 1, GL_FALSE, &inv[0][0]);
  glUniform2f(prog.uniform("display_size"), float(camera.width), float(camera.height));
  glDrawElements(GL_TRIANGLES, GLsizei(m.indices.size()), GL_UNSIGNED_INT, nullptr);
  glFinish();

  Raster r;
  Image rgba = fb.read_color();
  r.color = Image(camera.width, camera.height, 3);
  for (std::size_t p = 0, np = std::size_t(camera.width) * camera.height; p < np; ++p) {
    bool hit = rgba.pixels[4 * p + 3] > 0;
    for (int c = 0; c < 3; ++c)
      r.color.pixels[3 * p + c] = hit ? rgba.pixels[4 * p + c] : scene.background[c];
  }
  r.z = fb.read_depth();
  std::vector<std::uint32_t> id4 = fb.read_ids();
  r.object = Image(camera.width, camera.height, 1);
  for (std::size_t p = 0; p < r.object.pixels.size(); ++p) {
    r.object.pixels[p] = id4[4 * p] == ~0u ? 0.f : float(id4[4 * p]);
  }
  glDeleteBuffers(1, &ibo);
  glDeleteBuffers(2, vbo);
  glDeleteVertexArrays(1, &vao);
  return r;
}

Image depth_of(const Raster& r, const Camera& camera, DepthKind kind) {
  Image d = r.z;
  if (kind == DepthKind::kZ) return d;
  for (int j = 0; j < d.height; ++j) {
    for (int i = 0; i < d.width; ++i) {
      float& v = d.at(i, j);
      if (v > 0) v = float(v * glm::length(camera.ray(pixel_center(i), pixel_center(j))));
    }
  }
  return d;
}

}  // namespace ibr::synth
