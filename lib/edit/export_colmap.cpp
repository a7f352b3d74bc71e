// ibr-export --format colmap (edit/export.hpp): a COLMAP text model (Schönberger & Frahm,
// "Structure-from-Motion Revisited", CVPR 2016; the file formats of COLMAP's documentation,
// "Output Format") with the dense depth maps of its multi-view stereo workspace (Schönberger
// et al., "Pixelwise View Selection for Unstructured Multi-View Stereo", ECCV 2016), written
// from the edited scene rendered at each frame's camera.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <future>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <tuple>

#include "core/conventions.hpp"
#include "core/file_io.hpp"
#include "core/image.hpp"
#include "core/timer.hpp"
#include "edit/export_detail.hpp"

namespace ibr {

namespace {

namespace fs = std::filesystem;
using namespace export_detail;

// COLMAP's mvs/mat.h layout: "W&H&C&" then float32 little-endian, row-major per channel;
// no depth (0) where the frame has none or sees the sky (z < 0).
std::string depth_map_bytes(const Image& z) {
  std::string out = std::to_string(z.width) + "&" + std::to_string(z.height) + "&1&";
  const std::size_t head = out.size();
  out.resize(head + z.pixels.size() * sizeof(float));
  for (std::size_t p = 0; p < z.pixels.size(); ++p) {
    const float v = std::max(z.pixels[p], 0.f);
    std::memcpy(out.data() + head + p * sizeof(float), &v, sizeof(float));
  }
  return out;
}

// A 2D point's coordinate to 1e-4 pixel (text of 3 MB instead of 6 for 150 000 observations).
void append_fixed4(std::string& out, double v) {
  char buf[48];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 4);
  out.append(buf, r.ptr);
}

struct Point3D {
  glm::dvec3 x;
  std::uint8_t rgb[3];
  std::vector<std::pair<std::uint32_t, std::uint32_t>> track;  // (image id, point2D index)
};
struct Point2D {
  double x, y;
  std::uint64_t point3d;
};

// A frame's rendered depth, kept to find which frames see each point.
struct FrameDepth {
  Camera camera;
  glm::dmat3 image_from_ray;  // inverse(P): world direction -> (x z, y z, z)
  Image z;
};

// Where frame `f` sees world point `x`: its pixel position, if its rendered depth there is
// within 1% of the point's depth.
bool sees(const FrameDepth& f, const glm::dvec3& x, double& px, double& py) {
  const glm::dvec3 v = f.image_from_ray * (x - f.camera.eyep);
  if (!(v.z > 0)) return false;
  px = v.x / v.z, py = v.y / v.z;
  if (!(px >= 0 && py >= 0 && px < f.z.width && py < f.z.height)) return false;
  const float zf = f.z.pixels[std::size_t(py) * f.z.width + std::size_t(px)];
  return zf > 0 && std::abs(zf - v.z) <= 0.01 * v.z;
}

// images.txt: per frame its pose line and its 2D points.
std::string images_text(std::span<const Frame> frames, std::span<const Pinhole> pinholes,
                        std::span<const std::size_t> camera_of,
                        std::span<const std::vector<Point2D>> points2d,
                        std::size_t observations) {
  std::string images = "# Image list with two lines of data per image:\n"
                       "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
                       "#   POINTS2D[] as (X, Y, POINT3D_ID)\n";
  images += "# Number of images: " + std::to_string(frames.size()) +
            ", mean observations per image: " +
            num(frames.empty() ? 0.0 : double(observations) / double(frames.size())) + "\n";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const glm::dmat4 camera_from_world = glm::inverse(pinholes[k].world_from_camera);
    glm::dquat q = glm::quat_cast(glm::dmat3(camera_from_world));
    if (q.w < 0) q = -q;
    q = glm::normalize(q);
    const glm::dvec3 t(camera_from_world[3]);
    images += std::to_string(k + 1) + " " + exact(q.w) + " " + exact(q.x) + " " + exact(q.y) +
              " " + exact(q.z) + " " + exact(t.x) + " " + exact(t.y) + " " + exact(t.z) + " " +
              std::to_string(camera_of[k]) + " " + frames[k].stem + ".png\n";
    for (std::size_t e = 0; e < points2d[k].size(); ++e) {
      const Point2D& p = points2d[k][e];
      if (e) images += ' ';
      append_fixed4(images, p.x);
      images += ' ';
      append_fixed4(images, p.y);
      images += ' ';
      images += std::to_string(p.point3d);
    }
    images += '\n';
  }
  return images;
}

// points3D.txt: per point its position, color, ERROR 0 and track.
std::string points3d_text(std::span<const Point3D> points, std::size_t observations) {
  std::string points3d = "# 3D point list with one line of data per point:\n"
                         "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, "
                         "POINT2D_IDX)\n";
  points3d += "# Number of points: " + std::to_string(points.size()) +
              ", mean track length: " +
              num(points.empty() ? 0.0 : double(observations) / double(points.size())) + "\n";
  for (std::size_t id = 0; id < points.size(); ++id) {
    const Point3D& pt = points[id];
    points3d += std::to_string(id + 1);
    for (int c = 0; c < 3; ++c) {
      points3d += ' ';
      append_exact(points3d, pt.x[c]);
    }
    for (int c = 0; c < 3; ++c) {
      points3d += ' ';
      points3d += std::to_string(pt.rgb[c]);
    }
    points3d += " 0";
    for (const auto& [image, index] : pt.track) {
      points3d += ' ';  // (appended piece by piece: g++ 12 warns wrongly on " " + ..., -Wrestrict)
      points3d += std::to_string(image);
      points3d += ' ';
      points3d += std::to_string(index);
    }
    points3d += "\n";
  }
  return points3d;
}

}  // namespace

