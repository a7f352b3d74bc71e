// GLSL of the reference-image renderer (render.cpp). Kept apart so render.cpp reads as the
// algorithm. Conventions: core/conventions.hpp; framebuffer layout: gl/framebuffer.hpp.
#pragma once

namespace ibr::shaders {

// Line and triangle modes (point mode runs on the CPU, points.hpp). Positions arrive in
// display pixel coordinates, warped in double on the CPU, so no large world coordinate ever
// reaches the GPU (docs/design.md §10) and the CPU's culling sees exactly what the GPU draws.
// Colors are the reference's, read per fragment at the fragment's reference position
// (mesh.hpp: a merged block is drawn with the colors of the quads it stands for).
inline constexpr const char* kWarpVertex = R"(#version 450 core
// Per vertex = per reference pixel (i, j) of the mesh: its display position as (x z, y z, z)
// (x, y continuous pixels, z display depth, negative behind the display; computed in double on
// the CPU by warp_pixel_list), so a triangle across the display plane is clipped right, and
// q = (i + 0.5, j + 0.5 - row0, 1) / disparity, which is affine in the 3D point, so
// perspective-correct interpolation gives every fragment its reference position q.xy / q.z.
layout(location = 0) in vec3 xzyzz;
layout(location = 1) in vec3 q;
// The block whose bottom-left corner this pixel is: its first and last pixel column and row
// (rows from row0); the first corner of each of its triangles, so the GL's provoking vertex.
layout(location = 2) in uvec4 block;
uniform vec2 display_size;
uniform mat3 display_P;          // the display's P (eye-relative rays)
uniform vec3 ref_eye;            // the reference's eye, display-eye-relative
// Declared depth noise (render.hpp: kAgreeSigmas): the band in which two references' surfaces
// are one, as (a, b, c, s) of tau(z) z = a + b z + c z² + s; all 0 for exact depth.
uniform vec4 agree_noise;
// Only the varyings a variant needs: llvmpipe sets up every one for every triangle.
out vec3 v_q;
flat out uvec4 v_block;
#ifdef WEIGHTED
out float v_z;
out float v_angle_weight;
#endif
// The ray angle between reference and display at the point (z x, z y, z) of the display.
float ray_angle(vec2 xz_yz, float z) {
  vec3 x = display_P * vec3(xz_yz, z);  // the point, relative to the display eye
  return acos(clamp(dot(normalize(x - ref_eye), normalize(x)), -1.0, 1.0));
}
// The factor of the stored depth NEAR_Z / z that prefers near rays (main); 1 for exact depth.
float prefer_scale(vec2 xz_yz, float z) {
  if (!(agree_noise != vec4(0.0)) || !(z > 0.0)) return 1.0;
  float tau = (agree_noise.x + z * (agree_noise.y + z * agree_noise.z) + agree_noise.w) / z;
  float theta = ray_angle(xz_yz, z);
  return 1.0 / (1.0 + tau * theta / (theta + PREFER_ANGLE));
}
void main() {
  float z = xzyzz.z;
  v_q = q;
  v_block = block;
  gl_PointSize = 1.0;
#ifdef WEIGHTED
  v_z = z;
  v_angle_weight = 1.0 / (0.01 + ray_angle(xzyzz.xy, z));
#endif
  // Image row 0 -> framebuffer bottom row: readback is top-down (gl/framebuffer.hpp).
  // Clip (ndc z, NEAR_Z, z): depth = NEAR_Z / z (reversed z); z < NEAR_Z is clipped. With
  // declared noise, the depth test takes z (1 + tau(z) theta / (theta + PREFER_ANGLE)), theta
  // the angle between the reference's ray and the display's: of surfaces within the noise of
  // each other, the reference seeing it most nearly as the display does wins (render.hpp).
  gl_Position = vec4(2.0 * xzyzz.xy / display_size - z, NEAR_Z * prefer_scale(xzyzz.xy, z), z);
}
)";

inline constexpr const char* kWarpFragment = R"(#version 450 core
in vec3 v_q;
flat in uvec4 v_block;  // the triangle's block (the vertex shader's `block`)
#ifdef WEIGHTED
in float v_z;
in float v_angle_weight;
#endif
uniform vec3 tint;            // shade components: hue, else (1, 1, 1)
uniform int shade;
uniform float dim;            // color factor of the item (dimmed inactive layers)
uniform uvec2 ids;            // component, layer
uniform int lone_points;      // 1 while drawing the mesh's lone points
uniform int triangle_base;    // the item's triangles drawn before this draw call
uniform int ref_width;
uniform int row0;             // the first reference row in `colors`
uniform sampler2D colors;     // linear reference colors of rows row0.., clamped to [0, 1]
uniform sampler2D zbuffer;    // weighted blend: depth of the z-buffer pass (NEAR_Z / z)
uniform float agree;          // weighted blend: relative depth tolerance
uniform vec4 agree_noise;     // as the vertex shader's
#ifdef SEAM
uniform samplerBuffer seams;  // per seam: a point, (q / z, 1 / z) there, their gradients,
                              // its block
