// What a state draws (pipeline/scene_render.hpp: load_draw_list): its layers' sublayers grouped by
// component and transform, the references --references keeps (pipeline/select.hpp) and their
// pixels, loaded in parallel, with masks and paint applied (docs/design.md §6.1, §7).
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "pipeline/scene_render.hpp"
#include "render/content_key.hpp"
#include "scene/pack.hpp"
#include "scene/proxy.hpp"
#include "state/surface.hpp"
#include "state/workspace.hpp"
#include "warp/warp.hpp"

namespace ibr {

namespace {

// The sublayers of one component drawn with one transform (load_draw_list).
struct DrawGroup {
  std::size_t component;
  glm::dmat4 transform;
  std::uint32_t layer;
  bool dimmed;  // inactive while the state dims inactive layers: never merged with the active
  std::vector<const std::string*> masks;
  std::vector<const Sublayer*> subs;  // the sublayers of `masks`, for their paint
  bool surfaced = false;              // a member has surfaces of its own (state/surface.hpp)
};
// The candidates' proxies for the selection (pipeline/select.hpp). Packed: the stored proxy;
// unpacked: from the component's depth, loaded whole and kept in `keep` for the load that
// follows (which then reads only its color).
Result<DepthProxy> proxy_of(const ComponentInfo& info, std::optional<ComponentData>& keep) {
  if (info.packed()) return load_proxy(info);
  IBR_TRY(depth, load_component_parts(info, {false, nullptr}));
  DepthProxy p = make_proxy(depth.disparity);
  keep = std::move(depth);
  return p;
}

// load_components, where `fetched[k]`, when set, is component k's depth already loaded (by
// proxy_of): only its color is read. Without `keep_depth`, no ComponentData keeps its depth.
std::vector<Result<ComponentData>> load_with(std::span<const ComponentInfo* const> infos,
                                             std::vector<std::optional<ComponentData>> fetched,
                                             bool keep_depth, ThreadPool& pool) {
  std::vector<const ComponentInfo*> rest;
  std::vector<std::size_t> rest_at, color_at;
  for (std::size_t k = 0; k < infos.size(); ++k) {
    (fetched[k] ? color_at : rest_at).push_back(k);
    if (!fetched[k]) rest.push_back(infos[k]);
  }
  std::vector<Result<ComponentData>> out(infos.size(), fail(""));
  std::vector<Result<ComponentData>> loaded = load_components(rest, pool.size(), keep_depth);
  for (std::size_t r = 0; r < rest_at.size(); ++r) out[rest_at[r]] = std::move(loaded[r]);
  for_each_task(pool, color_at.size(), [&](std::size_t t) {
    const std::size_t k = color_at[t];
    auto color = load_component_color(*infos[k]);
    ComponentData& d = *fetched[k];
    if (!color) {
      out[k] = std::unexpected(color.error());
    } else if (color->width != d.depth.width || color->height != d.depth.height) {
      out[k] = fail(infos[k]->name + ": color and depth sizes differ (" +
                    std::to_string(color->width) + "x" + std::to_string(color->height) + " vs " +
                    std::to_string(d.depth.width) + "x" + std::to_string(d.depth.height) + ")");
    } else {
      d.color = std::move(*color);
      if (!keep_depth) d.depth = Image();
      out[k] = std::move(d);
    }
  });
  return out;
}

// u |= m, pixel by pixel (their sizes equal). Through raw pointers: a byte store may alias
// anything, so through the vectors each pixel would reload them.
void or_into(Mask& u, const Mask& m) {
  std::uint8_t* out = u.data();
  const std::uint8_t* in = m.data();
  for (std::size_t p = 0, n = u.size(); p < n; ++p) out[p] |= in[p];
}

// Which of the `drawn` components `select` keeps for each of its displays (1 = drawn).
Result<std::vector<std::vector<std::uint8_t>>> choose_components(
    std::span<const Scene> scenes, const State& state, const std::vector<DrawGroup>& groups,
    const std::vector<std::uint8_t>& drawn, const DrawSelection& select, SelectStats& stats,
    std::vector<std::optional<ComponentData>>& fetched, ThreadPool& pool) {
  using Kind = ReferenceChoice::Kind;
  const std::span<const Camera> displays =
      select.displays.empty() ? std::span<const Camera>(&select.display, 1) : select.displays;
  std::vector<std::size_t> cands;
  for (std::size_t c = 0; c < drawn.size(); ++c) {
    if (drawn[c]) cands.push_back(c);
  }
  std::vector<std::uint8_t> keep(drawn.size(), 0);
  stats = {};
  stats.candidates = cands.size();
  const auto same_for_all = [&](const std::vector<std::uint8_t>& k) {
    return std::vector<std::vector<std::uint8_t>>(displays.size(), k);
  };
  // Each display cell wants kSelectViews views: as few candidates are all drawn.
  if (select.choice.kind == Kind::kAll ||
      (select.choice.kind == Kind::kAuto && cands.size() <= std::size_t(kSelectViews))) {
    stats.selected = cands.size();
    return same_for_all(drawn);
  }
  if (select.choice.kind == Kind::kNames) {
    IBR_CHECK(check_component_names(state, select.choice.names));
    for (const std::string& name : select.choice.names) {
      for (std::size_t c = 0; c < drawn.size(); ++c) {
        if (state.components[c].name != name) continue;
        if (!drawn[c]) {
          return fail("component \"" + name +
                      "\" is not drawn (disabled, or off in every visible layer)");
        }
        keep[c] = 1;
      }
    }
    stats.selected = select.choice.names.size();
    return same_for_all(keep);
  }
  std::vector<SelectCandidate> sc(cands.size());
  for (std::size_t k = 0; k < cands.size(); ++k) {
    const ComponentInfo& info = component_info(scenes, state, cands[k]);
    sc[k].camera = &info.camera;
    for (const DrawGroup& g : groups) {
      if (g.component != cands[k]) continue;
      SelectCandidate::Placement pl;
      pl.world_from_object = g.transform;
      bool all = false;
      for (const std::string* m : g.masks) all = all || *m == "all";
      if (!all) {  // one full-size mask at a time: the union's blocks are what is kept
        const int w = info.camera.width, h = info.camera.height;
        Mask u(std::size_t(w) * h, 0);
        for (const std::string* m : g.masks) {
          IBR_TRY(mask, decode_mask(*m, w, h));
          or_into(u, mask);
        }
        pl.blocks = block_mask(u, w, h);
      }
      sc[k].placements.push_back(std::move(pl));
    }
  }
  // Each candidate's proxy is read once, whatever the number of displays.
  std::vector<std::optional<DepthProxy>> proxies(cands.size());
  auto fetch = [&](std::size_t k) -> Result<DepthProxy> {
    if (proxies[k]) return *proxies[k];
    const ComponentInfo& info = component_info(scenes, state, cands[k]);
    auto p = proxy_of(info, fetched[cands[k]]);
    if (!p) return fail_with(state.components[cands[k]].name, p.error());
    proxies[k] = *p;
    return p;
  };
  std::vector<std::vector<std::uint8_t>> out;
  for (const Camera& display : displays) {
    IBR_TRY(chosen, select_references(display, sc, select.choice, fetch, &stats, pool));
    std::fill(keep.begin(), keep.end(), std::uint8_t(0));
    for (std::size_t k : chosen) keep[cands[k]] = 1;
    out.push_back(keep);
  }
  return out;
}

// surfaced_pixels (state/surface.hpp) of state component c.
Mask surfaced_pixels(const State& state, const Sublayer& sub, std::size_t c) {
  const ComponentRef& cr = state.components[c];
  return surfaced_pixels(sub, c, cr.width, cr.height);
}

// Whether `sub` may be drawn in one item with group `g` (of component c): one mesh has one
// disparity per pixel, so no pixel that a member draws with its own disparity may be on in
// another member (a filled hole beside the surface around it merges; the same pixels pasted
// back over their fill do not).
bool can_merge(const State& state, const DrawGroup& g, const Sublayer& sub) {
  const std::size_t c = g.component;
  if (!g.surfaced && !sub.surface.count(std::uint32_t(c))) return true;
  const ComponentRef& cr = state.components[c];
  const Mask mine = surfaced_pixels(state, sub, c);
  const Mask on = *decode_mask(sub.masks[c], cr.width, cr.height);
  for (std::size_t q = 0; q < g.subs.size(); ++q) {
    const Mask theirs = surfaced_pixels(state, *g.subs[q], c);
    const Mask their_on = *decode_mask(*g.masks[q], cr.width, cr.height);
    for (std::size_t p = 0; p < on.size(); ++p) {
      if ((mine[p] && their_on[p]) || (theirs[p] && on[p])) return false;
    }
  }
  return true;
}

// The sublayers the state draws, grouped by (component, transform, dimmed), in first-seen
// order (layers, then sublayers, then components); masks "none" are no member. Sublayers with
// surfaces of their own join a group only where can_merge allows.
std::vector<DrawGroup> group_sublayers(const State& state) {
  std::vector<DrawGroup> groups;
  for (std::size_t l = 0; l < state.layers.size(); ++l) {
    if (state.render.show_only_active && l != state.active_layer) continue;
    for (const Sublayer& sub : state.layers[l].sublayers) {
      for (std::size_t c = 0; c < state.components.size(); ++c) {
        if (sub.masks[c] == "none") continue;
        const bool dimmed = state.render.dim_inactive && l != state.active_layer;
        DrawGroup* g = nullptr;
        for (DrawGroup& e : groups) {
          if (e.component == c && e.transform == sub.world_from_object && e.dimmed == dimmed &&
              can_merge(state, e, sub))
            g = &e;
        }
        if (!g) {
          groups.push_back({c, sub.world_from_object, std::uint32_t(l), dimmed, {}, {}});
          g = &groups.back();
        }
        g->masks.push_back(&sub.masks[c]);
        g->subs.push_back(&sub);
        g->surfaced = g->surfaced || sub.surface.count(std::uint32_t(c));
      }
    }
  }
  return groups;
}

// Loads the components of the groups that `drawn` marks (per state component) into list.data,
// in first-seen order, taking the depths the selection read from `fetched` (which it clears).
// Returns, per state component, its index in list.data (-1: not loaded).
Result<std::vector<int>> load_drawn(std::span<const Scene> scenes, const State& state,
                                    const std::vector<DrawGroup>& groups,
                                    const std::vector<std::uint8_t>& drawn,
                                    std::vector<std::optional<ComponentData>>& fetched,
                                    const DrawListNeeds& needs, ThreadPool& pool, DrawList& list) {
  std::vector<int> loaded(state.components.size(), -1);
  std::vector<const ComponentInfo*> to_load;
  std::vector<std::size_t> load_index;
  for (const DrawGroup& g : groups) {
    if (!drawn[g.component] || loaded[g.component] >= 0) continue;
    loaded[g.component] = int(to_load.size());
    to_load.push_back(&component_info(scenes, state, g.component));
    load_index.push_back(g.component);
  }
  std::vector<std::optional<ComponentData>> kept(to_load.size());
  for (std::size_t k = 0; k < kept.size(); ++k) kept[k] = std::move(fetched[load_index[k]]);
  fetched.clear();  // what the selection read and did not choose
  std::vector<Result<ComponentData>> data = load_with(to_load, std::move(kept), needs.depth, pool);
  list.data.reserve(data.size());  // items point into data, masks and colors: no reallocation
  for (std::size_t k = 0; k < data.size(); ++k) {
    if (!data[k]) return fail_with(state.components[load_index[k]].name, data[k].error());
    list.data.push_back(std::move(*data[k]));
  }
  return loaded;
}

// The valid pixels of `it` (disparity > 0) its mask has on (every one without a mask).
std::uint64_t valid_on_pixels(const DrawItem& it) {
  const std::size_t n = it.data->disparity.pixels.size();
  const float* disparity = it.data->disparity.pixels.data();
  std::uint64_t warped = 0;
  if (it.mask) {
    const std::uint8_t* on = it.mask->data();
    for (std::size_t p = 0; p < n; ++p) warped += (disparity[p] > 0) & (on[p] != 0);
  } else {
    for (std::size_t p = 0; p < n; ++p) warped += disparity[p] > 0;
  }
  return warped;
}

// A copy of `own` (component g.component's data) with the disparities and colors (when read)
// g's members give their pixels (state/surface.hpp), and its depth (when kept) the same surface
// in scene units (+Inf for the sky), in list.surfaced.
const ComponentData& surfaced_data(const State& state, const DrawGroup& g, const ComponentData& own,
                                   DrawList& list) {
  list.surfaced.push_back(own);
  ComponentData& d = list.surfaced.back();
  const ComponentInfo& info = component_info(list.scenes, state, g.component);
  const int w = info.camera.width;
  for (const Sublayer* sub : g.subs) {
    const auto it = sub->surface.find(std::uint32_t(g.component));
    if (it == sub->surface.end()) continue;
    const Mask mine = surfaced_pixels(state, *sub, g.component);
    const Surface made = *decode_surface(it->second, w, info.camera.height);  // checked on read
    for (std::size_t p = 0; p < mine.size(); ++p) {
      if (!mine[p]) continue;
      const float before = d.disparity.pixels[p];
      const float after = made.disparity[p];
      d.valid_pixels += (before > 0 ? 0 : 1);
      d.sky_pixels += std::size_t(is_sky(after)) - std::size_t(is_sky(before));
      d.disparity.pixels[p] = after;
      if (!d.color.pixels.empty()) {
        for (int ch = 0; ch < 3; ++ch)
          d.color.pixels[p * d.color.channels + ch] = made.color[p][ch];
      }
      if (d.depth.pixels.empty()) continue;
      const double x = pixel_center(int(p % w)), y = pixel_center(int(p / w));
      const double scene_depth = depth_from_disparity(info.camera, x, y, after, info.depth_kind);
      d.depth.pixels[p] = float(scene_depth);
      if (std::isfinite(scene_depth)) {
        d.depth_min = std::min(d.depth_min, scene_depth);
        d.depth_max = std::max(d.depth_max, scene_depth);
      }
    }
  }
  return d;
}

// One item per group that `drawn` marks, into list.items (their masks' unions into list.masks),
// on the data load_drawn loaded (`loaded`, per state component). Returns each item's group.
Result<std::vector<const DrawGroup*>> make_items(std::span<const Scene> scenes, const State& state,
                                                 const std::vector<DrawGroup>& groups,
                                                 const std::vector<std::uint8_t>& drawn,
                                                 const std::vector<int>& loaded, DrawList& list) {
  list.masks.reserve(groups.size());
  list.colors.reserve(groups.size());
  list.surfaced.reserve(groups.size());
  std::vector<const DrawGroup*> group_of;  // each item's group
  for (const DrawGroup& g : groups) {
    if (!drawn[g.component]) continue;
    const ComponentInfo& info = component_info(scenes, state, g.component);
    DrawItem it;
    it.component = std::uint32_t(g.component);
    it.info = &info;
    it.data = &list.data[loaded[g.component]];
    it.world_from_object = g.transform;
    it.layer = g.layer;
    it.dim = g.dimmed ? kDimFactor : 1.f;
    bool all = false;
    for (const std::string* m : g.masks) all = all || *m == "all";
    const std::size_t n = it.data->disparity.pixels.size();
    if (!all) {
      Mask u(n, 0);
      for (const std::string* m : g.masks) {
        IBR_TRY(mask, decode_mask(*m, info.camera.width, info.camera.height));
        or_into(u, mask);
      }
      list.masks.push_back(std::move(u));
      it.mask = &list.masks.back();
    }
    if (g.surfaced) it.data = &surfaced_data(state, g, *it.data, list);
    list.pixels_warped += valid_on_pixels(it);
    list.items.push_back(it);
    group_of.push_back(&g);
  }
  return group_of;
}

// One paint of one item: the paint of one of its sublayers, and that sublayer's mask.
struct Painting {
  std::size_t item;
  PackedPaint paint;
  Mask on;
};

// The paints of list.items (`group_of`: each item's group), per item in its sublayers' order.
Result<std::vector<Painting>> item_paintings(const DrawList& list,
                                             const std::vector<const DrawGroup*>& group_of) {
  std::vector<Painting> paintings;
  for (std::size_t k = 0; k < list.items.size(); ++k) {
    const DrawGroup& g = *group_of[k];
    const int w = list.items[k].info->camera.width, h = list.items[k].info->camera.height;
    for (std::size_t q = 0; q < g.subs.size(); ++q) {
      auto paint_of = g.subs[q]->paint.find(std::uint32_t(g.component));
      if (paint_of == g.subs[q]->paint.end()) continue;
      IBR_TRY(paint, decode_packed_paint(paint_of->second, w, h));
      IBR_TRY(on, decode_mask(*g.masks[q], w, h));
      paintings.push_back({k, std::move(paint), std::move(on)});
    }
  }
  return paintings;
}

// The index of item k's data: in list.data, or list.data.size() + its index in list.surfaced.
std::size_t data_of(const DrawList& list, std::size_t k) {
  const ComponentData* d = list.items[k].data;
  if (!list.surfaced.empty() && d >= list.surfaced.data() &&
      d < list.surfaced.data() + list.surfaced.size())
    return list.data.size() + std::size_t(d - list.surfaced.data());
  return std::size_t(d - list.data.data());
}
std::size_t entries(const DrawList& list) {
  return list.data.size() + list.surfaced.size();
}
ComponentData& entry(DrawList& list, std::size_t d) {
  return d < list.data.size() ? list.data[d] : list.surfaced[d - list.data.size()];
}
const ComponentData& entry(const DrawList& list, std::size_t d) {
  return d < list.data.size() ? list.data[d] : list.surfaced[d - list.data.size()];
}

// Per data entry (data_of): 1 where its own color may take its items' paints, no painted pixel of
// theirs being drawn by two of its items (never, with needs.reference_colors).
std::vector<std::uint8_t> paint_in_place(const DrawList& list,
                                         const std::vector<Painting>& paintings,
                                         const DrawListNeeds& needs) {
  std::vector<std::uint8_t> in_place(entries(list), !needs.reference_colors);
  if (needs.reference_colors || paintings.empty()) return in_place;
  std::vector<Mask> drawers(entries(list));  // per pixel: how many items draw it (to 2)
  for (const Painting& pt : paintings) {
    const std::size_t d = data_of(list, pt.item);
    if (!drawers[d].empty()) continue;
    drawers[d].assign(entry(list, d).disparity.pixels.size(), 0);
    std::uint8_t* count = drawers[d].data();
    const std::size_t n = drawers[d].size();
    for (const DrawItem& it : list.items) {
      if (it.data != &entry(list, d)) continue;
      const std::uint8_t* on = it.mask ? it.mask->data() : nullptr;
      for (std::size_t p = 0; p < n; ++p) {
        const int c = count[p] + (!on || on[p] != 0);
        count[p] = std::uint8_t(c < 2 ? c : 2);
      }
    }
  }
  for (const Painting& pt : paintings) {
    const std::size_t d = data_of(list, pt.item);
    if (!in_place[d]) continue;
    const std::uint8_t *painted = pt.paint.painted.data(), *on = pt.on.data(),
                       *count = drawers[d].data();
    std::uint8_t twice = 0;  // a painted pixel this painting draws, drawn by two items
    for (std::size_t p = 0, n = pt.on.size(); p < n; ++p)
      twice |= (painted[p] != 0) & (on[p] != 0) & (count[p] > 1);
    in_place[d] = !twice;
  }
  return in_place;
}

// Draws `paintings` over their items' colors: the data's own where `in_place` (per data entry)
// allows, else a copy in list.colors that the item then draws.
void apply_paintings(DrawList& list, const std::vector<Painting>& paintings,
                     const std::vector<std::uint8_t>& in_place) {
  std::vector<Image*> color_of(list.items.size(), nullptr);
  for (const Painting& pt : paintings) {
    const std::size_t d = data_of(list, pt.item);
    Image*& color = color_of[pt.item];
    if (!color && in_place[d]) {
      color = &entry(list, d).color;
    } else if (!color) {
      list.colors.push_back(entry(list, d).color);
      color = &list.colors.back();
      list.items[pt.item].color = color;
    }
    for (std::size_t p = 0, at = 0; p < pt.on.size(); ++p) {
      if (!pt.paint.painted[p]) continue;
      const glm::vec3& c = pt.paint.colors[at++];
      if (!pt.on[p]) continue;
      for (int ch = 0; ch < 3; ++ch) color->pixels[p * color->channels + ch] = c[ch];
    }
  }
}

// Keys every item (render/content_key.hpp) by its scene's fingerprint of its component (no
// pixel read) and its mask; colors that paint changed, and surfaced data, by their bytes.
void key_items(std::span<const Scene> scenes, const State& state,
               const std::vector<Painting>& paintings, DrawList& list) {
  std::vector<std::uint8_t> painted(entries(list), 0);
  for (const Painting& pt : paintings) painted[data_of(list, pt.item)] = 1;
  for (std::size_t k = 0; k < list.items.size(); ++k) {
    DrawItem& it = list.items[k];
    if (data_of(list, k) >= list.data.size()) {  // surfaced: keyed by its pixels' bytes
      key_item(it, 0, false);
      continue;
    }
    const Scene& scene = scenes[state.components[it.component].scene];
    const std::size_t index = std::size_t(it.info - scene.components.data());
    const std::uint64_t component = index < scene.fingerprint.components.size()
                                        ? component_key(scene.fingerprint, index)
                                        : 0;  // a scene made in memory: keyed by its bytes
    key_item(it, component, !painted[data_of(list, k)]);
  }
}

}  // namespace

Status check_component_names(const State& state, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    bool known = false;
    for (const ComponentRef& c : state.components) known = known || c.name == name;
    if (known) continue;
    std::string all;
    for (const ComponentRef& c : state.components) all += (all.empty() ? "" : ", ") + c.name;
    return fail("no component named \"" + name + "\" (components: " + all + ")");
  }
  return {};
}

