// Estimating a reference's depth uncertainty from its depth alone (DepthUncertainty,
// warp/warp.hpp): where the surface is smooth, what a plane does not explain is noise. On a
// plane, disparity (1 / z, canonical P) is affine in the pixel coordinates, so in each
// non-overlapping 3 x 3 window of valid pixels whose depths lie within 5% of each other (no
// edge, no flying pixel) a least-squares plane in disparity leaves residuals of the noise
// alone: their RMS r over the window's 6 degrees of freedom, times z², is the window's
// sigma(z) (first order: dz = dd z²). The windows' sigmas are binned by depth and their bins'
// medians fitted with sigma = b z (multi-view stereo, time of flight) or c z² (structured
// light), whichever slope log sigma / log z is nearer; the median of a chi distribution of 6
// degrees of freedom is 0.944 of its sigma, which is corrected for. Curved surfaces add their
// curvature to the residuals (a slight overestimate); quantization steps are not estimated.
#pragma once

#include <filesystem>

#include "core/image.hpp"
#include "core/json_io.hpp"
#include "core/result.hpp"
#include "warp/warp.hpp"

namespace ibr {

// The estimate of `disparity` (1 channel, 1 / z-depth, 0 = no data): exact (all zero) where
// fewer than 50 smooth windows are found or their noise is below 1e-5 of their depth.
DepthUncertainty estimate_depth_uncertainty(const Image& disparity);

// Sets "depth_uncertainty" on the components of `manifest` (a manifest document whose paths
// resolve against `manifest_path`'s folder, as the importers return it, its sky declared) that
// declare none and whose depth shows noise (estimate_depth_uncertainty; reads every such
// depth file). Returns how many it set. Errors: the manifest's, or a depth file that does not
// read.
Result<int> declare_depth_noise(Json& manifest, const std::filesystem::path& manifest_path);

}  // namespace ibr
