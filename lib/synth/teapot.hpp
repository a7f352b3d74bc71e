// The Utah teapot (M. Newell, 1975): its 32 bicubic Bezier patches and their tessellation
// into a synth::Mesh with exact patch normals.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>

#include "synth/mesh_builder.hpp"

namespace ibr::synth {

enum class TeapotPart : std::uint8_t { kBody, kLid, kHandle, kSpout };  // body: rim+body+bottom

struct TeapotPatch {
  TeapotPart part;
  std::array<int, 16> cp;  // 1-based indices into teapot_vertices(), 4 rows of 4
};

// Newell's data, z up, bottom at z = 0, 3.15 tall (teapot_data.cpp).
const std::array<TeapotPatch, 32>& teapot_patches();
const std::array<glm::dvec3, 306>& teapot_vertices();
constexpr double kTeapotDataHeight = 3.15;

// Object ids (may repeat) and materials of the four parts.
struct TeapotParts {
  Part body, lid, handle, spout;
};

// Appends the teapot tessellated at n x n quads per patch (2 n^2 triangles each, 64 n^2 in
// all), `height` tall, y up, standing on local y = 0 about the local y axis, spout toward +x
// and handle toward -x (each part's world_from_local places it).
void add_teapot(Mesh& mesh, const TeapotParts& parts, double height, int n = 12);

}  // namespace ibr::synth
