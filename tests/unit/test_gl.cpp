// The OpenGL backends of gl/context.hpp (OSMesa and EGL, loaded with dlopen): OpenGL 4.5 core
// contexts on llvmpipe, float framebuffers read back exactly, nesting, a second context on a
// second thread, the same bytes from both backends for line and triangle renders, the
// backend setting (parse_backend, set_backend, IBR_GL).
// A process uses one backend (the first one loaded), so every case that makes a context runs
// in a child process of its own: a death test (threadsafe style re-executes this binary),
// which exits 0 when every check held and else prints the failed check and exits 1.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "common/tool.hpp"
#include "gl/context.hpp"
#include "gl/framebuffer.hpp"
#include "gl/gl.hpp"
#include "render/render.hpp"
#include "render/render_context.hpp"
#include "support/analytic.hpp"

namespace ibr {
namespace gl {
void PrintTo(Backend b, std::ostream* os) {
  *os << backend_name(b);
}  // in test names
}  // namespace gl
namespace {

using gl::Backend;

// In the child: a failed check ends it with status 1 and the reason on stderr.
#define CHILD_CHECK(cond, what)                                                   \
  do {                                                                            \
    if (!(cond)) {                                                                \
      std::ostringstream child_msg_;                                              \
      child_msg_ << __FILE__ << ":" << __LINE__ << ": " << #cond << ": " << what; \
      std::fprintf(stderr, "%s\n", child_msg_.str().c_str());                     \
      std::fflush(stderr);                                                        \
      std::_Exit(1);                                                              \
    }                                                                             \
  } while (0)

// Ends the child: _Exit, so llvmpipe's threads and the drivers' static state are left alone.
[[noreturn]] void child_done() {
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(0);
}

// Runs `body` in a child process of its own; the case fails unless every check held.
template <class F>
void in_child(F body) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        body();
        child_done();
      },
      ::testing::ExitedWithCode(0), "");
}

std::unique_ptr<gl::Context> context_of(Backend b) {
  auto c = gl::create_context(b);
  CHILD_CHECK(c, (c ? "" : c.error().message));
  return std::move(*c);
}

bool is_llvmpipe(const gl::Context& c) {
  return c.renderer().find("llvmpipe") == 0;
}

class GlBackendTest : public ::testing::TestWithParam<Backend> {};

TEST_P(GlBackendTest, CoreContext45) {
  in_child([b = GetParam()] {
    auto c = context_of(b);
    CHILD_CHECK(c->backend() == b, c->backend_name());
    CHILD_CHECK(c->backend_name() == gl::backend_name(b), c->backend_name());
    CHILD_CHECK(c->version().rfind("4.5 (Core Profile)", 0) == 0, c->version());
    // OSMesa is llvmpipe; EGL is too unless the machine has a GPU (EGL_EXT_platform_device).
    CHILD_CHECK(b == Backend::kEgl || is_llvmpipe(*c), c->renderer());
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    CHILD_CHECK(major == 4 && minor == 5, major << "." << minor);
    CHILD_CHECK(profile & GL_CONTEXT_CORE_PROFILE_BIT, profile);
    // The other backend cannot join a process that uses this one (gl/context.hpp).
    auto other = gl::create_context(b == Backend::kOsMesa ? Backend::kEgl : Backend::kOsMesa);
    CHILD_CHECK(!other, "a second backend in one process");
    CHILD_CHECK(
        other.error().message.find("already uses " + c->backend_name()) != std::string::npos,
        other.error().message);
    // auto takes the backend already loaded.
    auto again = gl::create_context(Backend::kAuto);
    CHILD_CHECK(again && (*again)->backend() == b, (again ? "" : again.error().message));
  });
}

// RGBA32F color, D32F depth and RGBA32UI ids: cleared values read back exactly (values no
// 8-bit buffer could hold).
TEST_P(GlBackendTest, FloatFramebufferReadback) {
  in_child([b = GetParam()] {
    auto c = context_of(b);
    auto fb = gl::Framebuffer::create(7, 5, true);
    CHILD_CHECK(fb, (fb ? "" : fb.error().message));
    fb->bind_and_clear();
    const float color[4] = {0.123456789f, 1e-7f, 3.5f, -2.25f};
    glClearBufferfv(GL_COLOR, 0, color);
    const GLuint ids[4] = {1, 0x89abcdefu, 7, 0xfffffffeu};
    glClearBufferuiv(GL_COLOR, 1, ids);
    const float depth = 2e-13f;  // kNearZ / depth = display z 5
    glClearBufferfv(GL_DEPTH, 0, &depth);
    glFinish();
    const Image rc = fb->read_color();
    CHILD_CHECK(rc.width == 7 && rc.height == 5 && rc.channels == 4, rc.width);
    for (std::size_t k = 0; k < rc.pixels.size(); ++k)
      CHILD_CHECK(rc.pixels[k] == color[k % 4], k << ": " << rc.pixels[k]);
    const Image rz = fb->read_depth();
    for (float z : rz.pixels) CHILD_CHECK(z == gl::kNearZ / depth, z);
    const std::vector<std::uint32_t> ri = fb->read_ids();
    CHILD_CHECK(ri.size() == 7u * 5 * 4, ri.size());
    for (std::size_t k = 0; k < ri.size(); ++k) CHILD_CHECK(ri[k] == ids[k % 4], k);
    CHILD_CHECK(glGetError() == GL_NO_ERROR, "GL error");
  });
}

