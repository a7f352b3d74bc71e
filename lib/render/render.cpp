// The renderer of render.hpp: thesis §4.5 (warping every reference pixel), §3.4 (shade
// components). Line and triangle modes rasterize the meshes of mesh.cpp (thesis §4.6-4.7) on
// an OpenGL 4.5 core context (gl/); point mode splats on the CPU (points.hpp).
#include "render/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "gl/framebuffer.hpp"
#include "gl/gl.hpp"
#include "gl/program.hpp"
#include "render/points.hpp"
#include "render/post.hpp"
#include "render/shaders.hpp"

namespace ibr {
namespace {

// GPU copies of one item for one view.
struct ItemBuffers {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei triangle_indices = 0, point_indices = 0;
  GLint first_vertex = 0;  // pixel index of the buffer's first vertex
  ItemBuffers() = default;
  ItemBuffers(const ItemBuffers&) = delete;
  ItemBuffers(ItemBuffers&& o) noexcept { *this = std::move(o); }
  ItemBuffers& operator=(ItemBuffers&& o) noexcept {
    std::swap(vao, o.vao), std::swap(vbo, o.vbo), std::swap(ibo, o.ibo);
    triangle_indices = o.triangle_indices, point_indices = o.point_indices;
    first_vertex = o.first_vertex;
    return *this;
  }
  ~ItemBuffers() {
    if (ibo) glDeleteBuffers(1, &ibo);
    if (vbo) glDeleteBuffers(1, &vbo);
    if (vao) glDeleteVertexArrays(1, &vao);
  }
};

ItemBuffers upload(const DrawItem& item, const glm::dmat4& A, const Camera& display,
                   const RenderSettings& s, RenderStats& stats, std::vector<ItemMesh>* keep) {
  std::vector<float> xyz;  // the rows this item draws, and the row below for its last quads
  warp_positions(A, item.data->disparity, xyz, 0, item.row_begin,
                 item.row_end < 0 ? -1 : item.row_end + 1);
  const ViewCull cull{xyz.data(), display.width, display.height};
  ItemMesh mesh = build_mesh(item, s.skin_threshold, stats, s.cull_empty ? &cull : nullptr);
  ItemBuffers b;
  b.triangle_indices = GLsizei(mesh.triangles.size());
  b.point_indices = GLsizei(mesh.points.size());

  // Vertices: x, y, z (float) and linear color as 16-bit normalized RGB(A): 20 bytes, written
  // straight into the mapped buffer by both threads; only the pixel rows the item's rows
  // reference (row_begin .. row_end, one more for the last quads), offset by first_vertex.
  const int w = item.data->disparity.width, h = item.data->disparity.height;
  const int r0 = std::clamp(item.row_begin, 0, h),
            r1 = item.row_end < 0 ? h : std::clamp(item.row_end, r0, h);
  b.first_vertex = GLint(r0 * w);
  const std::size_t n = std::size_t(std::min(r1 + 1, h) - r0) * w;
  constexpr std::size_t kStride = 20;
  glGenVertexArrays(1, &b.vao);
  glBindVertexArray(b.vao);
  glGenBuffers(1, &b.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  glBufferStorage(GL_ARRAY_BUFFER, GLsizeiptr(n * kStride), nullptr, GL_MAP_WRITE_BIT);
  auto* v = static_cast<unsigned char*>(
      glMapBufferRange(GL_ARRAY_BUFFER, 0, GLsizeiptr(n * kStride),
                       GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT));
  const float* color = item.colors().pixels.data();
  for_each_band(int(n), hardware_threads(), [&](int, int k0, int k1) {
    for (int k = k0; k < k1; ++k) {
      unsigned char* o = v + std::size_t(k) * kStride;
      const std::size_t px = std::size_t(k) + std::size_t(b.first_vertex);
      std::memcpy(o, &xyz[3 * px], 12);
      std::uint16_t c[4] = {0, 0, 0, 0};
      for (int ch = 0; ch < 3; ++ch) {
        c[ch] = std::uint16_t(std::clamp(color[3 * px + ch], 0.f, 1.f) * 65535.f + 0.5f);
      }
      std::memcpy(o + 12, c, 8);
    }
  });
  glUnmapBuffer(GL_ARRAY_BUFFER);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_UNSIGNED_SHORT, GL_TRUE, kStride, reinterpret_cast<void*>(12));

  const std::size_t ni = mesh.triangles.size() + mesh.points.size();
  glGenBuffers(1, &b.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ibo);
  glBufferStorage(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(std::max<std::size_t>(ni, 1) * 4), nullptr,
                  GL_MAP_WRITE_BIT);
  auto* idx = static_cast<std::uint32_t*>(
      glMapBufferRange(GL_ELEMENT_ARRAY_BUFFER, 0, GLsizeiptr(std::max<std::size_t>(ni, 1) * 4),
                       GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT));
  std::copy(mesh.triangles.begin(), mesh.triangles.end(), idx);
  std::copy(mesh.points.begin(), mesh.points.end(), idx + mesh.triangles.size());
  glUnmapBuffer(GL_ELEMENT_ARRAY_BUFFER);
  if (keep) keep->push_back(std::move(mesh));
  return b;
}

Result<RenderResult> render_gl(const std::vector<DrawItem>& items, const Camera& display,
                               const RenderSettings& s, bool need_z) {
  RenderResult out;
  RenderStats& stats = out.stats;
  const bool weighted = s.blend == BlendMode::kWeighted;
  char near_z[64];
  std::snprintf(near_z, sizeof near_z, "#define NEAR_Z %.9e\n", double(gl::kNearZ));
  const std::string defines = near_z;
  IBR_TRY(fb, gl::Framebuffer::create(display.width, display.height, s.aovs.ids()));
  IBR_TRY(prog, gl::build_program(shaders::kWarpVertex, shaders::kWarpFragment,
                                  defines + (s.aovs.ids() ? "#define IDS 1\n" : "")));
  auto t0 = Clock::now();
  std::vector<ItemBuffers> buffers;
  for (const DrawItem& item : items) {  // (build_mesh counts triangles into stats)
    glm::dmat4 A = warp_matrix(item.info->camera, item.world_from_object, display);
    buffers.push_back(upload(item, A, display, s, stats, s.keep_meshes ? &out.meshes : nullptr));
  }
  stats.ms_mesh = ms_since(t0);

  const glm::mat3 display_P(display.P);
  auto draw_all = [&](const gl::Program& p) {
    glUseProgram(p.id());
    glUniform2f(p.uniform("display_size"), float(display.width), float(display.height));
    glUniform1i(p.uniform("shade"), s.shade_components ? 1 : 0);
    glUniform1f(p.uniform("agree"), kBlendAgreement);
    glUniform1i(p.uniform("zbuffer"), 0);
    glUniformMatrix3fv(p.uniform("display_P"), 1, GL_FALSE, &display_P[0][0]);
    for (std::size_t k = 0; k < items.size(); ++k) {
      const DrawItem& item = items[k];
      glm::dvec3 eye =
          glm::dvec3(item.world_from_object * glm::dvec4(item.info->camera.eyep, 1.0)) -
          display.eyep;
      glUniform3f(p.uniform("ref_eye"), float(eye.x), float(eye.y), float(eye.z));
      glUniform1i(p.uniform("ref_width"), item.data->disparity.width);
      glm::vec3 tint = component_hue(item.component);
      glUniform3f(p.uniform("tint"), tint.x, tint.y, tint.z);
      glUniform2ui(p.uniform("ids"), item.component, item.layer);
      glUniform1f(p.uniform("dim"), item.dim);
      glBindVertexArray(buffers[k].vao);
      const ItemBuffers& b = buffers[k];
      glUniform1i(p.uniform("source_offset"), b.first_vertex);
      glUniform1i(p.uniform("lone_points"), 0);
      glDrawElementsBaseVertex(GL_TRIANGLES, b.triangle_indices, GL_UNSIGNED_INT, nullptr,
                               -b.first_vertex);
      glUniform1i(p.uniform("lone_points"), 1);
      glDrawElementsBaseVertex(
          GL_POINTS, b.point_indices, GL_UNSIGNED_INT,
          reinterpret_cast<void*>(std::size_t(b.triangle_indices) * sizeof(std::uint32_t)),
          -b.first_vertex);
    }
  };

  t0 = Clock::now();
  glProvokingVertex(GL_FIRST_VERTEX_CONVENTION);
  glPolygonMode(GL_FRONT_AND_BACK, s.mode == RenderMode::kLine ? GL_LINE : GL_FILL);
  fb.bind_and_clear();
  draw_all(prog);
  if (weighted) {
    // Pass 2: every fragment within kBlendAgreement of the z-buffer adds (w color, w).
    IBR_TRY(acc, gl::Framebuffer::create(display.width, display.height, false));
    IBR_TRY(wprog, gl::build_program(shaders::kWarpVertex, shaders::kWarpFragment,
                                     defines + "#define WEIGHTED 1\n"));
    acc.bind_and_clear();
    glDepthFunc(GL_ALWAYS);
    glDepthMask(GL_FALSE);
    glEnablei(GL_BLEND, 0);
    glBlendFunc(GL_ONE, GL_ONE);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, fb.depth_texture());
    draw_all(wprog);
    glDisablei(GL_BLEND, 0);
    glFinish();
    stats.ms_raster = ms_since(t0);
    t0 = Clock::now();
    out.color = acc.read_color();
    for (std::size_t k = 0; k < out.color.pixels.size(); k += 4) {
      const float w = out.color.pixels[k + 3];
      for (int c = 0; c < 3; ++c)
        out.color.pixels[k + c] = w > 0 ? out.color.pixels[k + c] / w : 0.f;
      out.color.pixels[k + 3] = w > 0 ? 1.f : 0.f;
    }
  } else {
    glFinish();
    stats.ms_raster = ms_since(t0);
    t0 = Clock::now();
    out.color = fb.read_color();
  }
  if (need_z || s.aovs.z || s.fill_holes || s.supersample > 1) {
    out.z = fb.read_depth();  // for the Z AOV, or needed inside (merge, fill, downsample)
    stats.aov_readbacks += s.aovs.z;
  }
  if (s.aovs.ids()) {
    out.ids = fb.read_ids();
    ++stats.aov_readbacks;
  }
  stats.ms_readback = ms_since(t0);
  glBindVertexArray(0);
  return out;
}

// Line and triangle modes with the z-buffer on two GL contexts on two threads (llvmpipe sets
// triangles up on the submitting thread, so one context keeps one core busy): each draws the
// top or the bottom half of every item's rows, then the two are merged per pixel by depth,
// the second winning only where strictly nearer. The split does not depend on the machine,
// so neither do the bytes.
Result<RenderResult> render_gl_split(const std::vector<DrawItem>& items, const Camera& display,
                                     const RenderSettings& s) {
  std::vector<DrawItem> first = items, second = items;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const int h = items[k].data->disparity.height, mid = h / 2;
    first[k].row_begin = 0, first[k].row_end = mid;
    second[k].row_begin = mid, second[k].row_end = h;
  }
  Result<RenderResult> other = fail("second context did not run");
  std::thread worker([&] {
    auto context = gl::create_context();
    if (!context) {
      other = std::unexpected(context.error());
      return;
    }
    other = render_gl(second, display, s, true);
  });
  Result<RenderResult> mine = render_gl(first, display, s, true);
  worker.join();
  if (!mine) return mine;
  if (!other) return other;
  RenderResult& a = *mine;
  const RenderResult& b = *other;
  const std::size_t n = a.z.pixels.size();
  std::vector<std::uint8_t> from_second(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const float zb = b.z.pixels[p], za = a.z.pixels[p];
    if (!(zb > 0 && (za == 0 || zb < za))) continue;
    from_second[p] = 1;
    a.z.pixels[p] = zb;
    std::copy_n(&b.color.pixels[4 * p], 4, &a.color.pixels[4 * p]);
    if (!a.ids.empty()) std::copy_n(&b.ids[4 * p], 4, &a.ids[4 * p]);
  }
  for (std::size_t k = 0; k < b.meshes.size() && k < a.meshes.size(); ++k) {
    // Keep one mesh per item: the second half's triangles after the first's. Triangle ids
    // (ids[3]) of second-half pixels index into the second half; shift them.
    const std::uint32_t shift = std::uint32_t(a.meshes[k].triangles.size() / 3);
    for (std::size_t p = 0; p < n && !a.ids.empty(); ++p) {
      if (a.ids[4 * p] == items[k].component && from_second[p] && a.ids[4 * p + 3] != ~0u)
        a.ids[4 * p + 3] += shift;
    }
    a.meshes[k].triangles.insert(a.meshes[k].triangles.end(), b.meshes[k].triangles.begin(),
                                 b.meshes[k].triangles.end());
    a.meshes[k].points.insert(a.meshes[k].points.end(), b.meshes[k].points.begin(),
                              b.meshes[k].points.end());
  }
  RenderStats& st = a.stats;
  const RenderStats& o = b.stats;
  st.points_drawn += o.points_drawn, st.triangles_built += o.triangles_built;
  st.triangles_drawn += o.triangles_drawn, st.triangles_skin += o.triangles_skin;
  st.triangles_culled += o.triangles_culled;
  st.ms_mesh = std::max(st.ms_mesh, o.ms_mesh), st.ms_raster = std::max(st.ms_raster, o.ms_raster);
  st.ms_readback = std::max(st.ms_readback, o.ms_readback);
  st.aov_readbacks += o.aov_readbacks;
  return mine;
}

}  // namespace

