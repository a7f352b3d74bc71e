// Rendering reference images from any display camera (thesis §4.5-4.7, §5.3.5; docs/design.md
// §6.1): every on-pixel of every drawn component is warped (warp/warp.hpp) into the display and
// drawn as a point, as the edges of its pixel-quad triangles (line mode) or as those
// triangles with interpolated colors (triangle mode), with a z-buffer.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "core/image.hpp"
#include "core/render_mode.hpp"
#include "core/result.hpp"
#include "scene/scene.hpp"

namespace ibr {

enum class BlendMode { kZBuffer, kWeighted };

// Hole filling after the render (render/post.hpp: fill_holes, from the background side):
// none; the holes within kFillNearFraction of the display's larger side from a covered pixel
// (cracks and disocclusions, ibr-render's default), so what no reference came near stays a
// hole; or every hole. Filled pixels keep the ids of a hole (~0): the component, source and
// layer AOVs tell what was filled from what a reference saw.
enum class HoleFill { kNone, kNear, kAll };
constexpr double kFillNearFraction = 0.01;

// Skin test (thesis §4.7): a quad is dropped when an edge from its anchor pixel's 3D point
// makes |cos| > threshold with the anchor's reference ray. 1 keeps every quad.
constexpr double kDefaultSkinThreshold = 0.98;
// Captured depth (DepthUncertainty, warp/warp.hpp): the part of an edge along the anchor's ray
// within this many standard deviations of the two pixels' depth noise is not taken for a
// skin, so noise on a surface does not make holes while real depth edges still do.
constexpr double kSkinNoiseSigmas = 3;
// Captured depth, line and triangle modes: two references' surfaces within this many of their
// combined sigmas (sqrt(2) sigma(z)) are one surface. The z-test prefers, among them, the
// reference whose ray is nearest the display's: each fragment's depth is tested as
// z (1 + tau theta / (theta + kPreferAngle)), tau the band relative to z and theta the angle
// between the two rays, so a reference's own view shows that reference and a nearer surface
// beyond the band still wins; the weighted blend blends what lies within the band (or within
// kBlendAgreement, the larger). Exact depth: tau = 0, the plain z-test.
constexpr double kAgreeSigmas = 3;
constexpr double kPreferAngle = 0.1;  // radians

// Color factor of inactive layers when the state asks to dim them (thesis §3.5).
constexpr float kDimFactor = 0.35f;

struct Aovs {
  bool z = false, component = false, source = false, layer = false;
  bool ids() const { return component || source || layer; }
};

struct RenderSettings {
  RenderMode mode = RenderMode::kTriangle;
  double skin_threshold = kDefaultSkinThreshold;
  int point_size = 1;   // point mode: square splat of N x N display pixels
  int supersample = 1;  // render at N x the size, box-filter down
  BlendMode blend = BlendMode::kZBuffer;
  HoleFill fill_holes = HoleFill::kNone;  // background-side fill of the holes after rendering
  bool shade_components = false;  // one hue per component (thesis §3.4)
  Aovs aovs;
  bool keep_meshes = false;  // line/triangle: return each item's culled mesh (RenderResult)
  // (Culling and merging, which save work and change no surface, are not settings:
  // render/render_shortcuts.hpp turns them off for benchmarks and tests.)
  // Z-buffer triangle mode: a reference's triangles on what a reference nearer the display
  // draws too are left out (render/prune.hpp). Changes
  // which reference's sample of a surface shows, not which surface (docs/design.md §6.1,
  // measured); off to draw every reference whole.
  bool prune = true;
};

// One thing to draw: a component's pixels, an optional on/off mask (1 byte per reference
// pixel, nonzero = on; null = every valid pixel) and the sublayer transform.
struct DrawItem {
  std::uint32_t component = 0;  // index in the state's components (AOV "component", hue)
  const ComponentInfo* info = nullptr;
  const ComponentData* data = nullptr;
  const std::vector<std::uint8_t>* mask = nullptr;
  glm::dmat4 world_from_object{1.0};
  std::uint32_t layer = 0;          // AOV "layer"
  int row_begin = 0, row_end = -1;  // line/triangle: draw only these pixel rows (-1: all)
  float dim = 1.f;                  // color factor (dimmed inactive layers: kDimFactor)
  const Image* color = nullptr;     // the colors to draw (paint applied); null: data->color
  const Image& colors() const { return color ? *color : data->color; }
  // Content keys (render/content_key.hpp: key_item): of what its topology is made from (the
  // reference's disparity and camera, the mask), and of the colors drawn. The caches key by
  // them and the component index, never by address. 0: not keyed (render() keys it).
  std::uint64_t geometry_key = 0, color_key = 0;
};

// One item's mesh for one view (render/mesh.hpp: build_mesh).
struct ItemMesh {
  std::vector<std::uint32_t> triangles;  // reference pixel indices, 3 per triangle
  std::vector<std::uint32_t> points;     // reference pixel indices
};

struct RenderStats {
  std::uint64_t points_drawn = 0;      // points splatted (point mode) or drawn besides triangles
  std::uint64_t triangles_built = 0;   // line/triangle mode: quads' triangles considered
  std::uint64_t triangles_drawn = 0;   // submitted to the rasterizer
  std::uint64_t triangles_skin = 0;    // dropped by the skin test
  std::uint64_t triangles_culled = 0;  // covering no display pixel center (never drawn)
  std::uint64_t triangles_pruned = 0;  // on what a nearer reference draws (settings.prune)
  std::uint64_t seams_drawn = 0;       // of triangles_drawn: merged blocks' seams (mesh.hpp)
  std::uint64_t quads_merged = 0;      // triangle mode: kept quads drawn in merged blocks
  std::uint64_t aov_readbacks = 0;     // GL attachments read back for asked AOVs (Z, ids)
  std::uint64_t cache_loads = 0;       // topologies, covers read from --cache (disk_cache.hpp)
  double ms_mesh = 0, ms_raster = 0, ms_readback = 0, ms_post = 0;
};

struct RenderResult {
  Image color;  // RGBA linear, alpha 0 in holes, display size
  Image z;      // display z, 0 in holes (only with aovs.z)
  // 4 per pixel: component, source (reference pixel index: the splatted pixel, or in line and
  // triangle modes the pixel nearest to the fragment's reference position), layer, triangle
  // (index into meshes[item].triangles / 3 in line/triangle mode; ~0 for points); ~0 in holes.
  std::vector<std::uint32_t> ids;
  // With settings.keep_meshes, one per item: the triangles drawn (merged blocks' triangles
  // name block corners) and the lone points, in reference pixel indices.
  std::vector<ItemMesh> meshes;
  RenderStats stats;
};

class RenderContext;  // render/render_context.hpp

// Renders `items` seen by `display` (its width x height) in `ctx`: its pool runs the CPU's
// work, and what does not depend on the display (the items' topologies, pruning covers, GL
// objects) is made once for all renders in it that draw the same items (by content). Line
// and triangle modes draw on ctx's GL context (made on the first such render); point mode
// runs on the CPU and makes none. Items not keyed yet (DrawItem::geometry_key) are keyed here.
Result<RenderResult> render(RenderContext& ctx, const std::vector<DrawItem>& items,
                            const Camera& display, const RenderSettings& settings);

}  // namespace ibr
