// Line and triangle modes of render.hpp on OpenGL (render_gl.hpp): thesis §4.6-4.7's meshes
// (mesh.cpp) warped into the display per frame (thesis §4.5), rasterized on an OpenGL 4.5 core
// context (gl/) with a z-buffer or the weighted blend, shaded per component (thesis §3.4).
#include "render/render_gl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "gl/framebuffer.hpp"
#include "gl/gl.hpp"
#include "gl/program.hpp"
#include "render/points.hpp"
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
void seam_plane(const ItemTopology::Part& part, std::uint32_t q, const BigVector<float>& xyz,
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
              const glm::dmat4& A, const Camera& display, bool cull_empty, ThreadPool& pool,
              int threads, bool cpu_points, RenderStats& stats, ItemMesh* keep) {
  const Image& disp = item.data->disparity;
  BigVector<float> xyz, clip;
  warp_pixel_list(A, disp, part.vertices, xyz, pool, &clip, threads);
  // The triangles that may cover a display pixel center, in bands, in order.
  const ViewCull cull{xyz.data(), display.width, display.height};
  const int ntri = int(part.triangles.size() / 3);
  const int candidates = survivors ? int(survivors->size()) : ntri;
  const int bands = band_threads(pool, threads, candidates, 4096);
  std::vector<std::vector<std::uint32_t>> kept(bands);
  std::vector<std::uint64_t> seams(bands, 0);
  const int first_seam = int(part.first_seam);
  for_each_band(pool, candidates, bands, [&](int t, int t0, int t1) {
    for (int n = t0; n < t1; ++n) {
      const int q = survivors ? int((*survivors)[std::size_t(n)]) : n;
      const std::uint32_t* v = &part.triangles[3 * std::size_t(q)];
      const bool seam = q >= first_seam;
      if (cull_empty &&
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
  for_each_band(pool, int(n), band_threads(pool, threads, int(n), 4096), [&](int, int k0, int k1) {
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
    if (!inside && cull_empty) continue;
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

// The band in which two references' surfaces are one (render.hpp: kAgreeSigmas), as the
// shaders' agree_noise (a, b, c, s): tau(z) z = a + b z + c z² + s, from two references' noise
// together (sqrt(2) sigma), the step's as a uniform rounding's (step / sqrt(12)).
std::array<double, 4> agree_noise(const DepthUncertainty& u) {
  const double k = kAgreeSigmas * std::sqrt(2.0);
  return {k * u.a, k * u.b, k * u.c, k * u.step / std::sqrt(12.0)};
}

// The depth the z-test takes for a fragment of `item` (render.hpp: kAgreeSigmas), as the
// shaders' prefer_scale: z (1 + tau theta / (theta + kPreferAngle)); z itself for exact depth.
class NearRayPreference {
 public:
  NearRayPreference(const DrawItem& item, const Camera& display) : P_(display.P) {
    const std::array<double, 4> n = agree_noise(item.info->uncertainty);
    a_ = n[0] + n[3], b_ = n[1], c_ = n[2];
    eye_ =
        glm::dvec3(item.world_from_object * glm::dvec4(item.info->camera.eyep, 1.0)) - display.eyep;
  }
  float tested_z(double x, double y, double z) const {
    if ((a_ == 0 && b_ == 0 && c_ == 0) || !(z > 0)) return float(z);
    const glm::dvec3 p = P_ * glm::dvec3(x, y, 1.0) * z;
    const double cosine = glm::dot(glm::normalize(p - eye_), glm::normalize(p));
    const double theta = std::acos(std::clamp(cosine, -1.0, 1.0));
    const double tau = (a_ + z * (b_ + z * c_)) / z;
    return float(z * (1 + tau * theta / (theta + kPreferAngle)));
  }

 private:
  glm::dmat3 P_;
  glm::dvec3 eye_;
  double a_ = 0, b_ = 0, c_ = 0;
};

// Thesis §4.6's lone points drawn on the CPU into a read-back z-buffer render (llvmpipe
// costs about as much per 1-pixel point as per triangle, and they were a sixth of a frame's
// raster): each covers the display pixel it falls in, as a GL point of size 1 does (and point
// mode's splat), where its z is strictly less than what is there, in the order of `draws`
// (render_gl's), after every triangle. Against drawing them in GL after each item's
// triangles, only exact depth ties between a point and a triangle drawn after it there can go
// the other way: the triangle keeps the pixel. Colors as the fragment shader's for points:
// the reference pixel's, clamped, shaded, dimmed; ids (component, pixel, layer, ~0).
void splat_lone_points(const std::vector<DrawItem>& items, const std::vector<PartDraw>& draws,
                       const Camera& display, const RenderSettings& s, RenderResult& out) {
  const int W = out.z.width, H = out.z.height;
  for (const PartDraw& d : draws) {
    const DrawItem& item = items[d.item];
    const NearRayPreference prefer(item, display);
    const float* colors = item.colors().pixels.data();
    const glm::vec3 tint = component_hue(item.component);
    for (const LonePoint& pt : d.points) {
      if (!(pt.z > 0 && pt.x >= 0 && pt.x < float(W) && pt.y >= 0 && pt.y < float(H))) continue;
      const std::size_t p = std::size_t(int(pt.y)) * W + std::size_t(int(pt.x));
      const float zb = out.z.pixels[p], z = prefer.tested_z(pt.x, pt.y, pt.z);
      if (zb > 0 && !(z < zb)) continue;
      out.z.pixels[p] = z;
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

// One target's draws: each part's PartDraw in the order they are drawn, in groups [begin, end)
// drawn one after another, each its triangles and points, then its seams.
struct Draws {
  std::vector<PartDraw> parts;
  std::vector<std::pair<std::size_t, std::size_t>> groups;
};

// The reference colors are a texture (shaders.hpp): a reference must fit GL's limit.
Status check_texture_size(const std::vector<DrawItem>& items) {
  GLint max_texture = 0;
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
  return {};
}

// Writes `parts` of every item into the lane's storage (fill), in the draw order of
// render_on: in the z-buffer modes part by part (every item's parts[0], then every item's
// parts[1]), the weighted blend item by item, in one group. Counts into out.stats; with
// settings.keep_meshes, out.meshes gets each item's drawn mesh.
Draws prepare_draws(const std::vector<DrawItem>& items,
                    const std::vector<const ItemTopology*>& topologies, const Survivors& survivors,
                    std::initializer_list<int> parts, const Camera& display,
                    const RenderSettings& s, bool cull_empty, gl_cache::Lane& lane,
                    ThreadPool& pool, RenderResult& out) {
  const bool weighted = s.blend == BlendMode::kWeighted;
  // One part per context (render_gl's split): the other context's thread runs beside this
  // one, so this one warps and culls alone (more threads only contended for the cores).
  const int threads = parts.size() == 1 ? 1 : 0;
  // The z-buffer modes draw the lone points on the CPU (splat_lone_points); the weighted
  // blend sums them with the triangles in GL.
  const bool cpu_points = !weighted;
  if (s.keep_meshes) out.meshes.resize(items.size());
  Draws draws;
  std::vector<GLint> base(items.size(), 0);  // each item's triangles in its earlier parts
  auto add = [&](std::size_t k, int p) {
    const DrawItem& item = items[k];
    const glm::dmat4 A = warp_matrix(item.info->camera, item.world_from_object, display);
    const ItemTopology::Part& part = topologies[k]->parts[p];
    gl_cache::PartBuffers& b = lane.part(*topologies[k], p, item);
    draws.parts.push_back(fill(b, item, k, part, survivors.empty() ? nullptr : survivors[k][p], A,
                               display, cull_empty, pool, threads, cpu_points, out.stats,
                               s.keep_meshes ? &out.meshes[k] : nullptr));
    draws.parts.back().triangle_base = base[k];
    base[k] += draws.parts.back().triangle_indices / 3;
  };
  if (weighted) {
    for (std::size_t k = 0; k < items.size(); ++k) {
      for (int p : parts) add(k, p);
    }
    draws.groups.push_back({0, draws.parts.size()});
  } else {
    for (int p : parts) {
      const std::size_t begin = draws.parts.size();
      for (std::size_t k = 0; k < items.size(); ++k) add(k, p);
      draws.groups.push_back({begin, draws.parts.size()});
    }
  }
  return draws;
}

// Draws group g of `draws` with program p: its triangles and points (`seams` false) or its
// seams (true).
void draw_group(const gl::Program& p, bool seams, const Draws& draws,
                std::pair<std::size_t, std::size_t> g, const std::vector<DrawItem>& items,
                const Camera& display, const RenderSettings& s) {
  const glm::mat3 display_P(display.P);
  glUseProgram(p.id());
  glUniform2f(p.uniform("display_size"), float(display.width), float(display.height));
  glUniform1i(p.uniform("shade"), s.shade_components ? 1 : 0);
  glUniform1f(p.uniform("agree"), kBlendAgreement);
  glUniform1i(p.uniform("zbuffer"), 0);
  glUniform1i(p.uniform("colors"), 1);
  glUniform1i(p.uniform("seams"), 3);
  glUniformMatrix3fv(p.uniform("display_P"), 1, GL_FALSE, &display_P[0][0]);
  for (std::size_t n = g.first; n < g.second; ++n) {
    const PartDraw& d = draws.parts[n];
    const GLsizei others = d.triangle_indices / 3 - d.seams;  // the part's other triangles
    if (seams && d.seams == 0) continue;
    const gl_cache::PartBuffers& b = *d.buffers;
    const DrawItem& item = items[d.item];
    glm::dvec3 eye =
        glm::dvec3(item.world_from_object * glm::dvec4(item.info->camera.eyep, 1.0)) - display.eyep;
    glUniform3f(p.uniform("ref_eye"), float(eye.x), float(eye.y), float(eye.z));
    glUniform1i(p.uniform("ref_width"), item.data->disparity.width);
    glUniform1i(p.uniform("row0"), b.row0);
    glUniform1i(p.uniform("triangle_base"), d.triangle_base + (seams ? others : 0));
    glm::vec3 tint = component_hue(item.component);
    glUniform3f(p.uniform("tint"), tint.x, tint.y, tint.z);
    glUniform2ui(p.uniform("ids"), item.component, item.layer);
    glUniform1f(p.uniform("dim"), item.dim);
    const std::array<double, 4> band = agree_noise(item.info->uncertainty);
    glUniform4f(p.uniform("agree_noise"), float(band[0]), float(band[1]), float(band[2]),
                float(band[3]));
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
}

// Draws every group with the program of `defines` (its triangles and points), then its
// seams, if it draws any, with the SEAM variant (so line mode never builds it).
Status draw_all(gl_cache::Lane& lane, const std::string& defines, const Draws& draws,
                const std::vector<DrawItem>& items, const Camera& display,
                const RenderSettings& s) {
  IBR_TRY(p, lane.program(defines));
  for (const auto& g : draws.groups) {
    bool any_seams = false;
    for (std::size_t n = g.first; n < g.second; ++n)
      any_seams = any_seams || draws.parts[n].seams > 0;
    draw_group(*p, false, draws, g, items, display, s);
    if (!any_seams) continue;
    IBR_TRY(seam_p, lane.program(defines + "#define SEAM 1\n"));
    draw_group(*seam_p, true, draws, g, items, display, s);
  }
  return {};
}

// The weighted blend's pass 2 into target 1 of the lane, over the depth of `fb` (pass 1):
// every fragment within kBlendAgreement of the z-buffer adds (w color, w); returns the sums
// divided out, alpha 1 where any fragment added.
Result<Image> blend_weighted(gl_cache::Lane& lane, const gl::Framebuffer& fb,
                             const std::string& defines, const Draws& draws,
                             const std::vector<DrawItem>& items, const Camera& display,
                             const RenderSettings& s, RenderStats& stats, Clock::time_point& t0,
                             ImagePool& images) {
  IBR_TRY(sums, lane.target(1, display.width, display.height, false));
  gl::Framebuffer& acc = *sums;
  acc.bind_and_clear();
  glDepthFunc(GL_ALWAYS);
  glDepthMask(GL_FALSE);
  glEnablei(GL_BLEND, 0);
  glBlendFunc(GL_ONE, GL_ONE);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, fb.depth_texture());
  IBR_CHECK(draw_all(lane, defines + "#define WEIGHTED 1\n", draws, items, display, s));
  glDisablei(GL_BLEND, 0);
  glFinish();
  stats.ms_raster = ms_since(t0);
  t0 = Clock::now();
  Image color = acc.read_color(&images);
  for (std::size_t k = 0; k < color.pixels.size(); k += 4) {
    const float w = color.pixels[k + 3];
    for (int c = 0; c < 3; ++c) color.pixels[k + c] = w > 0 ? color.pixels[k + c] / w : 0.f;
    color.pixels[k + 3] = w > 0 ? 1.f : 0.f;
  }
  return color;
}

// Draws `parts` of every item into one target of `lane` (prepare_draws' order). With
// `merge_draws` (one context's half of render_gl's split), out.z holds the stored depth values
// (kNearZ / z) and the lone points are not splatted: the draws go to merge_draws, for after
// the merge.
Result<RenderResult> render_on(const std::vector<DrawItem>& items,
                               const std::vector<const ItemTopology*>& topologies,
                               const Survivors& survivors, std::initializer_list<int> parts,
                               const Camera& display, const RenderSettings& s, bool cull_empty,
                               std::vector<PartDraw>* merge_draws, gl_cache::Lane& lane,
                               ImagePool& images, ThreadPool& pool) {
  RenderResult out;
  RenderStats& stats = out.stats;
  const bool weighted = s.blend == BlendMode::kWeighted, cpu_points = !weighted;
  char near_z[96];
  std::snprintf(near_z, sizeof near_z, "#define NEAR_Z %.9e\n#define PREFER_ANGLE %.9e\n",
                double(gl::kNearZ), kPreferAngle);
  const std::string defines = near_z;
  IBR_TRY(target, lane.target(0, display.width, display.height, s.aovs.ids()));
  gl::Framebuffer& fb = *target;
  IBR_CHECK(check_texture_size(items));
  auto t0 = Clock::now();
  Draws draws =
      prepare_draws(items, topologies, survivors, parts, display, s, cull_empty, lane, pool, out);
  stats.ms_mesh = ms_since(t0);

  t0 = Clock::now();
  glProvokingVertex(GL_FIRST_VERTEX_CONVENTION);
  glPolygonMode(GL_FRONT_AND_BACK, s.mode == RenderMode::kLine ? GL_LINE : GL_FILL);
  fb.bind_and_clear();
  IBR_CHECK(
      draw_all(lane, defines + (s.aovs.ids() ? "#define IDS 1\n" : ""), draws, items, display, s));
  if (weighted) {
    IBR_TRY(color, blend_weighted(lane, fb, defines, draws, items, display, s, stats, t0, images));
    out.color = std::move(color);
  } else {
    glFinish();
    stats.ms_raster = ms_since(t0);
    t0 = Clock::now();
    out.color = fb.read_color(&images);
  }
  if (merge_draws) {
    out.z = fb.read_depth_values(&images);  // for the merge
    stats.aov_readbacks += s.aovs.z;
  } else if (cpu_points || s.aovs.z || s.fill_holes != HoleFill::kNone || s.supersample > 1) {
    out.z = fb.read_depth(&images);  // for the Z AOV, or needed inside (points, fill, downsample)
    stats.aov_readbacks += s.aovs.z;
  }
  if (s.aovs.ids()) {
    out.ids = fb.read_ids();
    ++stats.aov_readbacks;
  }
  if (merge_draws) {
    *merge_draws = std::move(draws.parts);
  } else if (cpu_points) {
    splat_lone_points(items, draws.parts, display, s, out);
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
// (render_on's order), so with a pool of one thread (render_context.hpp) both halves are
// drawn that way into one target on this thread's context, and the bytes are the same. The
// split does not depend on the machine, so neither do the bytes. (Triangle ids, ids[3], of
// the second half are shifted past the first half's triangles of the item whose component the
// pixel shows: the same as one target's when no two items draw one component.)
Result<RenderResult> render_split(const std::vector<DrawItem>& items,
                                  const std::vector<const ItemTopology*>& topologies,
                                  const Survivors& survivors, const Camera& display,
                                  const RenderSettings& s, bool cull_empty, gl_cache::Lanes& lanes,
                                  ImagePool& images, ThreadPool& pool) {
  Result<RenderResult> other = fail("second context did not run");
  std::vector<PartDraw> first_draws, second_draws;
  if (!lanes.second) lanes.second = std::make_unique<gl_cache::Worker>(lanes.backend);
  lanes.second->start([&](gl_cache::Lane* lane, const Error* e) {
    if (!lane) {
      other = std::unexpected(*e);
      return;
    }
    other = render_on(items, topologies, survivors, {1}, display, s, cull_empty, &second_draws,
                      *lane, images, pool);
    lane->drop_unused();
  });
  Result<RenderResult> mine = render_on(items, topologies, survivors, {0}, display, s, cull_empty,
                                        &first_draws, lanes.first, images, pool);
  lanes.second->wait();
  if (!mine) return mine;
  if (!other) return other;
  RenderResult& a = *mine;
  RenderResult& b = *other;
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
  splat_lone_points(items, first_draws, display, s, a);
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
  images.give(std::move(b.color));
  images.give(std::move(b.z));
  return mine;
}

}  // namespace

Result<RenderResult> render_gl(const std::vector<DrawItem>& items,
                               const std::vector<const ItemTopology*>& topologies,
                               const Survivors& survivors, const Camera& display,
                               const RenderSettings& s, bool cull_empty, gl_cache::Lanes& lanes,
                               ImagePool& images, ThreadPool& pool) {
  const bool split = s.blend == BlendMode::kZBuffer && pool.size() > 1;
  IBR_TRY(out, split ? render_split(items, topologies, survivors, display, s, cull_empty, lanes,
                                    images, pool)
                     : render_on(items, topologies, survivors, {0, 1}, display, s, cull_empty,
                                 nullptr, lanes.first, images, pool));
  lanes.first.drop_unused();
  return out;
}

}  // namespace ibr
