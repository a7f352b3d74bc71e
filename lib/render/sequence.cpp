// Many displays from one load (render/sequence.hpp).
#include "render/sequence.hpp"

#include <future>
#include <memory>

#include "core/timer.hpp"
#include "render/mesh.hpp"
#include "render/select.hpp"
#include "scene/proxy.hpp"
#include "state/workspace.hpp"

namespace ibr {

Status render_sequence(std::span<const Scene> scenes, const State& state,
                       std::span<const Camera> displays, const SequenceOptions& options,
                       const std::function<Status(std::size_t, RenderResult&)>& sink,
                       SequenceStats& stats,
                       const std::function<Status(const DrawList&)>& with_list) {
  auto t0 = Clock::now();
  IBR_TRY(list, load_draw_list(scenes, state, options.disabled));
  stats.ms_load += ms_since(t0);
  stats.pixels_warped += list.pixels_warped;
  stats.components_loaded += list.data.size();
  const RenderSettings& rs = options.settings;
  std::unique_ptr<gl::Context> context;
  if (rs.mode != RenderMode::kPoint) {
    IBR_TRY(c, gl::create_context());
    context = std::move(c);
  }
  // Per display, the references that draw it: candidates are the loaded components, with one
  // placement per item; their proxies come from the loaded depth, made once.
  using Kind = ReferenceChoice::Kind;
  const ReferenceChoice& choice = options.references;
  std::vector<std::uint32_t> cand_component;  // candidate -> state component
  std::vector<SelectCandidate> cands;
  std::vector<const ComponentData*> cand_data;
  for (const DrawItem& it : list.items) {
    std::size_t k = 0;
    while (k < cand_component.size() && cand_component[k] != it.component) ++k;
    if (k == cand_component.size()) {
      cand_component.push_back(it.component);
      cands.push_back({&it.info->camera, {}});
      cand_data.push_back(it.data);
    }
    SelectCandidate::Placement pl;
    pl.world_from_object = it.world_from_object;
    if (it.mask) pl.blocks = block_mask(*it.mask, it.info->camera.width, it.info->camera.height);
    cands[k].placements.push_back(std::move(pl));
  }
  std::vector<DepthProxy> proxies;
  if (choice.kind == Kind::kAuto || choice.kind == Kind::kCount) {
    for (const ComponentData* d : cand_data) proxies.push_back(make_proxy(d->disparity));
  }
  auto items_for = [&](const Camera& cam) -> Result<std::vector<DrawItem>> {
    std::vector<std::uint8_t> keep(state.components.size(), 0);
    if (choice.kind == Kind::kAll ||
        (choice.kind == Kind::kAuto && cands.size() <= std::size_t(kSelectViews))) {
      return list.items;
    }
    if (choice.kind == Kind::kNames) {
      for (const std::string& name : choice.names) {
        for (std::size_t c = 0; c < state.components.size(); ++c) {
          if (state.components[c].name != name) continue;
          if (!list.drawn[c])
            return fail("--references: component \"" + name +
                        "\" is not drawn (disabled, or off in every visible layer)");
          keep[c] = 1;
        }
      }
    } else {
      auto fetch = [&](std::size_t k) -> Result<DepthProxy> { return proxies[k]; };
      IBR_TRY(chosen, select_references(cam, cands, choice, fetch, nullptr));
      for (std::size_t k : chosen) keep[cand_component[k]] = 1;
    }
    std::vector<DrawItem> items;
    for (const DrawItem& it : list.items) {
      if (keep[it.component]) items.push_back(it);
    }
    return items;
  };
  struct Writer {
    std::future<Status> pending;
    Status wait() {
      if (!pending.valid()) return {};
      return pending.get();
    }
    ~Writer() {
      if (pending.valid()) pending.wait();
    }
  } writer;
  MeshCache meshes;  // the items' meshes, built on first use, for every frame
  for (std::size_t k = 0; k < displays.size(); ++k) {
    if (options.before) options.before(k, displays.size());
    t0 = Clock::now();
    IBR_TRY(items, items_for(displays[k]));
    IBR_TRY(r, render(items, displays[k], rs, context.get(), &meshes));
    stats.ms_render += ms_since(t0);
    auto out = std::make_shared<RenderResult>(std::move(r));
    IBR_CHECK(writer.wait());
    if (k > 0) ++stats.frames;
    writer.pending = std::async(std::launch::async, [&sink, k, out] { return sink(k, *out); });
  }
  IBR_CHECK(writer.wait());
  if (!displays.empty()) ++stats.frames;
  if (with_list) IBR_CHECK(with_list(list));
  return {};
}

}  // namespace ibr