// A framebuffer of the outer context, cleared to `v`, reads back `v`: the outer context is
// current (OpenGL calls without a current context do nothing, and the inner context's object
// of the same name holds another value).
void expect_current(const gl::Framebuffer& fb, float v, const char* where) {
  const Image r = fb.read_color();
  CHILD_CHECK(!r.pixels.empty() && r.pixels[0] == v, where << ": read " << r.pixels[0]);
}

gl::Framebuffer cleared(float v) {
  auto fb = gl::Framebuffer::create(4, 4, false);
  CHILD_CHECK(fb, (fb ? "" : fb.error().message));
  fb->bind_and_clear();
  const float c[4] = {v, v, v, v};
  glClearBufferfv(GL_COLOR, 0, c);
  return std::move(*fb);
}

TEST_P(GlBackendTest, ContextsNest) {
  in_child([b = GetParam()] {
    auto outer = context_of(b);
    gl::Framebuffer fb_outer = cleared(0.5f);
    {
      auto inner = context_of(b);
      gl::Framebuffer fb_inner = cleared(0.25f);  // in a new context: the same object names
      expect_current(fb_inner, 0.25f, "inner");
      {
        auto third = context_of(b);
        gl::Framebuffer fb_third = cleared(0.75f);
        expect_current(fb_third, 0.75f, "third");
      }
      expect_current(fb_inner, 0.25f, "inner after the third");
    }
    expect_current(fb_outer, 0.5f, "outer after the inner");
  });
}

// A second context on a second thread (as render.cpp's split render makes one), while the
// first stays current on the first thread.
TEST_P(GlBackendTest, SecondThreadContext) {
  in_child([b = GetParam()] {
    auto main_context = context_of(b);
    gl::Framebuffer fb_main = cleared(0.5f);
    std::string error;
    float read = -1;
    std::thread worker([&] {
      auto c = gl::create_context();
      if (!c) {
        error = c.error().message;
        return;
      }
      gl::Framebuffer fb = cleared(0.125f);
      read = fb.read_color().pixels[0];
    });
    worker.join();
    CHILD_CHECK(error.empty(), error);
    CHILD_CHECK(read == 0.125f, read);
    expect_current(fb_main, 0.5f, "main thread after the worker");
  });
}

INSTANTIATE_TEST_SUITE_P(Backends, GlBackendTest,
                         ::testing::Values(Backend::kOsMesa, Backend::kEgl),
                         [](const auto& backend) {
                           return std::string(gl::backend_name(backend.param));
                         });

// --- the same bytes from both backends -----------------------------------------------------

struct Component {
  ComponentInfo info;
  ComponentData data;
};

Component analytic_component(int view, int w, int h, DepthKind kind) {
  Component c;
  c.info.name = "ref" + std::to_string(view);
  c.info.camera = *camera_from_look_at(testdata::view(view), w, h);
  c.info.depth_kind = kind;
  testdata::Rendered r = testdata::render(c.info.camera, kind);
  c.data.color = r.color;
  c.data.depth = r.depth;
  c.data.disparity = disparity_map(c.info.camera, r.depth, kind, 1.0);
  for (float d : c.data.disparity.pixels) c.data.valid_pixels += d > 0;
  return c;
}

