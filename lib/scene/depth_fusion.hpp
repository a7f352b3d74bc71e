// Multi-view depth consistency (docs/design.md §3, "Captured depth"): the references of a
// captured scene test each other's depth within their uncertainty (DepthUncertainty,
// warp/warp.hpp), as multi-view stereo fusion does:
//   P. Merrell et al., "Real-Time Visibility-Based Fusion of Depth Maps", ICCV 2007 (a point
//   another view sees through is a free-space violation);
//   J. L. Schönberger et al., "Pixelwise View Selection for Unstructured Multi-View Stereo",
//   ECCV 2016 (COLMAP's fusion: a point is kept where other views agree with it).
// Per reference pixel with depth (not sky), its 3D point is projected into its neighbouring
// references. There, the 2 x 2 pixels around the projection whose depth lies within
// kFusionSigmas of the two depths' combined sigma agree: where their color is the point's too
// (kFusionColorGap), the view supports the point and adds their bilinear mean depth along the
// pixel's ray (weight 1 / sigma²); another color is another surface within the noise (a
// plate's rim over the table behind it), which says nothing. When the point lies in front
// of all of them by more than that (or they are sky), the view sees through it: a violation.
// Behind them, the point is occluded there and the view says nothing. A pixel with more
// violations than supports (a flying pixel between two surfaces, an outlier) loses its depth;
// the others take the weighted mean of their own depth and their supports' (denoised).
// Then the holes (no depth: dropouts, edges, the dropped pixels) are filled front by front,
// kFusionFillFronts fronts, each hole pixel with at least 2 surface 8-neighbours taking the
// mean of those on the background side (within tolerance of the farthest), so a hole at a depth
// edge joins the surface behind rather than smearing the one in front, unless its color is
// nearer that of the front side's (then it is the front object's pixel: it takes the front
// side's depth, as a joint bilateral fill would); larger holes stay.
// Every output pixel reads only the inputs: the result does not depend on the thread count.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "camera/camera.hpp"
#include "core/image.hpp"
#include "core/result.hpp"
#include "core/thread_pool.hpp"
#include "scene/scene.hpp"
#include "warp/warp.hpp"

namespace ibr {

constexpr double kFusionSigmas = 2;   // agreement: within this many combined sigmas
constexpr int kFusionFillFronts = 2;  // holes filled up to this many pixels from a surface
// With colors, a view's agreeing pixels support a point only where their (bilinear mean)
// linear RGB lies within this distance of the point's own color.
constexpr double kFusionColorGap = 0.2;
// Each view is tested against at most this many others: those looking the same way (axes
// within 90 degrees), nearest eyes first (ties: lower index), so the work grows linearly with
// the reference count.
constexpr std::size_t kFusionNeighbours = 6;

// One reference: its camera (sized), its disparity map (1 channel, 1 / z-depth, 0 = no data,
// sky = kSkyDisparity; camera-sized) and its depth's uncertainty. Exact references (all zero)
// take part as evidence with a sigma of 1e-6 of their depth and keep their depth unchanged.
// `color` (linear RGB, camera-sized; may be null: no color test) is the supports' photometric
// test and guides the fill at depth edges.
struct FusionView {
  const Camera* camera = nullptr;
  const Image* disparity = nullptr;
  const Image* color = nullptr;
  DepthUncertainty uncertainty;
};

// What fuse_depths did, over every non-exact reference's pixels with depth (sky excluded).
struct FusionStats {
  std::size_t pixels = 0;     // tested
  std::size_t supported = 0;  // agreed with by at least one other view (denoised)
  std::size_t dropped = 0;    // more violations than supports: depth removed
  std::size_t filled = 0;     // holes given a depth by the fill (dropped ones included)
};

// The fused disparity map of each view, in the same order and sizes; an exact view's is its
// input, unchanged. Not in place. Work: per pixel, one projection into each neighbour.
std::vector<Image> fuse_depths(std::span<const FusionView> views, ThreadPool& pool,
                               FusionStats* stats = nullptr);

// fuse_depths over the components of `scene` (loaded with none skipped; their depth files or
// packed files are read): per component, its stored depth as read_depth_file returns it
// (before depth_scale; what --pack writes, scene/pack.hpp), fused where its uncertainty is
// not exact: sky keeps its stored value, a pixel with no depth is 0. `fused[k]`: component k
// was fused. Errors name the file.
struct SceneFusion {
  std::vector<Image> stored;
  std::vector<bool> fused;
  FusionStats stats;
};
Result<SceneFusion> fuse_scene_depths(const Scene& scene, ThreadPool& pool);

}  // namespace ibr
