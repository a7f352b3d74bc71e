// Many displays from one load (render/sequence.hpp).
#include "render/sequence.hpp"

#include <future>
#include <memory>

#include "core/timer.hpp"
#include "render/mesh.hpp"

namespace ibr {

Status render_sequence(std::span<const Scene> scenes, const State& state,
                       std::span<const Camera> displays, const SequenceOptions& options,
                       const std::function<Status(std::size_t, RenderResult&)>& sink,
                       SequenceStats& stats,
                       const std::function<Status(const DrawList&)>& with_list) {
  // Every display's references are chosen up front, each as if alone (so a frame's choice
  // does not depend on the others, nor on how the displays were split), and only the
  // components some display chose are read (all drawn ones when with_list wants them).
  auto t0 = Clock::now();
  DrawSelection selection;
  selection.choice = options.references;
  selection.displays = displays;
  selection.load_all = bool(with_list);
  if (!displays.empty()) selection.display = displays[0];
  IBR_TRY(list,
          load_draw_list(scenes, state, options.disabled, displays.empty() ? nullptr : &selection));
  stats.ms_load += ms_since(t0);
  stats.pixels_warped += list.pixels_warped;
  stats.components_loaded += list.data.size();
  const RenderSettings& rs = options.settings;
  std::unique_ptr<gl::Context> context;
  if (rs.mode != RenderMode::kPoint && !displays.empty()) {
    IBR_TRY(c, gl::create_context());
    context = std::move(c);
  }
  auto items_for = [&](std::size_t k) {
    std::vector<DrawItem> items;
    for (const DrawItem& it : list.items) {
      if (list.chosen[k][it.component]) items.push_back(it);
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
    IBR_TRY(r, render(items_for(k), displays[k], rs, context.get(), &meshes));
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
