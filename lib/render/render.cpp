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
#include "render/mesh.hpp"
#include "render/points.hpp"
#include "render/post.hpp"
#include "render/shaders.hpp"

namespace ibr {
namespace {

// GPU copies of one part of one item (ItemTopology) for one view.
struct ItemBuffers {
  GLuint vao = 0, vbo = 0, ibo = 0, block_buffer = 0, block_texture = 0, color_texture = 0;
  GLsizei triangle_indices = 0, point_indices = 0;
  int row0 = 0;  // the first reference row in color_texture
  std::size_t item = 0;
  GLint triangle_base = 0;  // the item's triangles in earlier parts of this render_gl
  ItemBuffers() = default;
  ItemBuffers(const ItemBuffers&) = delete;
  ItemBuffers(ItemBuffers&& o) noexcept { *this = std::move(o); }
  ItemBuffers& operator=(ItemBuffers&& o) noexcept {
    std::swap(vao, o.vao), std::swap(vbo, o.vbo), std::swap(ibo, o.ibo);
    std::swap(block_buffer, o.block_buffer), std::swap(block_texture, o.block_texture);
    std::swap(color_texture, o.color_texture);
    triangle_indices = o.triangle_indices, point_indices = o.point_indices;
    row0 = o.row0, item = o.item, triangle_base = o.triangle_base;
    return *this;
  }
  ~ItemBuffers() {
    for (GLuint t : {block_texture, color_texture}) {
      if (t) glDeleteTextures(1, &t);
    }
    for (GLuint b : {block_buffer, ibo, vbo}) {
      if (b) glDeleteBuffers(1, &b);
    }
    if (vao) glDeleteVertexArrays(1, &vao);
  }
};

// A mapped, write-only buffer of `bytes` (at least 4) bound to `target`.
void* map_new_buffer(GLenum target, GLuint& name, std::size_t bytes) {
  bytes = std::max<std::size_t>(bytes, 4);
  glGenBuffers(1, &name);
  glBindBuffer(target, name);
  glBufferStorage(target, GLsizeiptr(bytes), nullptr, GL_MAP_WRITE_BIT);
  return glMapBufferRange(target, 0, GLsizeiptr(bytes),
                          GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT);
}

ItemBuffers upload(const DrawItem& item, std::size_t k, const ItemTopology::Part& part,
                   const glm::dmat4& A, const Camera& display, const RenderSettings& s,
                   RenderStats& stats, ItemMesh* keep) {
  const Image& disp = item.data->disparity;
  const int w = disp.width;
  std::vector<float> xyz, clip;
  warp_pixel_list(A, disp, part.vertices, xyz, &clip);
  // The triangles that may cover a display pixel center (ViewCull), in bands, in order.
  const ViewCull cull{xyz.data(), display.width, display.height};
  const int ntri = int(part.triangles.size() / 3);
  const int threads = band_threads(0, ntri, 4096);
  std::vector<std::vector<std::uint32_t>> kept(threads);
  for_each_band(ntri, threads, [&](int t, int t0, int t1) {
    for (int q = t0; q < t1; ++q) {
      const std::uint32_t* v = &part.triangles[3 * std::size_t(q)];
      if (!s.cull_empty || cull.may_cover(v[0], v[1], v[2])) kept[t].push_back(std::uint32_t(q));
    }
  });
  std::size_t drawn = 0;
  for (const auto& band : kept) drawn += band.size();
  stats.triangles_culled += std::uint64_t(ntri) - drawn;
  stats.triangles_drawn += drawn;
  // The points that may cover a display pixel center: a 1-pixel point covers the center
  // within half a pixel of its position (the same 1/64 px margin as ViewCull's).
  std::vector<std::uint32_t> points;
  points.reserve(part.points.size());
  const float e = 1.f / 64, xmax = float(display.width) + e, ymax = float(display.height) + e;
  for (std::uint32_t v : part.points) {
    const float* p = &xyz[3 * std::size_t(v)];
    const bool inside = p[2] > 0 && p[0] >= -e && p[0] <= xmax && p[1] >= -e && p[1] <= ymax;
    if (inside || !s.cull_empty) points.push_back(v);
  }
  stats.points_drawn += points.size();

  ItemBuffers b;
  b.item = k;
  b.triangle_indices = GLsizei(3 * drawn);
  b.point_indices = GLsizei(points.size());
  b.row0 = part.vertices.empty() ? 0 : int(part.vertices.front() / unsigned(w));
  const int row1 = part.vertices.empty() ? 0 : int(part.vertices.back() / unsigned(w)) + 1;

  // Vertices: x z, y z, z (the clip position) and q (float, shaders.hpp): 24 bytes, written
  // straight into the mapped buffer by every thread.
  const std::size_t n = part.vertices.size();
  constexpr std::size_t kStride = 24;
  glGenVertexArrays(1, &b.vao);
  glBindVertexArray(b.vao);
  auto* v = static_cast<float*>(map_new_buffer(GL_ARRAY_BUFFER, b.vbo, n * kStride));
  for_each_band(int(n), band_threads(0, int(n), 4096), [&](int, int k0, int k1) {
    for (int q = k0; q < k1; ++q) {
      const std::uint32_t px = part.vertices[q];
      const double inv = 1.0 / double(disp.pixels[px]);
      float* o = v + 6 * std::size_t(q);
      std::memcpy(o, &clip[3 * std::size_t(q)], 12);
      o[3] = float((px % unsigned(w) + 0.5) * inv);
      o[4] = float((int(px / unsigned(w)) - b.row0 + 0.5) * inv);
      o[5] = float(inv);
    }
  });
  glUnmapBuffer(GL_ARRAY_BUFFER);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(12));

