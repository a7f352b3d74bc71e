// Cameras: the three manifest forms (thesis eyep+P, look-at, pinhole) converted to the one
// internal form (eyep, P) in canonical scale, plus the 4x4 matrices of the warp. All
// conventions (pixels, canonical P, matrix naming, JSON rows): core/conventions.hpp.
#pragma once

#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>

#include "core/json_io.hpp"
#include "core/result.hpp"

namespace ibr {

enum class CameraAxes { kOpenCV, kOpenGL };  // +x right,+y down,+z fwd | +x right,+y up,-z fwd
struct Pinhole {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels; (cx, cy) in the corner convention
  glm::dmat4 world_from_camera{1.0};      // rigid: orthonormal rotation, det +1
  CameraAxes axes = CameraAxes::kOpenCV;
};
struct Camera {
  glm::dvec3 eyep{0.0};       // center of projection, world units
  glm::dmat3 P{1.0};          // columns du, dv, vp; canonical scale (axis() . vp == 1)
  int width = 0, height = 0;  // image size in pixels
  // The pinhole this camera was made from (camera_from_pinhole), as read: pinhole_of gives it
  // back exactly while eyep and P are still what it makes (a float32-precision rotation read
  // from a file, orthonormal to 1e-7 only, would otherwise change fx in the 8th digit).
  std::optional<Pinhole> read_as;

  // Unit optical axis n_hat: normal of the image plane, pointing away from the eye.
  glm::dvec3 axis() const;
  // World vector from eyep to the image-plane point at continuous pixel coords (x, y).
  glm::dvec3 ray(double x, double y) const { return P * glm::dvec3(x, y, 1.0); }
  glm::dmat4 world_from_image() const;  // thesis C0^-1 (conventions.hpp)
  glm::dmat4 image_from_world() const;  // thesis C1
  // Horizontal field of view in degrees at the image's horizontal center line.
  double fov_x_deg() const;
};

// Builds a camera from eyep and P (any scale). Refuses non-finite values, a singular or
// near-singular P (|det P| < 1e-9 |du||dv||vp|) and non-positive sizes.
Result<Camera> camera_from_eyep_P(const glm::dvec3& eyep, const glm::dmat3& P, int width,
                                  int height);

struct LookAt {
  glm::dvec3 eye, target, up;
  double fov_deg = 60.0;  // horizontal, in (0, 180)
};
// thesis §4.5 / docs/design.md §4: du = normalize(dir x up), dv = normalize(dir x du), n = du x dv.
Result<Camera> camera_from_look_at(const LookAt& la, int width, int height);

// eyep = t, P = R_cv * K^-1 with R_cv = R (opencv) or R * diag(1,-1,-1) (opengl).
Result<Camera> camera_from_pinhole(const Pinhole& ph, int width, int height);
// The inverse: the pinhole form of a camera (cx, cy in the corner convention;
// world_from_camera in `axes`). Refuses a camera whose pixels are skewed (du not
// perpendicular to dv) or mirrored (du x dv pointing towards the eye), which no pinhole
// describes.
Result<Pinhole> pinhole_of(const Camera& camera, CameraAxes axes);

// Parses one camera object (exactly one form; docs/design.md §5.1). `field` locates it in messages.
// Throws ErrorException: a building block for parsers, which catch it at their boundary
// (core/result.hpp); everything else calls camera_from_json.
Camera parse_camera(const JsonField& field, int width, int height);

// Result-returning form of parse_camera for a whole document node.
Result<Camera> camera_from_json(const Json& j, int width, int height, const std::string& source);

// A camera with its size, as a camera file and a state's view hold it: one camera object
// plus integer "width" and "height" in 1..65536. Throws like parse_camera.
Camera parse_sized_camera(const JsonField& field);

// A stand-alone camera file: parse_sized_camera of the file's document.
Result<Camera> read_camera_file(const std::filesystem::path& path);

// The thesis form {"eyep": [...], "P": [rows]} (canonical P); exact round trip in double.
Json camera_to_json(const Camera& c);
// camera_to_json plus "width" and "height": what parse_sized_camera reads (camera files,
// ibr-view's export, a state's views).
Json sized_camera_to_json(const Camera& c);

// Row-major JSON helpers shared with the importers.
glm::dmat3 mat3_from_rows(const std::vector<std::vector<double>>& rows);
glm::dmat4 mat4_from_rows(const std::vector<std::vector<double>>& rows);
Json rows_of(const glm::dmat3& m);
Json rows_of(const glm::dmat4& m);

}  // namespace ibr
