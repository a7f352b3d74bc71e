// The renderer of render.hpp: thesis §4.5 (warping every reference pixel), §3.4 (shade
// components). Line and triangle modes rasterize the meshes of mesh.cpp (thesis §4.6-4.7) on
// an OpenGL 4.5 core context (gl/); point mode splats on the CPU (points.hpp).
#include "render/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "gl/framebuffer.hpp"
#include "gl/gl.hpp"
#include "gl/program.hpp"
#include "render/disk_cache.hpp"
#include "render/gl_cache.hpp"
#include "render/mesh.hpp"
#include "render/points.hpp"
#include "render/post.hpp"
#include "render/prune.hpp"
#include "render/render_cache.hpp"
#include "render/shaders.hpp"

namespace ibr {
namespace {

// A lone point drawn on the CPU: its display position (continuous pixels) and z, and its
// reference pixel (j * width + i).
struct LonePoint {
  float x, y, z;
  std::uint32_t pixel;
};

// One part of one item as one render draws it: its storage (gl_cache.hpp) and counts, and
// its lone points when the CPU draws them (splat_lone_points).
struct PartDraw {
  const gl_cache::PartBuffers* buffers = nullptr;
  GLsizei triangle_indices = 0, point_indices = 0;
  GLsizei seams = 0;  // the last `seams` of the triangles (mesh.hpp: Part::first_seam)
  std::size_t item = 0;
  GLint triangle_base = 0;  // the item's triangles in earlier parts of this render_gl
  std::vector<LonePoint> points;
};

// The plane a seam (mesh.hpp) is drawn with, and its block, 20 floats: a display point (x, y,
// 0, 0), the attributes there, their x and y gradients, and the block's first and last pixel
// column and row (rows from row0); the attributes (q / z, 1 / z), with q as the
// vertices' (gl_cache.cpp), are affine in display position on a plane. The plane is the
// seam's block's, through the seam's ends and a block corner off their edge, where those
// three are well apart on the display; else (the block seen edge-on) the attributes vary
// along the ends' segment only.
void seam_plane(const ItemTopology::Part& part, std::uint32_t q, const std::vector<float>& xyz,
                const Image& disp, int row0, float* out) {
  const std::uint32_t* v = &part.triangles[3 * std::size_t(q)];
  const unsigned w = unsigned(disp.width);
  const std::array<std::uint16_t, 4>& bl = part.blocks[q];
  const std::uint32_t pa = part.vertices[v[0]], pb = part.vertices[v[2]];
  // A corner of the block off the seam's edge (both ends lie on one edge).
  const unsigned ia = pa % w, ja = pa / w, ib = pb % w, jb = pb / w;
  unsigned ic = bl[0], jc = bl[1];
  if (ia == ib && ia == bl[0])
    ic = bl[2], jc = bl[3];  // left edge: bottom right
  else if (ja == jb && ja == bl[1])
    ic = bl[0], jc = bl[3];  // top edge: bottom left
  const std::uint32_t pc = jc * w + ic;
  const std::uint32_t vc = std::uint32_t(
      std::lower_bound(part.vertices.begin(), part.vertices.end(), pc) - part.vertices.begin());
  struct Point {
    double x, y;
    std::array<double, 4> m;
  };
  auto point = [&](std::uint32_t vi, std::uint32_t px) {
    const float* x = &xyz[3 * std::size_t(vi)];
    const double iz = 1.0 / double(x[2]), inv = iz / double(disp.pixels[px]);
    return Point{x[0], x[1], {(px % w + 0.5) * inv, (int(px / w) - row0 + 0.5) * inv, inv, iz}};
  };
  const Point A = point(v[0], pa), B = point(v[2], pb);
  const double bx = B.x - A.x, by = B.y - A.y;
  std::array<double, 4> gx{}, gy{};
  bool plane = false;
  if (vc < part.vertices.size() && part.vertices[vc] == pc) {
    const Point C = point(vc, pc);
    const double cx = C.x - A.x, cy = C.y - A.y, det = bx * cy - by * cx;
    // sin of the angle at A above 1e-3: a well-conditioned plane
    plane = std::abs(det) > 1e-3 * std::hypot(bx, by) * std::hypot(cx, cy);
    for (int k = 0; plane && k < 4; ++k) {
      const double db = B.m[k] - A.m[k], dc = C.m[k] - A.m[k];
      gx[k] = (db * cy - dc * by) / det, gy[k] = (dc * bx - db * cx) / det;
    }
  }
  if (!plane) {
    const double l2 = std::max(bx * bx + by * by, 1e-300);
    for (int k = 0; k < 4; ++k) {
      const double g = (B.m[k] - A.m[k]) / l2;
      gx[k] = g * bx, gy[k] = g * by;
    }
  }
  out[0] = float(A.x), out[1] = float(A.y), out[2] = 0.f, out[3] = 0.f;
  for (int k = 0; k < 4; ++k)
    out[4 + k] = float(A.m[k]), out[8 + k] = float(gx[k]), out[12 + k] = float(gy[k]);
  out[16] = bl[0], out[17] = float(int(bl[1]) - row0), out[18] = bl[2];
  out[19] = float(int(bl[3]) - row0);
}

// Writes the display's vertices of `part` of item k and its triangles that may cover a
// display pixel center (ViewCull) and that no earlier-ranked item covers (`survivors`, the
// triangles left by pruning, ascending; null: all, prune.hpp) into `b`; its points that may
// cover one too, or with `cpu_points` into the returned PartDraw's points.
PartDraw fill(gl_cache::PartBuffers& b, const DrawItem& item, std::size_t k,
              const ItemTopology::Part& part, const std::vector<std::uint32_t>* survivors,
              const glm::dmat4& A, const Camera& display, const RenderSettings& s, int threads,
              bool cpu_points, RenderStats& stats, ItemMesh* keep) {
  const Image& disp = item.data->disparity;
  std::vector<float> xyz, clip;
  warp_pixel_list(A, disp, part.vertices, xyz, &clip, threads);
  // The triangles that may cover a display pixel center, in bands, in order.
  const ViewCull cull{xyz.data(), display.width, display.height};
  const int ntri = int(part.triangles.size() / 3);
  const int candidates = survivors ? int(survivors->size()) : ntri;
  const int bands = band_threads(threads, candidates, 4096);
  std::vector<std::vector<std::uint32_t>> kept(bands);
  std::vector<std::uint64_t> seams(bands, 0);
  const int first_seam = int(part.first_seam);
  for_each_band(candidates, bands, [&](int t, int t0, int t1) {
    for (int n = t0; n < t1; ++n) {
      const int q = survivors ? int((*survivors)[std::size_t(n)]) : n;
      const std::uint32_t* v = &part.triangles[3 * std::size_t(q)];
      const bool seam = q >= first_seam;
      if (s.cull_empty &&
          !(seam ? cull.seam_may_cover(v[0], v[1], v[2]) : cull.may_cover(v[0], v[1], v[2])))
        continue;
      kept[t].push_back(std::uint32_t(q));
      seams[t] += seam;
    }
  });
  std::size_t drawn = 0, drawn_seams = 0;
  const std::size_t left_out = std::size_t(ntri - candidates);
  for (const auto& band : kept) drawn += band.size();
  for (std::uint64_t n : seams) drawn_seams += n;
  stats.triangles_pruned += left_out;
  stats.triangles_culled += std::uint64_t(ntri) - drawn - left_out;
  stats.triangles_drawn += drawn;
  stats.seams_drawn += drawn_seams;

  // Vertices: x z, y z, z (the clip position; q, the rest, was written with the storage:
  // gl_cache.hpp), straight into the mapped buffer by every thread.
  const std::size_t n = part.vertices.size();
  for_each_band(int(n), band_threads(threads, int(n), 4096), [&](int, int k0, int k1) {
    for (int q = k0; q < k1; ++q)
      std::memcpy(b.vertices + gl_cache::PartBuffers::kFloats * std::size_t(q),
                  &clip[3 * std::size_t(q)], 12);
  });
  // Indices: the drawn triangles, then the points that may cover a display pixel center (a
  // 1-pixel point covers the center within half a pixel of its position: the same 1/64 px
  // margin as ViewCull's).
  std::uint32_t* idx = b.indices;
  for (const auto& band : kept) {
    for (std::uint32_t q : band) {
      std::memcpy(idx, &part.triangles[3 * std::size_t(q)], 12);
      idx += 3;
    }
  }
  // The seams' planes (shaders.hpp, SEAM).
  float* out = b.seams;
  for (const auto& band : kept) {
    for (auto it = std::lower_bound(band.begin(), band.end(), std::uint32_t(first_seam));
         it != band.end(); ++it, out += 20)
      seam_plane(part, *it, xyz, disp, b.row0, out);
  }
  PartDraw d;
  d.seams = GLsizei(drawn_seams);
  const float e = 1.f / 64, xmax = float(display.width) + e, ymax = float(display.height) + e;
  std::uint32_t* first_point = idx;
  for (const std::uint32_t v : part.points) {
    const float* x = &xyz[3 * std::size_t(v)];
    const bool inside = x[2] > 0 && x[0] >= -e && x[0] <= xmax && x[1] >= -e && x[1] <= ymax;
    if (!inside && s.cull_empty) continue;
    if (cpu_points) {
      d.points.push_back({x[0], x[1], x[2], part.vertices[v]});
    } else {
      *idx++ = v;
    }
  }
  d.buffers = &b;
  d.item = k;
  d.triangle_indices = GLsizei(3 * drawn);
  d.point_indices = GLsizei(idx - first_point);
  stats.points_drawn += std::uint64_t(d.point_indices) + d.points.size();
  if (keep) {
    for (const auto& band : kept) {
      for (std::uint32_t q : band) {
        for (int c = 0; c < 3; ++c)
          keep->triangles.push_back(part.vertices[part.triangles[3 * q + c]]);
      }
    }
    for (const std::uint32_t* x = first_point; x != idx; ++x)
      keep->points.push_back(part.vertices[*x]);
    for (const LonePoint& x : d.points) keep->points.push_back(x.pixel);
  }
  return d;
}

// Thesis §4.6's lone points drawn on the CPU into a read-back z-buffer render (llvmpipe
// costs about as much per 1-pixel point as per triangle, and they were a sixth of a frame's
// raster): each covers the display pixel it falls in, as a GL point of size 1 does (and point
// mode's splat), where its z is strictly less than what is there, in the order of `draws`
// (render_gl's), after every triangle. Against drawing them in GL after each item's
// triangles, only exact depth ties between a point and a triangle drawn after it there can go
// the other way: the triangle keeps the pixel. Colors as the fragment shader's for points:
// the reference pixel's, clamped, shaded, dimmed; ids (component, pixel, layer, ~0).
void splat_lone_points(const std::vector<DrawItem>& items, const std::vector<PartDraw>& draws,
                       const RenderSettings& s, RenderResult& out) {
  const int W = out.z.width, H = out.z.height;
  for (const PartDraw& d : draws) {
    const DrawItem& item = items[d.item];
    const float* colors = item.colors().pixels.data();
    const glm::vec3 tint = component_hue(item.component);
    for (const LonePoint& pt : d.points) {
      if (!(pt.z > 0 && pt.x >= 0 && pt.x < float(W) && pt.y >= 0 && pt.y < float(H))) continue;
      const std::size_t p = std::size_t(int(pt.y)) * W + std::size_t(int(pt.x));
      const float zb = out.z.pixels[p];
      if (zb > 0 && !(pt.z < zb)) continue;
      out.z.pixels[p] = pt.z;
      const float* src = colors + 3 * std::size_t(pt.pixel);
      glm::vec3 c(std::clamp(src[0], 0.f, 1.f), std::clamp(src[1], 0.f, 1.f),
                  std::clamp(src[2], 0.f, 1.f));
      if (s.shade_components)
        c = tint * (0.3f + 0.7f * glm::dot(c, glm::vec3(0.2126f, 0.7152f, 0.0722f)));
      c *= item.dim;
      float* dst = &out.color.pixels[4 * p];
      dst[0] = c.x, dst[1] = c.y, dst[2] = c.z, dst[3] = 1.f;
      if (!out.ids.empty()) {
        std::uint32_t* id = &out.ids[4 * p];
        id[0] = item.component, id[1] = pt.pixel, id[2] = item.layer, id[3] = ~0u;
      }
    }
  }
}

// Per item and part, the triangles pruning leaves (PruneCache::survivors); empty, or null for
// an item or part: all.
using Survivors = std::vector<std::array<const std::vector<std::uint32_t>*, 2>>;

// Draws `parts` of every item into one target. In the z-buffer modes part by part (every
// item's parts[0], then every item's parts[1]: triangles, then seams), which is the order
// render_gl_split's merge reproduces; the weighted blend item by item. With `merge_draws`
// (one context's half of render_gl_split), out.z holds the stored depth values (kNearZ / z)
// and the lone points are not splatted: the draws go to merge_draws, for after the merge.
Result<RenderResult> render_gl(const std::vector<DrawItem>& items,
                               const std::vector<const ItemTopology*>& topologies,
                               const Survivors& survivors, std::initializer_list<int> parts,
                               const Camera& display, const RenderSettings& s,
                               std::vector<PartDraw>* merge_draws, gl_cache::Lane& lane) {
  RenderResult out;
  RenderStats& stats = out.stats;
  const bool weighted = s.blend == BlendMode::kWeighted;
  char near_z[64];
  std::snprintf(near_z, sizeof near_z, "#define NEAR_Z %.9e\n", double(gl::kNearZ));
  const std::string defines = near_z;
  IBR_TRY(target, lane.target(0, display.width, display.height, s.aovs.ids()));
  gl::Framebuffer& fb = *target;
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
  std::vector<PartDraw> draws;
  // One part per context (render_gl_split): the other context's thread runs beside this one,
  // so this one warps and culls alone (more threads only contended for the cores).
  const int threads = parts.size() == 1 ? 1 : 0;
  // The z-buffer modes draw the lone points on the CPU (splat_lone_points); the weighted
  // blend sums them with the triangles in GL.
  const bool cpu_points = !weighted;
  if (s.keep_meshes) out.meshes.resize(items.size());
  std::vector<GLint> base(items.size(), 0);  // each item's triangles in its earlier parts
  auto add = [&](std::size_t k, int p) {
    const DrawItem& item = items[k];
    const glm::dmat4 A = warp_matrix(item.info->camera, item.world_from_object, display);
    const ItemTopology::Part& part = topologies[k]->parts[p];
    gl_cache::PartBuffers& b = lane.part(part, item.colors(), item.data->disparity);
    draws.push_back(fill(b, item, k, part, survivors.empty() ? nullptr : survivors[k][p], A,
                         display, s, threads, cpu_points, stats,
                         s.keep_meshes ? &out.meshes[k] : nullptr));
    draws.back().triangle_base = base[k];
    base[k] += draws.back().triangle_indices / 3;
  };
  // The draws in groups [begin, end), each its triangles, then its seams.
  std::vector<std::pair<std::size_t, std::size_t>> groups;
  if (weighted) {
    for (std::size_t k = 0; k < items.size(); ++k) {
      for (int p : parts) add(k, p);
    }
    groups.push_back({0, draws.size()});
  } else {
    for (int p : parts) {
      const std::size_t begin = draws.size();
      for (std::size_t k = 0; k < items.size(); ++k) add(k, p);
      groups.push_back({begin, draws.size()});
    }
  }
  stats.ms_mesh = ms_since(t0);

  const glm::mat3 display_P(display.P);
  // The group's triangles and points (`seams` false) or its seams (true) with program p.
  auto draw_parts = [&](const gl::Program& p, bool seams, std::pair<std::size_t, std::size_t> g) {
    glUseProgram(p.id());
    glUniform2f(p.uniform("display_size"), float(display.width), float(display.height));
    glUniform1i(p.uniform("shade"), s.shade_components ? 1 : 0);
    glUniform1f(p.uniform("agree"), kBlendAgreement);
    glUniform1i(p.uniform("zbuffer"), 0);
    glUniform1i(p.uniform("colors"), 1);
    glUniform1i(p.uniform("seams"), 3);
    glUniformMatrix3fv(p.uniform("display_P"), 1, GL_FALSE, &display_P[0][0]);
    for (std::size_t n = g.first; n < g.second; ++n) {
      const PartDraw& d = draws[n];
      const GLsizei others = d.triangle_indices / 3 - d.seams;  // the part's other triangles
      if (seams && d.seams == 0) continue;
      const gl_cache::PartBuffers& b = *d.buffers;
      const DrawItem& item = items[d.item];
      glm::dvec3 eye =
          glm::dvec3(item.world_from_object * glm::dvec4(item.info->camera.eyep, 1.0)) -
          display.eyep;
      glUniform3f(p.uniform("ref_eye"), float(eye.x), float(eye.y), float(eye.z));
      glUniform1i(p.uniform("ref_width"), item.data->disparity.width);
      glUniform1i(p.uniform("row0"), b.row0);
      glUniform1i(p.uniform("triangle_base"), d.triangle_base + (seams ? others : 0));
      glm::vec3 tint = component_hue(item.component);
      glUniform3f(p.uniform("tint"), tint.x, tint.y, tint.z);
      glUniform2ui(p.uniform("ids"), item.component, item.layer);
      glUniform1f(p.uniform("dim"), item.dim);
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, b.color_texture);
      glActiveTexture(GL_TEXTURE3);
      glBindTexture(GL_TEXTURE_BUFFER, b.seam_texture);
      glActiveTexture(GL_TEXTURE0);
      glBindVertexArray(b.vao);
      glUniform1i(p.uniform("lone_points"), 0);
      if (seams) {
        glDrawElements(GL_TRIANGLES, 3 * d.seams, GL_UNSIGNED_INT,
                       reinterpret_cast<void*>(3 * std::size_t(others) * sizeof(std::uint32_t)));
        continue;
      }
      glDrawElements(GL_TRIANGLES, 3 * others, GL_UNSIGNED_INT, nullptr);
      glUniform1i(p.uniform("lone_points"), 1);
      glDrawElements(
          GL_POINTS, d.point_indices, GL_UNSIGNED_INT,
          reinterpret_cast<void*>(std::size_t(d.triangle_indices) * sizeof(std::uint32_t)));
    }
  };
  // Group by group, its triangles and points with the program of these defines, then its
  // seams, if it draws any, with the SEAM variant (so line mode never builds it).
  auto draw_all = [&](const std::string& variant) -> Status {
    IBR_TRY(p, lane.program(defines + variant));
    for (const auto& g : groups) {
      bool any_seams = false;
      for (std::size_t n = g.first; n < g.second; ++n) any_seams = any_seams || draws[n].seams > 0;
      draw_parts(*p, false, g);
      if (!any_seams) continue;
      IBR_TRY(seam_p, lane.program(defines + variant + "#define SEAM 1\n"));
      draw_parts(*seam_p, true, g);
    }
    return {};
  };