Result<ExportStats> export_colmap(RenderContext& ctx, std::span<const Scene> scenes,
                                  const State& state, const fs::path& out_dir,
                                  const FrameOptions& options) {
  ExportStats stats;
  IBR_TRY(setup, start_frame_export(scenes, state, out_dir, options, CameraAxes::kOpenCV,
                                    {"images", "sparse/0", "stereo/depth_maps"}));
  const std::vector<Frame>& frames = setup.frames;
  const std::vector<Pinhole>& pinholes = setup.pinholes;
  TempFolder& folder = setup.folder;
  std::vector<FrameDepth> depths;
  std::vector<Point3D> points;
  auto write_frame = [&](std::size_t k, FrameImages& im) -> Status {
    const auto t0 = Clock::now();
    const Frame& f = frames[k];
    const std::string name = f.stem + ".png";
    IBR_CHECK(write_image(folder.temp / "images" / name, im.color));
    IBR_CHECK(write_file_atomic(folder.temp / "stereo/depth_maps" / (name + ".geometric.bin"),
                                depth_map_bytes(im.z)));
    // Sample points on a grid of about colmap_points_per_frame cells.
    const int w = im.z.width, h = im.z.height;
    const int step = std::max(
        1, int(std::lround(std::sqrt(double(w) * h / colmap_points_per_frame(frames.size())))));
    const glm::dmat4 world_from_image = f.camera.world_from_image();
    for (int j = step / 2; j < h; j += step) {
      for (int i = step / 2; i < w; i += step) {
        const std::size_t p = std::size_t(j) * w + i;
        const float z = im.z.pixels[p];
        if (!(z > 0)) continue;
        const glm::dvec4 q =
            world_from_image * glm::dvec4(pixel_center(i), pixel_center(j), 1.0, 1.0 / z);
        Point3D pt;
        pt.x = glm::dvec3(q) / q.w;
        for (int c = 0; c < 3; ++c) pt.rgb[c] = srgb8(im.color.pixels[3 * p + c]);
        pt.track.push_back({std::uint32_t(k), 0});  // its own frame; index set below
        points.push_back(std::move(pt));
      }
    }
    depths.push_back({f.camera, glm::inverse(f.camera.P), std::move(im.z)});
    stats.ms_write += ms_since(t0);
    return {};
  };
  IBR_CHECK(render_frames(ctx, scenes, state, frames, options, write_frame, stats));
  const auto t0 = Clock::now();
  // Tracks: every frame that sees each point, in frame order.
  std::vector<std::vector<Point2D>> points2d(frames.size());
  for (std::size_t id = 0; id < points.size(); ++id) {
    Point3D& pt = points[id];
    const std::uint32_t own = pt.track[0].first;
    pt.track.clear();
    for (std::uint32_t b = 0; b < depths.size(); ++b) {
      double px, py;
      if (!sees(depths[b], pt.x, px, py) && b != own) continue;
      if (b == own) {  // exactly its pixel's center (the projection may round across it)
        const glm::dvec3 v = depths[b].image_from_ray * (pt.x - depths[b].camera.eyep);
        px = v.x / v.z, py = v.y / v.z;
      }
      pt.track.push_back({b + 1, std::uint32_t(points2d[b].size())});
      points2d[b].push_back({px, py, id + 1});
    }
  }
  // cameras.txt: one PINHOLE camera per distinct size and intrinsics (equal to a micropixel:
  // the same camera computed along two paths differs in its last bits).
  auto micro = [](double v) { return std::llround(v * 1e6); };
  std::map<std::tuple<int, int, long long, long long, long long, long long>, std::size_t>
      camera_ids;
  std::vector<std::size_t> camera_of(frames.size());
  std::string cameras = "# Camera list with one line of data per camera:\n"
                        "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n";
  std::string cam_lines;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Pinhole& ph = pinholes[k];
    const auto key = std::make_tuple(frames[k].camera.width, frames[k].camera.height,
                                     micro(ph.fx), micro(ph.fy), micro(ph.cx), micro(ph.cy));
    auto [it, added] = camera_ids.emplace(key, camera_ids.size() + 1);
    camera_of[k] = it->second;
    if (added) {
      cam_lines += std::to_string(it->second) + " PINHOLE " +
                   std::to_string(frames[k].camera.width) + " " +
                   std::to_string(frames[k].camera.height) + " " + exact(ph.fx) + " " +
                   exact(ph.fy) + " " + exact(ph.cx) + " " + exact(ph.cy) + "\n";
    }
  }
  cameras += "# Number of cameras: " + std::to_string(camera_ids.size()) + "\n" + cam_lines;
  std::size_t observations = 0;
  for (const auto& p2 : points2d) observations += p2.size();
  // The two large texts, built side by side.
  auto images = std::async(std::launch::async, [&] {
    return images_text(frames, pinholes, camera_of, points2d, observations);
  });
  const std::string points3d = points3d_text(points, observations);
  const fs::path sparse = folder.temp / "sparse/0";
  IBR_CHECK(write_file_atomic(sparse / "cameras.txt", cameras));
  IBR_CHECK(write_file_atomic(sparse / "images.txt", images.get()));
  IBR_CHECK(write_file_atomic(sparse / "points3D.txt", points3d));
  IBR_CHECK(finish_folder(folder));
  stats.points = points.size();
  stats.ms_write += ms_since(t0);
  return stats;
}

}  // namespace ibr
