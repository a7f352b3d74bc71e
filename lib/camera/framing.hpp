// Display cameras framed from another camera: resized to a new image size, and the region a
// magnifier shows (thesis §3.10). Pixels in the frame of core/conventions.hpp.
#pragma once

#include "camera/camera.hpp"
#include "core/result.hpp"

namespace ibr {

// The display camera for `width` x `height` from `camera`: same eye, axis and horizontal
// field of view, centered. Error: a size not positive.
Result<Camera> resized(const Camera& camera, int width, int height);
// The same where one of the sizes may be 0: that one follows the camera's aspect (rounded,
// at least 1); both 0: the camera as it is.
Result<Camera> resized_keeping_aspect(const Camera& camera, int width, int height);

// The camera of thesis §3.10's magnifier: the region of `display` centered on display pixel
// (x, y), zoomed `zoom` times, at `width` x `height`. Errors (the caller names its options):
// zoom not positive and finite ("zoom must be positive"), (x, y) outside [0, width] x
// [0, height] of `display` ("500,500 is outside the 160x120 display").
Result<Camera> magnified(const Camera& display, double x, double y, double zoom, int width,
                         int height);

}  // namespace ibr
