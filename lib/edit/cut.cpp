#include "edit/cut.hpp"

#include "edit/layers.hpp"
#include "state/surface.hpp"

namespace ibr {
namespace {

std::string or_masks(const std::string& encoded, const Mask& add, int w, int h) {
  Mask m = *decode_mask(encoded, w, h);  // states hold valid masks (checked on read)
  for (std::size_t p = 0; p < m.size(); ++p) m[p] |= add[p];
  return encode_mask(m);
}

// The paint of `text` where `keep` is on; empty when nothing painted remains.
std::string paint_where(const std::string& text, const Mask& keep, bool on, int w, int h) {
  Paint p = *decode_paint(text, w, h);  // valid: checked on read
  bool any = false;
  for (std::size_t k = 0; k < p.painted.size(); ++k) {
    p.painted[k] = p.painted[k] && (keep[k] != 0) == on;
    any = any || p.painted[k];
  }
  return any ? encode_paint(p) : std::string();
}

// `add` painted over `into` (either may be empty).
std::string merged_paint(const std::string& into, const std::string& add, int w, int h) {
  if (into.empty() || add.empty()) return into.empty() ? add : into;
  Paint a = *decode_paint(into, w, h);
  const Paint b = *decode_paint(add, w, h);
  for (std::size_t k = 0; k < a.painted.size(); ++k) {
    if (b.painted[k]) a.painted[k] = 1, a.color[k] = b.color[k];
  }
  return encode_paint(a);
}

}  // namespace

void apply_cut(State& state, const Hits& hits, const CutOptions& o) {
  if (hits.count == 0) return;  // nothing hit: layers and clipboard stay as they are
  Layer& layer = state.layers[state.active_layer];
  std::vector<Sublayer> taken;
  for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
    Sublayer& sub = layer.sublayers[q];
    Sublayer clip{
        sub.world_from_object, std::vector<std::string>(state.components.size(), "none"), {}, {}};
    bool any = false;
    for (std::size_t c = 0; c < state.components.size(); ++c) {
      const Mask& hit = hits.masks[q][c];
      if (hit.empty()) continue;
      any = true;
      clip.masks[c] = encode_mask(hit);
      const ComponentRef& cr = state.components[c];
      auto painted = sub.paint.find(std::uint32_t(c));
      if (painted != sub.paint.end()) {  // paint travels with its pixels
        std::string p = paint_where(painted->second, hit, true, cr.width, cr.height);
        if (!p.empty()) clip.paint[std::uint32_t(c)] = std::move(p);
      }
      auto made = sub.surface.find(std::uint32_t(c));
      if (made != sub.surface.end()) {  // so do the surfaces ibr-fill made
        std::string d = surface_where(made->second, hit, true, cr.width, cr.height);
        if (!d.empty()) clip.surface[std::uint32_t(c)] = std::move(d);
      }
      if (!o.copy) {
        Mask m = *decode_mask(sub.masks[c], cr.width, cr.height);
        for (std::size_t p = 0; p < m.size(); ++p) m[p] = m[p] && !hit[p];
        sub.masks[c] = encode_mask(m);
        if (painted != sub.paint.end()) {
          std::string rest = paint_where(painted->second, hit, false, cr.width, cr.height);
          if (rest.empty()) {
            sub.paint.erase(painted);
          } else {
            painted->second = std::move(rest);
          }
        }
        if (made != sub.surface.end()) {
          std::string rest = surface_where(made->second, hit, false, cr.width, cr.height);
          if (rest.empty()) {
            sub.surface.erase(made);
          } else {
            made->second = std::move(rest);
          }
        }
      }
    }
    if (any) taken.push_back(std::move(clip));
  }
  if (o.discard) return;
  if (!o.more || !state.clipboard) {
    state.clipboard = Clipboard{state.active_layer, std::move(taken)};
    return;
  }
  for (Sublayer& t : taken) {
    Sublayer* same = nullptr;
    for (Sublayer& s : state.clipboard->sublayers)
      same = s.world_from_object == t.world_from_object ? &s : same;
    if (!same) {
      state.clipboard->sublayers.push_back(std::move(t));
      continue;
    }
    for (std::size_t c = 0; c < state.components.size(); ++c) {
      if (t.masks[c] == "none") continue;
      const ComponentRef& cr = state.components[c];
      same->masks[c] = or_masks(same->masks[c], *decode_mask(t.masks[c], cr.width, cr.height),
                                cr.width, cr.height);
      if (auto tp = t.paint.find(std::uint32_t(c)); tp != t.paint.end()) {
        std::string& into = same->paint[std::uint32_t(c)];
        into = merged_paint(into, tp->second, cr.width, cr.height);
      }
      if (auto ts = t.surface.find(std::uint32_t(c)); ts != t.surface.end()) {
        std::string& into = same->surface[std::uint32_t(c)];
        into = merged_surface(into, ts->second, cr.width, cr.height);
      }
    }
  }
}

Status apply_paste(State& state, const std::string& name) {
  if (!state.clipboard || state.clipboard->sublayers.empty()) {
    return fail("the clipboard is empty (cut or copy something first)");
  }
  std::string n = name;
  if (n.empty()) {
    for (std::size_t k = state.layers.size();; ++k) {
      n = "layer" + std::to_string(k);
      bool used = false;
      for (const Layer& l : state.layers) used = used || l.name == n;
      if (!used) break;
    }
  }
  IBR_CHECK(check_layer_name(state, n, -1));
  state.layers.push_back({n, state.clipboard->sublayers});
  state.active_layer = std::uint32_t(state.layers.size() - 1);
  return {};
}

}  // namespace ibr
