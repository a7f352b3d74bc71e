// Point mode on the CPU (render.hpp): llvmpipe draws points about 25x slower than the warp
// library splats them (measured: 497 ms vs 20 ms for 3 x 1024^2 points), so point mode
// needs no GL context at all. Same outputs as the GL modes: RGBA color, z, ids.
#pragma once

#include <vector>

#include "core/image_pool.hpp"
#include "core/thread_pool.hpp"
#include "render/render.hpp"

namespace ibr {

// `display` is the (possibly supersampled) camera; results are at its size. The color and z
// images are taken from `images` (core/image_pool.hpp); the warp runs on `pool`.
RenderResult render_points(const std::vector<DrawItem>& items, const Camera& display,
                           const RenderSettings& settings, ImagePool& images, ThreadPool& pool);

// The hue of component k for "shade components" (thesis §3.4), shared with the GL path.
glm::vec3 component_hue(std::uint32_t k);

// Weighted blending's per-sample weight (render.hpp, BlendMode::kWeighted): favours the
// reference whose ray to the point is closest to the display ray, 1 / (0.01 + angle).
double angle_weight(const glm::dvec3& point_rel_display_eye, const glm::dvec3& ref_eye_rel);

// Relative depth tolerance within which samples count as the same surface when blending.
constexpr float kBlendAgreement = 0.01f;

}  // namespace ibr
