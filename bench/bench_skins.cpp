// bench-skins: how well the skin test (thesis §4.7) separates skins from surfaces, per
// threshold, on an ibr-synth scene (definitions: tests/support/skin_score.hpp). Prints CSV:
// threshold, skin quads, % of them removed (recall), surface quads, % of them removed, precision (%
// of removed quads that are skins). usage: bench-skins SCENE.json [THRESHOLD...]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "pipeline/scene_render.hpp"
#include "render/render.hpp"
#include "support/skin_score.hpp"
#include "synth/raster.hpp"
#include "synth/synth.hpp"

int main(int argc, char** argv) {
  using namespace ibr;
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench-skins SCENE.json [THRESHOLD...]\n");
    return 2;
  }
  auto scene = load_scene(argv[1]);
  if (!scene) return 1;
  auto synth_scene = synth::make_scene(scene->name);
  auto context = gl::create_context();
  if (!synth_scene || !context) return 1;
  ThreadPool pool;
  auto list = load_draw_list(pool, *scene, initial_state(*scene));
  if (!list) return 1;
  std::vector<double> thresholds;
  for (int k = 2; k < argc; ++k) thresholds.push_back(std::atof(argv[k]));
  if (thresholds.empty()) thresholds = {0.9, 0.95, 0.97, 0.98, 0.99, 0.995, 1.0};
  std::printf(
      "threshold,skin_quads,skins_removed_pct,surface_quads,surfaces_removed_pct,precision_pct\n");
  std::vector<Image> objects;
  for (const DrawItem& item : list->items) {
    objects.push_back(synth::rasterize(*synth_scene, item.info->camera, **context)->object);
  }
  for (double t : thresholds) {
    const testdata::SkinScore s = testdata::score_skin_test(list->items, objects, t);
    const double removed = double(s.skins_removed + s.surfaces_removed);
    std::printf("%.3f,%llu,%.2f,%llu,%.3f,%.2f\n", t, (unsigned long long)s.skins,
                100.0 * s.skins_removed / std::max<std::uint64_t>(s.skins, 1),
                (unsigned long long)s.surfaces,
                100.0 * s.surfaces_removed / std::max<std::uint64_t>(s.surfaces, 1),
                removed > 0 ? 100.0 * s.skins_removed / removed : 0.0);
  }
  return 0;
}
