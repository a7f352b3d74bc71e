// Camera paths (camera/camera_path.hpp): nerfstudio's camera_path.json, orbits, and smooth
// interpolation through keyframes (Catmull-Rom splines for positions, after Catmull & Rom,
// "A class of local interpolating splines", 1974; Shoemake's slerp for rotations, "Animating
// rotation with quaternion curves", SIGGRAPH 1985).
#include "camera/camera_path.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/quaternion.hpp>

#include "camera/motion.hpp"
#include "core/file_io.hpp"

namespace ibr {

namespace {

constexpr double kPi = 3.14159265358979323846;

double radians(double deg) {
  return deg * kPi / 180.0;
}

// A rigid camera_to_world: orthonormal rotation with det +1, last row 0 0 0 1.
void check_rigid(const JsonField& f, const glm::dmat4& m) {
  if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1)
    f.error("the last row must be 0 0 0 1");
  const glm::dmat3 r(m);
  const glm::dmat3 rtr = glm::transpose(r) * r;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (std::abs(rtr[a][b] - (a == b ? 1.0 : 0.0)) > 1e-6)
        f.error("the rotation is not orthonormal (a camera_to_world is rigid)");
    }
  }
  if (std::abs(glm::determinant(r) - 1.0) > 1e-6)
    f.error("the rotation's determinant is not +1 (a mirrored pose)");
}

}  // namespace

Result<CameraPath> parse_camera_path(const Json& doc, const std::string& source) {
  try {
    JsonField root(doc, source, "");
    root.require_object();
    CameraPath path;
    if (auto t = root.find("camera_type"); t && t->string() != "perspective")
      t->error("only \"perspective\" cameras are rendered, got \"" + t->string() + "\"");
    auto size = [&](const char* key) {
      const JsonField f = root.at(key);
      const long long v = f.integer();
      if (v < 1 || v > 16384) f.error("must be in 1..16384");
      return int(v);
    };
    path.width = size("render_width");
    path.height = size("render_height");
    if (auto f = root.find("fps")) path.fps = f->positive_number();
    const JsonField list = root.at("camera_path");
    list.require_array();
    if (list.size() == 0) list.error("is empty: a path needs at least one camera");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const JsonField e = list.at(k);
      e.require_object();
      PathFrame fr;
      const JsonField m = e.at("camera_to_world");
      const std::vector<double> v = m.numbers(16);
      fr.camera_to_world =
          mat4_from_rows({{v[0], v[1], v[2], v[3]}, {v[4], v[5], v[6], v[7]},
                          {v[8], v[9], v[10], v[11]}, {v[12], v[13], v[14], v[15]}});
      check_rigid(m, fr.camera_to_world);
      const JsonField fov = e.at("fov");
      fr.fov_deg = fov.number();
      if (!(fr.fov_deg > 0 && fr.fov_deg < 180)) fov.error("must be in (0, 180) degrees");
      if (auto a = e.find("aspect")) fr.aspect = a->positive_number();
      else fr.aspect = double(path.width) / path.height;
      path.frames.push_back(fr);
    }
    return path;
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

Result<CameraPath> read_camera_path(const std::filesystem::path& path) {
  IBR_TRY(doc, read_json_file(path));
  return parse_camera_path(doc, path.string());
}

Json camera_path_json(const CameraPath& path) {
  Json frames = Json::array();
  for (const PathFrame& f : path.frames) {
    Json m = Json::array();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) m.push_back(f.camera_to_world[c][r]);  // row-major
    }
    frames.push_back(Json{{"camera_to_world", std::move(m)}, {"fov", f.fov_deg}, {"aspect", f.aspect}});
  }
  return Json{{"camera_type", "perspective"},
              {"render_width", path.width},
              {"render_height", path.height},
              {"fps", path.fps},
              {"seconds", double(path.frames.size()) / path.fps},
              {"camera_path", std::move(frames)}};
}

