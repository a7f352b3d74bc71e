#include "gl/framebuffer.hpp"

#include <string>

namespace ibr::gl {
namespace {

GLuint texture(GLenum internal, int w, int h) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal, w, h);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

}  // namespace

Result<Framebuffer> Framebuffer::create(int width, int height, bool with_ids) {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size) {
    return fail("render size " + size + " is outside 1.." + std::to_string(max_size));
  }
  IBR_CHECK(check_render_targets(width, height, with_ids));  // before anything is allocated
  const std::int64_t mb = render_target_mb(width, height, with_ids);
  for (int k = 0; k < 16 && glGetError() != GL_NO_ERROR; ++k) {
  }  // older errors, so the check below sees the allocations' own
  Framebuffer f;
  f.width_ = width;
  f.height_ = height;
  f.with_ids_ = with_ids;
  glGenFramebuffers(1, &f.fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, f.fbo_);
  f.color_ = texture(GL_RGBA32F, width, height);
  f.depth_ = texture(GL_DEPTH_COMPONENT32F, width, height);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, f.color_, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, f.depth_, 0);
  if (with_ids) {
    f.ids_ = texture(GL_RGBA32UI, width, height);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, f.ids_, 0);
  }
  const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(with_ids ? 2 : 1, bufs);
  if (glGetError() == GL_OUT_OF_MEMORY) {
    return fail("a " + size + " render needs " + std::to_string(mb) +
                " MB of render targets: OpenGL could not allocate them (out of memory)");
  }
  GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    return fail("a " + size + " render (" + std::to_string(mb) +
                " MB of render targets): framebuffer incomplete (status " + std::to_string(status) +
                ")");
  }
  return f;
}

Framebuffer::Framebuffer(Framebuffer&& o) noexcept
    : width_(o.width_),
      height_(o.height_),
      with_ids_(o.with_ids_),
      fbo_(o.fbo_),
      color_(o.color_),
      ids_(o.ids_),
      depth_(o.depth_) {
  o.fbo_ = o.color_ = o.ids_ = o.depth_ = 0;
}

Framebuffer::~Framebuffer() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  for (GLuint t : {color_, ids_, depth_}) {
    if (t) glDeleteTextures(1, &t);
  }
}

void Framebuffer::bind_and_clear() {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);
  glDepthMask(GL_TRUE);
  const float zero[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, zero);
  if (with_ids_) {
    const GLuint none[4] = {~0u, ~0u, ~0u, ~0u};
    glClearBufferuiv(GL_COLOR, 1, none);
  }
  const float depth_clear = 0.f;
  glClearBufferfv(GL_DEPTH, 0, &depth_clear);
}

Image Framebuffer::read_color(ImagePool* pool) const {
  Image img = pool ? pool->take(width_, height_, 4) : Image(width_, height_, 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, img.pixels.data());
  return img;
}

Image Framebuffer::read_depth_values(ImagePool* pool) const {
  Image img = pool ? pool->take(width_, height_, 1) : Image(width_, height_, 1);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, img.pixels.data());
  return img;
}

Image Framebuffer::read_depth(ImagePool* pool) const {
  Image img = read_depth_values(pool);
  for (float& d : img.pixels) d = d > 0 ? kNearZ / d : 0.f;
  return img;
}

std::vector<std::uint32_t> Framebuffer::read_ids() const {
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(width_) * height_ * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA_INTEGER, GL_UNSIGNED_INT, ids.data());
  return ids;
}

}  // namespace ibr::gl
