// ibr-view: the camera tool and the display views of a state (thesis §3.7, DESIGN §6.5).
#include <algorithm>
#include <iostream>

#include "camera/framing.hpp"
#include "camera/motion.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "raster/selection.hpp"
#include "render/scene_render.hpp"
#include "state/workspace.hpp"

namespace {

// The orbit's default pivot: the scene point at the view's center, at the depth a point-mode
// render shows there (or the median depth of the view when the center is a hole).
ibr::Result<glm::dvec3> center_point(std::span<const ibr::Scene> scenes, const ibr::State& state,
                                     const ibr::Camera& cam) {
  ibr::RenderSettings s;
  s.mode = ibr::RenderMode::kPoint;
  s.aovs.z = true;
  IBR_TRY(r, ibr::render_scene(scenes, state, cam, s, {}));
  const ibr::Image& z = r.result.z;
  double d = z.at(cam.width / 2, cam.height / 2);
  if (!(d > 0)) {
    std::vector<float> valid;
    for (float v : z.pixels) {
      if (v > 0) valid.push_back(v);
    }
    if (valid.empty()) return ibr::fail("orbit: the view shows nothing; give --pivot");
    std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
    d = valid[valid.size() / 2];
  }
  return cam.eyep + cam.ray(cam.width / 2.0, cam.height / 2.0) * d;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string tool = "ibr-view";
  CLI::App app{"Move a display view (camera tool) and manage the display views of a state.", tool};
  ibr::tool::add_version(app);
  app.require_subcommand(1);
  std::string scene_path, state_path, output, view, arg, pivot, from, camera_path, name;
  app.add_option("-s,--scene", scene_path, "scene manifest")->required();
  app.add_option("-i,--state", state_path, "input state ('-' = stdin); default: the initial state");
  app.add_option("-o,--output", output, "output state ('-' = stdout); not for list");
  app.add_option("--view", view, "the display view to move (default: the active one)");
  auto* pan = app.add_subcommand("pan", "move the eye by DX,DY along the camera's x and y axes");
  pan->add_option("dx_dy", arg, "DX,DY in scene units")->required();
  auto* dolly = app.add_subcommand("dolly", "move the eye by D along the optical axis");
  dolly->add_option("D", arg, "scene units (+ forward)")->required();
  auto* orbit = app.add_subcommand("orbit", "rotate the view about a pivot: azimuth, elevation");
  orbit->add_option("az_el", arg, "AZ,EL in degrees")->required();
  orbit->add_option("--pivot", pivot, "x,y,z (default: the scene point at the view's center)");
  auto* spin = app.add_subcommand("spin", "turn the view about its vertical axis");
  spin->add_option("DEG", arg, "degrees")->required();
  auto* twist = app.add_subcommand("twist", "roll the view about its optical axis");
  twist->add_option("DEG", arg, "degrees")->required();
  auto* look = app.add_subcommand("look-at", "turn the view to look at a world point");
  look->add_option("point", arg, "x,y,z: a world point")->required();
  auto* reset =
      app.add_subcommand("reset", "back to the first component's camera, at the view's size");
  auto* add = app.add_subcommand("add", "add a display view");
  add->add_option("NAME", name, "view name")->required();
  add->add_option("--camera", camera_path, "camera file (a camera object plus width, height)");
  add->add_option("--from", from, "copy of this view");
  auto* remove = app.add_subcommand("remove", "remove a display view");
  remove->add_option("NAME", name, "view name")->required();
  auto* activate = app.add_subcommand("activate", "make a display view the active one");
  activate->add_option("NAME", name, "view name")->required();
  auto* list = app.add_subcommand("list", "print the display views (to stdout)");
  auto* save = app.add_subcommand(
      "export", "write the view (--view, default the active one) to -o as a camera file");
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  if (!list->parsed() && output.empty())
    return ibr::tool::usage_error(tool, "-o/--output is required");
  if (add->parsed() && camera_path.empty() == from.empty()) {
    return ibr::tool::usage_error(tool, "add needs exactly one of --camera, --from");
  }
  std::vector<double> nums;
  const std::size_t want = pan->parsed() || orbit->parsed()                         ? 2
                           : look->parsed()                                         ? 3
                           : (dolly->parsed() || spin->parsed() || twist->parsed()) ? 1
                                                                                    : 0;
  if (want) {
    auto v = ibr::parse_numbers(pan->parsed()     ? "pan"
                                : orbit->parsed() ? "orbit"
                                : look->parsed()  ? "look-at"
                                : dolly->parsed() ? "dolly"
                                : spin->parsed()  ? "spin"
                                                  : "twist",
                                arg, want);
    if (!v) return ibr::tool::usage_error(tool, v.error().message);
    nums = *v;
  }
  std::vector<double> pv;
  if (!pivot.empty()) {
    auto v = ibr::parse_numbers("--pivot", pivot, 3);
    if (!v) return ibr::tool::usage_error(tool, v.error().message);
    pv = *v;
  }
  if (!output.empty()) {
    if (auto w = ibr::check_writable_target(output); !w) return ibr::tool::report(tool, w.error());
  }
  auto loaded = ibr::open_workspace(scene_path, state_path);
  if (!loaded) return ibr::tool::report(tool, loaded.error());
  auto& [scenes, state] = *loaded;
  auto fail = [&](const ibr::Error& e) { return ibr::tool::report(tool, e); };

  if (save->parsed()) {  // a camera file: ibr-render --camera, ibr-synth --render, view add
    auto v = ibr::find_view(state, view);
    if (!v) return fail(v.error());
    ibr::Json cam = ibr::camera_to_json((*v)->camera);
    cam["width"] = (*v)->camera.width;
    cam["height"] = (*v)->camera.height;
    if (auto w = ibr::write_file_atomic(output, ibr::dump_json(cam)); !w) return fail(w.error());
    return ibr::tool::kOk;
  }
  if (list->parsed()) {
    for (const ibr::DisplayView& v : state.views) {
      std::cout << v.name << "  " << v.camera.width << "x" << v.camera.height << "  eye ("
                << v.camera.eyep.x << ", " << v.camera.eyep.y << ", " << v.camera.eyep.z << ")"
                << (v.name == state.active_view ? "  (active)" : "") << "\n";
    }
    return ibr::tool::kOk;
  }
  auto index_of = [&](const std::string& n) -> int {
    for (std::size_t k = 0; k < state.views.size(); ++k) {
      if (state.views[k].name == n) return int(k);
    }
    return -1;
  };
  if (add->parsed()) {
    if (index_of(name) >= 0) return fail({"a display view named \"" + name + "\" exists already"});
    ibr::Camera cam;
    if (!camera_path.empty()) {
      auto c = ibr::read_camera_file(camera_path);
      if (!c) return fail(c.error());
      cam = *c;
    } else {
      auto v = ibr::find_view(state, from);
      if (!v) return fail(v.error());
      cam = (*v)->camera;
    }
    state.views.push_back({name, cam});
  } else if (remove->parsed() || activate->parsed()) {
    const int k = index_of(name);
    if (k < 0) return fail(ibr::find_view(state, name).error());
    if (activate->parsed()) {
      state.active_view = name;
    } else {
      if (state.views.size() == 1) return fail({"cannot remove the only display view"});
      state.views.erase(state.views.begin() + k);
      if (state.active_view == name) state.active_view = state.views[0].name;
    }
  } else {
    auto v = ibr::find_view(state, view);
    if (!v) return fail(v.error());
    ibr::DisplayView& dv = state.views[index_of((*v)->name)];
    const ibr::Camera& c = dv.camera;
    if (pan->parsed()) dv.camera = ibr::panned(c, nums[0], nums[1]);
    if (dolly->parsed()) dv.camera = ibr::dollied(c, nums[0]);
    if (spin->parsed()) dv.camera = ibr::spun(c, nums[0]);
    if (twist->parsed()) dv.camera = ibr::twisted(c, nums[0]);
    if (orbit->parsed()) {
      glm::dvec3 p;
      if (!pv.empty()) {
        p = {pv[0], pv[1], pv[2]};
      } else {
        auto cp = center_point(scenes, state, c);
        if (!cp) return fail(cp.error());
        p = *cp;
      }
      dv.camera = ibr::orbited(c, nums[0], nums[1], p);
    }
    if (look->parsed()) {
      auto l = ibr::looking_at(c, {nums[0], nums[1], nums[2]});
      if (!l) return fail(l.error());
      dv.camera = *l;
    }
    if (reset->parsed()) {
      auto r = ibr::resized(scenes[0].components[0].camera, c.width, c.height);
      if (!r) return fail(r.error());
      dv.camera = *r;
    }
  }
  if (auto w = ibr::write_state(output, state); !w) return fail(w.error());
  return ibr::tool::kOk;
}