  // Indices: the drawn triangles, then the points; their blocks in a buffer texture.
  auto* idx = static_cast<std::uint32_t*>(map_new_buffer(
      GL_ELEMENT_ARRAY_BUFFER, b.ibo, (3 * drawn + points.size()) * sizeof(std::uint32_t)));
  std::vector<std::array<std::uint16_t, 4>> blocks;
  blocks.reserve(drawn);
  for (const auto& band : kept) {
    for (std::uint32_t q : band) {
      std::memcpy(idx, &part.triangles[3 * std::size_t(q)], 12);
      idx += 3;
      blocks.push_back(part.blocks[q]);
    }
  }
  std::copy(points.begin(), points.end(), idx);
  glUnmapBuffer(GL_ELEMENT_ARRAY_BUFFER);
  if (keep) {
    for (const auto& band : kept) {
      for (std::uint32_t q : band) {
        for (int c = 0; c < 3; ++c)
          keep->triangles.push_back(part.vertices[part.triangles[3 * q + c]]);
      }
    }
    for (std::uint32_t q : points) keep->points.push_back(part.vertices[q]);
  }
  void* bl = map_new_buffer(GL_TEXTURE_BUFFER, b.block_buffer, blocks.size() * 8);
  if (!blocks.empty()) std::memcpy(bl, blocks.data(), blocks.size() * 8);
  glUnmapBuffer(GL_TEXTURE_BUFFER);
  glGenTextures(1, &b.block_texture);
  glBindTexture(GL_TEXTURE_BUFFER, b.block_texture);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA16UI, b.block_buffer);

  // Colors of the rows the part's vertices lie on.
  glGenTextures(1, &b.color_texture);
  glBindTexture(GL_TEXTURE_2D, b.color_texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  const Image& color = item.colors();
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGB32F, w, std::max(row1 - b.row0, 1));
  if (row1 > b.row0) {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, row1 - b.row0, GL_RGB, GL_FLOAT,
                    color.pixels.data() + std::size_t(b.row0) * w * 3);
  }
  return b;
}

