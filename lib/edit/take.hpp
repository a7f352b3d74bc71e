// What a cut takes (ibr-cut; docs/design.md §6.3-6.4): the hits of a display selection and of
// masks drawn on references' own pixels, grown to whole objects when asked (edit/grow.hpp).
// The library function ibr-cut's main calls; tests call it directly.
#pragma once

#include <vector>

#include "edit/classify.hpp"
#include "edit/grow.hpp"

namespace ibr {

// A selection of one reference's own pixels (ibr-cut --ref-mask): nonzero = selected.
struct RefMask {
  std::size_t component = 0;  // state component index
  Mask mask;                  // the component's width x height
};

struct TakeRequest {
  // A display selection (all three, or none): the view, the selection drawn in it, and the
  // z-buffer of the view as drawn (classify_settings; the tools' ShownView::shown.z).
  const DisplayView* view = nullptr;
  const Selection* selection = nullptr;
  const Image* zbuffer = nullptr;
  // The colors of the view as drawn (the tools' ShownView::shown.color). For a removal where the
  // references declare depth noise, a hit must have the hue shown where it lands (the table just
  // behind a plate's rim is within the noise of its depth); with whole, a display hit seeds only
  // where its color is the one shown (kCarryColorGap), on a surface the selection holds. Null:
  // depth alone decides, and every hit seeds.
  const Image* shown = nullptr;
  std::vector<RefMask> ref_masks;
  double tolerance = kDefaultTolerance;
  // A removal (cut, copy, more): the display selection classifies against removal_zbuffer,
  // and on captured depth a hit must have the hue shown (`shown`). Paint is no removal.
  bool removal = true;
  bool whole = false;       // grow the hits to whole objects (grow_whole), every selection a guard
  double whole_limit = -1;  // GrowOptions::limit
};

struct Taken {
  Hits hits;
  GrowStats grow;                   // with whole
  std::uint64_t removed_drawn = 0;  // removal_zbuffer's pixels drawn
};

// The hits of the request's selections in the active layer of `state` (`list`: the display's
// draw list, as classify's), their union; with `whole`, grown. A reference mask takes the
// pixels it selects that are on in a sublayer of the active layer; with `whole` it is also a
// selection drawn in the reference's own view (its own depth the z-buffer), whose hits in the
// other references seed, and a guard view, as the display selection is.
Result<Taken> take(RenderContext& ctx, const State& state, const DrawList& list,
                   const TakeRequest& request);

}  // namespace ibr
