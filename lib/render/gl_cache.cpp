// The GL objects kept across renders (render/gl_cache.hpp).
#include "render/gl_cache.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "gl/context.hpp"
#include "render/shaders.hpp"

namespace ibr {

namespace gl_cache {
namespace {

// A persistently mapped, coherent, write-only buffer of `bytes` (at least 4) bound to `target`.
void* persistent_buffer(GLenum target, GLuint& name, std::size_t bytes) {
  bytes = std::max<std::size_t>(bytes, 4);
  constexpr GLbitfield kFlags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
  glGenBuffers(1, &name);
  glBindBuffer(target, name);
  glBufferStorage(target, GLsizeiptr(bytes), nullptr, kFlags);
  return glMapBufferRange(target, 0, GLsizeiptr(bytes), kFlags);
}

}  // namespace

PartBuffers::PartBuffers(const ItemTopology::Part& part, const Image& colors,
                         const Image& disparity) {
  const int width = disparity.width;
  const std::size_t n = part.vertices.size(), ntri = part.triangles.size() / 3;
  row0 = part.vertices.empty() ? 0 : int(part.vertices.front() / unsigned(width));
  const int row1 = part.vertices.empty() ? 0 : int(part.vertices.back() / unsigned(width)) + 1;
  // Vertices: x z, y z, z (the clip position), q, and the block whose bottom-left corner the
  // pixel is (4 x 16 bits), 32 bytes (shaders.hpp).
  constexpr std::size_t kStride = 32;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  vertices = static_cast<float*>(persistent_buffer(GL_ARRAY_BUFFER, vbo, n * kStride));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(12));
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 4, GL_UNSIGNED_SHORT, kStride, reinterpret_cast<void*>(24));
  // q = (i + 0.5, j + 0.5 - row0, 1) / disparity and the block depend on the pixel alone:
  // written once here, while each render writes the clip positions.
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t px = part.vertices[k];
    const double inv = 1.0 / double(disparity.pixels[px]);
    float* o = vertices + kFloats * k;
    o[3] = float((px % unsigned(width) + 0.5) * inv);
    o[4] = float((int(px / unsigned(width)) - row0 + 0.5) * inv);
    o[5] = float(inv);
    std::memset(o + 6, 0, 8);
  }
  for (std::size_t t = 0; t < part.first_seam; ++t) {         // a triangle's first corner is its
    const std::array<std::uint16_t, 4>& bl = part.blocks[t];  // block's bottom-left (mesh.hpp)
    const std::uint16_t r[4] = {bl[0], std::uint16_t(bl[1] - row0), bl[2],
                                std::uint16_t(bl[3] - row0)};
    std::memcpy(vertices + kFloats * part.triangles[3 * t] + 6, r, 8);
  }
  indices = static_cast<std::uint32_t*>(persistent_buffer(
      GL_ELEMENT_ARRAY_BUFFER, ibo, (3 * ntri + part.points.size()) * sizeof(std::uint32_t)));
  glBindVertexArray(0);
  seams = static_cast<float*>(
      persistent_buffer(GL_TEXTURE_BUFFER, seam_buffer, (ntri - part.first_seam) * 80));
  glGenTextures(1, &seam_texture);
  glBindTexture(GL_TEXTURE_BUFFER, seam_texture);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, seam_buffer);
  // The colors of the rows the part's vertices lie on, clamped to [0, 1] (what the shader
  // interpolates), RGBA: llvmpipe fetches 16-byte texels faster than 12-byte ones. Converted
  // and sent a band of rows at a time, so the staging stays small and warm.
  glGenTextures(1, &color_texture);
  glBindTexture(GL_TEXTURE_2D, color_texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, width, std::max(row1 - row0, 1));
  const int band = std::max(1, (256 << 10) / (16 * std::max(width, 1)));  // rows of 256 KiB
  std::vector<float> rgba(std::size_t(width) * std::min(band, std::max(row1 - row0, 0)) * 4);
  for (int j0 = row0; j0 < row1; j0 += band) {
    const int rows = std::min(band, row1 - j0);
    const float* c = colors.pixels.data() + std::size_t(j0) * width * 3;
    for (std::size_t k = 0; k < std::size_t(width) * rows; ++k) {
      for (int i = 0; i < 3; ++i) rgba[4 * k + i] = std::clamp(c[3 * k + i], 0.f, 1.f);
      rgba[4 * k + 3] = 1.f;
    }
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, j0 - row0, width, rows, GL_RGBA, GL_FLOAT, rgba.data());
  }
}

PartBuffers::~PartBuffers() {
  for (GLuint t : {seam_texture, color_texture}) {
    if (t) glDeleteTextures(1, &t);
  }
  for (GLuint b : {seam_buffer, ibo, vbo}) {
    if (b) glDeleteBuffers(1, &b);  // unmaps it
  }
  if (vao) glDeleteVertexArrays(1, &vao);
}

Result<const gl::Program*> Lane::program(const std::string& defines) {
  auto it = programs_.find(defines);
  if (it == programs_.end()) {
    IBR_TRY(p, gl::build_program(shaders::kWarpVertex, shaders::kWarpFragment, defines));
    it = programs_.emplace(defines, std::move(p)).first;
  }
  return &it->second;
}

Result<gl::Framebuffer*> Lane::target(int slot, int width, int height, bool with_ids) {
  std::optional<gl::Framebuffer>& t = targets_[slot];
  if (!t || t->width() != width || t->height() != height || t->with_ids() != with_ids) {
    t.reset();
    IBR_TRY(f, gl::Framebuffer::create(width, height, with_ids));
    t.emplace(std::move(f));
  }
  return &*t;
}

PartBuffers& Lane::part(const ItemTopology& t, int p, const DrawItem& item) {
  const PartKey key{t.content_key, p, item.color_key};
  const int nth = asked_[key]++;
  Entry& e = parts_[{key, nth}];
  if (!e.buffers)
    e.buffers = std::make_unique<PartBuffers>(t.parts[p], item.colors(), item.data->disparity);
  e.used = true;
  return *e.buffers;
}

void Lane::drop_unused() {
  std::erase_if(parts_, [](const auto& kv) { return !kv.second.used; });
  for (auto& [key, e] : parts_) e.used = false;
  asked_.clear();
}

Worker::Worker(gl::Backend backend) : backend_(backend), thread_([this] { loop(); }) {}

Worker::~Worker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void Worker::start(Job job) {
  std::lock_guard<std::mutex> lock(mutex_);
  job_ = std::move(job);
  busy_ = true;
  cv_.notify_all();
}

void Worker::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return !busy_; });
}

void Worker::loop() {
  auto context = gl::create_context(backend_);
  auto lane = context ? std::make_unique<Lane>() : nullptr;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [&] { return stop_ || busy_; });
    if (!busy_) break;  // stop_, nothing pending
    Job job = std::move(job_);
    lock.unlock();
    job(lane.get(), context ? nullptr : &context.error());
    lock.lock();
    busy_ = false;
    cv_.notify_all();
  }
  lock.unlock();
  lane.reset();  // its objects, while the context is current
}

}  // namespace gl_cache
}  // namespace ibr
