// bench-render: render() of a scene from a display camera, excluding file I/O and context
// start (the performance targets). Loads the components once, then renders each
// mode REPEATS times and prints one JSON line per mode with the median total and per-stage
// milliseconds and the counters.
// usage: bench-render SCENE.json CAMERA.json [REPEATS] [MODES...]
//   modes: point line triangle, triangle-nocull (triangle without ViewCull's culling),
//   triangle-nomerge (triangle without merging planar quads, render/mesh.hpp),
//   triangle-noprune (triangle drawing every reference whole, render/prune.hpp), cut
//   (classify the view's central quarter against a triangle z-buffer and cut it), paint (the
//   ibr-paint work: render the view with its z-buffer, paint a 40 px stroke across it on the
//   canvas, classify and commit) and relight (render, normals, the same stroke's footprint,
//   classify, light)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "bench_stats.hpp"
#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/paint.hpp"
#include "pipeline/scene_render.hpp"
#include "raster/canvas.hpp"
#include "render/normals.hpp"
#include "render/render.hpp"
#include "render/render_shortcuts.hpp"

namespace {
using ibr::bench::median;
}  // namespace

int main(int argc, char** argv) {
  using namespace ibr;
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench-render SCENE.json CAMERA.json [REPEATS] [MODES...]\n");
    return 2;
  }
  auto scene = load_scene(argv[1]);
  auto cam = read_camera_file(argv[2]);
  if (!scene || !cam) {
    std::fprintf(stderr, "bench-render: error: %s\n",
                 (!scene ? scene.error() : cam.error()).message.c_str());
    return 1;
  }
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 7;
  std::vector<std::string> modes;
  for (int k = 4; k < argc; ++k) modes.push_back(argv[k]);
  if (modes.empty()) modes = {"point", "triangle"};
  RenderContext ctx;
  auto state_list = load_draw_list(ctx.pool(), *scene, initial_state(*scene));
  if (!state_list) {
    std::fprintf(stderr, "bench-render: error: %s\n", state_list.error().message.c_str());
    return 1;
  }
  const std::vector<DrawItem>& items = state_list->items;
  if (!ctx.gl()) return 1;
  State state = initial_state(*scene);
  DisplayView view{"bench", *cam};
  Selection box{cam->width, cam->height,
                std::vector<std::uint8_t>(std::size_t(cam->width) * cam->height, 0)};
  add_box(box, {cam->width * 0.25, cam->height * 0.25, cam->width * 0.75, cam->height * 0.75});
  for (const std::string& m : modes) {
    if (m == "cut") {  // classify the central quarter of the view and cut it (triangle z-buffer)
      std::vector<double> ms;
      std::uint64_t hits = 0;
      for (int r = 0; r < repeats; ++r) {
        State st = state;
        auto t0 = std::chrono::steady_clock::now();
        auto h = classify(ctx, st, *state_list, view, box, kDefaultTolerance);
        if (!h) return 1;
        apply_cut(st, *h, {});
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        hits = h->count;
      }
      std::printf("{\"mode\": \"cut\", \"repeats\": %d, \"total_ms\": %.1f, \"hits\": %llu}\n",
                  repeats, median(ms), (unsigned long long)hits);
      continue;
    }
    if (m == "paint" || m == "relight") {
      const std::vector<double> stroke{cam->width * 0.2, cam->height * 0.5, cam->width * 0.8,
                                       cam->height * 0.45};
      std::vector<double> ms;
      std::uint64_t hits = 0;
      for (int r = 0; r < repeats; ++r) {
        State st = state;
        auto t0 = std::chrono::steady_clock::now();
        auto shown = render(ctx, items, *cam, classify_settings(st));
        if (!shown) return 1;
        Selection sel{cam->width, cam->height, {}};
        Canvas canvas;
        NormalMap normals;
        if (m == "paint") {
          canvas = make_canvas(shown->color);
          paint_stroke(canvas, stroke, 40, {1, 0, 0});
          sel.selected = canvas.painted;
        } else {
          normals = normals_from_z(shown->z, *cam, ctx.pool());
          sel.selected = stroke_footprint(cam->width, cam->height, stroke, 40);
        }
        auto h = classify_against(ctx.pool(), st, *state_list, view, sel, kDefaultTolerance,
                                  shown->z, true);
        if (!h) return 1;
        if (m == "paint") {
          commit_paint(st, *h, canvas.color);
        } else {
          Light light;
          light.direction = {0, 1, 0};
          if (!apply_light(st, *h, *state_list, normals.n, light)) return 1;
        }
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        hits = h->count;
      }
      std::printf("{\"mode\": \"%s\", \"repeats\": %d, \"total_ms\": %.1f, \"hits\": %llu}\n",
                  m.c_str(), repeats, median(ms), (unsigned long long)hits);
      continue;
    }
    RenderSettings s;
    s.mode = m == "point"  ? RenderMode::kPoint
             : m == "line" ? RenderMode::kLine
                           : RenderMode::kTriangle;
    RenderShortcuts x;
    x.cull_empty = m != "triangle-nocull";
    x.merge_planar = m != "triangle-nomerge";
    s.prune = m != "triangle-noprune";
    std::map<std::string, std::vector<double>> t;
    RenderStats last;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      auto out = render(ctx, items, *cam, s, x);
      double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (!out) return 1;
      last = out->stats;
      t["total"].push_back(ms);
      t["mesh"].push_back(last.ms_mesh);
      t["raster"].push_back(last.ms_raster);
      t["readback"].push_back(last.ms_readback);
    }
    std::printf(
        "{\"mode\": \"%s\", \"repeats\": %d, \"total_ms\": %.1f, \"mesh_ms\": %.1f, "
        "\"raster_ms\": %.1f, \"readback_ms\": %.1f, \"points\": %llu, "
        "\"triangles_drawn\": %llu, \"triangles_pruned\": %llu, \"triangles_culled\": %llu, "
        "\"triangles_skin\": %llu}\n",
        m.c_str(), repeats, median(t["total"]), median(t["mesh"]), median(t["raster"]),
        median(t["readback"]), (unsigned long long)last.points_drawn,
        (unsigned long long)last.triangles_drawn, (unsigned long long)last.triangles_pruned,
        (unsigned long long)last.triangles_culled, (unsigned long long)last.triangles_skin);
  }
  return 0;
}
