// The edit state (docs/design.md §5.2; layout in docs/state.md): what every editing tool reads and
// writes. One self-contained JSON document: the scenes it was made from (with fingerprints),
// the components in use, layers -> sublayers -> per-component masks and a world_from_object
// transform, display views, the active layer and view, the clipboard and render settings.
// Its size grows with the edits, not with the pixel count (masks are run-length encoded,
// state/mask.hpp), and the same state always serializes to the same bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "core/json_io.hpp"
#include "core/render_mode.hpp"
#include "core/result.hpp"
#include "scene/scene.hpp"
#include "state/mask.hpp"
#include "state/paint.hpp"

namespace ibr {

// Version 2 added sublayers' "surface" (state/surface.hpp, ibr-fill). A state is written as
// version 1 unless it holds one, so older tools still read every state they can draw, and both
// versions are read.
constexpr int kStateVersion = 2;
constexpr int kOldestStateVersion = 1;
// What a state may hold (and kMaxComponents, scene/scene.hpp): beyond these counts a file is
// refused, so a hostile one cannot make a tool allocate per component x sublayer without bound.
constexpr std::size_t kMaxLayers = 65536;

// In memory a scene's path is usable from the working directory; in the file it is relative
// to the state file's folder (to the working directory for standard input and output), so a
// folder holding a state and its scenes can move as a whole.
struct SceneRef {
  std::string path;
  SceneFingerprint fingerprint;  // Scene::fingerprint
};

struct ComponentRef {
  std::uint32_t scene = 0;  // index into State::scenes
  std::string name;         // unique in the state: the masks' key
  std::string component;    // its name in its scene's manifest (= name in the base scene)
  int width = 0, height = 0;
};

struct Sublayer {
  glm::dmat4 world_from_object{1.0};
  std::vector<std::string> masks;  // encoded (state/mask.hpp), one per State::components
  // Paint colors (state/paint.hpp, encoded) by component index, only for painted components.
  std::map<std::uint32_t, std::string> paint;
  // Disparities and colors the pixels draw with instead of their reference's
  // (state/surface.hpp, encoded) by component index, only for components that have them (what
  // ibr-fill made).
  std::map<std::uint32_t, std::string> surface;
};

struct Layer {
  std::string name;
  std::vector<Sublayer> sublayers;
};

struct DisplayView {
  std::string name;
  Camera camera;  // with its width and height
};

struct Clipboard {
  std::uint32_t source_layer = 0;  // the layer the sublayers were cut or copied from
  std::vector<Sublayer> sublayers;
};

struct StateRender {
  RenderMode mode = RenderMode::kTriangle;  // JSON: "point" | "line" | "triangle"
  double skin_threshold = 0.98;
  std::vector<std::string> disabled;  // component names
  bool dim_inactive = false, show_only_active = false;
};

struct State {
  std::vector<SceneRef> scenes;  // [0]: the base scene
  std::vector<ComponentRef> components;
  std::vector<Layer> layers;
  std::uint32_t active_layer = 0;
  std::vector<DisplayView> views;
  std::string active_view = "main";
  std::optional<Clipboard> clipboard;
  StateRender render;
};

// The state a tool starts from without --state: one layer "layer0" with every valid pixel of
// every component on, identity transform, one display view "main" = component 0's camera and
// size, no clipboard, default render settings.
State initial_state(const Scene& scene);

// `folder`: where the scene paths are written relative to (the output's folder; "" = the
// working directory).
Json state_to_json(const State& state, const std::filesystem::path& folder = {});

// Parses a state without its scenes: version, fields and types, then check_state
// (state/check.hpp: names, sizes, masks decoded to check their run lengths, indices, views
// and settings). Scene
// paths are resolved against `folder` (the state file's folder; "" = the working directory).
Result<State> parse_state(const Json& j, const std::string& source,
                          const std::filesystem::path& folder);

// Checks a parsed state against its scenes, loaded (`scenes[k]` for `state.scenes[k]`): the
// fingerprints (a state made from another scene, or from a scene since changed, is refused
// naming both and what differs: a field, a component, a file), that every component exists
// in its scene and has its size (unless skipped). Sets scenes[k]'s path in the state to the
// loaded manifest's and its fingerprint to the scene's (merge_fingerprints: a state written
// before content fingerprints is upgraded).
Status check_state_scenes(State& state, std::span<const Scene> scenes, const std::string& source);

// parse_state + check_state_scenes for a state of one scene (no imports).
Result<State> state_from_json(const Json& j, const std::string& source, const Scene& base);

// Reads ("-" = standard input) and checks a state of one scene; writes one atomically
// ("-" = stdout; scene paths relative to the output's folder) after check_state: an invalid
// state is an error ("not writing an invalid state: <check_state's error>") and nothing is
// written.
Result<State> read_state(const std::filesystem::path& path, const Scene& base);
Status write_state(const std::filesystem::path& path, const State& state);

// The component names of scene `scene` that no layer or clipboard sublayer has on, or that are
// disabled: what a tool never needs to open (docs/design.md §7).
std::set<std::string> unused_components(const State& state, std::uint32_t scene,
                                        const std::set<std::string>& disabled);

// A summary for ibr-info: the scenes (path, how many components each gives), layers with their
// sublayers' on-pixel (and painted-pixel) counts per component, the clipboard likewise, views, the
// active layer and view, render settings.
Json describe_state(const State& state);
std::string format_state(const Json& description);

// The display view named `name`, or the active one when `name` is empty.
Result<const DisplayView*> find_view(const State& state, const std::string& name);

}  // namespace ibr
