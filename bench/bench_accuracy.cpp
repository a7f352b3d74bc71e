// bench-accuracy: what accuracy costs in time. Renders an ibr-synth scene from novel views
// with each accuracy setting and compares against the scene's ground truth (the same mesh
// rasterized from the display camera). Prints CSV, one line per setting and view:
//   setting,view,ms,psnr_db,psnr_covered_db,holes_pct,skin_pct
// ms:        median over REPEATS of render() (no file I/O, no context start)
// psnr_db:   over pixels where the ground truth has a surface, 8-bit sRGB, holes count as black
// psnr_covered_db: the same over the pixels the render covered (interpolation quality)
// holes_pct: of those pixels, the share the render left empty
// skin_pct:  of those pixels, the share drawn by a triangle whose three reference pixels
//            belong to different objects in the reference's object-id image
// Every setting draws all the references; "point-1 auto" and "triangle auto" draw those that
// --references auto chooses for the view (pipeline/select.hpp), with the selection's time in ms.
// usage: bench-accuracy [--only NAME,...] SCENE.json REPEATS CAMERA.json...
//   --only: just these settings (and their "auto" rows)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_stats.hpp"
#include "pipeline/scene_render.hpp"
#include "render/render.hpp"
#include "scene/scene.hpp"
#include "synth/raster.hpp"
#include "synth/synth.hpp"

