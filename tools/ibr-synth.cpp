// ibr-synth: synthetic scenes with ground truth (issue "rendering"; thesis Ch. 7 scenes).
#include <filesystem>
#include <iostream>
#include <sstream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "common/report_args.hpp"
#include "common/tool.hpp"
#include "synth/synth.hpp"
#include "synth/write.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-synth";
#if defined(__GLIBC__)
  // Buffers of 1 MB and more (a view's images and render targets) are mapped and returned to
  // the system when freed. glibc's dynamic threshold would serve them from the heap after the
  // first view and keep them: 256 views of 1920x1080 peaked at 9.8 GB, now at one view's 0.3 GB.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
  CLI::App app{"Write a procedural scene as an ibr scene, or render its ground truth.", tool};
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  ibr::tool::add_threads_option(app);
  std::string name, output, size = "640x480", camera_path, aov_list, layout = "front";
  int views = 3;
  bool list = false, as_json = false;
  std::vector<std::string> without;
  app.add_option("name", name, "scene: dining | teapot | statue | office");
  app.add_option("-o,--output", output,
                 "output folder (scene) or image (.png | .exr, with --render)");
  app.add_option("--views", views, "number of reference views (default 3)")
      ->check(CLI::Range(1, 256));
  app.add_option("--layout", layout,
                 "where the views stand: front (an arc in front), arc (a hand-held orbit) or "
                 "walk (a walk-through) (default front)")
      ->check(CLI::IsMember(ibr::synth::layout_names()));
  app.add_option("--size", size, "reference image size WxH (default 640x480)");
  std::string depth_noise = "none";
  std::uint64_t seed = 1;
  app.add_option("--depth-noise", depth_noise,
                 "degrade the references' depth as a capture does: none, mvs, kinect or a,b,c "
                 "(sigma = a + b z + c z^2; default none)");
  app.add_option("--seed", seed, "the depth noise's random seed (default 1)");
  app.add_option("--render", camera_path, "render the ground truth seen by this camera file");
  app.add_option("--without", without, "with --render: leave these objects out")->delimiter(',');
  app.add_option("--aov", aov_list, "with --render: extra EXR channels: any of Z,object");
  app.add_flag("--list", list, "print the scenes and their objects");
  app.add_flag("--json", as_json,
               "with --list: one JSON array of {\"name\", \"objects\": [names]}");
  ibr::tool::Report report(tool);
  report.add_to(app, false);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  if (as_json && !list) return ibr::tool::usage_error(tool, "--json goes with --list");
  if (list) {
    ibr::Json scenes = ibr::Json::array();
    std::string text;
    for (const std::string& n : ibr::synth::scene_names()) {
      auto s = ibr::synth::make_scene(n);
      if (!s) return ibr::tool::report(tool, s.error());
      ibr::Json objects = ibr::Json::array();
      text += n + ":";
      for (const auto& o : s->objects) text += " " + o.name, objects.push_back(o.name);
      text += "\n";
      scenes.push_back({{"name", n}, {"objects", objects}});
    }
    std::cout << (as_json ? scenes.dump() + "\n" : text);
    return ibr::tool::kOk;
  }
  if (name.empty()) return ibr::tool::usage_error(tool, "give a scene name (or --list)");
  if (output.empty()) return ibr::tool::usage_error(tool, "-o/--output is required");
  if (!camera_path.empty() && app.count("--depth-noise") + app.count("--seed") > 0)
    return ibr::tool::usage_error(tool, "--depth-noise and --seed go with a scene, not --render");
  if (camera_path.empty()) {
    if (!without.empty() || !aov_list.empty()) {
      return ibr::tool::usage_error(tool, "--without and --aov go with --render");
    }
    auto lay = ibr::synth::parse_layout(layout);  // IsMember'd
    if (!lay) return ibr::tool::usage_error(tool, "--layout: " + lay.error().message);
    int w = 0, h = 0;
    char x = 0;
    std::istringstream in(size);
    if (!(in >> w >> x >> h) || x != 'x' || !in.eof() || w < 8 || h < 8 || w > 8192 || h > 8192) {
      return ibr::tool::usage_error(tool, "--size expects WxH within 8x8 .. 8192x8192");
    }
    auto noise = ibr::synth::parse_depth_noise(depth_noise);
    if (!noise) return ibr::tool::usage_error(tool, "--depth-noise: " + noise.error().message);
    noise->seed = seed;
    auto r = ibr::synth::write_scene(name, output, views, w, h, *lay,
                                     ibr::tool::process_flags().backend, *noise);
    if (!r) return ibr::tool::report(tool, r.error());
    report.stage("write");
    report.info("wrote " + output + "/scene.json (" + std::to_string(r->views) + " views of " +
                std::to_string(r->triangles) + " triangles)");
    return ibr::tool::kOk;
  }
  ibr::synth::GroundTruthOptions o;
  o.without = without;
  o.backend = ibr::tool::process_flags().backend;
  std::istringstream aovs(aov_list);
  for (std::string a; std::getline(aovs, a, ',');) {
    if (a == "Z")
      o.z = true;
    else if (a == "object")
      o.object = true;
    else
      return ibr::tool::usage_error(tool, "--aov: unknown AOV \"" + a + "\" (Z, object)");
  }
  const std::string ext = std::filesystem::path(output).extension().string();
  if (ext != ".png" && ext != ".exr")
    return ibr::tool::usage_error(tool, "-o must end in .png or .exr");
  if ((o.z || o.object) && ext != ".exr")
    return ibr::tool::usage_error(tool, "--aov needs an .exr output");
  auto cam = ibr::read_camera_file(camera_path);
  if (!cam) return ibr::tool::report(tool, cam.error());
  if (auto s = ibr::synth::write_ground_truth(name, *cam, o, output); !s)
    return ibr::tool::report(tool, s.error());
  report.stage("render");
  return ibr::tool::kOk;
}
