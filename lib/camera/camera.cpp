#include "camera/camera.hpp"

#include <algorithm>
#include <cmath>

namespace ibr {
namespace {

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string size_error(int width, int height) {
  return "image size " + std::to_string(width) + "x" + std::to_string(height) + " must be positive";
}

constexpr double kPi = 3.14159265358979323846;

}  // namespace

glm::dvec3 Camera::axis() const {
  glm::dvec3 n = glm::normalize(glm::cross(P[0], P[1]));
  return glm::dot(n, P[2]) < 0 ? -n : n;
}

glm::dmat4 Camera::world_from_image() const {
  glm::dmat4 m(1.0);
  for (int c = 0; c < 3; ++c) m[c] = glm::dvec4(P[c], 0.0);
  m[3] = glm::dvec4(eyep, 1.0);
  return m;
}

glm::dmat4 Camera::image_from_world() const {
  glm::dmat3 inv = glm::inverse(P);
  glm::dmat4 m(1.0);
  for (int c = 0; c < 3; ++c) m[c] = glm::dvec4(inv[c], 0.0);
  m[3] = glm::dvec4(-(inv * eyep), 1.0);
  return m;
}

double Camera::fov_x_deg() const {
  glm::dvec3 left = ray(0.0, height / 2.0), right = ray(width, height / 2.0);
  double c = glm::dot(glm::normalize(left), glm::normalize(right));
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / kPi;
}

Result<Camera> camera_from_eyep_P(const glm::dvec3& eyep, const glm::dmat3& P, int width,
                                  int height) {
  if (width <= 0 || height <= 0) return fail(size_error(width, height));
  if (!finite(eyep)) return fail("eyep is not finite");
  for (int c = 0; c < 3; ++c) {
    if (!finite(P[c])) return fail("P is not finite");
  }
  double scale = glm::length(P[0]) * glm::length(P[1]) * glm::length(P[2]);
  double det = glm::determinant(P);
  if (!(scale > 0) || !(std::abs(det) > 1e-9 * scale)) {
    return fail("P is singular or nearly so (|det P| / (|du| |dv| |vp|) = " +
                std::to_string(scale > 0 ? std::abs(det) / scale : 0.0) + ")");
  }
  Camera cam;
  cam.eyep = eyep;
  cam.P = P;
  cam.width = width;
  cam.height = height;
  double s = glm::dot(cam.axis(), P[2]);  // distance of the image plane from the eye
  // Already canonical (within rounding): keep P bit for bit, so that writing a camera and
  // reading it back is exact (states round-trip byte for byte).
  if (std::abs(s - 1.0) > 1e-12) cam.P = P / s;
  return cam;
}

Result<Camera> camera_from_look_at(const LookAt& la, int width, int height) {
  if (width <= 0 || height <= 0) return fail(size_error(width, height));
  if (!finite(la.eye) || !finite(la.target) || !finite(la.up)) {
    return fail("look_at: eye, target and up must be finite");
  }
  if (!(la.fov_deg > 0 && la.fov_deg < 180)) {
    return fail("look_at.fov_deg must be in (0, 180), got " + std::to_string(la.fov_deg));
  }
  glm::dvec3 dir = la.target - la.eye;
  double dl = glm::length(dir), ul = glm::length(la.up);
  if (!(dl > 0)) return fail("look_at: target equals eye");
  glm::dvec3 side = glm::cross(dir, la.up);
  if (!(ul > 0) || !(glm::length(side) > 1e-9 * dl * ul)) {
    return fail("look_at: up is zero or parallel to the viewing direction");
  }
  glm::dvec3 du = glm::normalize(side);
  glm::dvec3 dv = glm::normalize(glm::cross(dir, du));
  glm::dvec3 n = glm::cross(du, dv);
  double k = width / (2.0 * std::tan(la.fov_deg * kPi / 360.0));
  // Canonical scale: P / k (conventions.hpp), so vp = n - (w/2k) du - (h/2k) dv.
  glm::dmat3 P(du / k, dv / k, n - (width / (2.0 * k)) * du - (height / (2.0 * k)) * dv);
  return camera_from_eyep_P(la.eye, P, width, height);
}

Result<Camera> camera_from_pinhole(const Pinhole& ph, int width, int height) {
  if (width <= 0 || height <= 0) return fail(size_error(width, height));
  if (!(ph.fx > 0) || !(ph.fy > 0) || !std::isfinite(ph.fx) || !std::isfinite(ph.fy)) {
    return fail("pinhole: focal length must be positive (fx = " + std::to_string(ph.fx) +
                ", fy = " + std::to_string(ph.fy) + ")");
  }
  if (!std::isfinite(ph.cx) || !std::isfinite(ph.cy)) return fail("pinhole: cx, cy not finite");
  const glm::dmat4& m = ph.world_from_camera;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return fail("pinhole.world_from_camera is not finite");
    }
  }
  if (std::abs(m[0][3]) > 1e-9 || std::abs(m[1][3]) > 1e-9 || std::abs(m[2][3]) > 1e-9 ||
      std::abs(m[3][3] - 1.0) > 1e-9) {
    return fail("pinhole.world_from_camera: last row must be [0, 0, 0, 1]");
  }
  glm::dmat3 R(m);
  glm::dmat3 should_be_identity = glm::transpose(R) * R;
  double err = 0;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) err = std::max(err, std::abs(should_be_identity[c][r] - (c == r)));
  }
  if (err > 1e-6) {
    return fail("pinhole.world_from_camera: rotation is not orthonormal (|R^T R - I| = " +
                std::to_string(err) + ")");
  }
  if (glm::determinant(R) < 0) {
    return fail("pinhole.world_from_camera: rotation is a reflection (det = -1)");
  }
  if (ph.axes == CameraAxes::kOpenGL) {
    R[1] = -R[1];  // camera +y up -> +y down
    R[2] = -R[2];  // camera -z forward -> +z forward
  }
  glm::dmat3 K_inv(1.0);  // column-major: K^-1 = [[1/fx,0,-cx/fx],[0,1/fy,-cy/fy],[0,0,1]]
  K_inv[0][0] = 1.0 / ph.fx;
  K_inv[1][1] = 1.0 / ph.fy;
  K_inv[2][0] = -ph.cx / ph.fx;
  K_inv[2][1] = -ph.cy / ph.fy;
  IBR_TRY(cam, camera_from_eyep_P(glm::dvec3(m[3]), R * K_inv, width, height));
  cam.read_as = ph;
  return cam;
}