namespace {

using namespace ibr;

struct Setting {
  const char* name;
  RenderSettings s;
};

std::vector<Setting> settings() {
  auto make = [](RenderMode m, int point, int ss, BlendMode b, HoleFill fill) {
    RenderSettings s;
    s.mode = m, s.point_size = point, s.supersample = ss, s.blend = b, s.fill_holes = fill;
    s.aovs.component = s.aovs.source = true;
    s.keep_meshes = true;
    return s;
  };
  auto unpruned = [](RenderSettings s) {
    s.prune = false;
    return s;
  };
  const auto Z = BlendMode::kZBuffer, W = BlendMode::kWeighted;
  const auto none = HoleFill::kNone, near = HoleFill::kNear, all = HoleFill::kAll;
  return {{"point-1", make(RenderMode::kPoint, 1, 1, Z, none)},
          {"point-2", make(RenderMode::kPoint, 2, 1, Z, none)},
          {"point-3", make(RenderMode::kPoint, 3, 1, Z, none)},
          {"point-1+fill", make(RenderMode::kPoint, 1, 1, Z, near)},
          {"line", make(RenderMode::kLine, 1, 1, Z, none)},
          {"triangle", make(RenderMode::kTriangle, 1, 1, Z, none)},
          {"triangle unpruned", unpruned(make(RenderMode::kTriangle, 1, 1, Z, none))},
          {"triangle+fill", make(RenderMode::kTriangle, 1, 1, Z, near)},
          {"triangle+fill all", make(RenderMode::kTriangle, 1, 1, Z, all)},
          {"triangle+ss2", make(RenderMode::kTriangle, 1, 2, Z, none)},
          {"triangle+weighted", make(RenderMode::kTriangle, 1, 1, W, none)},
          {"triangle+weighted+fill", make(RenderMode::kTriangle, 1, 1, W, near)}};
}

using ibr::bench::median;

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> only;  // empty: every setting
  if (argc > 2 && std::string(argv[1]) == "--only") {
    std::string list = argv[2];
    for (std::size_t start = 0; start <= list.size();) {
      const std::size_t comma = std::min(list.find(',', start), list.size());
      only.push_back(list.substr(start, comma - start));
      start = comma + 1;
    }
    argv += 2, argc -= 2;
  }
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: bench-accuracy [--only NAME,...] SCENE.json REPEATS CAMERA.json...\n");
    return 2;
  }
  auto scene = load_scene(argv[1]);
  if (!scene) {
    std::fprintf(stderr, "bench-accuracy: error: %s\n", scene.error().message.c_str());
    return 1;
  }
  const int repeats = std::max(1, std::atoi(argv[2]));
  auto synth_scene = synth::make_scene(scene->name);
  if (!synth_scene) {
    std::fprintf(stderr, "bench-accuracy: error: %s\n", synth_scene.error().message.c_str());
    return 1;
  }
  auto context = gl::create_context();
  if (!context) return 1;
  RenderContext ctx;           // made after `context`: it is current for the renders (ctx.gl())
  std::vector<Image> objects;  // reference object ids, rasterized from the same mesh
  for (const ComponentInfo& c : scene->components) {
    objects.push_back(synth::rasterize(*synth_scene, c.camera, **context)->object);
  }
  const State state = initial_state(*scene);
  auto all = load_draw_list(ctx.pool(), *scene, state);
  if (!all) {
    std::fprintf(stderr, "bench-accuracy: error: %s\n", all.error().message.c_str());
    return 1;
  }
  std::printf("setting,view,ms,psnr_db,psnr_covered_db,holes_pct,skin_pct\n");
  for (int v = 3; v < argc; ++v) {
    auto cam = read_camera_file(argv[v]);
    if (!cam) {
      std::fprintf(stderr, "bench-accuracy: error: %s\n", cam.error().message.c_str());
      return 1;
    }
    synth::Raster gt = *synth::rasterize(*synth_scene, *cam, **context);
    const DrawSelection select{*cam, {}};  // --references auto
    auto chosen = load_draw_list(ctx.pool(), *scene, state, {}, &select);
    if (!chosen) {
      std::fprintf(stderr, "bench-accuracy: error: %s\n", chosen.error().message.c_str());
      return 1;
    }
    const double ms_select = chosen->ms_select;  // proxies read and warped
    auto wanted = [&](const Setting& st) {
      return only.empty() || std::find(only.begin(), only.end(), st.name) != only.end();
    };
    std::vector<std::pair<Setting, bool>> runs;  // (setting, drawn by the auto selection)
    for (const Setting& st : settings()) {
      if (wanted(st)) runs.push_back({st, false});
    }
    for (const Setting& st : settings()) {
      const std::string n = st.name;
      if (wanted(st) && (n == "point-1" || n == "triangle")) runs.push_back({st, true});
    }
    for (const auto& [st, automatic] : runs) {
      const std::vector<DrawItem>& items = automatic ? chosen->items : all->items;
      std::vector<double> ms;
      RenderResult r;
      for (int k = 0; k < repeats; ++k) {
        auto t0 = std::chrono::steady_clock::now();
        auto out = render(ctx, items, *cam, st.s);
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        if (!out) {
          std::fprintf(stderr, "bench-accuracy: error: %s\n", out.error().message.c_str());
          return 1;
        }
        r = std::move(*out);
        if (automatic) ms.back() += ms_select;
      }
      double se = 0, se_covered = 0;
      std::size_t surface = 0, holes = 0, skins = 0;
      for (int j = 0; j < cam->height; ++j) {
        for (int i = 0; i < cam->width; ++i) {
          if (gt.z.at(i, j) <= 0) continue;
          ++surface;
          const float a = r.color.at(i, j, 3);
          holes += a <= 0;
          for (int c = 0; c < 3; ++c) {
            double got = a > 0 ? linear_to_srgb(r.color.at(i, j, c)) : 0.0;
            double d = got - linear_to_srgb(gt.color.at(i, j, c));
            se += d * d;
            se_covered += a > 0 ? d * d : 0.0;
          }
          const std::size_t p = std::size_t(j) * cam->width + i;
          const std::uint32_t comp = r.ids[4 * p], tri = r.ids[4 * p + 3];
          if (a <= 0 || tri == ~0u || st.s.mode == RenderMode::kPoint) continue;
          std::size_t item = 0;  // the item drawing component `comp` (one per component here)
          while (item < items.size() && items[item].component != comp) ++item;
          if (item == items.size() || comp >= objects.size()) continue;
          const std::uint32_t* t = &r.meshes[item].triangles[3 * std::size_t(tri)];
          const Image& obj = objects[comp];
          skins += !(obj.pixels[t[0]] == obj.pixels[t[1]] && obj.pixels[t[1]] == obj.pixels[t[2]]);
        }
      }
      const double mse = se / (3.0 * std::max<std::size_t>(surface, 1));
      const double mse_c = se_covered / (3.0 * std::max<std::size_t>(surface - holes, 1));
      const std::string name = std::string(st.name) + (automatic ? " auto" : "");
      std::printf("%s,%d,%.2f,%.3f,%.3f,%.3f,%.3f\n", name.c_str(), v - 3, median(ms),
                  10 * std::log10(1.0 / std::max(mse, 1e-12)),
                  10 * std::log10(1.0 / std::max(mse_c, 1e-12)), 100.0 * holes / surface,
                  100.0 * skins / surface);
      std::fflush(stdout);
    }
  }
  return 0;
}
