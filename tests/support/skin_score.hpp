// How well the skin test (thesis §4.7) separates skins from surfaces, against ground-truth
// object ids. A quad (2x2 reference pixels, all with depth) is a skin when its pixels belong
// to two or more objects across a depth jump (largest depth over smallest > 1.05), a surface
// when all four belong to one object. Shared by bench-skins and the tests.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.hpp"
#include "render/render.hpp"

namespace ibr::testdata {

struct SkinScore {
  std::uint64_t skins = 0, skins_removed = 0, surfaces = 0, surfaces_removed = 0;
};

// `objects[k]`: the object-id image of items[k]'s reference.
SkinScore score_skin_test(const std::vector<DrawItem>& items, const std::vector<Image>& objects,
                          double threshold);

}  // namespace ibr::testdata