  t0 = Clock::now();
  glProvokingVertex(GL_FIRST_VERTEX_CONVENTION);
  glPolygonMode(GL_FRONT_AND_BACK, s.mode == RenderMode::kLine ? GL_LINE : GL_FILL);
  fb.bind_and_clear();
  IBR_CHECK(draw_all(s.aovs.ids() ? "#define IDS 1\n" : ""));
  if (weighted) {
    // Pass 2: every fragment within kBlendAgreement of the z-buffer adds (w color, w).
    IBR_TRY(sums, lane.target(1, display.width, display.height, false));
    gl::Framebuffer& acc = *sums;
    acc.bind_and_clear();
    glDepthFunc(GL_ALWAYS);
    glDepthMask(GL_FALSE);
    glEnablei(GL_BLEND, 0);
    glBlendFunc(GL_ONE, GL_ONE);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, fb.depth_texture());
    IBR_CHECK(draw_all("#define WEIGHTED 1\n"));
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
  if (merge_draws) {
    out.z = fb.read_depth_values();  // for the merge
    stats.aov_readbacks += s.aovs.z;
  } else if (cpu_points || s.aovs.z || s.fill_holes || s.supersample > 1) {
    out.z = fb.read_depth();  // for the Z AOV, or needed inside (points, fill, downsample)
    stats.aov_readbacks += s.aovs.z;
  }
  if (s.aovs.ids()) {
    out.ids = fb.read_ids();
    ++stats.aov_readbacks;
  }
  if (merge_draws) {
    *merge_draws = std::move(draws);
  } else if (cpu_points) {
    splat_lone_points(items, draws, s, out);
  }
  stats.ms_readback = ms_since(t0);
  glBindVertexArray(0);
  return out;
}

// Line and triangle modes with the z-buffer on two GL contexts on two threads (llvmpipe sets
// triangles up on the submitting thread, so one context keeps one core busy): each draws the
// top or the bottom half of every item's rows, then the two are merged per pixel by their
// stored depths, the second winning only where strictly nearer (the depth test's GL_GREATER),
// and then the lone points of both are splatted, the first's before the second's. That is
// what one z-buffer holds after every item's first half and then every item's second half
// (render_gl's order), so with a thread budget of one (core/parallel.hpp) both halves are
// drawn that way into one target on this thread's context, and the bytes are the same. The
// split does not depend on the machine, so neither do the bytes. (Triangle ids, ids[3], of
// the second half are shifted past the first half's triangles of the item whose component the
// pixel shows: the same as one target's when no two items draw one component.)
Result<RenderResult> render_gl_split(const std::vector<DrawItem>& items,
                                     const std::vector<const ItemTopology*>& topologies,
                                     const Survivors& survivors, const Camera& display,
                                     const RenderSettings& s, gl_cache::Lanes& lanes) {
  if (hardware_threads() == 1)
    return render_gl(items, topologies, survivors, {0, 1}, display, s, nullptr, lanes.first);
  Result<RenderResult> other = fail("second context did not run");
  std::vector<PartDraw> first_draws, second_draws;
  if (!lanes.second) lanes.second = std::make_unique<gl_cache::Worker>();
  lanes.second->start([&](gl_cache::Lane* lane, const Error* e) {
    if (!lane) {
      other = std::unexpected(*e);
      return;
    }
    other = render_gl(items, topologies, survivors, {1}, display, s, &second_draws, *lane);
    lane->drop_unused();
  });
  Result<RenderResult> mine =
      render_gl(items, topologies, survivors, {0}, display, s, &first_draws, lanes.first);
  lanes.second->wait();
  if (!mine) return mine;
  if (!other) return other;
  RenderResult& a = *mine;
  const RenderResult& b = *other;
  const std::size_t n = a.z.pixels.size();
  std::vector<std::uint8_t> from_second(a.ids.empty() ? 0 : n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const float db = b.z.pixels[p], da = a.z.pixels[p];
    if (!(db > da)) continue;
    a.z.pixels[p] = db;
    std::copy_n(&b.color.pixels[4 * p], 4, &a.color.pixels[4 * p]);
    if (!a.ids.empty()) std::copy_n(&b.ids[4 * p], 4, &a.ids[4 * p]), from_second[p] = 1;
  }
  for (float& d : a.z.pixels) d = d > 0 ? gl::kNearZ / d : 0.f;  // as read_depth
  if (!a.ids.empty()) {
    std::vector<std::uint32_t> shift(items.size(), 0);  // each item's first-half triangles
    for (const PartDraw& d : first_draws) shift[d.item] += std::uint32_t(d.triangle_indices / 3);
    for (std::size_t k = 0; k < items.size(); ++k) {
      for (std::size_t p = 0; p < n && shift[k] > 0; ++p) {
        if (a.ids[4 * p] == items[k].component && from_second[p] && a.ids[4 * p + 3] != ~0u)
          a.ids[4 * p + 3] += shift[k];
      }
    }
  }
  for (std::size_t k = 0; k < b.meshes.size() && k < a.meshes.size(); ++k) {
    // One mesh per item: the second half's triangles after the first's.
    a.meshes[k].triangles.insert(a.meshes[k].triangles.end(), b.meshes[k].triangles.begin(),
                                 b.meshes[k].triangles.end());
    a.meshes[k].points.insert(a.meshes[k].points.end(), b.meshes[k].points.begin(),
                              b.meshes[k].points.end());
  }
  first_draws.insert(first_draws.end(), std::make_move_iterator(second_draws.begin()),
                     std::make_move_iterator(second_draws.end()));
  splat_lone_points(items, first_draws, s, a);
  RenderStats& st = a.stats;
  const RenderStats& o = b.stats;
  st.points_drawn += o.points_drawn;
  st.triangles_drawn += o.triangles_drawn;
  st.triangles_culled += o.triangles_culled;
  st.triangles_pruned += o.triangles_pruned;
  st.seams_drawn += o.seams_drawn;
  // Side by side the halves take the longer one's time.
  st.ms_mesh = std::max(st.ms_mesh, o.ms_mesh), st.ms_raster = std::max(st.ms_raster, o.ms_raster);
  st.ms_readback = std::max(st.ms_readback, o.ms_readback);
  st.aov_readbacks += o.aov_readbacks;
  return mine;
}

}  // namespace

