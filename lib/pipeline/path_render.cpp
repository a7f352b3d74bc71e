// Rendering a camera path in one process (pipeline/path_render.hpp).
#include "pipeline/path_render.hpp"

#include <glob.h>

#include <algorithm>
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
    // A width without its 0 (%5d: printf pads with spaces) is not a frame number here.
    if (j >= pattern.size() || pattern[j] != 'd' || width > 9 || (zero && width == 0) ||
        (!zero && width > 0))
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

Result<std::vector<std::filesystem::path>> expand_frame_files(
    const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const std::string& a : args) {
    std::error_code ec;
    if (a.find('%') != std::string::npos) {
      IBR_TRY(p, parse_frame_pattern(a));
      // Every file of the pattern's folder named prefix + digits + suffix, by number.
      const fs::path folder = fs::path(p.prefix).parent_path();
      const std::string head = fs::path(p.prefix).filename().string();
      std::vector<std::pair<std::size_t, fs::path>> found;
      for (fs::directory_iterator it(folder.empty() ? "." : folder, ec), end; !ec && it != end;
           it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.size() <= head.size() + p.suffix.size() || !name.starts_with(head) ||
            !name.ends_with(p.suffix))
          continue;
        const std::string_view digits =
            std::string_view(name).substr(head.size(), name.size() - head.size() - p.suffix.size());
        std::size_t k = 0;
        auto r = std::from_chars(digits.data(), digits.data() + digits.size(), k);
        if (r.ec != std::errc() || r.ptr != digits.data() + digits.size()) continue;
        if (frame_file(p, k) == (folder / name).string() || frame_file(p, k) == name)
          found.emplace_back(k, folder / name);
      }
      if (found.empty()) return fail("--frames " + a + ": no file matches");
      std::sort(found.begin(), found.end());
      for (auto& [k, f] : found) files.push_back(std::move(f));
    } else if (a.find_first_of("*?[") != std::string::npos && !fs::exists(a, ec)) {
      glob_t g{};
      const int rc = ::glob(a.c_str(), GLOB_ERR, nullptr, &g);
      for (std::size_t k = 0; rc == 0 && k < g.gl_pathc; ++k) files.emplace_back(g.gl_pathv[k]);
      globfree(&g);
      if (rc != 0) return fail("--frames " + a + ": no file matches");
    } else {
      files.emplace_back(a);
    }
  }
  return files;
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

Result<PathRenderStats> render_path(RenderContext& ctx, std::span<const Scene> scenes,
                                    const State& state, const CameraPath& path,
                                    const PathRenderOptions& options) {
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
    if (options.width > 0 || options.height > 0) {
      IBR_TRY(r, resized_keeping_aspect(c, options.width, options.height));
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
  IBR_CHECK(render_sequence(ctx, scenes, state, cameras, seq, write, stats.sequence));
  return stats;
}

}  // namespace ibr