template <class T, class A>
void append(std::string& out, const std::vector<T, A>& v) {
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// Line and triangle renders (z-buffer: two contexts on two threads; weighted blending: one)
// of two analytic references, with every AOV: color, z and ids, as bytes.
std::string render_bytes(Backend b) {
  RenderContext ctx({0, {}, b});
  auto context = ctx.gl();
  CHILD_CHECK(context, (context ? "" : context.error().message));
  CHILD_CHECK(is_llvmpipe(**context), "not llvmpipe: " << (*context)->renderer());
  const std::vector<Component> cs = {analytic_component(0, 128, 96, DepthKind::kZ),
                                     analytic_component(2, 128, 96, DepthKind::kRange)};
  std::vector<DrawItem> items;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    DrawItem it;
    it.component = std::uint32_t(k);
    it.info = &cs[k].info;
    it.data = &cs[k].data;
    items.push_back(it);
  }
  const Camera display = *camera_from_look_at(testdata::view(1), 150, 100);
  std::string out;
  for (RenderMode m : {RenderMode::kLine, RenderMode::kTriangle}) {
    for (BlendMode blend : {BlendMode::kZBuffer, BlendMode::kWeighted}) {
      RenderSettings s;
      s.mode = m;
      s.blend = blend;
      s.aovs.z = s.aovs.component = s.aovs.source = true;
      auto r = render(ctx, items, display, s);
      CHILD_CHECK(r, (r ? "" : r.error().message));
      append(out, r->color.pixels);
      append(out, r->z.pixels);
      append(out, r->ids);
    }
  }
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// The folder prefix of the children's outputs: named by the parent, inherited by its
// children (re-executed, they run the case's body again up to their own EXPECT_EXIT).
std::string out_prefix() {
  if (const char* d = std::getenv("IBR_TEST_GL_OUT")) return d;
  const std::string d = ::testing::TempDir() + "ibr_test_gl." + std::to_string(::getpid());
  ::setenv("IBR_TEST_GL_OUT", d.c_str(), 1);
  return d;
}

TEST(GlBackends, RendersAreByteIdentical) {
  const Backend backends[2] = {Backend::kOsMesa, Backend::kEgl};
  std::string paths[2];
  for (int k = 0; k < 2; ++k) {
    paths[k] = out_prefix() + "." + gl::backend_name(backends[k]) + ".bin";
    in_child([b = backends[k], path = paths[k]] {
      const std::string bytes = render_bytes(b);
      std::ofstream f(path, std::ios::binary);
      f.write(bytes.data(), std::streamsize(bytes.size()));
      CHILD_CHECK(f.good(), path);
    });
  }
  const std::string a = read_file(paths[0]), e = read_file(paths[1]);
  for (const std::string& p : paths) std::remove(p.c_str());
  EXPECT_GT(a.size(), 150u * 100 * 4 * 4 * 4);  // 4 renders of RGBA32F and more
  EXPECT_EQ(a.size(), e.size());
  EXPECT_TRUE(a == e) << "the OSMesa and EGL renders differ";
}

// --- the setting ---------------------------------------------------------------------------

TEST(GlSetting, ParseBackend) {
  EXPECT_EQ(*gl::parse_backend("auto"), Backend::kAuto);
  EXPECT_EQ(*gl::parse_backend("osmesa"), Backend::kOsMesa);
  EXPECT_EQ(*gl::parse_backend("egl"), Backend::kEgl);
  for (const char* bad : {"", "EGL", "glx", "osmesa ", "auto,egl"}) {
    auto r = gl::parse_backend(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().message,
              "'" + std::string(bad) + "' is not an OpenGL backend (auto, osmesa or egl)");
  }
  for (Backend b : {Backend::kAuto, Backend::kOsMesa, Backend::kEgl})
    EXPECT_EQ(*gl::parse_backend(gl::backend_name(b)), b);
}

// A tool's backend (tools/common/tool.hpp; the library reads no environment): --gl, else
// $IBR_GL (a bad one is an error naming it, at start), else auto.
TEST(GlSetting, FlagOverEnvironment) {
  in_child([] {
    ::unsetenv("IBR_GL");
    CHILD_CHECK(*tool::gl_backend_of("") == Backend::kAuto, "no IBR_GL: auto");
    ::setenv("IBR_GL", "egl", 1);
    CHILD_CHECK(*tool::gl_backend_of("") == Backend::kEgl, "IBR_GL=egl");
    ::setenv("IBR_GL", "bogus", 1);
    auto r = tool::gl_backend_of("");
    const std::string want = "IBR_GL: 'bogus' is not an OpenGL backend (auto, osmesa or egl)";
    CHILD_CHECK(!r && r.error().message == want, (r ? "accepted" : r.error().message));
    CHILD_CHECK(*tool::gl_backend_of("osmesa") == Backend::kOsMesa, "--gl over a bad IBR_GL");
  });
}

TEST(GlSetting, AutoPrefersOsMesa) {
  in_child([] {
    ::unsetenv("IBR_GL");
    auto c = gl::create_context();
    CHILD_CHECK(c, (c ? "" : c.error().message));
    CHILD_CHECK((*c)->backend() == Backend::kOsMesa, (*c)->backend_name());
  });
}

}  // namespace
}  // namespace ibr