Result<RenderResult> render(const std::vector<DrawItem>& items, const Camera& display_in,
                            const RenderSettings& s, gl::Context* context, RenderCache* cache) {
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
    IBR_CHECK(check_render_targets(display.width, display.height, s.aovs.ids()));
    out = render_points(items, display, s);
  } else {
    // The items' topologies (split where it balances the two contexts), cached or not.
    auto t0 = Clock::now();
    const bool merge = s.merge_planar && s.mode == RenderMode::kTriangle;
    std::optional<RenderCache> local;
    RenderCache& c = cache ? *cache : local.emplace();
    const std::uint64_t loads = c.meshes.loads() + c.prunes.loads();
    // With a cache folder, the ones no other process is making first (claims,
    // render/disk_cache.hpp), then the others, made meanwhile.
    std::vector<const ItemTopology*> topologies(items.size());
    const bool folder = !render_cache_dir().empty();
    const auto missing = [](const auto& got) {  // the indices of the entries still null
      std::vector<std::size_t> m;
      for (std::size_t k = 0; k < got.size(); ++k) {
        if (!got[k]) m.push_back(k);
      }
      return m;
    };
    for_each_task(items.size(), 0, [&](std::size_t k) {
      topologies[k] = folder ? c.meshes.try_get(items[k], s.skin_threshold, merge, -1)
                             : &c.meshes.get(items[k], s.skin_threshold, merge, -1);
    });
    const std::vector<std::size_t> claimed = missing(topologies);  // by other processes
    for_each_task(claimed.size(), 0, [&](std::size_t t) {
      const std::size_t k = claimed[t];
      topologies[k] = &c.meshes.get(items[k], s.skin_threshold, merge, -1);
    });
    // Pruning (prune.hpp): each item leaves out what an item nearer the display covers; the
    // covers are built once per pair and kept in the cache.
    Survivors survivors;
    const bool prune = s.prune && s.mode == RenderMode::kTriangle && s.blend == BlendMode::kZBuffer;
    if (prune && items.size() > 1) {
      const std::vector<int> rank = prune_order(items, display);
      std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (a, b): a prunes b
      for (std::size_t b = 0; b < items.size(); ++b) {
        for (std::size_t a = 0; a < items.size(); ++a) {
          if (rank[a] < rank[b] && may_prune(items[a], items[b])) pairs.push_back({a, b});
        }
      }
      // The pairs made already (kept, or in the cache folder); with a cache folder, the pairs
      // no other process is making; then, for the others, each pruning item's inner quads
      // once (none where a process is making them: they come from the folder), then those
      // pairs.
      std::vector<const PairCover*> got(pairs.size());
      for_each_task(pairs.size(), 0, [&](std::size_t k) {
        const auto [a, b] = pairs[k];
        got[k] = c.prunes.stored(items[a], *topologies[a], items[b], *topologies[b]);
      });
      if (folder) {
        const std::vector<std::size_t> unmade = missing(got);
        for_each_task(unmade.size(), 0, [&](std::size_t t) {
          const auto [a, b] = pairs[unmade[t]];
          got[unmade[t]] = c.prunes.try_get(items[a], *topologies[a], items[b], *topologies[b]);
        });
      }
      std::vector<std::size_t> pruners;
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::size_t a = pairs[k].first;
        if (!got[k] && std::find(pruners.begin(), pruners.end(), a) == pruners.end())
          pruners.push_back(a);
      }
      for_each_task(folder ? 0 : pruners.size(), 0, [&](std::size_t k) {
        c.prunes.inner(items[pruners[k]], *topologies[pruners[k]]);
      });
      for_each_task(pairs.size(), 0, [&](std::size_t k) {
        const auto [a, b] = pairs[k];
        if (!got[k]) got[k] = &c.prunes.get(items[a], *topologies[a], items[b], *topologies[b]);
      });
      c.prunes.drop_unused();  // what this render holds stays
      std::vector<std::vector<const PairCover*>> covers(items.size());
      for (std::size_t k = 0; k < pairs.size(); ++k) covers[pairs[k].second].push_back(got[k]);
      survivors.assign(items.size(), {nullptr, nullptr});
      for_each_task(2 * items.size(), 0, [&](std::size_t t) {
        const std::size_t k = t / 2;
        if (!covers[k].empty())
          survivors[k][t % 2] = &c.prunes.survivors(*topologies[k], int(t % 2), covers[k]);
      });
    }
    const double ms_topology = ms_since(t0);
    const std::uint64_t cache_loads = c.meshes.loads() + c.prunes.loads() - loads;
    if (!c.lanes) c.lanes = std::make_unique<gl_cache::Lanes>();
    if (s.blend == BlendMode::kZBuffer) {
      IBR_TRY(r, render_gl_split(items, topologies, survivors, display, s, *c.lanes));
      out = std::move(r);
    } else {
      IBR_TRY(r,
              render_gl(items, topologies, survivors, {0, 1}, display, s, nullptr, c.lanes->first));
      out = std::move(r);
    }
    c.lanes->first.drop_unused();
    out.stats.ms_mesh += ms_topology;
    out.stats.cache_loads = cache_loads;
    for (const ItemTopology* t : topologies) {
      out.stats.triangles_built += t->triangles_built;
      out.stats.triangles_skin += t->triangles_skin;
      out.stats.quads_merged += t->quads_merged;
    }
  }
  auto t0 = Clock::now();
  // Holes are filled per sample, before the box filter, so every pixel's samples are all
  // covered: filled pixels end with alpha 1, supersampled or not.
  if (s.fill_holes) fill_holes(out.color, out.z);
  if (ss > 1) downsample(ss, out.color, out.z, out.ids);
  out.stats.ms_post = ms_since(t0);
  if (!s.aovs.z) out.z = Image();
  return out;
}

}  // namespace ibr
