// Reference selection (docs/design.md §7.2): which components draw a display view. A capture of
// hundreds of views shows any one display through a few of them; drawing the others costs load,
// mesh and raster time and changes little. The choice follows the Unstructured Lumigraph's
// preference for references whose rays are close to the display's, and the view selection of
// MPEG's RVS/TMIV, on coarse proxies (scene/proxy.hpp) rather than full images:
//   C. Buehler, M. Bosse, L. McMillan, S. Gortler, M. Cohen, "Unstructured Lumigraph
//   Rendering", SIGGRAPH 2001 (angle and resolution penalties, k best cameras);
//   B. Salahieh et al., "Test Model 8 for MPEG Immersive Video", ISO/IEC JTC1/SC29/WG04 N0055,
//   2021 (view selection by coverage of the target view).
// Steps, all deterministic and independent of the thread count:
//  1. Rank the candidates on cameras alone: the display's look point is found from the proxy of
//     the candidate whose camera is most like the display's; then candidates are ranked by the
//     mean angle, at 3 x 3 points of the display at that depth, between the display's ray and
//     theirs (a point a candidate cannot see counts 180 degrees).
//  2. Fetch proxies in that order and warp each into a coarse display grid (cells of
//     select_cell x select_cell display pixels): per cell its nearest depth and a quality
//     q = angle term x resolution term in (0, 1]. A candidate is useful when it sees, at the
//     front-most depth of all fetched candidates (10% tolerance), at least `tail` cells where
//     its quality is more than twice the third best so far. Fetching stops after
//     kSelectPatience candidates in a row that are not useful (a view at least half as good as
//     the cell's best is useful; or when none is left). Then, while
//     `tail` cells or more are seen by no fetched candidate, the candidate whose frustum holds
//     the most of those cells' rays (at the depths seen so far) is fetched, up to kSelectExtra,
//     until one sees fewer than `tail` of them (cells with no surface at all stay unseen).
//  3. Choose greedily among the fetched: each cell wants kSelectViews (three) views (as the
//     Unstructured Lumigraph blends its k best cameras; the second and third fill the
//     disocclusions and cracks of the first), a second or third only where the fetched hold
//     one at least half as good as the best. Each step takes the candidate that raises the sum
//     over cells of the three best qualities (each capped by the fetched's three best) the
//     most, until every cell has each at half or more of those of all the fetched (all but
//     `tail` cells): covered as well as all the references would cover it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "core/result.hpp"
#include "core/thread_pool.hpp"
#include "scene/proxy.hpp"

namespace ibr {

constexpr int kSelectCell = 16;  // display pixels per coarse cell side, at most
// The cell side for a display: width / 40 within [kProxyBlock, kSelectCell] (8 at 320 wide).
int select_cell(const Camera& display);
constexpr int kSelectPatience = 3;  // useless candidates in a row that end the fetching
constexpr int kSelectViews = 3;     // views wanted per cell
constexpr int kSelectExtra = 8;     // fetches for cells no fetched candidate sees

// --references: auto (the selection above), all, a count (the N best by the greedy step, fewer
// when fewer add anything), or component names (exactly those).
struct ReferenceChoice {
  enum class Kind { kAuto, kAll, kCount, kNames } kind = Kind::kAuto;
  int count = 0;
  std::vector<std::string> names;
};
// "auto" | "all" | N (1..4096) | NAME[,NAME...]; the error says what is expected.
Result<ReferenceChoice> parse_references(const std::string& text);
std::string references_text(const ReferenceChoice& choice);

// One candidate: a component with the places it is drawn at (one per distinct sublayer
// transform) and, for each, which proxy blocks hold an on pixel.
struct SelectCandidate {
  const Camera* camera = nullptr;  // the component's reference camera (sized)
  struct Placement {
    glm::dmat4 world_from_object{1.0};
    // ceil(w / kProxyBlock) x ceil(h / kProxyBlock), nonzero = some pixel of the block is on
    // (block_mask); empty = every block.
    std::vector<std::uint8_t> blocks;
  };
  std::vector<Placement> placements;
};

// The blocks of a width x height mask (1 byte per pixel, nonzero = on) that hold an on pixel.
std::vector<std::uint8_t> block_mask(const std::vector<std::uint8_t>& mask, int width, int height);

struct SelectStats {
  std::uint64_t candidates = 0;
  std::uint64_t proxies_fetched = 0;
  std::uint64_t selected = 0;
  std::uint64_t cells = 0;          // coarse display cells
  std::uint64_t cells_seen = 0;     // seen by some fetched candidate
  std::uint64_t cells_covered = 0;  // seen by a selected one at half the best quality or more
};

// Fetches candidate k's proxy; called in batches of up to `threads` at a time (from several
// threads at once): first the `threads` most display-like candidates, then in rank order; never
// twice for the same k.
using ProxyFetch = std::function<Result<DepthProxy>(std::size_t k)>;

// The selection for `choice` kAuto or kCount (kAll and kNames need no proxies: the caller
// takes them as they are). Returns the chosen candidate indices, ascending. A fetch error is
// returned as it is. Fetches run on the pool, `threads` = its size at a time (results
// identical for every size).
Result<std::vector<std::size_t>> select_references(const Camera& display,
                                                   const std::vector<SelectCandidate>& candidates,
                                                   const ReferenceChoice& choice,
                                                   const ProxyFetch& fetch, SelectStats* stats,
                                                   ThreadPool& pool);

}  // namespace ibr