Result<DrawList> load_draw_list(ThreadPool& pool, std::span<const Scene> scenes, const State& state,
                                const std::vector<std::string>& disabled,
                                const DrawSelection* select, const DrawListNeeds& needs) {
  IBR_CHECK(check_component_names(state, disabled));
  std::set<std::string> off(state.render.disabled.begin(), state.render.disabled.end());
  off.insert(disabled.begin(), disabled.end());
  // DrawGroup (component, transform) -> sublayers, in first-seen order.
  const std::vector<DrawGroup> groups = group_sublayers(state);
  // The components drawn, in first-seen order; with a selection, only those it chooses.
  DrawList list;
  std::vector<std::uint8_t> drawn(state.components.size(), 0);
  // Per state component: the depth the selection loaded (unpacked candidates).
  std::vector<std::optional<ComponentData>> fetched(state.components.size());
  for (const DrawGroup& g : groups) {
    const ComponentInfo& info = component_info(scenes, state, g.component);
    drawn[g.component] = !off.count(state.components[g.component].name) && !info.skipped;
  }
  list.scenes = scenes;
  list.drawn = drawn;
  if (select) {
    auto t0 = Clock::now();
    IBR_TRY(chosen, choose_components(scenes, state, groups, drawn, *select, list.selection,
                                      fetched, pool));
    if (!select->load_all) {
      std::fill(drawn.begin(), drawn.end(), std::uint8_t(0));
      for (const std::vector<std::uint8_t>& keep : chosen) {
        for (std::size_t c = 0; c < drawn.size(); ++c) drawn[c] |= keep[c];
      }
    }
    list.chosen = std::move(chosen);
    list.ms_select = ms_since(t0);
    if (select->choose_only) return list;
  }
  IBR_TRY(loaded, load_drawn(scenes, state, groups, drawn, fetched, needs, pool, list));
  IBR_TRY(group_of, make_items(scenes, state, groups, drawn, loaded, list));
  // Painted pixels draw with their paint color (thesis §6.2.3): each item's paints, in its
  // sublayers' order, over a copy of its component's color. In place, the component's own color
  // takes them instead when that draws the same: no painted pixel is drawn by two of its items
  // (a copied object drawn twice, unpainted, beside a painted wall is).
  IBR_TRY(paintings, item_paintings(list, group_of));
  const std::vector<std::uint8_t> in_place = paint_in_place(list, paintings, needs);
  apply_paintings(list, paintings, in_place);
  key_items(scenes, state, paintings, list);
  return list;
}

}  // namespace ibr
