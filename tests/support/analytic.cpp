#include "support/analytic.hpp"

#include <cmath>
#include <fstream>

#include "core/file_io.hpp"
#include "core/json_io.hpp"

namespace ibr::testdata {
namespace {

namespace fs = std::filesystem;

struct Sphere {
  glm::dvec3 center;
  double radius;
};
constexpr Sphere kSpheres[2] = {{{0.0, 1.0, 0.0}, 1.0}, {{1.6, 0.5, 0.8}, 0.5}};

Status write_text(const fs::path& p, const std::string& s) {
  return write_file_atomic(p, s);
}

std::string name_of(int k) {
  return "ref" + std::to_string(k);
}

}  // namespace

std::optional<Hit> trace(const glm::dvec3& eye_w, const glm::dvec3& dir_w, const glm::dvec3& offset,
                         double scale) {
  // Work in canonical scene coordinates: p = (world - offset) / scale.
  glm::dvec3 eye = (eye_w - offset) / scale, dir = dir_w / scale;
  double best = HUGE_VAL;
  int obj = -1;
  if (dir.y < 0) {  // ground plane y = 0, limited to |x|, |z| <= 8
    double t = -eye.y / dir.y;
    glm::dvec3 p = eye + t * dir;
    if (t > 0 && std::abs(p.x) <= 8 && p.z >= -6 && p.z <= 8 && t < best) best = t, obj = 0;
  }
  if (dir.z < 0) {  // back wall z = -6, up to y = 5
    double t = (-6 - eye.z) / dir.z;
    glm::dvec3 p = eye + t * dir;
    if (t > 0 && std::abs(p.x) <= 8 && p.y >= 0 && p.y <= 5 && t < best) best = t, obj = 1;
  }
  for (int s = 0; s < 2; ++s) {
    glm::dvec3 oc = eye - kSpheres[s].center;
    double a = glm::dot(dir, dir), b = glm::dot(oc, dir);
    double c = glm::dot(oc, oc) - kSpheres[s].radius * kSpheres[s].radius;
    double disc = b * b - a * c;
    if (disc < 0) continue;
    double t = (-b - std::sqrt(disc)) / a;
    if (t > 0 && t < best) best = t, obj = 2 + s;
  }
  if (obj < 0) return std::nullopt;
  return Hit{offset + scale * (eye + best * dir), obj};
}

glm::dvec3 albedo(const Hit& hit, const glm::dvec3& offset, double scale) {
  glm::dvec3 p = (hit.point - offset) / scale;
  switch (hit.object) {
    case 0: {
      int cx = int(std::floor(p.x * 2)), cz = int(std::floor(p.z * 2));
      return ((cx + cz) & 1) ? glm::dvec3(0.8, 0.8, 0.75) : glm::dvec3(0.15, 0.2, 0.3);
    }
    case 1:
      return glm::dvec3(0.5 + 0.3 * std::sin(p.x * 3), 0.45, 0.35 + 0.25 * std::cos(p.y * 4));
    case 2: {
      glm::dvec3 n = glm::normalize(p - kSpheres[0].center);
      double stripes = 0.5 + 0.5 * std::sin(10 * std::atan2(n.z, n.x));
      return glm::dvec3(0.9, 0.3 + 0.5 * stripes, 0.2);
    }
    default:
      return glm::dvec3(0.2, 0.7, 0.3 + 0.4 * std::abs(p.y - 0.5) * 2);
  }
}

Rendered render(const Camera& cam, DepthKind kind, const glm::dvec3& offset, double scale) {
  Rendered r{Image(cam.width, cam.height, 3), Image(cam.width, cam.height, 1)};
  glm::dvec3 n = cam.axis();
  for (int j = 0; j < cam.height; ++j) {
    for (int i = 0; i < cam.width; ++i) {
      glm::dvec3 dir = cam.ray(pixel_center(i), pixel_center(j));
      auto hit = trace(cam.eyep, dir, offset, scale);
      if (!hit) continue;
      glm::dvec3 v = hit->point - cam.eyep;
      r.depth.at(i, j) = float(kind == DepthKind::kRange ? glm::length(v) : glm::dot(v, n));
      glm::dvec3 a = albedo(*hit, offset, scale);
      for (int c = 0; c < 3; ++c) r.color.at(i, j, c) = float(a[c]);
    }
  }
  return r;
}

LookAt view(int k, const glm::dvec3& offset, double scale) {
  double az = -0.5 + 0.35 * k;  // radians around the y axis
  glm::dvec3 eye(5.5 * std::sin(az), 2.2 + 0.3 * (k % 2), 5.5 * std::cos(az));
  glm::dvec3 target(0.3, 0.8, 0.0);
  return LookAt{offset + scale * eye, offset + scale * target, {0, 1, 0}, 55.0};
}

Pinhole look_at_pinhole(const Camera& c, CameraAxes axes) {
  glm::dvec3 du = glm::normalize(c.P[0]), dv = glm::normalize(c.P[1]), n = c.axis();
  double k = 1.0 / glm::length(c.P[0]);
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(du, 0);
  m[1] = glm::dvec4(axes == CameraAxes::kOpenGL ? -dv : dv, 0);
  m[2] = glm::dvec4(axes == CameraAxes::kOpenGL ? -n : n, 0);
  m[3] = glm::dvec4(c.eyep, 1);
  return Pinhole{k, k, c.width / 2.0, c.height / 2.0, m, axes};
}

Status write_native_scene(const fs::path& dir, int n, int w, int h) {
  fs::create_directories(dir);
  Json comps = Json::array();
  for (int k = 0; k < n; ++k) {
    LookAt la = view(k);
    IBR_TRY(cam, camera_from_look_at(la, w, h));
    DepthKind kind = (k % 2) ? DepthKind::kRange : DepthKind::kZ;
    Rendered r = render(cam, kind);
    IBR_CHECK(write_image(dir / (name_of(k) + ".png"), r.color));
    WriteOptions zopt;
    zopt.channel_names = {"Z"};
    IBR_CHECK(write_image(dir / (name_of(k) + ".exr"), r.depth, zopt));
    Json camj;
    switch (k % 4) {
      case 0:
        camj = {{"look_at",
                 {{"eye", {la.eye.x, la.eye.y, la.eye.z}},
                  {"target", {la.target.x, la.target.y, la.target.z}},
                  {"up", {0, 1, 0}},
                  {"fov_deg", la.fov_deg}}}};
        break;
      case 1:
      case 2: {
        Pinhole ph = look_at_pinhole(cam, k % 4 == 1 ? CameraAxes::kOpenCV : CameraAxes::kOpenGL);
        camj = {{"pinhole",
                 {{"fx", ph.fx},
                  {"fy", ph.fy},
                  {"cx", ph.cx},
                  {"cy", ph.cy},
                  {"world_from_camera", rows_of(ph.world_from_camera)},
                  {"axes", k % 4 == 1 ? "opencv" : "opengl"}}}};
        break;
      }
      default:
        camj = {{"eyep", {cam.eyep.x, cam.eyep.y, cam.eyep.z}}, {"P", rows_of(cam.P * 2.5)}};
    }
    comps.push_back(Json{{"name", name_of(k)},
                         {"color", name_of(k) + ".png"},
                         {"depth", name_of(k) + ".exr"},
                         {"depth_kind", kind == DepthKind::kRange ? "range" : "z"},
                         {"camera", camj}});
  }
  Json m{{"ibr_scene", 1}, {"name", "analytic"}, {"units", "m"}, {"components", comps}};
  return write_text(dir / "scene.json", dump_json(m));
}

Status write_transforms_scene(const fs::path& dir, int n, int w, int h, double sky) {
  fs::create_directories(dir / "images");
  fs::create_directories(dir / "depth");
  Json frames = Json::array();
  double fx = 0;
  for (int k = 0; k < n; ++k) {
    IBR_TRY(cam, camera_from_look_at(view(k), w, h));
    Rendered r = render(cam, DepthKind::kZ);
    // Depth in millimetres, replicated into R, G, B like Blender's depth pass.
    Image rgb(w, h, 3);
    for (std::size_t p = 0; p < r.depth.pixels.size(); ++p) {
      for (int c = 0; c < 3; ++c) rgb.pixels[3 * p + c] = r.depth.pixels[p] * 1000.f;
    }
    for (std::size_t p = 0; sky > 0 && p < std::size_t(w) * (h / 5); ++p) {
      const float blue[3] = {0.25f, 0.45f, 0.9f};
      for (int c = 0; c < 3; ++c)
        rgb.pixels[3 * p + c] = float(sky), r.color.pixels[3 * p + c] = blue[c];
    }
    IBR_CHECK(write_image(dir / "images" / (name_of(k) + ".png"), r.color));
    IBR_CHECK(write_image(dir / "depth" / (name_of(k) + ".exr"), rgb));
    Pinhole ph = look_at_pinhole(cam, CameraAxes::kOpenGL);
    fx = ph.fx;
    frames.push_back(Json{{"file_path", "images/" + name_of(k) + ".png"},
                          {"depth_file_path", "depth/" + name_of(k) + ".exr"},
                          {"transform_matrix", rows_of(ph.world_from_camera)}});
  }
  // No fl_x: camera_angle_x exercises the fallback; fl_y given.
  Json t{{"camera_angle_x", 2 * std::atan(0.5 * w / fx)},
         {"fl_y", fx},
         {"w", w},
         {"h", h},
         {"depth_unit_scale_factor", 0.001},
         {"frames", frames}};
  return write_text(dir / "transforms.json", dump_json(t));
}

Status write_colmap_scene(const fs::path& dir, int n, int w, int h) {
  fs::create_directories(dir / "sparse");
  fs::create_directories(dir / "images");
  fs::create_directories(dir / "depth");
  std::string images = "# Image list with two lines of data per image:\n";
  double f = 0;
  for (int k = 0; k < n; ++k) {
    IBR_TRY(cam, camera_from_look_at(view(k), w, h));
    Rendered r = render(cam, DepthKind::kZ);
    IBR_CHECK(write_image(dir / "images" / (name_of(k) + ".png"), r.color));
    std::string bin = std::to_string(w) + "&" + std::to_string(h) + "&1&";
    bin.append(reinterpret_cast<const char*>(r.depth.pixels.data()), r.depth.pixels.size() * 4);
    IBR_CHECK(write_text(dir / "depth" / (name_of(k) + ".png.geometric.bin"), bin));
    Pinhole ph = look_at_pinhole(cam, CameraAxes::kOpenCV);
    f = ph.fx;
    glm::dmat3 R = glm::transpose(glm::dmat3(ph.world_from_camera));  // camera_from_world
    glm::dvec3 t = -(R * glm::dvec3(ph.world_from_camera[3]));
    // Rotation matrix -> Hamilton quaternion (w, x, y, z); element (row r, col c) = R[c][r].
    auto e = [&](int row, int col) { return R[col][row]; };
    double tr = e(0, 0) + e(1, 1) + e(2, 2), qw, qx, qy, qz;
    if (tr > 0) {
      double s = 2 * std::sqrt(1 + tr);
      qw = s / 4, qx = (e(2, 1) - e(1, 2)) / s, qy = (e(0, 2) - e(2, 0)) / s,
      qz = (e(1, 0) - e(0, 1)) / s;
    } else if (e(0, 0) > e(1, 1) && e(0, 0) > e(2, 2)) {
      double s = 2 * std::sqrt(1 + e(0, 0) - e(1, 1) - e(2, 2));
      qw = (e(2, 1) - e(1, 2)) / s, qx = s / 4, qy = (e(0, 1) + e(1, 0)) / s,
      qz = (e(0, 2) + e(2, 0)) / s;
    } else if (e(1, 1) > e(2, 2)) {
      double s = 2 * std::sqrt(1 + e(1, 1) - e(0, 0) - e(2, 2));
      qw = (e(0, 2) - e(2, 0)) / s, qx = (e(0, 1) + e(1, 0)) / s, qy = s / 4,
      qz = (e(1, 2) + e(2, 1)) / s;
    } else {
      double s = 2 * std::sqrt(1 + e(2, 2) - e(0, 0) - e(1, 1));
      qw = (e(1, 0) - e(0, 1)) / s, qx = (e(0, 2) + e(2, 0)) / s, qy = (e(1, 2) + e(2, 1)) / s,
      qz = s / 4;
    }
    char line[512];
    std::snprintf(line, sizeof line, "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g 1 %s.png\n\n",
                  k + 1, qw, qx, qy, qz, t.x, t.y, t.z, name_of(k).c_str());
    images += line;
  }
  char cams[256];
  std::snprintf(cams, sizeof cams, "# Camera list\n1 PINHOLE %d %d %.17g %.17g %.17g %.17g\n", w, h,
                f, f, w / 2.0, h / 2.0);
  IBR_CHECK(write_text(dir / "sparse" / "cameras.txt", cams));
  return write_text(dir / "sparse" / "images.txt", images);
}

Status write_list_scene(const fs::path& dir, int n, int w, int h) {
  fs::create_directories(dir);
  std::string list = "# thesis input: image, range depth with ibr:eyep / ibr:P\n";
  for (int k = 0; k < n; ++k) {
    IBR_TRY(cam, camera_from_look_at(view(k), w, h));
    Rendered r = render(cam, DepthKind::kRange);
    IBR_CHECK(write_image(dir / (name_of(k) + ".png"), r.color));
    glm::dmat3 P = cam.P * 7.0;  // any scale: positions do not depend on it
    std::vector<double> rows;
    for (int rr = 0; rr < 3; ++rr) {
      for (int c = 0; c < 3; ++c) rows.push_back(P[c][rr]);
    }
    WriteOptions opt;
    opt.channel_names = {"Y"};
    opt.double_attributes = {{"ibr:eyep", {cam.eyep.x, cam.eyep.y, cam.eyep.z}}, {"ibr:P", rows}};
    IBR_CHECK(write_image(dir / (name_of(k) + "_range.exr"), r.depth, opt));
    list += name_of(k) + ".png " + name_of(k) + "_range.exr\n";
  }
  return write_text(dir / "list.txt", list);
}

}  // namespace ibr::testdata
