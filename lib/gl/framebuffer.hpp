// The render target: a framebuffer object with
//   attachment 0  RGBA32F  linear color, alpha 1 where something was drawn, 0 in holes
//   attachment 1  RGBA32UI ids (only when asked): 4 values a shader defines; 0xffffffff in
//                          holes
//   depth         D32F     reversed z: depth = kNearZ / z, cleared to 0, GL_GREATER, with
//                          glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE); float keeps its
//                          relative precision over any depth range (1e-3 .. 1e4 in one view).
//                          Linear z (display-camera z, conventions.hpp) is kNearZ / depth: no
//                          extra attachment, no extra varying per fragment.
// Shaders map image row 0 to the framebuffer's bottom row, so glReadPixels' bottom-up
// order is the images' top-down order and readback needs no flip.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.hpp"
#include "core/image_pool.hpp"
#include "core/result.hpp"
#include "gl/gl.hpp"

namespace ibr::gl {

// Display z below this (scene units) is clipped: points on or behind the camera plane.
constexpr float kNearZ = 1e-12f;

class Framebuffer {
 public:
  static Result<Framebuffer> create(int width, int height, bool with_ids);
  Framebuffer(Framebuffer&& o) noexcept;
  Framebuffer& operator=(Framebuffer&&) = delete;
  ~Framebuffer();

  int width() const { return width_; }
  int height() const { return height_; }
  bool with_ids() const { return with_ids_; }
  GLuint depth_texture() const { return depth_; }  // sample it and take kNearZ / value
  // Binds, sets the viewport and depth state, clears every attachment.
  void bind_and_clear();
  // With `pool`, the images are taken from it (core/image_pool.hpp).
  // 4 channels, top-down.
  Image read_color(ImagePool* pool = nullptr) const;
  // 1 channel: display z (kNearZ / depth), 0 = hole.
  Image read_depth(ImagePool* pool = nullptr) const;
  // 1 channel: the stored depth itself (kNearZ / z, 0 = hole), which the depth test compares.
  Image read_depth_values(ImagePool* pool = nullptr) const;
  // 4 values per pixel (component, source, layer, object), top-down; the framebuffer must be
  // created with_ids.
  std::vector<std::uint32_t> read_ids() const;

 private:
  Framebuffer() = default;
  int width_ = 0, height_ = 0;
  bool with_ids_ = false;
  GLuint fbo_ = 0, color_ = 0, ids_ = 0, depth_ = 0;
};

}  // namespace ibr::gl
