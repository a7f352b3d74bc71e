// Packed scenes (docs/design.md §5.1, §7): `ibr-scene --pack` writes a copy of a scene whose
// components each are one OpenEXR multi-part file, so that a load reads at memory speed and
// reads only what it needs. NAME.exr holds three tiled parts, uncompressed, 32-bit float:
//   "image"   32 x 32 tiles (kBoundsTile), channels R, G, B = the linear color as
//             read_color_image returns it, Z = the stored depth as read_depth_file returns it
//             (before depth_scale; depth_kind, depth_scale and depth_max stay in the manifest);
//   "proxy"   one tile, channel D = DepthProxy::coarse (scene/proxy.hpp);
//   "bounds"  one tile, channels Dmin, Dmax = DepthProxy::bounds (disparity_min and _max are
//             those of its tiles).
// The packed manifest is the source's with, per component, "packed": "NAME.exr" and
// "packed_identity": "<bytes>:<16 hex XXH64>" (the file's identity as --pack wrote it) in
// place of color, depth and depth_channel. A packed scene is an immutable product of --pack:
// load_scene checks each file's size, not its bytes, and takes packed_identity as the file's
// fingerprint. A packed component loads bit-identical to its source component, so every tool
// gives the same bytes from either, but for a component with declared depth noise, whose
// depth --pack fuses by default (PackDepth).
#pragma once

#include <filesystem>

#include "core/json_io.hpp"
#include "core/result.hpp"
#include "scene/depth_fusion.hpp"
#include "scene/proxy.hpp"
#include "scene/scene.hpp"

namespace ibr {

// The depth proxy of a component. Packed: reads the proxy and bounds parts only (a few KB);
// unpacked: reads the depth file, computes its disparity map and make_proxy of it. Equal
// results for a packed component and its source.
Result<DepthProxy> load_proxy(const ComponentInfo& info);

// What load_component_parts reads of a component.
struct ComponentParts {
  bool color = true;               // false: ComponentData::color is empty (0 x 0)
  const TileSet* tiles = nullptr;  // per bounds tile (kBoundsTile); null or empty: every tile
};

// A component's pixels, only the parts asked for: depth always, color when asked, and only the
// pixels of the wanted tiles. Pixels of the other tiles have depth 0 and disparity 0 (color 0);
// valid_pixels, depth_min and depth_max count the loaded pixels. A packed component reads only
// those channels and tiles; an unpacked one decodes its files whole and zeroes the rest, so both
// give the same data. Every tile loaded: load_component's refusal of a depth with no valid
// pixel; a tile subset is never refused for that. A tile set of another size than
// tiles_x * tiles_y (ceil(size / 32)) is an error.
Result<ComponentData> load_component_parts(const ComponentInfo& info, const ComponentParts& parts);

// A component's color alone (linear RGB, as read_color_image): the contact and mask sheets.
Result<Image> load_component_color(const ComponentInfo& info);

// What pack_scene did.
struct PackStats {
  std::size_t components = 0;
  std::uintmax_t bytes = 0;  // all packed files together
  FusionStats fusion;        // PackDepth::kFused: what fuse_depths did (all zero: nothing)
};

// The depth --pack writes: kFused (the default) fuses the depth of the components whose
// depth_uncertainty is not exact (scene/depth_fusion.hpp) and packs that, so a captured scene
// is cleaned once, where it is packed; exact components, and every component with kStored,
// pack their stored depth bit for bit.
enum class PackDepth { kFused, kStored };

// Packs `scene` (loaded with no component skipped; `manifest` its parsed document), its depth
// as `depth` says, into the folder `dir`, which must not exist or be empty: a folder beside it is
// written first and renamed to `dir` at the end, so `dir` is complete or absent. Components are
// packed in parallel on up to `threads` threads (0: the hardware's); the same bytes whatever the
// count. The source is only read.
Result<PackStats> pack_scene(const Scene& scene, const Json& manifest,
                             const std::filesystem::path& dir, int threads = 0,
                             PackDepth depth = PackDepth::kFused);

}  // namespace ibr
