// Camera motions: the camera tool's moves of a display view (thesis §3.7, docs/design.md §6.5) and the
// hand tool's world motions built in a camera's axes (thesis §3.12). Motions are in the
// camera's own axes (camera_axes: +x right, +y down, +z forward); world units and degrees.
#pragma once

#include <glm/glm.hpp>
#include <span>

#include "camera/camera.hpp"
#include "core/result.hpp"

namespace ibr {

// The camera's axes in world space, orthonormal: +x right (du), +y down (dv), +z forward (axis).
glm::dmat3 camera_axes(const Camera& camera);

// The hand tool's motions, in world space. translate: t in the camera's axes, scene units.
// rotate: about the camera's x, y or z axis through `pivot`, degrees. scale: uniformly about
// `pivot` (thesis §3.12 scales about the display eye, so that view looks unchanged).
glm::dmat4 translation_in_camera(const Camera& camera, const glm::dvec3& t);
// The rotation by `degrees` (right-handed) about the line through `pivot` along `axis`
// (any length but 0).
glm::dmat4 rotation_about(const glm::dvec3& axis, double degrees, const glm::dvec3& pivot);
glm::dmat4 rotation_in_camera(const Camera& camera, char axis, double degrees,
                              const glm::dvec3& pivot);
// A capture's up (unit): the direction most perpendicular to its cameras' x axes (upright
// cameras have horizontal x axes, pitched or not), on the side of their image-up (-y of
// camera_axes); the zero vector when their image-ups disagree too much for a mean to mean
// anything (its length under half the count). Cameras that all share one x axis give their
// mean image-up across it.
glm::dvec3 up_of_cameras(std::span<const Camera> cameras);
glm::dmat4 scaling_about(double factor, const glm::dvec3& pivot);

// Applies a rigid world motion to a camera: eye' = M eye, P' = R P (R the rotation of M).
Camera moved_camera(const Camera& camera, const glm::dmat4& world_motion);

Camera panned(const Camera& c, double dx, double dy);  // eye += dx x + dy y
Camera dollied(const Camera& c, double d);             // eye += d z
// Rotates the camera about `pivot`: azimuth about its y axis, then elevation about its x axis.
Camera orbited(const Camera& c, double azimuth_deg, double elevation_deg, const glm::dvec3& pivot);
Camera spun(const Camera& c, double degrees);     // about its y axis, through the eye
Camera twisted(const Camera& c, double degrees);  // about its z axis, through the eye
// Turns the camera to look at `target` (which must differ from the eye), keeping its y axis as
// close to the old one as possible; the intrinsics (P's shape) do not change.
Result<Camera> looking_at(const Camera& c, const glm::dvec3& target);

}  // namespace ibr
