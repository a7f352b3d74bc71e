#include "edit/cut.hpp"

#include "edit/layers.hpp"

namespace ibr {
namespace {

std::string or_masks(const std::string& encoded, const Mask& add, int w, int h) {
  Mask m = *decode_mask(encoded, w, h);  // states hold valid masks (checked on read)
  for (std::size_t p = 0; p < m.size(); ++p) m[p] |= add[p];
  return encode_mask(m);
}

}  // namespace

void apply_cut(State& state, const Hits& hits, const CutOptions& o) {
  if (hits.count == 0) return;  // nothing hit: layers and clipboard stay as they are
  Layer& layer = state.layers[state.active_layer];
  std::vector<Sublayer> taken;
  for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
    Sublayer& sub = layer.sublayers[q];
    Sublayer clip{sub.world_from_object, std::vector<std::string>(state.components.size(), "none")};
    bool any = false;
    for (std::size_t c = 0; c < state.components.size(); ++c) {
      const Mask& hit = hits.masks[q][c];
      if (hit.empty()) continue;
      any = true;
      clip.masks[c] = encode_mask(hit);
      if (!o.copy) {
        const ComponentRef& cr = state.components[c];
        Mask m = *decode_mask(sub.masks[c], cr.width, cr.height);
        for (std::size_t p = 0; p < m.size(); ++p) m[p] = m[p] && !hit[p];
        sub.masks[c] = encode_mask(m);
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