Result<RenderResult> render_gl(const std::vector<DrawItem>& items,
                               const std::vector<const ItemTopology*>& topologies,
                               std::initializer_list<int> parts, const Camera& display,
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
  GLint max_texture = 0;  // the reference colors are a texture (shaders.hpp)
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
  for (const DrawItem& item : items) {
    const Image& d = item.data->disparity;
    if (d.width > max_texture || d.height > max_texture) {
      return fail(item.info->name + " is " + std::to_string(d.width) + "x" +
                  std::to_string(d.height) + ": line and triangle modes draw references of at " +
                  "most " + std::to_string(max_texture) +
                  " pixels a side (point mode has no limit)");
    }
  }
  auto t0 = Clock::now();
  std::vector<ItemBuffers> buffers;
  if (s.keep_meshes) out.meshes.resize(items.size());
  for (std::size_t k = 0; k < items.size(); ++k) {
    const glm::dmat4 A = warp_matrix(items[k].info->camera, items[k].world_from_object, display);
    GLint base = 0;
    for (int p : parts) {
      buffers.push_back(upload(items[k], k, topologies[k]->parts[p], A, display, s, stats,
                               s.keep_meshes ? &out.meshes[k] : nullptr));
      buffers.back().triangle_base = base;
      base += buffers.back().triangle_indices / 3;
    }
  }
  stats.ms_mesh = ms_since(t0);

  const glm::mat3 display_P(display.P);
  auto draw_all = [&](const gl::Program& p) {
    glUseProgram(p.id());
    glUniform2f(p.uniform("display_size"), float(display.width), float(display.height));
    glUniform1i(p.uniform("shade"), s.shade_components ? 1 : 0);
    glUniform1f(p.uniform("agree"), kBlendAgreement);
    glUniform1i(p.uniform("zbuffer"), 0);
    glUniform1i(p.uniform("colors"), 1);
    glUniform1i(p.uniform("blocks"), 2);
    glUniformMatrix3fv(p.uniform("display_P"), 1, GL_FALSE, &display_P[0][0]);
    for (const ItemBuffers& b : buffers) {
      const DrawItem& item = items[b.item];
      glm::dvec3 eye =
          glm::dvec3(item.world_from_object * glm::dvec4(item.info->camera.eyep, 1.0)) -
          display.eyep;
      glUniform3f(p.uniform("ref_eye"), float(eye.x), float(eye.y), float(eye.z));
      glUniform1i(p.uniform("ref_width"), item.data->disparity.width);
      glUniform1i(p.uniform("row0"), b.row0);
      glUniform1i(p.uniform("triangle_base"), b.triangle_base);
      glm::vec3 tint = component_hue(item.component);
      glUniform3f(p.uniform("tint"), tint.x, tint.y, tint.z);
      glUniform2ui(p.uniform("ids"), item.component, item.layer);
      glUniform1f(p.uniform("dim"), item.dim);
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, b.color_texture);
      glActiveTexture(GL_TEXTURE2);
      glBindTexture(GL_TEXTURE_BUFFER, b.block_texture);
      glActiveTexture(GL_TEXTURE0);
      glBindVertexArray(b.vao);
      glUniform1i(p.uniform("lone_points"), 0);
      glDrawElements(GL_TRIANGLES, b.triangle_indices, GL_UNSIGNED_INT, nullptr);
      glUniform1i(p.uniform("lone_points"), 1);
      glDrawElements(
          GL_POINTS, b.point_indices, GL_UNSIGNED_INT,
          reinterpret_cast<void*>(std::size_t(b.triangle_indices) * sizeof(std::uint32_t)));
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
Result<RenderResult> render_gl_split(const std::vector<DrawItem>& items,
                                     const std::vector<const ItemTopology*>& topologies,
                                     const Camera& display, const RenderSettings& s) {
  Result<RenderResult> other = fail("second context did not run");
  std::thread worker([&] {
    auto context = gl::create_context();
    if (!context) {
      other = std::unexpected(context.error());
      return;
    }
    other = render_gl(items, topologies, {1}, display, s, true);
  });
  Result<RenderResult> mine = render_gl(items, topologies, {0}, display, s, true);
  worker.join();
  if (!mine) return mine;
  if (!other) return other;
  RenderResult& a = *mine;
  const RenderResult& b = *other;
  const std::size_t n = a.z.pixels.size();
  std::vector<std::uint8_t> from_second(a.ids.empty() ? 0 : n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const float zb = b.z.pixels[p], za = a.z.pixels[p];
    if (!(zb > 0 && (za == 0 || zb < za))) continue;
    a.z.pixels[p] = zb;
    std::copy_n(&b.color.pixels[4 * p], 4, &a.color.pixels[4 * p]);
    if (!a.ids.empty()) std::copy_n(&b.ids[4 * p], 4, &a.ids[4 * p]), from_second[p] = 1;
  }
  for (std::size_t k = 0; k < b.meshes.size() && k < a.meshes.size(); ++k) {
    // One mesh per item: the second half's triangles after the first's. Triangle ids (ids[3])
    // of second-half pixels index into the second half; shift them.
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
  st.points_drawn += o.points_drawn;
  st.triangles_drawn += o.triangles_drawn;
  st.triangles_culled += o.triangles_culled;
  st.ms_mesh = std::max(st.ms_mesh, o.ms_mesh), st.ms_raster = std::max(st.ms_raster, o.ms_raster);
  st.ms_readback = std::max(st.ms_readback, o.ms_readback);
  st.aov_readbacks += o.aov_readbacks;
  return mine;
}

}  // namespace

Result<RenderResult> render(const std::vector<DrawItem>& items, const Camera& display_in,
                            const RenderSettings& s, gl::Context* context, MeshCache* cache) {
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
  } else {
    // The items' topologies (split where it balances the two contexts), cached or not.
    auto t0 = Clock::now();
    const bool merge = s.merge_planar && s.mode == RenderMode::kTriangle;
    MeshCache local;
    MeshCache& topo = cache ? *cache : local;
    std::vector<const ItemTopology*> topologies(items.size());
    for_each_task(items.size(), 0, [&](std::size_t k) {
      topologies[k] = &topo.get(items[k], s.skin_threshold, merge, -1);
    });
    const double ms_topology = ms_since(t0);
    if (s.blend == BlendMode::kZBuffer) {
      IBR_TRY(r, render_gl_split(items, topologies, display, s));
      out = std::move(r);
    } else {
      IBR_TRY(r, render_gl(items, topologies, {0, 1}, display, s, false));
      out = std::move(r);
    }
    out.stats.ms_mesh += ms_topology;
    for (const ItemTopology* t : topologies) {
      out.stats.triangles_built += t->triangles_built;
      out.stats.triangles_skin += t->triangles_skin;
      out.stats.quads_merged += t->quads_merged;
    }
  }
  auto t0 = Clock::now();
  if (ss > 1) downsample(ss, out.color, out.z, out.ids);
  if (s.fill_holes) fill_holes(out.color, out.z);
  out.stats.ms_post = ms_since(t0);
  if (!s.aovs.z) out.z = Image();
  return out;
}

}  // namespace ibr