uniform mat3 display_P;
uniform vec3 ref_eye;
float ray_angle(float z) {  // the vertex shader's, at this fragment
  vec3 x = display_P * vec3(gl_FragCoord.xy * z, z);
  return acos(clamp(dot(normalize(x - ref_eye), normalize(x)), -1.0, 1.0));
}
#endif
layout(location = 0) out vec4 out_color;
#ifdef IDS
layout(location = 1) out uvec4 out_ids;
#endif
vec3 texel(ivec2 k) { return texelFetch(colors, k, 0).rgb; }
void main() {
#ifdef SEAM
  // A seam (render/mesh.hpp) has no area in exact arithmetic, so the rasterizer's planes
  // through its corners are ill-conditioned (they gave fragments on the near plane): its
  // attributes (q / z, 1 / z) come from its block's plane instead (render.cpp seam_plane).
  vec2 f = gl_FragCoord.xy - texelFetch(seams, 5 * gl_PrimitiveID).xy;
  vec4 m = texelFetch(seams, 5 * gl_PrimitiveID + 1) +
           f.x * texelFetch(seams, 5 * gl_PrimitiveID + 2) +
           f.y * texelFetch(seams, 5 * gl_PrimitiveID + 3);
  vec4 block = texelFetch(seams, 5 * gl_PrimitiveID + 4);
  float z = 1.0 / m.w;
  float depth_scale = 1.0;  // the vertex shader's prefer_scale
  if (agree_noise != vec4(0.0) && z > 0.0) {
    float theta = ray_angle(z);
    float tau = (agree_noise.x + z * (agree_noise.y + z * agree_noise.z) + agree_noise.w) / z;
    depth_scale = 1.0 / (1.0 + tau * theta / (theta + PREFER_ANGLE));
  }
  gl_FragDepth = NEAR_Z * m.w * depth_scale;
  vec2 p = m.xy / m.z - 0.5;
#ifdef WEIGHTED
  float angle_weight = 1.0 / (0.01 + ray_angle(z));
#endif
#else
  vec2 p = v_q.xy / v_q.z - 0.5;  // reference pixel coordinates, centers on integers
  vec4 block = vec4(v_block);
#ifdef WEIGHTED
  float z = v_z, angle_weight = v_angle_weight;
#endif
#endif
  vec3 c;
  ivec2 nearest;
  if (lone_points != 0) {
    nearest = ivec2(round(p));
    c = texel(nearest);
  } else {
    // The quad of the block under p, and the linear interpolation on its triangle (split
    // top-right to bottom-left, thesis §4.6); p clamped to the block, whose pixels all exist.
    vec2 lo = block.xy, hi = block.zw;
    vec2 pc = clamp(p, lo, hi);
    ivec2 k = min(ivec2(floor(pc)), ivec2(hi) - 1);
    vec2 f = pc - vec2(k);
    // Upper-left triangle (a, b, c): a + f.x (b - a) + f.y (c - a); lower-right (d, c, b):
    // d + (1 - f.x) (c - d) + (1 - f.y) (b - d). One form, three fetches, no branch.
    bool upper = f.x + f.y <= 1.0;
    ivec2 k1 = k + (upper ? ivec2(1, 0) : ivec2(0, 1));
    ivec2 k2 = k + (upper ? ivec2(0, 1) : ivec2(1, 0));
    vec2 g = upper ? f : vec2(1.0) - f;
    vec3 c0 = texel(upper ? k : k + ivec2(1, 1));
    c = c0 + g.x * (texel(k1) - c0) + g.y * (texel(k2) - c0);
    nearest = ivec2(round(pc));
  }
  if (shade != 0) c = tint * (0.3 + 0.7 * dot(c, vec3(0.2126, 0.7152, 0.0722)));
  c *= dim;
#ifdef WEIGHTED
  float zb = NEAR_Z / texelFetch(zbuffer, ivec2(gl_FragCoord.xy), 0).r;
  float noise = agree_noise.x + zb * (agree_noise.y + zb * agree_noise.z) + agree_noise.w;
  if (!(abs(z - zb) <= max(agree * zb, noise))) discard;
  float w = angle_weight;
  // Reference pixels per display pixel: small for stretched (skin-like) triangles. Lone
  // points drawn with the triangles have no derivatives: weight 1.
  float stretch = abs(determinant(mat2(dFdx(p), dFdy(p))));
  w *= stretch > 0.0 ? min(stretch, 1.0) : 1.0;
  out_color = vec4(c * w, w);
#else
  out_color = vec4(c, 1.0);
#endif
#ifdef IDS
  // source: the reference pixel nearest to the fragment's reference position; the 4th id:
  // the triangle's index in the item's mesh (RenderResult::meshes).
  out_ids = uvec4(ids.x, uint((nearest.y + row0) * ref_width + nearest.x), ids.y,
                  lone_points != 0 ? 0xffffffffu : uint(triangle_base + gl_PrimitiveID));
#endif
}
)";

}  // namespace ibr::shaders
