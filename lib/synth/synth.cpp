// ibr-synth's public interface (synth.hpp): the scene table, object removal, and the
// reference views, whose cameras cycle through the three manifest forms of docs/design.md §5.1
// (look-at, pinhole in OpenCV or OpenGL axes, thesis eyep+P) while all describing the same
// intended look-at camera.
#include "synth/synth.hpp"

#include <algorithm>
#include <cmath>

#include "synth/scenes.hpp"

namespace ibr::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

Json vec_json(const glm::dvec3& v) {
  return Json::array({v.x, v.y, v.z});
}

Json look_at_json(const LookAt& la) {
  return Json{{"look_at",
               {{"eye", vec_json(la.eye)},
                {"target", vec_json(la.target)},
                {"up", vec_json(la.up)},
                {"fov_deg", la.fov_deg}}}};
}

// The pinhole form of a centred (look-at) camera in canonical scale: R = [du/|du|, dv/|dv|,
// axis] in OpenCV axes (OpenGL: the 2nd and 3rd columns negated), fx = 1/|du|, fy = 1/|dv|,
// and the principal point at the image centre (corner convention: cx = w/2, cy = h/2).
Json pinhole_json(const Camera& c, CameraAxes axes) {
  glm::dvec3 du = c.P[0], dv = c.P[1], n = c.axis();
  double sign = axes == CameraAxes::kOpenGL ? -1.0 : 1.0;
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(glm::normalize(du), 0.0);
  m[1] = glm::dvec4(sign * glm::normalize(dv), 0.0);
  m[2] = glm::dvec4(sign * n, 0.0);
  m[3] = glm::dvec4(c.eyep, 1.0);
  return Json{{"pinhole",
               {{"fx", 1.0 / glm::length(du)},
                {"fy", 1.0 / glm::length(dv)},
                {"cx", c.width / 2.0},
                {"cy", c.height / 2.0},
                {"world_from_camera", rows_of(m)},
                {"axes", axes == CameraAxes::kOpenGL ? "opengl" : "opencv"}}}};
}

// The thesis form with P at some non-canonical scale (any scale is accepted on load).
Json thesis_json(const Camera& c, double scale) {
  return Json{{"eyep", vec_json(c.eyep)}, {"P", rows_of(c.P * scale)}};
}

}  // namespace

const std::vector<std::string>& scene_names() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const SceneDef& d : scene_defs()) names.push_back(d.name);
    return names;
  }();
  return kNames;
}

Result<Scene> make_scene(const std::string& name) {
  const SceneDef* def = find_scene(name);
  if (!def) return fail("unknown scene \"" + name + "\" (scenes: " + joined(scene_names()) + ")");
  return def->build();
}

Status remove_object(Scene& scene, const std::string& object) {
  auto it = std::find_if(scene.objects.begin(), scene.objects.end(),
                         [&](const Object& o) { return o.name == object; });
  if (it == scene.objects.end()) {
    std::vector<std::string> names;
    for (const Object& o : scene.objects) names.push_back(o.name);
    return fail("unknown object \"" + object + "\" in scene " + scene.name +
                " (objects: " + joined(names) + ")");
  }
  const std::uint16_t id = it->id;
  Mesh& m = scene.mesh;
  std::size_t out = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    if (m.objects[m.indices[t]] == id) continue;  // a triangle belongs to one object
    for (int k = 0; k < 3; ++k) m.indices[out++] = m.indices[t + k];
  }
  m.indices.resize(out);
  return {};
}

std::vector<LookAt> reference_look_ats(const std::string& scene, int count) {
  const SceneDef* def = find_scene(scene);
  if (!def || count <= 0) return {};
  const ViewRig& rig = def->rig;
  const double step = (rig.span_deg / 2.0) / std::max(1, count / 2);
  std::vector<LookAt> views;
  for (int k = 0; k < count; ++k) {
    // 0, +1, -1, +2, -2, ... steps: view 0 in front, then alternately right and left.
    int i = (k + 1) / 2;
    double theta = (k % 2 == 1 ? i : -i) * step * kPi / 180.0;
    double dy = 0.08 * std::sin(2.1 * k);  // small height variation, none for view 0
    glm::dvec3 eye =
        rig.target + glm::dvec3(rig.radius * std::sin(theta), 0.0, rig.radius * std::cos(theta));
    eye.y = rig.eye_height + dy;
    views.push_back({eye, rig.target, {0.0, 1.0, 0.0}, rig.fov_deg});
  }
  return views;
}

std::vector<View> reference_views(const std::string& scene, int count, int width, int height) {
  const SceneDef* def = find_scene(scene);
  if (!def) return {};
  std::vector<View> views;
  int k = 0;
  for (const LookAt& la : reference_look_ats(scene, count)) {
    auto cam = camera_from_look_at(la, width, height);
    if (!cam) return {};  // a bad image size: no view is valid
    View v;
    v.name = "ref" + std::to_string(k);
    switch (k % 3) {
      case 0:
        v.camera = look_at_json(la);
        break;
      case 1:
        v.camera = pinhole_json(*cam, def->rig.pinhole_axes);
        break;
      default:
        v.camera = thesis_json(*cam, 2.0 + 0.5 * k);
        break;
    }
    switch (def->rig.depth) {
      case DepthPolicy::kZ:
        v.depth_kind = DepthKind::kZ;
        break;
      case DepthPolicy::kRange:
        v.depth_kind = DepthKind::kRange;
        break;
      case DepthPolicy::kAlternate:
        v.depth_kind = k % 2 == 0 ? DepthKind::kZ : DepthKind::kRange;
        break;
    }
    views.push_back(std::move(v));
    ++k;
  }
  return views;
}

}  // namespace ibr::synth
