// Exemplar inpainting in one reference image (ibr-fill's unseen pixels, edit/fill.hpp step 3):
// Efros and Leung 1999, "Texture Synthesis by Non-parametric Sampling", filled from the
// region's rim inward (Criminisi, Pérez and Toyama 2004's onion-peel order, without their
// priority term), each pixel taking the center of the best-matching source patch, the patch
// cost extended by the depth difference so a surface is filled from itself. Candidate sources
// are a grid over a window around the pixel plus, as in PatchMatch (Barnes et al. 2009), the
// sources its filled neighbours took, shifted by one pixel (coherent copies of texture).
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.hpp"
#include "core/thread_pool.hpp"

namespace ibr {

struct InpaintInput {
  int patch = 7;  // odd side, pixels
  // w * h each: sources may center a patch only where every pixel of the patch is a source;
  // targets are filled; other pixels neither (their colors are not read).
  const std::vector<std::uint8_t>* source = nullptr;
  const std::vector<std::uint8_t>* target = nullptr;
  const std::vector<float>* disparity = nullptr;  // w * h, > 0 at sources and targets
};

// Fills `color` (linear RGB, 3 channels) at the targets, in place, from the rim inward: the
// pixels at 4-neighbour distance d from a non-target are filled together (in parallel on
// `pool`), each reading only what distance < d holds, so the result never depends on the
// thread count. Targets that no source patch fits (an image with none) are marked 0 in
// `filled` (w * h, set to 1 at every target filled). Returns the number filled.
std::uint64_t inpaint(Image& color, const InpaintInput& input, std::vector<std::uint8_t>& filled,
                      ThreadPool& pool);

}  // namespace ibr