Result<RenderResult> render(const std::vector<DrawItem>& items, const Camera& display_in,
                            const RenderSettings& s, gl::Context* context) {
  if (s.point_size < 1 || s.point_size > 64) return fail("point size must be in 1..64");
  if (s.supersample < 1 || s.supersample > 8) return fail("supersample must be in 1..8");
  if (!(s.skin_threshold > 0 && s.skin_threshold <= 1)) return fail("threshold must be in (0, 1]");
  const bool points = s.mode == RenderMode::kPoint;
  if (!points && !context) return fail("line and triangle modes need a GL context");
  const int ss = s.supersample;
  Camera display = display_in;
  display.width *= ss;
  display.height *= ss;
  display.P[0] /= ss;
  display.P[1] /= ss;
  RenderResult out;
  if (points) {
    out = render_points(items, display, s);
  } else if (s.blend == BlendMode::kZBuffer) {
    IBR_TRY(r, render_gl_split(items, display, s));
    out = std::move(r);
  } else {
    IBR_TRY(r, render_gl(items, display, s, false));
    out = std::move(r);
  }
  auto t0 = Clock::now();
  if (ss > 1) downsample(ss, out.color, out.z, out.ids);
  if (s.fill_holes) fill_holes(out.color, out.z);
  out.stats.ms_post = ms_since(t0);
  if (!s.aovs.z) out.z = Image();
  return out;
}

}  // namespace ibr