Result<Pinhole> pinhole_of(const Camera& camera, CameraAxes axes) {
  if (camera.read_as) {
    // Still the camera it was read as (nothing moved or rescaled it since)?
    auto again = camera_from_pinhole(*camera.read_as, camera.width, camera.height);
    if (again && again->eyep == camera.eyep && again->P == camera.P) {
      Pinhole ph = *camera.read_as;
      for (int r = 0; r < 3 && ph.axes != axes; ++r) {
        ph.world_from_camera[1][r] = -ph.world_from_camera[1][r];
        ph.world_from_camera[2][r] = -ph.world_from_camera[2][r];
      }
      ph.axes = axes;
      return ph;
    }
  }
  const glm::dvec3 du = camera.P[0], dv = camera.P[1], vp = camera.P[2];
  const glm::dvec3 n = camera.axis();
  Pinhole ph;
  ph.fx = 1.0 / glm::length(du);
  ph.fy = 1.0 / glm::length(dv);
  const glm::dvec3 r0 = du * ph.fx, r1 = dv * ph.fy;
  if (std::abs(glm::dot(r0, r1)) > 1e-6)
    return fail("camera has skewed pixels (du . dv = " + std::to_string(glm::dot(r0, r1)) +
                "): no pinhole describes it");
  const glm::dvec3 r2 = glm::cross(r0, r1);
  if (glm::dot(r2, n) <= 0)
    return fail("camera has mirrored pixels (du x dv points towards the eye): no pinhole "
                "describes it");
  const double s = glm::dot(vp, r2);  // 1 in canonical scale
  ph.cx = -glm::dot(vp, r0) * ph.fx / s;
  ph.cy = -glm::dot(vp, r1) * ph.fy / s;
  ph.fx /= s, ph.fy /= s;
  ph.axes = axes;
  const glm::dvec3 ys = axes == CameraAxes::kOpenGL ? -r1 : r1;
  const glm::dvec3 zs = axes == CameraAxes::kOpenGL ? -r2 : r2;
  ph.world_from_camera = glm::dmat4(glm::dvec4(r0, 0), glm::dvec4(ys, 0), glm::dvec4(zs, 0),
                                    glm::dvec4(camera.eyep, 1));
  return ph;
}

