// Rendering a camera path in one process (docs/design.md §7.3): every frame of a CameraPath
// (camera/camera_path.hpp), or the part --frames and --shard choose, through one load
// (pipeline/sequence.hpp), each written atomically to a numbered file. A frame's bytes depend
// on its camera and the state only, never on which frames share the process.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "camera/camera_path.hpp"
#include "pipeline/sequence.hpp"

namespace ibr {

// An output pattern: text with exactly one printf-style frame number, %d or %0Nd (N in 1..9);
// "%%" is a literal "%". Anything else after a '%' is refused.
struct FramePattern {
  std::string prefix, suffix;  // "%%" already unescaped
  int width = 0;               // zero-padded to this many digits
  bool numbered = false;       // false: the pattern is a plain file name
};
// Refuses a '%' that is neither "%%" nor a frame number, and a second frame number.
Result<FramePattern> parse_frame_pattern(const std::string& pattern);
std::string frame_file(const FramePattern& p, std::size_t frame);

// The files an argument names, in order: a numbered pattern (%05d, as -o of a path) gives
// every existing file it matches, by frame number; one with glob characters (* ? [) and no
// file of that very name, the files glob(3) matches, sorted; else the name itself. A pattern
// that matches nothing is an error naming it.
Result<std::vector<std::filesystem::path>> expand_frame_files(const std::vector<std::string>& args);

// The frames [first, last] (0-based, inclusive) of a path of `count`, then shard `shard` of
// `shards` (1-based): the contiguous block [first + floor((shard-1) m / shards),
// first + floor(shard m / shards)) of its m frames, as Snakemake's --batch splits. Errors:
// "--frames A-B" out of 0..count-1 or A > B; "--shard I/N" with I outside 1..N.
struct FrameRange {
  std::size_t begin = 0, end = 0;  // [begin, end)
};
Result<FrameRange> choose_frames(std::size_t count,
                                 std::optional<std::pair<std::size_t, std::size_t>> frames,
                                 int shard, int shards);
// "A-B" -> (A, B); "I/N" -> (I, N): non-negative decimal integers.
Result<std::pair<std::size_t, std::size_t>> parse_frames_option(const std::string& text);
Result<std::pair<int, int>> parse_shard_option(const std::string& text);

struct PathRenderOptions {
  SequenceOptions sequence;  // settings (mode, AOVs, ...), disabled, references (not before)
  FramePattern output;       // must be numbered when more than one frame is rendered
  FrameRange range;
  bool skip_existing = false;  // a frame whose file exists is not rendered again
  // > 0: every frame resized (camera/framing.hpp's resized_keeping_aspect: one of them alone
  // keeps each frame's aspect)
  int width = 0, height = 0;
  // Before the i-th of the n frames to render (path frame k), on the rendering thread.
  std::function<void(std::size_t i, std::size_t n, std::size_t k)> starting;
  // After frame k's file is written (k the path's index; on the writer thread): its file and
  // milliseconds from the start of its render to the end of its write.
  std::function<void(std::size_t k, const std::string& file, double ms)> written;
};

struct PathRenderStats {
  SequenceStats sequence;
  std::size_t skipped = 0;  // frames whose file existed
  double ms_write = 0;
};

// Renders the chosen frames of `path` (their files written atomically, .png or .exr with the
// settings' AOVs, as ibr-render writes one view). Errors: an output that is not numbered for
// more than one frame, a camera that does not make (path_camera), a render, a write.
Result<PathRenderStats> render_path(RenderContext& ctx, std::span<const Scene> scenes,
                                    const State& state, const CameraPath& path,
                                    const PathRenderOptions& options);

}  // namespace ibr
