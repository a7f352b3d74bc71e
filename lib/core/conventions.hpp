// The conventions of ibr, written once. Every other file cites this header instead of
// restating them ("see core/conventions.hpp").
//
// PIXELS. The origin is the top-left corner of the top-left pixel; x grows to the right,
// y grows down. Pixel (i, j) covers [i, i+1) x [j, j+1) and its center is (i+0.5, j+0.5).
// Every coordinate a user types (selections, strokes) is in this frame, in display pixels.
// Images are stored top-down, row-major, channels interleaved: index (j*width + i)*nch + c.
//
// CAMERAS (thesis §4.5). A camera is (eyep, P) with P a 3x3 matrix whose columns are
// du, dv, vp: P * (x, y, 1)^T is the world-space vector from eyep to the image-plane point
// at continuous pixel coordinates (x, y). ibr keeps P in CANONICAL SCALE: the image plane
// lies at unit distance along the optical axis, n_hat . vp = 1 with n_hat the unit normal of
// the image plane pointing away from the eye (n_hat = ±normalize(du x dv)). Then P equals
// R * K^-1 of the pinhole form and the third homogeneous coordinate of a projected point is
// its z-depth. Positions never depend on the scale of P, so any input scale is accepted
// and normalized on load.
//
// TRANSFORMS are named by direction, `to_from_from`: world_from_camera maps camera
// coordinates to world coordinates. Matrices act on column vectors, are double precision
// (glm::dmat4, column-major storage: m[col][row]) and are written in JSON as rows.
//   world_from_image  = | P  eyep |      (the thesis' C0^-1, 4x4, homogeneous)
//                       | 0   1   |
//   image_from_world  = world_from_image^-1 (the thesis' C1)
//   world_from_object = a sublayer's transform (object frame = the reference's world frame)
//
// DEPTH. kind "range": Euclidean distance from eyep along the pixel's ray (thesis range
// data). kind "z": distance along the optical axis (Blender, OpenCV, RGB-D, EXR Z). Stored
// values times depth_scale are scene units. Depth <= 0, NaN or +-Inf means "no data": the
// pixel never warps.
//
// SKY (no ray hit: Blender writes 1e10, others +Inf, 65504 or a far value they declare). A
// component that declares depth_max (stored units, before depth_scale) has sky where its
// stored depth is at or beyond it, +Inf included: those pixels get disparity kSkyDisparity
// (1e-10: a surface 1e10 scene units along the axis, where Blender puts its background), so
// renders draw them as background at infinity, behind every surface, while nothing that needs
// a surface takes them (extents, point clouds, exported depth, classification): is_sky()
// tests a disparity. Rendered, sky lies at display z >= kSkyZ (1e9 scene units).
//
// DISPARITY. A reference pixel with continuous center x_hat = (x, y, 1) has generalized
// disparity delta = |P x_hat| / range = (n_hat . P x_hat) / z = 1 / z (canonical P).
// Its homogeneous world point is world_from_image * (x, y, 1, delta)^T.
//
// PROJECTION into a camera C1 of a homogeneous point gives q = (a, b, c, w): the point is in
// front iff c/w > 0 (strictly, and finite); its display position is (a/c, b/c); its display
// z-depth is c/w; its display disparity w/c. Points with c/w <= 0 are dropped, never wrapped.
//
// COLOR. Linear floating point inside. Integer-typed images (8/16-bit PNG, JPEG, TIFF) are
// sRGB-decoded on read; float images (EXR, HDR) are linear. PNG output is 8-bit sRGB.
//
// WORLD. Right-handed, any orientation, in the scene's units (manifest "units").
#pragma once

namespace ibr {

// See SKY above.
constexpr float kSkyDisparity = 1e-10f;
constexpr double kSkyZ = 1e9;
constexpr bool is_sky(float disparity) {
  return disparity > 0 && disparity <= kSkyDisparity;
}

// Continuous coordinate of the center of pixel index i (see PIXELS above).
constexpr double pixel_center(int i) {
  return i + 0.5;
}

}  // namespace ibr