glm::dmat3 mat3_from_rows(const std::vector<std::vector<double>>& rows) {
  glm::dmat3 m(0.0);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[c][r] = rows[r][c];
  }
  return m;
}

glm::dmat4 mat4_from_rows(const std::vector<std::vector<double>>& rows) {
  glm::dmat4 m(0.0);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m[c][r] = rows[r][c];
  }
  return m;
}

Json rows_of(const glm::dmat3& m) {
  Json rows = Json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m[0][r], m[1][r], m[2][r]});
  return rows;
}

Json rows_of(const glm::dmat4& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
  return rows;
}

Camera parse_camera(const JsonField& f, int width, int height) {
  f.require_object();
  f.allow_only({"eyep", "P", "look_at", "pinhole", "width", "height"});
  bool thesis = f.has("eyep") || f.has("P");
  int forms = int(thesis) + int(f.has("look_at")) + int(f.has("pinhole"));
  if (forms == 0) f.error("no camera form (expected one of eyep+P, look_at, pinhole)");
  if (forms > 1)
    f.error("more than one camera form (give exactly one of eyep+P, look_at, pinhole)");
  auto vec3 = [](const JsonField& v) {
    auto n = v.numbers(3);
    return glm::dvec3(n[0], n[1], n[2]);
  };
  Result<Camera> cam;
  if (thesis) {
    cam = camera_from_eyep_P(vec3(f.at("eyep")), mat3_from_rows(f.at("P").matrix(3, 3)), width,
                             height);
  } else if (auto la = f.find("look_at")) {
    la->allow_only({"eye", "target", "up", "fov_deg"});
    LookAt l{vec3(la->at("eye")), vec3(la->at("target")), vec3(la->at("up")),
             la->at("fov_deg").number()};
    cam = camera_from_look_at(l, width, height);
  } else {
    auto ph = f.at("pinhole");
    ph.allow_only({"fx", "fy", "cx", "cy", "world_from_camera", "axes"});
    Pinhole p;
    p.fx = ph.at("fx").number();
    p.fy = ph.at("fy").number();
    p.cx = ph.at("cx").number();
    p.cy = ph.at("cy").number();
    p.world_from_camera = mat4_from_rows(ph.at("world_from_camera").matrix(4, 4));
    std::string axes = ph.at("axes").string();
    if (axes == "opencv") {
      p.axes = CameraAxes::kOpenCV;
    } else if (axes == "opengl") {
      p.axes = CameraAxes::kOpenGL;
    } else {
      ph.at("axes").error("must be \"opencv\" or \"opengl\", got \"" + axes + "\"");
    }
    cam = camera_from_pinhole(p, width, height);
  }
  if (!cam) f.error(cam.error().message);
  return *cam;
}

Result<Camera> camera_from_json(const Json& j, int width, int height, const std::string& source) {
  try {
    return parse_camera(JsonField(j, source, ""), width, height);
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

Camera parse_sized_camera(const JsonField& f) {
  f.require_object();
  long long w = f.at("width").integer(), h = f.at("height").integer();
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536) {
    f.error("width and height must be in 1..65536, got " + std::to_string(w) + "x" +
            std::to_string(h));
  }
  return parse_camera(f, static_cast<int>(w), static_cast<int>(h));
}

Result<Camera> read_camera_file(const std::filesystem::path& path) {
  IBR_TRY(j, read_json_file(path));
  try {
    return parse_sized_camera(JsonField(j, path.string(), ""));
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

Json camera_to_json(const Camera& c) {
  return Json{{"eyep", {c.eyep.x, c.eyep.y, c.eyep.z}}, {"P", rows_of(c.P)}};
}

Json sized_camera_to_json(const Camera& c) {
  Json cam = camera_to_json(c);
  cam["width"] = c.width;
  cam["height"] = c.height;
  return cam;
}

}  // namespace ibr
