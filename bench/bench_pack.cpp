// bench-pack: what a packed scene costs to open and to select from (docs/design.md §7).
// Prints one JSON object: the milliseconds of load_scene, and the median over REPEATS rounds
// of the per-component mean of load_proxy, of load_component_parts of depth only for one tile
// in four, and of load_component (all measured in one process, page-cached).
// usage: bench-pack SCENE.json [REPEATS]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench_stats.hpp"
#include "core/timer.hpp"
#include "scene/pack.hpp"
#include "scene/scene.hpp"

namespace {

using ibr::Clock;
using ibr::ms_since;

using ibr::bench::median;

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench-pack SCENE.json [REPEATS]\n");
    return 2;
  }
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  auto t0 = Clock::now();
  auto scene = ibr::load_scene(argv[1]);
  const double ms_scene = ms_since(t0);
  if (!scene) {
    std::fprintf(stderr, "bench-pack: error: %s\n", scene.error().message.c_str());
    return 1;
  }
  const double n = double(scene->components.size());
  std::vector<double> proxy, parts, whole;
  for (int r = 0; r < repeats; ++r) {
    t0 = Clock::now();
    for (const auto& c : scene->components) {
      if (!ibr::load_proxy(c)) return 1;
    }
    proxy.push_back(ms_since(t0) / n);
    t0 = Clock::now();
    for (const auto& c : scene->components) {
      const int tiles = ((c.camera.width + 31) / 32) * ((c.camera.height + 31) / 32);
      ibr::TileSet set(std::size_t(tiles), 0);
      for (int t = 0; t < tiles; t += 4) set[std::size_t(t)] = 1;
      if (!ibr::load_component_parts(c, {false, &set})) return 1;
    }
    parts.push_back(ms_since(t0) / n);
    t0 = Clock::now();
    for (const auto& c : scene->components) {
      if (!ibr::load_component(c)) return 1;
    }
    whole.push_back(ms_since(t0) / n);
  }
  std::printf(
      "{\"components\": %zu, \"ms_load_scene\": %.3f, \"ms_load_proxy\": %.3f, "
      "\"ms_depth_quarter_tiles\": %.3f, \"ms_load_component\": %.3f}\n",
      scene->components.size(), ms_scene, median(proxy), median(parts), median(whole));
  return 0;
}
