// Whole objects from a selection (ibr-cut --whole; docs/design.md §6.3, "Whole objects"): the
// hits of a selection seed an object, which grows over each reference's pixels where the
// surface goes on and is carried between references where their depths agree, so that one
// selection in one view takes the object from every reference, its back included.
//   Region growing over the pixel graph of range images (Besl & Jain, "Segmentation through
//   variable-order surface fitting", PAMI 1988; Hoover et al., "An experimental comparison of
//   range image segmentation algorithms", PAMI 1996), bounded by depth and color edges; the
//   references are tied together by the depth agreement of multi-view fusion (Merrell et al.
//   2007, as scene/depth_fusion.hpp).
// The steps (each monotone: the result is their fixed point, whatever the threads):
//   - seeds: the selection's hits (edit/take.hpp says which);
//   - grow: from core pixel to core pixel of a reference (a core pixel's 8 neighbours are all
//     within kGrowColorGap of its color: mixed outline pixels are not, so no chain of them
//     bridges a plate and its table), 4-neighbours whose edge is no skin by the render's own
//     test (render/mesh.hpp, thesis §4.7, with the declared depth noise taken off) and whose
//     colors are alike: what the render draws as one surface, the grow follows, and the color
//     edge where an object rests on its support bounds it;
//   - carry: the grown pixels (on a kCarryStride grid) seed the other references where they
//     land on a core pixel of the same depth and color;
//   - 3D links: pixels near the grown object in 3D, of its hue, join it (kLinkFraction);
//   - outline: mixed and silhouette pixels next to the object join the side their depth is
//     on, else the side of the nearest color (kOutlinePasses deep; the first pixel also where
//     its color is clearly the object's, kColorOutlinePasses).
// Pixels a guard view sees outside its selection are never taken (the user saw them and did
// not select them), nor are pixels beyond `limit` of the seeds.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "camera/camera.hpp"
#include "core/image.hpp"
#include "core/thread_pool.hpp"
#include "edit/classify.hpp"
#include "raster/selection.hpp"

namespace ibr {

// Largest color difference of two neighbours of one surface (linear RGB): the larger of the
// largest |a - b| over RGB relative to the largest channel of a and b (at least 0.05), and
// kChromaWeight times the largest difference of their chromaticities rgb / (r + g + b) (the
// sums at least kChromaFloor). Shading and texture change less per pixel; the edge of a white
// plate on a wooden table changes 0.8.
constexpr double kGrowColorGap = 0.3;
constexpr double kChromaWeight = 3, kChromaFloor = 0.15;
// The measure of kGrowColorGap: of the first three channels of two linear RGB(A) colors.
double color_gap(const float* a, const float* b);
// Its chromaticity term alone: what shading leaves alike (two faces of one chair, one lit).
double chroma_gap(const float* a, const float* b);
// A pixel carried into another reference must have its color there within this (the
// photometric test of scene/depth_fusion.hpp's kFusionColorGap, relative as above).
constexpr double kCarryColorGap = 0.35;
// Of a grow's pixels, those on a grid of this step are carried to the other references.
constexpr int kCarryStride = 3;
// Display pixels within this distance of a guard view's selection are not guarded: a
// reference's pixel lands up to half a pixel off, and the selection's outline is drawn by hand.
constexpr int kGuardMargin = 2;
// How deep the outline a grow leaves (mixed pixels, highlights, silhouettes) joins the object:
// pixels.
constexpr int kOutlinePasses = 8;
// Of those, the first passes in which a pixel of the object's color (within kGrowColorGap, and
// under half the gap to every pixel outside) joins whatever its depth: a silhouette pixel whose
// depth is the background's (blended, or filled by fusion). 1: the silhouette pixel alone,
// since deeper a color alone would lead a chain into a neighbour of the object's color (5-view
// room: the cup left 0.61% -> 0.31%, chair2 0.83% -> 0.70%; 64 views: the plate 1.33% ->
// 1.14%; other pixels the same).
constexpr int kColorOutlinePasses = 1;
// With a display selection, pixels that land in it at most this fraction of the view's depth
// behind the surface it shows, and have its hue there, seed too (edit/take.hpp): the back of
// a chair's backrest, never seen with its front by any reference, is carried by nothing else.
constexpr double kWholeBehind = 0.15;
// 3D links (edit/grow.cpp, link_3d): pixels in the cells next to the grown object's, of its hue,
// join it; cells of this fraction of the seeds' box's largest side, kLinkHues hues kept per
// cell; at most kLinkRounds times.
// 0.1: a chair's back leg that ref0 of the 5-view room sees only below the seat, 8-10 cm from
// any grown pixel, joins (chair2 left 2.2% -> 0.83% there; 0.07 left it; every other figure of
// tests/unit/test_cut_whole.cpp the same at 5 and 64 views).
constexpr double kLinkFraction = 0.1;
constexpr std::size_t kLinkHues = 4;
constexpr int kLinkRounds = 2;
// A surface of the selecting view seeds only when at least this fraction of its pixels is
// selected (edit/take.cpp, held_surfaces): what the selection holds, not what it grazes.
constexpr double kHeldFraction = 0.5;
// ... and when its mean depth is at most this fraction behind the largest such surface's.
constexpr double kHeldDepthReach = 0.2;
// Rounds of grow-then-carry at most (each carries what the round before grew).
constexpr int kMaxGrowRounds = 16;

// A view a selection was drawn in: pixels of the active layer it shows (within the hit
// tolerance of its z-buffer) outside `selection` grown by kGuardMargin are never taken.
struct GuardView {
  Camera camera;
  Image zbuffer;        // z per pixel of `camera` (0: nothing, >= kSkyZ: the sky)
  Selection selection;  // camera size
};

struct GrowOptions {
  double tolerance = kDefaultTolerance;  // as classify's: depth agreement when carrying
  // Scene units the object may reach beyond the box of its seeds; < 0: the box's largest side.
  double limit = -1;
};

struct GrowStats {
  std::uint64_t seeds = 0;              // hits that seed (all 4 neighbours hit too)
  std::uint64_t grown = 0;              // pixels added to the hits
  std::uint64_t carried = 0;            // of them, seeded from another reference or a 3D link
  std::uint64_t rounds = 0;             // of grow-then-carry
  std::uint64_t references = 0;         // references that may see the object (grown over)
};

// Grows `hits` (classify's, or reference masks', for the active layer of `state`) to whole
// objects, in place: masks and count. Per sublayer of the active layer: the seeds are the
// pixels of `seeds` (hits' shape: [sublayer][component], empty: none) whose 4 neighbours are
// seeds too, and core pixels. The references grown over are the components drawn by the state
// (list.drawn) and on in the sublayer whose camera sees the seeds' box grown by the limit; their
// pixels are `data`'s (per state component; null: the draw list's, else read here, color and
// depth), and the colors they show `colors`'s (the paint over them; null: data's own colors;
// paint on what is read here is not applied). Deterministic: the result is a fixed point of
// monotone steps, the same whatever the threads and their order.
Result<GrowStats> grow_whole(ThreadPool& pool, const State& state, const DrawList& list,
                             std::span<const GuardView> guards, const GrowOptions& options,
                             const std::vector<std::vector<Mask>>& seeds,
                             std::vector<const ComponentData*> data,
                             std::vector<const Image*> colors, Hits& hits);

}  // namespace ibr
