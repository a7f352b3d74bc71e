// render/render_context.hpp.
#include "render/render_context.hpp"

#include "render/gl_cache.hpp"

namespace ibr {

RenderContext::RenderContext(const RenderContextOptions& options)
    : pool_(options.threads), backend_(options.gl_backend) {
  if (!options.cache_folder.empty()) folder_.emplace(options.cache_folder);
}

RenderContext::~RenderContext() {
  // The second context's thread, then this context's objects, while it is current.
  if (gl_) (void)gl_->make_current();
  lanes_.reset();
}

Result<gl::Context*> RenderContext::gl() {
  if (!gl_) {
    IBR_TRY(c, gl::create_context(backend_));
    gl_ = std::move(c);
  } else {
    IBR_CHECK(gl_->make_current());  // another context may have been made since
  }
  return gl_.get();
}

gl_cache::Lanes& RenderContext::lanes() {
  if (!lanes_) lanes_ = std::make_unique<gl_cache::Lanes>(backend_);
  return *lanes_;
}

}  // namespace ibr
