// The renderer of render.hpp: thesis §4.5 (warping every reference pixel), §4.6 (triangle
// meshes of pixel quads), §4.7 (skin removal by the Threshold lever), §3.4 (shade
// components), §3.10 (magnify). Line and triangle modes rasterize on an OpenGL 4.5 core
// context (gl/); point mode splats on the CPU (points.hpp).
#include "render/render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "gl/framebuffer.hpp"
#include "gl/gl.hpp"
#include "gl/program.hpp"
#include "render/points.hpp"
#include "render/post.hpp"
#include "render/shaders.hpp"

namespace ibr {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool on(const DrawItem& item, std::size_t k) {
  return item.data->disparity.pixels[k] > 0 && (!item.mask || (*item.mask)[k]);
}

// Runs body(t, t0, t1) over `threads` bands of [0, n); band order is fixed, so results
// concatenated in band order do not depend on the thread count.
template <class F>
void bands(int n, int threads, F&& body) {
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] { body(t, n * t / threads, n * (t + 1) / threads); });
  body(0, 0, n / threads);
  for (auto& th : pool) th.join();
}

int hardware_threads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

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
  bands(int(n), hardware_threads(), [&](int, int k0, int k1) {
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

bool ViewCull::may_cover(std::uint32_t ia, std::uint32_t ib, std::uint32_t ic) const {
  const float *a = xyz + 3 * std::size_t(ia), *b = xyz + 3 * std::size_t(ib),
              *c = xyz + 3 * std::size_t(ic);
  if (!(a[2] > 0 && b[2] > 0 && c[2] > 0)) return true;  // let the GPU clip it
  // llvmpipe snaps vertices to 1/256 px; a margin of 1/64 px stays clear of any snapping.
  const float e = 1.f / 64;
  // The box, clamped to the display plus a margin; floor without a libm call (generic x86-64
  // has no rounding instruction): truncation after an offset that makes the value positive.
  const double ox = width + 8.0, oy = height + 8.0;
  auto cx = [&](float v) { return std::clamp(double(v), -2.0, width + 2.0); };
  auto cy = [&](float v) { return std::clamp(double(v), -2.0, height + 2.0); };
  auto floor_x = [&](double v) { return int(v + ox) - int(ox); };
  auto floor_y = [&](double v) { return int(v + oy) - int(oy); };
  const double x0 = cx(std::min(a[0], std::min(b[0], c[0])) - e);
  const double x1 = cx(std::max(a[0], std::max(b[0], c[0])) + e);
  const double y0 = cy(std::min(a[1], std::min(b[1], c[1])) - e);
  const double y1 = cy(std::max(a[1], std::max(b[1], c[1])) + e);
  // Pixel centers k + 0.5 in [x0, x1]: ceil(x0 - 0.5) <= k <= floor(x1 - 0.5), inside the
  // display; ceil(v) = -floor(-v).
  const int kx0 = std::max(-floor_x(0.5 - x0), 0), kx1 = std::min(floor_x(x1 - 0.5), width - 1);
  const int ky0 = std::max(-floor_y(0.5 - y0), 0), ky1 = std::min(floor_y(y1 - 0.5), height - 1);
  if (kx0 > kx1 || ky0 > ky1) return false;
  if ((kx1 - kx0 + 1) * (ky1 - ky0 + 1) > 4) return true;  // big enough: certainly drawn
  // Few candidate centers: test each against the three edges. A triangle is culled only when
  // every candidate lies outside some edge by more than e (so GL's fill rule at an edge can
  // never be contradicted); zero-area triangles make no fragment at all.
  const double ax = a[0], ay = a[1], bx = b[0], by = b[1], qx = c[0], qy = c[1];
  const double area2 = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax);
  if (area2 == 0) return false;
  const double sgn = area2 > 0 ? 1.0 : -1.0;
  const double ex[3] = {bx - ax, qx - bx, ax - qx}, ey[3] = {by - ay, qy - by, ay - qy};
  const double ox_[3] = {ax, bx, qx}, oy_[3] = {ay, by, qy};
  double margin[3];
  for (int k = 0; k < 3; ++k) margin[k] = -double(e) * std::sqrt(ex[k] * ex[k] + ey[k] * ey[k]);
  for (int ky = ky0; ky <= ky1; ++ky) {
    for (int kx = kx0; kx <= kx1; ++kx) {
      const double px = kx + 0.5, py = ky + 0.5;
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k) {
        inside = sgn * (ex[k] * (py - oy_[k]) - ey[k] * (px - ox_[k])) >= margin[k];
      }
      if (inside) return true;
    }
  }
  return false;
}

