// The display-view operations of ibr-view (edit/view_ops.hpp): lookup by name or index, add,
// remove, activate, the camera-tool motions and the listings.
#include "edit/view_ops.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include "camera/framing.hpp"
#include "camera/motion.hpp"
#include "core/json_io.hpp"
#include "pipeline/scene_render.hpp"
#include "raster/selection.hpp"
#include "state/workspace.hpp"

namespace ibr {

namespace {

bool all_digits(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

std::string known_views(const State& state) {
  std::string known;
  for (const DisplayView& v : state.views) known += (known.empty() ? "" : ", ") + v.name;
  return known;
}

// The display z of a point-mode render of `cam` (0 in holes): what the view shows, cheaply.
Result<Image> point_z(RenderContext& ctx, std::span<const Scene> scenes, const State& state,
                      const Camera& cam) {
  RenderSettings s;
  s.mode = RenderMode::kPoint;
  s.aovs.z = true;
  IBR_TRY(r, render_scene(ctx, scenes, state, cam, s, {}));
  return std::move(r.result.z);
}

// The scene point at the view's center (move_view's orbit pivot).
Result<glm::dvec3> center_point(RenderContext& ctx, std::span<const Scene> scenes,
                                const State& state, const Camera& cam) {
  IBR_TRY(z, point_z(ctx, scenes, state, cam));
  double d = z.at(cam.width / 2, cam.height / 2);
  if (!(d > 0)) {
    std::vector<float> valid;
    for (float v : z.pixels) {
      if (v > 0) valid.push_back(v);
    }
    if (valid.empty()) return fail("orbit: the view shows nothing; give --pivot");
    std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
    d = valid[valid.size() / 2];
  }
  return cam.eyep + cam.ray(cam.width / 2.0, cam.height / 2.0) * d;
}

}  // namespace

Result<std::size_t> find_view_index(const State& state, const std::string& which) {
  const std::string& want = which.empty() ? state.active_view : which;
  if (all_digits(want)) {
    const unsigned long long k = std::stoull(want.size() > 9 ? "999999999" : want);
    if (k >= state.views.size())
      return fail("display view " + want + " out of range (views 0.." +
                  std::to_string(state.views.size() - 1) + ": " + known_views(state) + ")");
    return std::size_t(k);
  }
  for (std::size_t k = 0; k < state.views.size(); ++k) {
    if (state.views[k].name == want) return k;
  }
  return fail("no display view \"" + want + "\" (views: " + known_views(state) + ")");
}

Result<const DisplayView*> find_view_by(const State& state, const std::string& which) {
  IBR_TRY(k, find_view_index(state, which));
  return &state.views[k];
}

Result<std::size_t> find_reference(const State& state, const std::string& which) {
  std::string known;
  for (std::size_t c = 0; c < state.components.size() && c < 8; ++c)
    known += (c ? ", " : "") + state.components[c].name;
  if (state.components.size() > 8) known += ", ...";
  if (all_digits(which)) {
    const unsigned long long k = std::stoull(which.size() > 9 ? "999999999" : which);
    if (k >= state.components.size())
      return fail("reference " + which + " out of range (references 0.." +
                  std::to_string(state.components.size() - 1) + ": " + known + ")");
    return std::size_t(k);
  }
  for (std::size_t c = 0; c < state.components.size(); ++c) {
    if (state.components[c].name == which) return c;
  }
  return fail("no reference \"" + which + "\" (references: " + known + ")");
}

Result<DisplayView> reference_view(std::span<const Scene> scenes, const State& state,
                                   const std::string& which) {
  IBR_TRY(c, find_reference(state, which));
  return DisplayView{state.components[c].name, component_info(scenes, state, c).camera};
}

Result<DisplayView> view_or_reference(std::span<const Scene> scenes, const State& state,
                                      const std::string& view, const std::string& from_ref) {
  if (!from_ref.empty()) return reference_view(scenes, state, from_ref);
  IBR_TRY(v, find_view_by(state, view));
  return *v;
}

Status check_view_name(const State& state, const std::string& name) {
  if (name.empty()) return fail("a display view name must not be empty");
  if (all_digits(name))
    return fail("display view name \"" + name + "\" is all digits (it would read as an index)");
  for (const DisplayView& v : state.views) {
    if (v.name == name) return fail("a display view named \"" + name + "\" exists already");
  }
  return {};
}

Status add_view(State& state, const std::string& name, const Camera& camera) {
  IBR_CHECK(check_view_name(state, name));
  state.views.push_back({name, camera});
  return {};
}

Status remove_view(State& state, const std::string& which) {
  if (which.empty()) return fail("remove: give a display view name or index");
  IBR_TRY(k, find_view_index(state, which));
  if (state.views.size() == 1) return fail("cannot remove the only display view");
  const std::string name = state.views[k].name;
  state.views.erase(state.views.begin() + std::ptrdiff_t(k));
  if (state.active_view == name) state.active_view = state.views[0].name;
  return {};
}

Status activate_view(State& state, const std::string& which) {
  if (which.empty()) return fail("activate: give a display view name or index");
  IBR_TRY(k, find_view_index(state, which));
  state.active_view = state.views[k].name;
  return {};
}

Status move_view(RenderContext& ctx, std::span<const Scene> scenes, State& state,
                 const std::string& which, const ViewMove& move) {
  IBR_TRY(k, find_view_index(state, which));
  const Camera c = state.views[k].camera;
  const std::vector<double>& n = move.numbers;
  const std::size_t want = move.motion == ViewMotion::kPan || move.motion == ViewMotion::kOrbit ? 2
                           : move.motion == ViewMotion::kLookAt                                 ? 3
                           : move.motion == ViewMotion::kReset                                  ? 0
                                                                                                : 1;
  if (n.size() != want) return fail("view motion: expected " + std::to_string(want) + " numbers");
  Camera out = c;
  switch (move.motion) {
    case ViewMotion::kPan:
      out = panned(c, n[0], n[1]);
      break;
    case ViewMotion::kDolly:
      out = dollied(c, n[0]);
      break;
    case ViewMotion::kSpin:
      out = spun(c, n[0]);
      break;
    case ViewMotion::kTwist:
      out = twisted(c, n[0]);
      break;
    case ViewMotion::kOrbit: {
      glm::dvec3 p;
      if (move.pivot) {
        p = *move.pivot;
      } else {
        IBR_TRY(cp, center_point(ctx, scenes, state, c));
        p = cp;
      }
      out = orbited(c, n[0], n[1], p);
      break;
    }
    case ViewMotion::kLookAt: {
      IBR_TRY(l, looking_at(c, {n[0], n[1], n[2]}));
      out = l;
      break;
    }
    case ViewMotion::kReset: {
      if (scenes.empty() || scenes[0].components.empty()) return fail("reset: no scene");
      IBR_TRY(r, resized(scenes[0].components[0].camera, c.width, c.height));
      out = r;
      break;
    }
  }
  state.views[k].camera = out;
  return {};
}

Json views_json(const State& state) {
  Json views = Json::array();
  for (std::size_t k = 0; k < state.views.size(); ++k) {
    const DisplayView& v = state.views[k];
    views.push_back({{"name", v.name},
                     {"index", k},
                     {"width", v.camera.width},
                     {"height", v.camera.height},
                     {"eye", {v.camera.eyep.x, v.camera.eyep.y, v.camera.eyep.z}},
                     {"active", v.name == state.active_view}});
  }
  return views;
}

std::string views_text(const State& state) {
  std::ostringstream out;
  for (const DisplayView& v : state.views) {
    out << v.name << "  " << v.camera.width << "x" << v.camera.height << "  eye ("
        << v.camera.eyep.x << ", " << v.camera.eyep.y << ", " << v.camera.eyep.z << ")"
        << (v.name == state.active_view ? "  (active)" : "") << "\n";
  }
  return out.str();
}

Result<Camera> reference_camera(std::span<const Scene> scenes, const std::string& which) {
  if (scenes.empty()) return fail("no scene");
  const auto& first = scenes[0].components;
  if (all_digits(which)) {
    const unsigned long long k = std::stoull(which.size() > 9 ? "999999999" : which);
    if (k >= first.size())
      return fail("reference " + which + " out of range (0.." + std::to_string(first.size() - 1) +
                  ")");
    return first[k].camera;
  }
  std::string known;
  for (const Scene& scene : scenes) {
    for (const ComponentInfo& c : scene.components) {
      if (c.name == which) return c.camera;
      known += (known.empty() ? "" : ", ") + c.name;
    }
  }
  return fail("no reference \"" + which + "\" (components: " + known + ")");
}

Result<std::vector<NamedCamera>> reference_cameras(std::span<const Scene> scenes,
                                                   const State& state) {
  std::vector<NamedCamera> out;
  std::map<std::size_t, Scene> reread;
  for (std::size_t c = 0; c < state.components.size(); ++c) {
    const ComponentInfo* info = &component_info(scenes, state, c);
    if (info->skipped) {
      const std::size_t s = state.components[c].scene;
      if (!reread.count(s)) {
        IBR_TRY(j, read_json_file(scenes[s].manifest_path));
        IBR_TRY(again, scene_from_json(j, scenes[s].manifest_path));
        reread.emplace(s, std::move(again));
      }
      for (const ComponentInfo& ci : reread.at(s).components) {
        if (ci.name == state.components[c].component) info = &ci;
      }
    }
    out.push_back({state.components[c].name, info->camera});
  }
  return out;
}

namespace {

Result<CameraPath> path_of(std::span<const Camera> cameras, int width, int height, double fps) {
  CameraPath path;
  path.width = width;
  path.height = height;
  path.fps = fps;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    auto f = path_frame_of(cameras[k]);
    if (!f) return fail_with("frame " + std::to_string(k), f.error());
    path.frames.push_back(*f);
  }
  return path;
}

// The mean world point of what `cam` shows (a point-mode render's covered pixels).
Result<glm::dvec3> view_centroid(RenderContext& ctx, std::span<const Scene> scenes,
                                 const State& state, const Camera& cam) {
  IBR_TRY(zs, point_z(ctx, scenes, state, cam));
  glm::dvec3 sum(0.0);
  std::size_t n = 0;
  for (int j = 0; j < cam.height; ++j) {
    for (int i = 0; i < cam.width; ++i) {
      const double z = zs.at(i, j);
      if (!(z > 0)) continue;
      sum += cam.eyep + cam.ray(pixel_center(i), pixel_center(j)) * z;
      ++n;
    }
  }
  if (n == 0) return fail("orbit: the view shows nothing to turn about; give --pivot");
  return sum / double(n);
}

}  // namespace

Result<CameraPath> orbit_of_view(RenderContext& ctx, std::span<const Scene> scenes,
                                 const State& state, const std::string& which,
                                 const OrbitSpec& spec) {
  IBR_TRY(v, find_view_by(state, which));
  const Camera& cam = v->camera;
  glm::dvec3 pivot;
  if (spec.pivot) {
    pivot = *spec.pivot;
  } else {
    IBR_TRY(c, view_centroid(ctx, scenes, state, cam));
    pivot = c;
  }
  glm::dvec3 up;
  if (spec.up) {
    if (!(glm::length(*spec.up) > 0)) return fail("--up must be a nonzero vector");
    up = glm::normalize(*spec.up);
  } else {
    IBR_TRY(u, scene_up(scenes, state, cam));
    up = u;
  }
  const std::vector<Camera> cams = orbit_path(cam, pivot, up, spec.frames, spec.turn, spec.elevation);
  return path_of(cams, cam.width, cam.height, spec.fps);
}

Result<glm::dvec3> scene_up(std::span<const Scene> scenes, const State& state, const Camera& view) {
  IBR_TRY(refs, reference_cameras(scenes, state));
  std::vector<Camera> cams;
  for (const NamedCamera& r : refs) cams.push_back(r.camera);
  const glm::dvec3 up = up_of_cameras(cams);
  if (glm::length(up) > 0) return up;
  return -camera_axes(view)[1];  // the references disagree: the view's own image-up
}

Result<CameraPath> interpolate_views(const State& state, const std::vector<std::string>& views,
                                     int frames, double fps) {
  if (views.size() < 2) return fail("interpolate: give at least 2 views");
  std::vector<Camera> keys;
  for (const std::string& w : views) {
    IBR_TRY(v, find_view_by(state, w));
    keys.push_back(v->camera);
  }
  IBR_TRY(cams, interpolate_path(keys, frames));
  return path_of(cams, keys[0].width, keys[0].height, fps);
}

Result<CameraPath> references_path(std::span<const Scene> scenes, const State& state,
                                   double fps) {
  IBR_TRY(refs, reference_cameras(scenes, state));
  std::vector<Camera> cams;
  for (const NamedCamera& r : refs) cams.push_back(r.camera);
  return path_of(cams, cams[0].width, cams[0].height, fps);
}

}  // namespace ibr
