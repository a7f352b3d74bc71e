// The camera tool (thesis §3.7, DESIGN §6.5): moves one display view. Motions are in the
// view's own camera axes (edit/layers.hpp camera_axes: +x right, +y down, +z forward).
#pragma once

#include <glm/glm.hpp>

#include "camera/camera.hpp"
#include "core/result.hpp"

namespace ibr {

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
