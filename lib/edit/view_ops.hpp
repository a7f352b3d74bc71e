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
#include "core/json_io.hpp"
#include "core/result.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr {

// The index of the view `which` names: an index (all digits, 0-based) or a name; "" = the
// active view. An unknown name or an index out of range is an error listing the views.
Result<std::size_t> find_view_index(const State& state, const std::string& which);
// The same view itself (a pointer into state.views).
Result<const DisplayView*> find_view_by(const State& state, const std::string& which);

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
Status move_view(std::span<const Scene> scenes, State& state, const std::string& which,
                 const ViewMove& move);

// The views as JSON: [{"name", "index", "width", "height", "eye": [x,y,z], "active"}].
Json views_json(const State& state);
// The views as text, one line each: "NAME  WxH  eye (x, y, z)[  (active)]".
std::string views_text(const State& state);

// The camera (and size) of reference `which`: a component name, searched in every scene in
// order, or an index (all digits) into the first scene's components.
Result<Camera> reference_camera(std::span<const Scene> scenes, const std::string& which);

}  // namespace ibr
