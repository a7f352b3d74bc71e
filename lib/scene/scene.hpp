// Scene manifests (docs/design.md §5.1): parsing, validation against the image headers, and loading
// a component's pixels on demand. A manifest is never modified by any tool.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "camera/camera.hpp"
#include "core/image.hpp"
#include "core/json_io.hpp"
#include "core/result.hpp"
#include "scene/fingerprint.hpp"
#include "warp/warp.hpp"

namespace ibr {

constexpr int kSceneVersion = 1;
constexpr std::size_t kMaxComponents = 4096;  // per manifest, and per state

// One reference image as the manifest describes it; no pixels.
struct ComponentInfo {
  std::string name;
  std::filesystem::path color_path;  // resolved against the manifest's folder
  std::filesystem::path depth_path;  // (a packed component: both are packed_path)
  DepthKind depth_kind = DepthKind::kZ;
  double depth_scale = 1.0;   // stored value * depth_scale = scene units
  std::string depth_channel;  // empty: the single or first channel
  // > 0: stored values >= depth_max, and +Inf, are sky: no ray hit, drawn as background at
  // infinity, never a surface (core/conventions.hpp, SKY); Blender's background is 1e10
  double depth_max = 0.0;
  DepthUncertainty uncertainty;  // "depth_uncertainty": {"sigma": [a, b, c], "step": s}
  Camera camera;              // sized from the color image's header
  bool skipped = false;       // loaded with `skip`: no file opened, camera unsized
  // A packed component (scene/pack.hpp): its OpenEXR file, and the identity --pack recorded
  // for it ("<bytes>:<16 hex XXH64>"), its fingerprint. Empty: color and depth files.
  std::filesystem::path packed_path;
  std::string packed_identity;
  bool packed() const { return !packed_path.empty(); }
};

// A manifest's "depth_uncertainty" of `u`: {"sigma": [a, b, c], "step": s}.
Json uncertainty_json(const DepthUncertainty& u);

struct Scene {
  std::filesystem::path manifest_path;
  SceneFingerprint fingerprint;  // load_scene: fingerprint_scene (scene/fingerprint.hpp)
  std::string name;
  std::string units;
  std::vector<ComponentInfo> components;
};

// Parses and validates a manifest: fields and types, unique component names, camera forms
// and their validity, that every referenced file opens as an image, that color and depth
// sizes agree and that a named depth channel exists. A component gives either "color" and
// "depth" (optionally "depth_channel") or "packed" and "packed_identity" (scene/pack.hpp);
// both or neither is an error naming the component. Reads image headers only, and none of
// the components named in `skip` (docs/design.md §7: what is not drawn is not read); those are
// marked `skipped` and their files are never opened. The fingerprint reads every other
// referenced file once (its bytes hashed; a few ms per megabyte), but packed files: their size
// is checked against packed_identity, which is taken as their fingerprint.
Result<Scene> load_scene(const std::filesystem::path& manifest,
                         const std::set<std::string>& skip = {});

// Same, from an already parsed document; `manifest` gives the folder paths resolve against.
Result<Scene> scene_from_json(const Json& j, const std::filesystem::path& manifest,
                              const std::set<std::string>& skip = {});

// A component's pixels.
struct ComponentData {
  Image color;      // linear RGB
  Image depth;      // 1 channel, scene units as stored * depth_scale; no-data pixels keep
                    // their stored value (use disparity to test validity)
  Image disparity;  // 1 channel; 0 = no data (warp/warp.hpp)
  std::size_t valid_pixels = 0;         // disparity > 0: drawn (sky included)
  std::size_t sky_pixels = 0;           // of those, sky (is_sky)
  double depth_min = 0, depth_max = 0;  // over valid pixels but sky, scene units
};

// Reads color and depth (or the packed file: the same data, bit for bit), checks sizes against
// the header, computes disparity; refuses a depth image with no valid pixel. Only some tiles or
// no color: load_component_parts (scene/pack.hpp).
Result<ComponentData> load_component(const ComponentInfo& info);

// load_component for several components at once: their color and depth files are decoded in
// parallel on up to `threads` threads (0: the hardware's), since decoding dominates a load.
// Entry k is what load_component(*infos[k]) returns; the same data whatever the thread count.
// Without `keep_depth`, ComponentData::depth is left empty (its disparity is computed over it).
std::vector<Result<ComponentData>> load_components(std::span<const ComponentInfo* const> infos,
                                                   int threads = 0, bool keep_depth = true);

// Reads a depth file: any image OpenImageIO reads (channel by name or the first), or a COLMAP
// dense depth map (*.bin: "W&H&C&" header then float32 rows). Raw stored values. Without a
// named channel, an image whose first three channels differ somewhere (a color image) is
// refused.
Result<Image> read_depth_file(const std::filesystem::path& path, const std::string& channel);

// "fnv1a64:<16 hex digits>": the FNV-1a 64-bit hash of a manifest's bytes (the fingerprint
// states recorded before content fingerprints; SceneFingerprint::legacy).
std::string fingerprint_of(std::string_view bytes);

// Writes a manifest document atomically (deterministic bytes).
Status write_manifest(const std::filesystem::path& path, const Json& manifest);

}  // namespace ibr
