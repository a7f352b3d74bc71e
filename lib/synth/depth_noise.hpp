// Captured depth, simulated (ibr-synth --depth-noise): what RGB-D sensors and multi-view
// stereo do to an exact depth map, so the tests, examples and accuracy benchmarks have noisy
// captures whose ground truth is known. Axial noise growing with distance (sigma(z) of
// warp/warp.hpp's DepthUncertainty, Gaussian, along the pixel's ray), quantized steps, flying
// pixels at depth edges (a mix of the two sides, as a sensor's footprint straddling an edge
// measures) and holes there and elsewhere (no depth: 0). Models after K. Khoshelham and
// S. O. Elberink, "Accuracy and Resolution of Kinect Depth Data", Sensors 12(2), 2012
// (structured light, sigma = 1.425e-3 z² m) and the 0.2-0.3% of depth of good multi-view
// stereo. Every random number is a hash of (seed, view, pixel, draw), so the bytes do not
// depend on the thread count, the order of work or the standard library.
#pragma once

#include <cstdint>
#include <string_view>

#include "camera/camera.hpp"
#include "core/image.hpp"
#include "core/result.hpp"
#include "warp/warp.hpp"

namespace ibr::synth {

struct DepthNoise {
  DepthUncertainty model;  // sigma(z) in scene units, and the quantization step
  double flying = 0;       // of the depth-edge pixels, the fraction mixed with the other side
  double edge_holes = 0;   // of the depth-edge pixels, the fraction with no depth
  double dropout = 0;      // of all pixels with depth, the fraction with none
  std::uint64_t seed = 1;
  bool none() const { return model.exact() && flying == 0 && edge_holes == 0 && dropout == 0; }
};

// A relative jump of more than this between 4-neighbours' z-depths is a depth edge.
constexpr double kDepthEdgeJump = 0.05;

// "none"; "mvs" (sigma 0.25% of z; 30% of edge pixels flying, 30% holes; 0.5% dropout);
// "kinect" (sigma 1.5e-3 z² in metres, 1 mm steps; 50% flying, 50% holes at edges; 1%
// dropout); or "a,b,c" (sigma = a + b z + c z², the mvs edges and dropout). Errors name the
// value.
Result<DepthNoise> parse_depth_noise(std::string_view spec);

// `depth` (1 channel: stored values of `kind`, scene units, 0 or less = no data, seen by
// `camera`, sized alike) degraded by `noise`; view `view` draws its own random numbers. Not in
// place. Depth edges are taken from the exact depth, before any noise.
Image noisy_depth(const Image& depth, const Camera& camera, DepthKind kind, const DepthNoise& noise,
                  std::uint32_t view);

}  // namespace ibr::synth
