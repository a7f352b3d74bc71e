// ibr-export --format scene (edit/export.hpp): the edited references as a new ibr scene. The
// thesis' edits are per-reference-pixel masks and colors (thesis ch. 3-5); flattening bakes
// them into each reference's own images, so the scene renders as the state does without it.
#include <cmath>
#include <map>
#include <set>

#include "core/file_io.hpp"
#include "core/image.hpp"
#include "core/json_io.hpp"
#include "core/timer.hpp"
#include "edit/export_detail.hpp"
#include "state/workspace.hpp"

namespace ibr {

namespace fs = std::filesystem;
using namespace export_detail;

Result<ExportStats> export_scene(RenderContext& ctx, std::span<const Scene> scenes,
                                 const State& state, const fs::path& out_dir, bool force,
                                 std::span<const fs::path> inputs) {
  ExportStats stats;
  State drawn = state;
  drawn.render.dim_inactive = false;
  IBR_TRY(folder, start_folder(out_dir, force, {"images", "depth"}, input_files(scenes, inputs)));
  auto t0 = Clock::now();
  IBR_TRY(list, load_draw_list(ctx.pool(), scenes, drawn));
  stats.ms_load = ms_since(t0);
  stats.pixels_warped = list.pixels_warped;
  if (list.items.empty()) return fail(out_dir.string() + ": the state draws nothing to export");
  t0 = Clock::now();
  Json components = Json::array();
  std::set<std::string> names;
  std::vector<std::uint8_t> named(state.components.size(), 0);
  std::map<std::size_t, Json> manifests;  // of the scenes whose cameras are copied
  for (std::size_t k = 0; k < list.items.size(); ++k) {
    const DrawItem& it = list.items[k];
    const glm::dmat4& m = it.world_from_object;
    if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1)
      return fail("layer " + state.layers[it.layer].name +
                  ": a projective layer transform has no camera to export");
    const std::string& base = state.components[it.component].name;
    const std::string want =
        named[it.component] ? state.layers[it.layer].name + "." + base : base;
    named[it.component] = 1;
    std::string name = want;
    for (int d = 2; !names.insert(name).second; ++d) name = want + "_" + std::to_string(d);
    const std::string stem = "component" + std::to_string(k);
    const Camera& cam = it.info->camera;
    const glm::dmat3 L(m);
    const glm::dmat3 P = L * cam.P;
    const glm::dvec3 eyep = glm::dvec3(m * glm::dvec4(cam.eyep, 1.0));
    const bool identity = m == glm::dmat4(1.0);
    // World points are M (eyep + P x z) = eyep' + P' x z with P' = L P: the depth along the
    // axis is z again, for P' as written; the loader scales P' to canonical by k (camera.cpp),
    // so z becomes z zk. Range scales as z does under a similarity (L^T L = s^2 I: zk = s);
    // under any other placement range depth is written as z.
    Camera placed;
    placed.P = P;
    const double canon = glm::dot(placed.axis(), P[2]);
    const double zk = std::abs(canon - 1.0) > 1e-12 ? canon : 1.0;
    const glm::dmat3 LtL = glm::transpose(L) * L;
    bool similarity = LtL[0][0] > 0;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b)
        similarity = similarity && std::abs(LtL[a][b] - (a == b ? LtL[0][0] : 0.0)) <=
                                       1e-9 * LtL[0][0];
    }
    const bool as_z = it.info->depth_kind == DepthKind::kZ || !similarity;
    const int w = cam.width, h = cam.height;
    const Image& disp = it.data->disparity;
    const Image& stored = it.data->depth;  // stored * depth_scale
    Image depth(w, h, 1), color(w, h, 3);
    const Image& src = it.colors();
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const std::size_t p = std::size_t(j) * w + i;
        for (int c = 0; c < 3; ++c) color.pixels[3 * p + c] = src.pixels[p * src.channels + c];
        const float d = disp.pixels[p];
        if (!(d > 0) || (it.mask && !(*it.mask)[p])) continue;
        const bool same_kind = it.info->depth_kind == DepthKind::kZ || similarity;
        depth.pixels[p] = !same_kind ? float(zk / double(d))  // range written as z
                          : zk == 1.0 ? stored.pixels[p]
                                     : float(double(stored.pixels[p]) * zk);
      }
    }
    const std::string cfile = "images/" + stem + ".exr", dfile = "depth/" + stem + ".exr";
    IBR_CHECK(write_image(folder.temp / cfile, color));
    IBR_CHECK(write_image(folder.temp / dfile, depth));
    // An unplaced reference keeps its manifest's camera object as written (the same camera,
    // bit for bit, once parsed), a placed one the thesis form of the placed camera.
    Json camera = {{"eyep", {eyep.x, eyep.y, eyep.z}}, {"P", rows_of(P)}};
    if (identity) {
      const std::size_t sc = state.components[it.component].scene;
      if (!manifests.count(sc)) {
        IBR_TRY(j, read_json_file(scenes[sc].manifest_path));
        manifests.emplace(sc, std::move(j));
      }
      for (const Json& c : manifests.at(sc).at("components")) {
        if (c.value("name", "") == it.info->name) camera = c.at("camera");
      }
    }
    components.push_back(Json{{"name", name},
                              {"color", cfile},
                              {"depth", dfile},
                              {"depth_kind", as_z ? "z" : "range"},
                              {"camera", std::move(camera)}});
  }
  const Json doc{{"ibr_scene", kSceneVersion},
                 {"name", scenes[0].name},
                 {"units", scenes[0].units},
                 {"components", std::move(components)}};
  const fs::path manifest = folder.temp / "scene.json";
  if (auto s = scene_from_json(doc, manifest); !s)
    return fail(out_dir.string() + ": the flattened scene is invalid: " + s.error().message);
  IBR_CHECK(write_manifest(manifest, doc));
  IBR_CHECK(finish_folder(folder));
  stats.components = list.items.size();
  stats.ms_write = ms_since(t0);
  return stats;
}

}  // namespace ibr
