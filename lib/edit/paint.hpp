// Committing paint and light to the state (thesis §6.2.2 commit, §6.2.4 erase paint, §6.3.2
// painting light; docs/design.md §6.8-6.9). The drawing itself happens on a display-space canvas
// (raster/canvas.hpp); classification (edit/classify.hpp, with `landing`) says which
// reference pixels of the active layer are seen at each painted display pixel, and these
// functions change those pixels' paint colors (state/paint.hpp). In place.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "edit/classify.hpp"
#include "state/state.hpp"

namespace ibr {

// Every hit pixel's paint color becomes the display color where it landed (`display`:
// width * height linear RGB of the view; `hits` from classify_against with landing).
void commit_paint(State& state, const Hits& hits, const std::vector<glm::vec3>& display);

// Every hit pixel's paint color becomes `color` (linear RGB): ibr-paint --whole, whose grown
// pixels landed nowhere in the view.
void commit_flat_paint(State& state, const Hits& hits, const glm::vec3& color);

// Hit pixels lose their paint color; their reference colors come back.
void erase_paint(State& state, const Hits& hits);

struct Light {
  glm::vec3 color{1.f};       // l; black = diffuse: the pixel's own color c instead of l
  double brightness = 1.0;    // w >= 0
  double exponent = 1.0;      // e >= 0 (specular coefficient)
  glm::dvec3 direction{0.0};  // d: unit, world; the normal direction lit most
  bool subtract = false;
};

// Re-lights every hit pixel once: its color c (its paint color, else its reference color from
// `list`) becomes c ± w · f · l (or · c for a black l), f = (n·d)^e where n·d > 0 and 0
// elsewhere, n the display normal where it landed (`normals`: width * height world unit
// normals, 0 where none). The result is stored as paint, unclamped: adding then subtracting
// a colored light restores c to float rounding. A hit component the list does not hold (the
// view's reference selection left it out) has its color read from its files; an error there
// names the component and leaves `state` unchanged.
Status apply_light(State& state, const Hits& hits, const DrawList& list,
                   const std::vector<glm::vec3>& normals, const Light& light);

}  // namespace ibr
