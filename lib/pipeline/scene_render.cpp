// Rendering a state from a display camera (pipeline/scene_render.hpp): the GL context beside the
// draw list (pipeline/draw_list.cpp), the mask sheet, writing renders, --stats.
#include "pipeline/scene_render.hpp"

#include <algorithm>
#include <thread>

#include "core/thumbnails.hpp"
#include "core/timer.hpp"
#include "render/points.hpp"
#include "scene/pack.hpp"
#include "state/workspace.hpp"

namespace ibr {

Result<SceneRender> render_scene(RenderContext& ctx, std::span<const Scene> scenes,
                                 const State& state, const Camera& display,
                                 const RenderSettings& settings,
                                 const std::vector<std::string>& disabled,
                                 const ReferenceChoice& references) {
  SceneRender out;
  auto t0 = Clock::now();
  // Line and triangle modes: the GL library loads on a thread of its own while the images
  // decode (its errors come again, with the same words, from the context's gl() below).
  std::thread gl_loader;
  if (settings.mode != RenderMode::kPoint)
    gl_loader = std::thread([b = ctx.gl_backend()] { (void)gl::load_backend(b); });
  const DrawSelection select{display, references};
  auto listed = load_draw_list(ctx.pool(), scenes, state, disabled, &select, kDrawOnly);
  if (gl_loader.joinable()) gl_loader.join();
  IBR_TRY(list, std::move(listed));
  out.stats.pixels_warped = list.pixels_warped;
  out.stats.components_loaded = list.data.size();
  out.stats.selection = list.selection;
  out.stats.ms_select = list.ms_select;
  out.stats.ms_load = ms_since(t0) - list.ms_select;
  if (settings.mode != RenderMode::kPoint) {  // point mode needs no GL (render/points.hpp)
    t0 = Clock::now();
    IBR_CHECK(ctx.gl());
    out.stats.ms_context = ms_since(t0);
  }
  IBR_TRY(r, render(ctx, list.items, display, settings));
  out.result = std::move(r);
  out.stats.render = out.result.stats;
  return out;
}

Result<Image> mask_sheet(std::span<const Scene> scenes, const State& state, int thumb) {
  std::vector<const std::vector<Sublayer>*> rows;
  for (const Layer& l : state.layers) rows.push_back(&l.sublayers);
  if (state.clipboard && !state.clipboard->sublayers.empty())
    rows.push_back(&state.clipboard->sublayers);
  const int cols = int(state.components.size());
  Image sheet = thumbnail_sheet(cols, int(rows.size()), thumb);
  for (int c = 0; c < cols; ++c) {
    const ComponentRef& cr = state.components[c];
    IBR_TRY(img, load_component_color(component_info(scenes, state, c)));
    const glm::vec3 hue = component_hue(std::uint32_t(c));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      Mask on(std::size_t(cr.width) * cr.height, 0);
      for (const Sublayer& sub : *rows[r]) {
        IBR_TRY(m, decode_mask(sub.masks[c], cr.width, cr.height));
        for (std::size_t p = 0; p < on.size(); ++p) on[p] |= m[p];
      }
      // Off pixels count in the mean as black.
      draw_thumbnail(sheet, thumb, c, int(r), img.width, img.height, [&](int i, int j, int ch) {
        if (!on[std::size_t(j) * img.width + i]) return 0.0;
        return 0.5 * img.at(i, j, ch) + 0.5 * hue[ch];
      });
    }
  }
  return sheet;
}

Status write_render(const std::filesystem::path& path, const RenderResult& r, const Aovs& aovs) {
  std::string ext = path.extension().string();
  bool exr = ext == ".exr" || ext == ".EXR";
  if (!exr && (aovs.z || aovs.ids())) {
    return fail(path.string() + ": AOVs need an .exr output");
  }
  if (!exr) return write_image(path, r.color);
  WriteOptions opt;
  opt.channel_names = {"R", "G", "B", "A"};
  int extra = 0;
  if (aovs.z) opt.channel_names.push_back("Z"), ++extra;
  const char* id_names[3] = {"component", "source", "layer"};
  const bool id_on[3] = {aovs.component, aovs.source, aovs.layer};
  for (int k = 0; k < 3; ++k) {
    if (id_on[k]) opt.channel_names.push_back(id_names[k]), ++extra;
  }
  const int nc = 4 + extra;
  Image img(r.color.width, r.color.height, nc);
  const std::size_t n = std::size_t(img.width) * img.height;
  for (std::size_t p = 0; p < n; ++p) {
    float* o = &img.pixels[p * nc];
    for (int c = 0; c < 4; ++c) o[c] = r.color.pixels[4 * p + c];
    int c = 4;
    if (aovs.z) o[c++] = r.z.pixels[p];
    for (int k = 0; k < 3; ++k) {
      if (!id_on[k]) continue;
      std::uint32_t v = r.ids[4 * p + k];
      o[c++] = v == ~0u ? -1.f : float(v);
    }
  }
  return write_image(path, img, opt);
}

Json stats_json(const SceneRenderStats& s) {
  const RenderStats& r = s.render;
  const SelectStats& sel = s.selection;
  return Json{{"components_loaded", s.components_loaded},
              {"components_selected", sel.selected},
              {"references",
               {{"candidates", sel.candidates},
                {"proxies_fetched", sel.proxies_fetched},
                {"cells", sel.cells},
                {"cells_seen", sel.cells_seen},
                {"cells_covered", sel.cells_covered}}},
              {"pixels_warped", s.pixels_warped},
              {"points_drawn", r.points_drawn},
              {"triangles_built", r.triangles_built},
              {"triangles_drawn", r.triangles_drawn},
              {"triangles_skin", r.triangles_skin},
              {"triangles_culled", r.triangles_culled},
              {"triangles_pruned", r.triangles_pruned},
              {"seams_drawn", r.seams_drawn},
              {"quads_merged", r.quads_merged},
              {"aov_readbacks", r.aov_readbacks},
              {"cache_loads", r.cache_loads},
              {"ms",
               {{"context", s.ms_context},
                {"select", s.ms_select},
                {"load", s.ms_load},
                {"mesh", r.ms_mesh},
                {"raster", r.ms_raster},
                {"readback", r.ms_readback},
                {"post", r.ms_post},
                {"write", s.ms_write}}}};
}

}  // namespace ibr
