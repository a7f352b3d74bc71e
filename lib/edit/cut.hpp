// Cut, copy, more and paste (thesis §5.3–5.7, docs/design.md §6.4), as changes of a State's masks.
#pragma once

#include <string>

#include "edit/classify.hpp"
#include "state/state.hpp"

namespace ibr {

struct CutOptions {
  bool copy = false;     // set the clipboard only; the active layer keeps its pixels
  bool more = false;     // add to the clipboard instead of replacing it
  bool discard = false;  // the scalpel (thesis §5.6): remove the hits, clipboard untouched
};

// Moves (or, with copy, copies) the hit pixels of the active layer to the clipboard; each
// clipboard sublayer keeps the transform of the sublayer its pixels came from. With more,
// hits are added to the clipboard sublayer of equal transform (or appended), and the
// clipboard's source layer stays as it was. No hit changes nothing (the clipboard is kept).
void apply_cut(State& state, const Hits& hits, const CutOptions& options);

// Makes a new layer from the clipboard (nothing moves: the sublayers keep their transforms)
// and makes it the active layer. An empty clipboard is an error. `name` empty: "layerN".
Status apply_paste(State& state, const std::string& name);

}  // namespace ibr
