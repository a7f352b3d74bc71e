// GLSL of the reference-image renderer (render.cpp). Kept apart so render.cpp reads as the
// algorithm. Conventions: core/conventions.hpp; framebuffer layout: gl/framebuffer.hpp.
#pragma once

namespace ibr::shaders {

// Line and triangle modes (point mode runs on the CPU, points.hpp). Positions arrive in
// display pixel coordinates, warped in double on the CPU, so no large world coordinate ever
// reaches the GPU (docs/design.md §10) and the CPU's culling sees exactly what the GPU draws.
inline constexpr const char* kWarpVertex = R"(#version 450 core
// Per vertex = per reference pixel: its display position (x, y continuous pixels, z display
// depth; computed in double on the CPU by warp_positions) and linear color. The pixel index
// (j * ref_width + i) is gl_VertexID + source_offset.
layout(location = 0) in vec3 xyz;
layout(location = 1) in vec3 color;
uniform int ref_width;
uniform int source_offset;       // pixel index of vertex 0 (an item drawing some rows only)
uniform vec2 display_size;
uniform mat3 display_P;          // weighted blend: the display's P (eye-relative rays)
uniform vec3 ref_eye;            // weighted blend: reference eye, display-eye-relative
// Only the varyings a variant needs: llvmpipe sets up every one for every triangle.
out vec3 v_color;
#ifdef IDS
flat out uint v_source;
#endif
#ifdef WEIGHTED
out float v_z;
out vec2 v_ref;
out float v_angle_weight;
#endif
void main() {
  float z = xyz.z;
  v_color = color;
  int source = gl_VertexID + source_offset;
#ifdef IDS
  v_source = uint(source);
#endif
  gl_PointSize = 1.0;
#ifdef WEIGHTED
  v_z = z;
  v_ref = vec2(float(source % ref_width), float(source / ref_width));
  vec3 x = z * (display_P * vec3(xyz.xy, 1.0));   // the point, relative to the display eye
  float c = dot(normalize(x - ref_eye), normalize(x));
  v_angle_weight = 1.0 / (0.01 + acos(clamp(c, -1.0, 1.0)));
#endif
  if (!(z > 0.0)) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the clip volume: never drawn
  } else {
    // Image row 0 -> framebuffer bottom row: readback is top-down (gl/framebuffer.hpp).
    vec2 ndc = 2.0 * xyz.xy / display_size - 1.0;
    gl_Position = vec4(ndc * z, NEAR_Z, z);  // depth = NEAR_Z / z (reversed z)
  }
}
)";

inline constexpr const char* kWarpFragment = R"(#version 450 core
in vec3 v_color;
#ifdef IDS
flat in uint v_source;
#endif
#ifdef WEIGHTED
in float v_z;
in vec2 v_ref;
in float v_angle_weight;
#endif
uniform vec3 tint;            // shade components: hue, else (1, 1, 1)
uniform int shade;
uniform float dim;            // color factor of the item (dimmed inactive layers)
uniform uvec2 ids;            // component, layer
uniform int lone_points;      // 1 while drawing the mesh's lone points
uniform sampler2D zbuffer;    // weighted blend: depth of the z-buffer pass (NEAR_Z / z)
uniform float agree;          // weighted blend: relative depth tolerance
layout(location = 0) out vec4 out_color;
#ifdef IDS
layout(location = 1) out uvec4 out_ids;
#endif
void main() {
  vec3 c = v_color;
  if (shade != 0) c = tint * (0.3 + 0.7 * dot(c, vec3(0.2126, 0.7152, 0.0722)));
  c *= dim;
#ifdef WEIGHTED
  float zb = NEAR_Z / texelFetch(zbuffer, ivec2(gl_FragCoord.xy), 0).r;
  if (!(abs(v_z - zb) <= agree * zb)) discard;
  float w = v_angle_weight;
  // Reference pixels per display pixel: small for stretched (skin-like) triangles. Lone
  // points drawn with the triangles have no derivatives: weight 1.
  float stretch = abs(determinant(mat2(dFdx(v_ref), dFdy(v_ref))));
  w *= stretch > 0.0 ? min(stretch, 1.0) : 1.0;
  out_color = vec4(c * w, w);
#else
  out_color = vec4(c, 1.0);
#endif
#ifdef IDS
  // 4th id: the triangle's index in the item's triangle list (ItemMesh), ~0 for points.
  out_ids = uvec4(ids.x, v_source, ids.y, lone_points != 0 ? 0xffffffffu : uint(gl_PrimitiveID));
#endif
}
)";

}  // namespace ibr::shaders
