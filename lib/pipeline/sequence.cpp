// Many displays from one load (pipeline/sequence.hpp).
#include "pipeline/sequence.hpp"

#include <future>
#include <memory>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "render/render_context.hpp"
#include "state/workspace.hpp"

namespace ibr {

namespace {

// A loaded component's estimated bytes: color (3 floats), depth, disparity, a mask byte.
std::uint64_t component_bytes(const ComponentInfo& info) {
  return std::uint64_t(info.camera.width) * std::uint64_t(info.camera.height) * (12 + 4 + 4 + 1);
}

// The displays split in contiguous blocks whose chosen references (plan[k]: display k's,
// per component) fit `budget` bytes; a block has at least one display, however many bytes
// its references take.
std::vector<std::pair<std::size_t, std::size_t>> budget_blocks(
    std::span<const Scene> scenes, const State& state,
    const std::vector<std::vector<std::uint8_t>>& plan, std::uint64_t budget) {
  std::vector<std::pair<std::size_t, std::size_t>> blocks;
  std::vector<std::uint8_t> in(state.components.size(), 0);
  std::uint64_t bytes = 0;
  std::size_t begin = 0;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    auto added = [&] {
      std::uint64_t b = 0;
      for (std::size_t c = 0; c < in.size(); ++c) {
        if (plan[k][c] && !in[c]) b += component_bytes(component_info(scenes, state, c));
      }
      return b;
    };
    std::uint64_t add = added();
    if (k > begin && bytes + add > budget) {
      blocks.push_back({begin, k});
      std::fill(in.begin(), in.end(), std::uint8_t(0));
      bytes = 0, begin = k, add = added();
    }
    for (std::size_t c = 0; c < in.size(); ++c) in[c] |= plan[k][c];
    bytes += add;
  }
  blocks.push_back({begin, plan.size()});
  return blocks;
}

}  // namespace

Status render_sequence(RenderContext& ctx, std::span<const Scene> scenes, const State& state,
                       std::span<const Camera> displays, const SequenceOptions& options,
                       const std::function<Status(std::size_t, RenderResult&)>& sink,
                       SequenceStats& stats,
                       const std::function<Status(const DrawList&)>& with_list) {
  // Every display's references are chosen up front, each as if alone (so a frame's choice
  // does not depend on the others, nor on how the displays were split), and only the
  // components some display chose are read (all drawn ones when with_list wants them). When
  // the state's references do not fit the budget, the displays are drawn in contiguous
  // blocks whose chosen references do, each block loading its own.
  DrawSelection selection;
  selection.choice = options.references;
  selection.displays = displays;
  selection.load_all = bool(with_list);
  std::uint64_t all_bytes = 0;
  for (std::size_t c = 0; c < state.components.size(); ++c) {
    const ComponentInfo& info = component_info(scenes, state, c);
    if (!info.skipped) all_bytes += component_bytes(info);
  }
  std::vector<std::vector<std::uint8_t>> plan;  // per display, when drawn in blocks
  std::vector<std::pair<std::size_t, std::size_t>> blocks{{0, displays.size()}};
  auto t0 = Clock::now();
  if (!with_list && !displays.empty() && all_bytes > options.budget_bytes) {
    selection.choose_only = true;
    IBR_TRY(chosen, load_draw_list(ctx.pool(), scenes, state, options.disabled, &selection));
    plan = std::move(chosen.chosen);
    blocks = budget_blocks(scenes, state, plan, options.budget_bytes);
  }
  stats.ms_load += ms_since(t0);
  const RenderSettings& rs = options.settings;
  if (rs.mode != RenderMode::kPoint && !displays.empty()) IBR_CHECK(ctx.gl());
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
  for (const auto& [k0, k1] : blocks) {
    t0 = Clock::now();
    DrawSelection names;  // a block: the references its displays chose, by name
    if (!plan.empty()) {
      names.choice.kind = ReferenceChoice::Kind::kNames;
      for (std::size_t c = 0; c < state.components.size(); ++c) {
        bool any = false;
        for (std::size_t k = k0; k < k1; ++k) any = any || plan[k][c];
        if (any) names.choice.names.push_back(state.components[c].name);
      }
    }
    IBR_TRY(list, load_draw_list(ctx.pool(), scenes, state, options.disabled,
                                 !plan.empty()      ? &names
                                 : displays.empty() ? nullptr
                                                    : &selection,
                                 kDrawOnly));
    stats.ms_load += ms_since(t0);
    stats.pixels_warped += list.pixels_warped;
    stats.components_loaded += list.data.size();
    const std::vector<std::vector<std::uint8_t>>& chosen = plan.empty() ? list.chosen : plan;
    for (std::size_t k = k0; k < k1; ++k) {
      if (options.before) options.before(k, displays.size());
      t0 = Clock::now();
      std::vector<DrawItem> items;
      for (const DrawItem& it : list.items) {
        if (chosen[k][it.component]) items.push_back(it);
      }
      IBR_TRY(r, render(ctx, items, displays[k], rs));
      stats.ms_render += ms_since(t0);
      stats.cache_loads += r.stats.cache_loads;
      auto out = std::make_shared<RenderResult>(std::move(r));
      IBR_CHECK(writer.wait());
      if (k > 0) ++stats.frames;
      // The frame is written beside the next one's render; on this thread, when the
      // context's pool has one thread.
      const auto policy = ctx.pool().size() > 1 ? std::launch::async : std::launch::deferred;
      // The frame's images go back to the context's pool once written.
      writer.pending = std::async(policy, [&sink, k, out, images = ctx.images] {
        Status written = sink(k, *out);
        images->give(std::move(out->color));
        images->give(std::move(out->z));
        return written;
      });
    }
    ctx.meshes.drop_unused();  // the block's references go
    if (with_list) {
      IBR_CHECK(writer.wait());
      if (!displays.empty()) ++stats.frames;
      IBR_CHECK(with_list(list));
      return {};
    }
  }
  IBR_CHECK(writer.wait());
  if (!displays.empty()) ++stats.frames;
  return {};
}

}  // namespace ibr
