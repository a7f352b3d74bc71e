// ibr-export --format ply (edit/export.hpp): the drawn pixels of chosen layers as a binary
// little-endian PLY point cloud (the format of Turk's PLY, as Open3D, MeshLab and CloudCompare
// read it), optionally merged per voxel.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>

#include "core/file_io.hpp"
#include "core/image.hpp"
#include "core/timer.hpp"
#include "edit/export.hpp"
#include "edit/export_detail.hpp"
#include "render/normals.hpp"
#include "state/workspace.hpp"

namespace ibr {

namespace {

namespace fs = std::filesystem;

void put_float(std::string& out, float v) {
  char b[4];
  std::memcpy(b, &v, 4);  // x86 and arm64 are little-endian (checked in export_ply)
  out.append(b, 4);
}

}  // namespace

namespace export_detail {

Result<PlyBytes> ply_bytes(ThreadPool& pool, const DrawList& list, const PlyOptions& options) {
  struct Point {
    glm::dvec3 x;
    glm::vec3 color;  // linear
    glm::vec3 n{0.f};
  };
  std::vector<Point> points;
  points.reserve(list.pixels_warped);
  for (const DrawItem& it : list.items) {
    const Camera& cam = it.info->camera;
    const int w = cam.width, h = cam.height;
    const Image& disp = it.data->disparity;
    const Image& colors = it.colors();
    const glm::dmat4 m = it.world_from_object * cam.world_from_image();
    const glm::dmat3 normal_m = glm::transpose(glm::inverse(glm::dmat3(it.world_from_object)));
    NormalMap normals;
    if (options.normals) {
      Image z(w, h, 1);
      for (std::size_t p = 0; p < z.pixels.size(); ++p) {
        const float d = disp.pixels[p];
        z.pixels[p] = d > 0 ? 1.f / d : 0.f;
      }
      normals = normals_from_z(z, cam, pool);
    }
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const std::size_t p = std::size_t(j) * w + i;
        const float d = disp.pixels[p];
        if (!(d > 0) || is_sky(d) || (it.mask && !(*it.mask)[p])) continue;
        const glm::dvec4 q = m * glm::dvec4(pixel_center(i), pixel_center(j), 1.0, d);
        Point pt;
        pt.x = glm::dvec3(q) / q.w;
        for (int c = 0; c < 3; ++c) pt.color[c] = colors.pixels[p * colors.channels + c];
        if (options.normals && normals.n[p] != glm::vec3(0.f))
          pt.n = glm::vec3(glm::normalize(normal_m * glm::dvec3(normals.n[p])));
        points.push_back(pt);
      }
    }
  }
  if (options.voxel > 0) {
    struct Sum {
      glm::dvec3 x{0.0}, color{0.0}, n{0.0};
      std::uint64_t count = 0;
    };
    std::map<std::array<std::int64_t, 3>, Sum> voxels;
    for (const Point& pt : points) {
      std::array<std::int64_t, 3> key;
      for (int c = 0; c < 3; ++c) key[c] = std::int64_t(std::floor(pt.x[c] / options.voxel));
      Sum& s = voxels[key];
      s.x += pt.x, s.color += glm::dvec3(pt.color), s.n += glm::dvec3(pt.n), ++s.count;
    }
    points.clear();
    for (const auto& [key, s] : voxels) {
      Point pt;
      pt.x = s.x / double(s.count);
      pt.color = glm::vec3(s.color / double(s.count));
      if (glm::length(s.n) > 0) pt.n = glm::vec3(glm::normalize(s.n));
      points.push_back(pt);
    }
  }
  if (points.empty()) return fail("no point to write (the layers draw nothing)");
  std::string bytes = "ply\nformat binary_little_endian 1.0\ncomment written by ibr-export\n";
  bytes += "element vertex " + std::to_string(points.size()) + "\n";
  bytes += "property float x\nproperty float y\nproperty float z\n";
  bytes += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (options.linear_colors) {
    bytes += "property float red_linear\nproperty float green_linear\nproperty float blue_linear\n";
  }
  if (options.normals) bytes += "property float nx\nproperty float ny\nproperty float nz\n";
  bytes += "end_header\n";
  const std::size_t stride = 15 + (options.linear_colors ? 12 : 0) + (options.normals ? 12 : 0);
  bytes.reserve(bytes.size() + points.size() * stride);
  for (const Point& pt : points) {
    for (int c = 0; c < 3; ++c) put_float(bytes, float(pt.x[c]));
    for (int c = 0; c < 3; ++c) bytes.push_back(char(srgb8(pt.color[c])));
    if (options.linear_colors) {
      for (int c = 0; c < 3; ++c) put_float(bytes, pt.color[c]);
    }
    if (options.normals) {
      for (int c = 0; c < 3; ++c) put_float(bytes, pt.n[c]);
    }
  }
  return PlyBytes{std::move(bytes), points.size()};
}

}  // namespace export_detail

Result<ExportStats> export_ply(RenderContext& ctx, std::span<const Scene> scenes,
                               const State& state, const fs::path& out, const PlyOptions& options) {
  static_assert(std::endian::native == std::endian::little, "PLY is written little-endian");
  ExportStats stats;
  IBR_CHECK(check_writable_target(out));
  // The state drawing only the chosen layers, undimmed.
  State drawn = state;
  drawn.render.dim_inactive = false;
  if (!options.layers.empty()) {
    std::vector<std::uint8_t> keep(state.layers.size(), 0);
    for (const std::string& l : options.layers) {
      if (l == "all") {
        std::fill(keep.begin(), keep.end(), 1);
        continue;
      }
      if (l == "active") {
        keep[state.active_layer] = 1;
        continue;
      }
      bool found = false;
      for (std::size_t k = 0; k < state.layers.size(); ++k) {
        if (state.layers[k].name == l || std::to_string(k) == l) keep[k] = 1, found = true;
      }
      if (!found) {
        std::string names;
        for (std::size_t k = 0; k < state.layers.size(); ++k)
          names += (k ? ", " : "") + std::to_string(k) + " " + state.layers[k].name;
        return fail("no layer \"" + l + "\" (layers: " + names + ")");
      }
    }
    drawn.layers.clear();
    for (std::size_t k = 0; k < keep.size(); ++k) {
      if (keep[k]) drawn.layers.push_back(state.layers[k]);
    }
    drawn.active_layer = 0;
    drawn.render.show_only_active = false;
  }
  auto t0 = Clock::now();
  IBR_TRY(list, load_draw_list(ctx.pool(), scenes, drawn));
  stats.ms_load = ms_since(t0);
  stats.pixels_warped = list.pixels_warped;
  t0 = Clock::now();
  auto ply = export_detail::ply_bytes(ctx.pool(), list, options);
  if (!ply) return fail_with(out.string(), ply.error());
  stats.points = ply->points;
  IBR_CHECK(write_file_atomic(out, ply->bytes));
  stats.ms_write = ms_since(t0);
  return stats;
}

}  // namespace ibr