ItemMesh build_mesh(const DrawItem& item, double threshold, RenderStats& stats,
                    const ViewCull* cull) {
  const Image& disp = item.data->disparity;
  const Camera& cam = item.info->camera;
  const int w = disp.width, h = disp.height;
  const int r0 = std::clamp(item.row_begin, 0, h),
            r1 = item.row_end < 0 ? h : std::clamp(item.row_end, r0, h);
  const double t2 = threshold * threshold;
  const int threads = hardware_threads();
  // Phase 1, bands of quad rows: which quads are kept (on, valid, not a skin). Quad row
  // r0 - 1 is examined too (pixel row r0's points depend on it) but not counted or drawn.
  std::vector<std::uint8_t> kept(std::size_t(w) * h, 0);
  std::vector<std::uint64_t> built(threads, 0), skins(threads, 0);
  const int q0 = std::max(r0 - 1, 0), q1 = std::min(r1, h - 1);
  bands(std::max(q1 - q0, 0), threads, [&](int t, int j0, int j1) {
    j0 += q0, j1 += q0;
    // Per row: the reference ray of each pixel and its point relative to the eye
    // (ray / disparity); valid = on and with depth.
    std::vector<glm::dvec3> ray0(w), ray1(w), pt0(w), pt1(w);
    std::vector<std::uint8_t> ok0(w), ok1(w);
    auto row = [&](int j, std::vector<glm::dvec3>& ray, std::vector<glm::dvec3>& pt,
                   std::vector<std::uint8_t>& ok) {
      const glm::dvec3 base = cam.P[2] + cam.P[1] * pixel_center(j) + cam.P[0] * 0.5;
      const float* d = disp.pixels.data() + std::size_t(j) * w;
      for (int i = 0; i < w; ++i) {
        ray[i] = base + cam.P[0] * double(i);
        ok[i] = on(item, std::size_t(j) * w + i);
        pt[i] = ok[i] ? ray[i] / double(d[i]) : glm::dvec3(0.0);
      }
    };
    if (j0 < j1) row(j0, ray1, pt1, ok1);
    for (int j = j0; j < j1; ++j) {
      std::swap(ray0, ray1), std::swap(pt0, pt1), std::swap(ok0, ok1);
      row(j + 1, ray1, pt1, ok1);
      for (int i = 0; i + 1 < w; ++i) {
        const std::size_t a = std::size_t(j) * w + i;
        if (!(ok0[i] & ok0[i + 1] & ok1[i] & ok1[i + 1])) continue;
        const bool mine = j >= r0;
        built[t] += mine ? 2 : 0;
        // Thesis §4.7 with p3 = pixel (i, j): drop the quad when an edge from p3 runs along
        // p3's reference ray: (r . v)^2 > T^2 |r|^2 |v|^2.
        const glm::dvec3& r = ray0[i];
        const glm::dvec3& p3 = pt0[i];
        const double rr = glm::dot(r, r);
        bool skin = false;
        for (const glm::dvec3* pk : {&pt0[i + 1], &pt1[i], &pt1[i + 1]}) {
          const glm::dvec3 v = *pk - p3;
          const double rv = glm::dot(r, v);
          skin |= rv * rv > t2 * rr * glm::dot(v, v);
        }
        if (skin) {
          skins[t] += mine ? 2 : 0;
        } else {
          kept[a] = 1;
        }
      }
    }
  });
  // Phase 2, bands of rows: triangles of kept quads; points for pixels on the mesh's border.
  // A pixel inside the mesh (its four quads kept) is covered by its triangles; one on the
  // border may not be (a sample exactly on a bottom or right edge belongs to no triangle
  // under GL's fill rule), so it is also drawn as a point, behind any triangle at the same
  // depth (the z-test is strict).
  std::vector<std::vector<std::uint32_t>> tris(threads), pts(threads);
  std::vector<std::uint64_t> culled(threads, 0);
  bands(r1 - r0, threads, [&](int t, int j0, int j1) {
    j0 += r0, j1 += r0;
    std::vector<std::uint32_t>& out = tris[t];
    out.resize(std::size_t(j1 - j0) * w * 6);
    std::uint32_t* o = out.data();
    for (int j = j0; j < j1; ++j) {
      for (int i = 0; i < w; ++i) {
        const std::size_t a = std::size_t(j) * w + i;
        if (kept[a] && j < h - 1) {
          const std::uint32_t ua = std::uint32_t(a), ub = ua + 1, uc = ua + std::uint32_t(w),
                              ud = uc + 1;
          const bool first = !cull || cull->may_cover(ua, uc, ub);
          o[0] = ua, o[1] = uc, o[2] = ub;
          o += first ? 3 : 0;
          const bool second = !cull || cull->may_cover(ub, uc, ud);
          o[0] = ub, o[1] = uc, o[2] = ud;
          o += second ? 3 : 0;
          culled[t] += !first + !second;
        }
        if (!on(item, a)) continue;
        const int quads = (i > 0 && j > 0 && kept[a - w - 1]) + (j > 0 && kept[a - w]) +
                          (i > 0 && kept[a - 1]) + kept[a];
        if (quads < 4) pts[t].push_back(std::uint32_t(a));
      }
    }
    out.resize(std::size_t(o - out.data()));
  });
  ItemMesh mesh;
  for (int t = 0; t < threads; ++t) {
    mesh.triangles.insert(mesh.triangles.end(), tris[t].begin(), tris[t].end());
    mesh.points.insert(mesh.points.end(), pts[t].begin(), pts[t].end());
    stats.triangles_built += built[t];
    stats.triangles_skin += skins[t];
    stats.triangles_culled += culled[t];
  }
  stats.triangles_drawn += mesh.triangles.size() / 3;
  stats.points_drawn += mesh.points.size();
  return mesh;
}

Result<Camera> magnified(const Camera& display, double x, double y, double zoom, int width,
                         int height) {
  if (!(zoom > 0) || !std::isfinite(zoom)) return fail("magnify: zoom must be positive");
  if (!(x >= 0 && x <= display.width && y >= 0 && y <= display.height)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "--magnify %g,%g is outside the %dx%d display", x, y,
                  display.width, display.height);
    return fail(buf);
  }
  // New pixel (u, v) sees old (x + (u - width/2) / zoom, y + (v - height/2) / zoom).
  glm::dmat3 P = display.P;
  glm::dmat3 Pm(P[0] / zoom, P[1] / zoom,
                P[2] + (x - width / (2.0 * zoom)) * P[0] + (y - height / (2.0 * zoom)) * P[1]);
  return camera_from_eyep_P(display.eyep, Pm, width, height);
}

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
