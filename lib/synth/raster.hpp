// Ground truth: the synthetic scene's mesh rasterized by the same GL code path as the
// renderer (gl/), one sample per pixel center, for reference images and for any camera.
#pragma once

#include <cstdint>
#include <vector>

#include "camera/camera.hpp"
#include "core/image.hpp"
#include "gl/context.hpp"
#include "synth/synth.hpp"

namespace ibr::synth {

struct Raster {
  Image color;   // linear RGB, background color where nothing is hit
  Image z;       // display z, 0 where nothing is hit
  Image object;  // object id as float (0 = background)
};

// Rasterizes `scene` seen by `camera`. The GL context must be current.
Result<Raster> rasterize(const Scene& scene, const Camera& camera, gl::Context& context);

// Depth image of `kind` from a raster's z: range = z * |P (x, y, 1)| at each pixel center.
Image depth_of(const Raster& r, const Camera& camera, DepthKind kind);

}  // namespace ibr::synth
