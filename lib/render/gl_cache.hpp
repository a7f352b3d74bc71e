// The GL objects a RenderContext (render/render_context.hpp) keeps across renders, per context
// ("lane"): the programs, the render targets and each item part's storage; and the worker
// thread that owns the second context of render()'s split. Internal to render.cpp.
#pragma once

#include <array>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <tuple>

#include "core/image.hpp"
#include "core/result.hpp"
#include "gl/context.hpp"
#include "gl/framebuffer.hpp"
#include "gl/gl.hpp"
#include "gl/program.hpp"
#include "render/mesh.hpp"

namespace ibr::gl_cache {

// GPU storage of one topology part (render/mesh.hpp) drawn with one color image: made once,
// with room for all of the part's vertices, triangles and points, persistently mapped. Each
// vertex is 32 bytes (shaders.hpp): its q and the block whose bottom-left corner it is (the
// provoking vertex of that block's triangles), functions of the pixel, written here, and its
// clip position, which each render writes for its display, with its culled triangles (3
// indices each, then the points' indices) and its seams' planes through the maps; render()
// waits for the GL to finish before it returns, so the next render may write them again.
struct PartBuffers {
  static constexpr std::size_t kFloats = 8;  // per vertex: 6 floats, then 4 x 16 bits
  GLuint vao = 0, vbo = 0, ibo = 0, color_texture = 0, seam_buffer = 0, seam_texture = 0;
  float* vertices = nullptr;
  std::uint32_t* indices = nullptr;
  // Per drawn seam (mesh.hpp), 20 floats written by each render: its plane and its block
  // (render.cpp seam_plane; shaders.hpp, SEAM).
  float* seams = nullptr;
  int row0 = 0;  // the first reference row in color_texture (the part's first vertex's)

  // `colors`: the reference's RGB float image; `disparity` its disparity (its width: pixels
  // per row).
  PartBuffers(const ItemTopology::Part& part, const Image& colors, const Image& disparity);
  PartBuffers(const PartBuffers&) = delete;
  PartBuffers& operator=(const PartBuffers&) = delete;
  ~PartBuffers();
};

// One context's objects; used on that context's thread only.
class Lane {
 public:
  // The program of the warp shaders (render/shaders.hpp) with these defines, built once.
  Result<const gl::Program*> program(const std::string& defines);
  // Render target `slot` (0: the z-buffer pass, 1: the weighted blend's sums) of this size,
  // made again when the size or the ids attachment differ. The caller binds and clears it.
  Result<gl::Framebuffer*> target(int slot, int width, int height, bool with_ids);
  // The storage of part p of `t` (item's topology) drawn with the item's colors, made on first
  // use (keyed by the topology's content key, p, the item's color_key and how many times
  // they were asked for since drop_unused(): two items of one render that share a topology
  // and colors, at other transforms, get storage of their own).
  PartBuffers& part(const ItemTopology& t, int p, const DrawItem& item);
  // Deletes the parts' storage that part() did not hand out since the last call; call it
  // after each render.
  void drop_unused();

 private:
  struct Entry {
    std::unique_ptr<PartBuffers> buffers;
    bool used = false;
  };
  std::map<std::string, gl::Program> programs_;
  std::array<std::optional<gl::Framebuffer>, 2> targets_;
  using PartKey = std::tuple<std::uint64_t, int, std::uint64_t>;  // topology, part, colors
  std::map<std::pair<PartKey, int>, Entry> parts_;                // and the n-th ask
  std::map<PartKey, int> asked_;                                  // since drop_unused()
};

// A thread with its own GL context (of `backend`) and Lane, running one job at a time. The
// context is made on the thread when it starts; a job gets the lane, or null and the reason the
// context could not be made. Destroying the worker deletes the lane's objects and the context on
// the thread, then joins it.
class Worker {
 public:
  using Job = std::function<void(Lane*, const Error*)>;
  explicit Worker(gl::Backend backend);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  void start(Job job);  // at most one job at a time: wait() before the next start()
  void wait();          // until the started job has returned

 private:
  void loop();
  std::mutex mutex_;
  std::condition_variable cv_;
  Job job_;
  bool busy_ = false, stop_ = false;
  gl::Backend backend_;
  std::thread thread_;  // last: started once the members above exist
};

struct Lanes {
  explicit Lanes(gl::Backend b) : backend(b) {}
  gl::Backend backend;             // the second context's
  Lane first;                      // the context of render()'s caller
  std::unique_ptr<Worker> second;  // made by the first split render
};

}  // namespace ibr::gl_cache
