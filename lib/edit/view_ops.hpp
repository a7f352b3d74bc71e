// The operations of ibr-view on the display views of a state (thesis §3.7, docs/design.md §6.5):
// addressing a view by name or index, adding, removing and activating views, moving one with
// the camera tool (camera/motion.hpp), and the list as text or JSON. Every function changes
// `state` in place only when it succeeds.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "camera/camera_path.hpp"
#include "core/json_io.hpp"
#include "core/result.hpp"
#include "render/render_context.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr {

// The index of the view `which` names: an index (all digits, 0-based) or a name; "" = the
// active view. An unknown name or an index out of range is an error listing the views.
Result<std::size_t> find_view_index(const State& state, const std::string& which);
// The same view itself (a pointer into state.views).
Result<const DisplayView*> find_view_by(const State& state, const std::string& which);

// The state component (a reference) `which` names: its name, or its index (all digits,
// 0-based, in the state's component order); unknown names and indices are errors listing them.
Result<std::size_t> find_reference(const State& state, const std::string& which);
// The view from reference `which` (--from-ref): named after it, with its camera and size, so a
// selection can be drawn on its own pixels. `scenes` as for load_draw_list.
Result<DisplayView> reference_view(std::span<const Scene> scenes, const State& state,
                                   const std::string& which);
// The view a tool works in: reference `from_ref`'s own (reference_view) when not empty, else
// view `view` of the state (find_view_by; "" = the active one); a copy.
Result<DisplayView> view_or_reference(std::span<const Scene> scenes, const State& state,
                                      const std::string& view, const std::string& from_ref);

// View names are nonempty, not all digits (they would read as indices) and unique.
Status check_view_name(const State& state, const std::string& name);

// Appends the view {name, camera} (check_view_name); the active view does not change.
Status add_view(State& state, const std::string& name, const Camera& camera);
// Removes view `which` (name or index, not ""); the only view cannot go. When it was the
// active one, the first remaining view becomes active.
Status remove_view(State& state, const std::string& which);
// Makes view `which` (name or index, not "") the active one.
Status activate_view(State& state, const std::string& which);

// One camera-tool motion of a view. Numbers are scene units and degrees, in the view's own
// camera axes (camera/motion.hpp).
enum class ViewMotion { kPan, kDolly, kOrbit, kSpin, kTwist, kLookAt, kReset };
struct ViewMove {
  ViewMotion motion = ViewMotion::kPan;
  std::vector<double> numbers;      // pan dx,dy; dolly d; orbit az,el; spin, twist deg; look-at xyz
  std::optional<glm::dvec3> pivot;  // orbit: default the scene point at the view's center
};
// Moves view `which` ("" = the active one) of `state`. Orbit's default pivot is the scene point
// at the view's center pixel, at the depth a point-mode render shows there (the median depth
// of the view when the center is a hole); reset goes back to the first component's camera at
// the view's size.
Status move_view(RenderContext& ctx, std::span<const Scene> scenes, State& state,
                 const std::string& which, const ViewMove& move);

// The views as JSON: [{"name", "index", "width", "height", "eye": [x,y,z], "active"}].
Json views_json(const State& state);
// The views as text, one line each: "NAME  WxH  eye (x, y, z)[  (active)]".
std::string views_text(const State& state);

// The camera (and size) of reference `which`: a component name, searched in every scene in
// order, or an index (all digits) into the first scene's components.
Result<Camera> reference_camera(std::span<const Scene> scenes, const std::string& which);

// Every state component's name and reference camera, in the state's order. A component skipped
// when the scene was loaded (off in every layer, or disabled) gets its camera from its
// manifest, read again.
struct NamedCamera {
  std::string name;
  Camera camera;
};
Result<std::vector<NamedCamera>> reference_cameras(std::span<const Scene> scenes,
                                                   const State& state);

// ibr-view path (camera/camera_path.hpp), at `fps` frames a second.
// An orbit of view `which` ("" = the active one): `frames` frames turning about the scene's
// up through the pivot, after an `elevation` tilt (camera/camera_path.hpp's orbit_path). Up is
// given, or the references' (up_of_cameras of the state's components' cameras), else the
// view's own image-up; the pivot is given, or the centroid of what the view shows (the mean
// world point of a point-mode render's covered pixels; a view that shows nothing is an
// error).
struct OrbitSpec {
  int frames = 0;
  OrbitTurn turn;  // degrees: 0 .. 360 by default
  double elevation = 0, fps = 24;
  std::optional<glm::dvec3> pivot, up;
};
Result<CameraPath> orbit_of_view(RenderContext& ctx, std::span<const Scene> scenes,
                                 const State& state, const std::string& which,
                                 const OrbitSpec& spec);
// The up orbit_of_view turns about without a given one (unit, world).
Result<glm::dvec3> scene_up(std::span<const Scene> scenes, const State& state, const Camera& view);
// `frames` frames through the display views `views` (names or indices, at least 2), at the
// size of the first (interpolate_path).
Result<CameraPath> interpolate_views(const State& state, const std::vector<std::string>& views,
                                     int frames, double fps);
// The capture's own cameras: one frame per state component, in its order, at the first
// reference's size (each frame keeps its camera's vertical field of view).
Result<CameraPath> references_path(std::span<const Scene> scenes, const State& state,
                                   double fps);

}  // namespace ibr