Result<Camera> path_camera(const CameraPath& path, std::size_t k) {
  const PathFrame& f = path.frames[k];
  const double fy = 0.5 * path.height / std::tan(radians(f.fov_deg) / 2);
  const Pinhole ph{fy, fy, 0.5 * path.width, 0.5 * path.height, f.camera_to_world,
                   CameraAxes::kOpenGL};
  return camera_from_pinhole(ph, path.width, path.height);
}

Result<PathFrame> path_frame_of(const Camera& camera) {
  IBR_TRY(ph, pinhole_of(camera, CameraAxes::kOpenGL));
  PathFrame f;
  f.camera_to_world = ph.world_from_camera;
  f.fov_deg = 2.0 * std::atan(0.5 * camera.height / ph.fy) * 180.0 / kPi;
  f.aspect = double(camera.width) / camera.height;
  return f;
}

std::vector<Camera> orbit_path(const Camera& start, const glm::dvec3& pivot, const glm::dvec3& up,
                               int frames, const OrbitTurn& turn, double elevation) {
  glm::dvec3 tilt_axis = glm::cross(start.eyep - pivot, up);
  if (!(glm::length(tilt_axis) > 1e-9 * glm::length(start.eyep - pivot)))
    tilt_axis = camera_axes(start)[0];
  const Camera tilted =
      elevation == 0 ? start : moved_camera(start, rotation_about(tilt_axis, elevation, pivot));
  const int steps = turn.ends ? std::max(frames - 1, 1) : frames;
  std::vector<Camera> out;
  for (int k = 0; k < frames; ++k) {
    const double deg = turn.from + (turn.to - turn.from) * k / steps;
    out.push_back(moved_camera(tilted, rotation_about(up, deg, pivot)));
  }
  return out;
}

Result<std::vector<Camera>> interpolate_path(std::span<const Camera> keys, int frames) {
  if (keys.size() < 2) return fail("interpolate: needs at least 2 keyframes");
  if (frames < 2) return fail("interpolate: needs at least 2 frames");
  std::vector<PathFrame> k;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    auto f = path_frame_of(keys[i]);
    if (!f) return fail_with("keyframe " + std::to_string(i), f.error());
    k.push_back(*f);
  }
  const auto eye = [&](long i) {  // the end points mirrored past the ends
    const long n = long(k.size());
    const auto at = [&](long j) { return glm::dvec3(k[std::size_t(j)].camera_to_world[3]); };
    if (i < 0) return 2.0 * at(0) - at(1);
    if (i >= n) return 2.0 * at(n - 1) - at(n - 2);
    return at(i);
  };
  CameraPath path;
  path.width = keys[0].width;
  path.height = keys[0].height;
  for (int i = 0; i < frames; ++i) {
    const double t = double(k.size() - 1) * i / (frames - 1);
    const long s = std::min(long(t), long(k.size()) - 2);
    const double u = t - double(s);
    const glm::dvec3 p0 = eye(s - 1), p1 = eye(s), p2 = eye(s + 1), p3 = eye(s + 2);
    const glm::dvec3 pos =
        0.5 * ((2.0 * p1) + (-p0 + p2) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u +
               (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u * u * u);
    glm::dquat q0 = glm::quat_cast(glm::dmat3(k[std::size_t(s)].camera_to_world));
    glm::dquat q1 = glm::quat_cast(glm::dmat3(k[std::size_t(s) + 1].camera_to_world));
    if (glm::dot(q0, q1) < 0) q1 = -q1;  // the shorter way round
    const glm::dmat3 r = glm::mat3_cast(glm::normalize(glm::slerp(q0, q1, u)));
    PathFrame f;
    f.camera_to_world = glm::dmat4(glm::dvec4(r[0], 0), glm::dvec4(r[1], 0),
                                   glm::dvec4(r[2], 0), glm::dvec4(pos, 1));
    f.fov_deg = (1 - u) * k[std::size_t(s)].fov_deg + u * k[std::size_t(s) + 1].fov_deg;
    f.aspect = double(path.width) / path.height;
    path.frames.push_back(f);
  }
  std::vector<Camera> out;
  for (std::size_t i = 0; i < path.frames.size(); ++i) {
    IBR_TRY(c, path_camera(path, i));
    out.push_back(c);
  }
  return out;
}

}  // namespace ibr
