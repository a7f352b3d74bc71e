// ibr-render's display camera options (--camera, --from-ref, --width/--height/--size,
// --magnify/--zoom) and --aov: their checks and the camera they give (camera/framing.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <sstream>
#include <string>

#include "camera/framing.hpp"
#include "common/tool.hpp"
#include "edit/view_ops.hpp"
#include "render/render.hpp"

namespace ibr::tool {

struct DisplayArgs {
  std::string camera_path, from_ref, magnify, size;
  int width = 0, height = 0;
  double zoom = 2;
  double size_w = 0, size_h = 0;  // check_usage: --size parsed

  void add_to(CLI::App& app) {
    app.add_option("--camera", camera_path,
                   "display camera file (a camera object plus width and height); default: the "
                   "first component's camera");
    app.add_option("--from-ref", from_ref,
                   "render from this reference's camera, at its size: a component name or index");
    app.add_option("--width", width, "display width in pixels (keeps the horizontal field of view)")
        ->check(CLI::Range(1, 16384));
    app.add_option("--height", height, "display height in pixels")->check(CLI::Range(1, 16384));
    app.add_option("--magnify", magnify, "X,Y: render the region around display pixel X,Y");
    app.add_option("--zoom", zoom, "with --magnify: zoom factor (default 2)")
        ->check(positive_finite());
    app.add_option("--size", size,
                   "output size WxH (--width and --height together; with --magnify the "
                   "magnified image's size, default the display size)");
  }

  // "a,b" -> two numbers; "WxH" -> two integers.
  static bool parse_pair(const std::string& s, char sep, double& a, double& b) {
    std::istringstream in(s);
    char c = 0;
    return (in >> a >> c >> b) && c == sep && in.eof();
  }

  // The usage checks, --view given as `view`. Returns -1 when all is well, else the exit
  // status (the line printed).
  int check_usage(const std::string& tool, const CLI::App& app, const std::string& view) {
    if (magnify.empty() && app.count("--zoom"))
      return usage_error(tool, "--zoom goes with --magnify");
    if (!size.empty() && (width || height))
      return usage_error(tool, "give --size or --width/--height, not both");
    if (!size.empty() &&
        (!parse_pair(size, 'x', size_w, size_h) || size_w < 1 || size_h < 1 || size_w > 16384 ||
         size_h > 16384 || size_w != std::floor(size_w) || size_h != std::floor(size_h))) {
      return usage_error(tool, "--size expects WxH, integers in 1..16384");
    }
    if (!size.empty() && magnify.empty()) width = int(size_w), height = int(size_h);
    if (int(!camera_path.empty()) + int(!view.empty()) + int(!from_ref.empty()) > 1) {
      return usage_error(tool, "give one of --view, --camera, --from-ref");
    }
    return -1;
  }

  // The display: `view_camera` (the state's view), or --camera's file or --from-ref's
  // reference, resized, then magnified. Returns -1 when all is well, else the exit status.
  int resolve(const std::string& tool, std::span<const Scene> scenes, const Camera& view_camera,
              Camera& display) const {
    display = view_camera;
    if (!camera_path.empty()) {
      auto cam = read_camera_file(camera_path);
      if (!cam) return report(tool, cam.error());
      display = *cam;
    }
    if (!from_ref.empty()) {
      auto cam = reference_camera(scenes, from_ref);
      if (!cam) return report(tool, cam.error());
      display = *cam;
    }
    if (width || height) {
      auto r = resized_keeping_aspect(display, width, height);
      if (!r) return report(tool, r.error());
      display = *r;
    }
    if (!magnify.empty()) {
      double x, y, mw = display.width, mh = display.height;
      if (!parse_pair(magnify, ',', x, y)) return usage_error(tool, "--magnify expects X,Y");
      if (!size.empty()) mw = size_w, mh = size_h;
      auto m = magnified(display, x, y, zoom, int(mw), int(mh));
      if (!m) return report(tool, fail_with("--magnify", m.error()).error());
      display = *m;
    }
    return -1;
  }
};

// --aov: any of Z, component, source, layer, comma-separated. Returns -1 or the exit status.
inline int parse_aovs(const std::string& tool, const std::string& list, Aovs& aovs) {
  std::istringstream in(list);
  for (std::string a; std::getline(in, a, ',');) {
    if (a == "Z")
      aovs.z = true;
    else if (a == "component")
      aovs.component = true;
    else if (a == "source")
      aovs.source = true;
    else if (a == "layer")
      aovs.layer = true;
    else
      return usage_error(tool, "--aov: unknown AOV \"" + a + "\" (Z, component, source, layer)");
  }
  return -1;
}

}  // namespace ibr::tool
