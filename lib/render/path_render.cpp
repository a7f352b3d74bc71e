// Rendering a camera path in one process (render/path_render.hpp).
#include "render/path_render.hpp"

#include <charconv>
#include <filesystem>

#include "camera/framing.hpp"
#include "core/timer.hpp"

namespace ibr {

Result<FramePattern> parse_frame_pattern(const std::string& pattern) {
  FramePattern p;
  std::string* part = &p.prefix;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if (c != '%') {
      *part += c;
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      *part += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    bool zero = j < pattern.size() && pattern[j] == '0';
    if (zero) ++j;
    int width = 0;
    while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9' && width < 100)
      width = width * 10 + (pattern[j++] - '0');
    if (j >= pattern.size() || pattern[j] != 'd' || width > 9 || (zero && width == 0))
      return fail("-o " + pattern +
                  ": a '%' must begin a frame number, %d or %0Nd (N 1..9), or be %%");
    if (p.numbered) return fail("-o " + pattern + ": more than one frame number");
    p.numbered = true;
    p.width = zero ? width : 0;
    part = &p.suffix;
    i = j;
  }
  return p;
}

std::string frame_file(const FramePattern& p, std::size_t frame) {
  if (!p.numbered) return p.prefix;
  std::string digits = std::to_string(frame);
  if (int(digits.size()) < p.width) digits.insert(0, std::size_t(p.width) - digits.size(), '0');
  return p.prefix + digits + p.suffix;
}

namespace {

bool parse_size(std::string_view s, std::size_t& out) {
  if (s.empty() || s.size() > 9) return false;
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

Result<std::pair<std::size_t, std::size_t>> parse_frames_option(const std::string& text) {
  const std::size_t dash = text.find('-');
  std::size_t a = 0, b = 0;
  if (dash == std::string::npos || !parse_size(std::string_view(text).substr(0, dash), a) ||
      !parse_size(std::string_view(text).substr(dash + 1), b))
    return fail("--frames " + text + ": expects A-B, frame numbers (0-based, inclusive)");
  return std::make_pair(a, b);
}

Result<std::pair<int, int>> parse_shard_option(const std::string& text) {
  const std::size_t slash = text.find('/');
  std::size_t i = 0, n = 0;
  if (slash == std::string::npos || !parse_size(std::string_view(text).substr(0, slash), i) ||
      !parse_size(std::string_view(text).substr(slash + 1), n) || n == 0 || n > 100000)
    return fail("--shard " + text + ": expects I/N, shard I (1-based) of N (1..100000)");
  if (i < 1 || i > n) return fail("--shard " + text + ": I must be in 1.." + std::to_string(n));
  return std::make_pair(int(i), int(n));
}

Result<FrameRange> choose_frames(std::size_t count,
                                 std::optional<std::pair<std::size_t, std::size_t>> frames,
                                 int shard, int shards) {
  std::size_t a = 0, b = count - 1;
  if (frames) {
    a = frames->first, b = frames->second;
    if (a > b || b >= count)
      return fail("--frames " + std::to_string(a) + "-" + std::to_string(b) +
                  ": the path has frames 0-" + std::to_string(count - 1));
  }
  if (shard < 1 || shard > shards)
    return fail("--shard " + std::to_string(shard) + "/" + std::to_string(shards) +
                ": I must be in 1.." + std::to_string(shards));
  const std::size_t m = b - a + 1;
  FrameRange r;
  r.begin = a + std::size_t(shard - 1) * m / std::size_t(shards);
  r.end = a + std::size_t(shard) * m / std::size_t(shards);
  return r;
}

Result<PathRenderStats> render_path(std::span<const Scene> scenes, const State& state,
                                    const CameraPath& path, const PathRenderOptions& options) {
  PathRenderStats stats;
  const FrameRange& range = options.range;
  if (range.end - range.begin > 1 && !options.output.numbered)
    return fail("-o " + options.output.prefix +
                ": more than one frame to write needs a frame number in the name (%05d)");
  std::vector<std::size_t> todo;
  std::vector<Camera> cameras;
  for (std::size_t k = range.begin; k < range.end; ++k) {
    std::error_code ec;
    if (options.skip_existing && std::filesystem::exists(frame_file(options.output, k), ec)) {
      ++stats.skipped;
      continue;
    }
    auto cam = path_camera(path, k);
    if (!cam) return fail_with("camera_path[" + std::to_string(k) + "]", cam.error());
    Camera c = *cam;
    if (options.width > 0 && options.height > 0) {
      IBR_TRY(r, resized(c, options.width, options.height));
      c = r;
    }
    todo.push_back(k);
    cameras.push_back(c);
  }
  if (todo.empty()) return stats;
  std::vector<Clock::time_point> started(todo.size());
  SequenceOptions seq = options.sequence;
  seq.before = [&](std::size_t i, std::size_t n) {
    started[i] = Clock::now();
    if (options.starting) options.starting(i, n, todo[i]);
  };
  auto write = [&](std::size_t i, RenderResult& r) -> Status {
    const auto t0 = Clock::now();
    const std::string file = frame_file(options.output, todo[i]);
    IBR_CHECK(write_render(file, r, seq.settings.aovs));
    stats.ms_write += ms_since(t0);
    if (options.written) options.written(todo[i], file, ms_since(started[i]));
    return {};
  };
  IBR_CHECK(render_sequence(scenes, state, cameras, seq, write, stats.sequence));
  return stats;
}

}  // namespace ibr
