// The frame exports' shared parts (edit/export_detail.hpp): cameras, output folder, renders.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "core/file_io.hpp"
#include "core/image.hpp"
#include "core/json_io.hpp"
#include "core/timer.hpp"
#include "edit/export_detail.hpp"
#include "edit/view_ops.hpp"
#include "pipeline/sequence.hpp"
#include "render/post.hpp"
#include "state/surface.hpp"
#include "state/workspace.hpp"

namespace ibr::export_detail {

namespace fs = std::filesystem;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string exact(double v) {
  std::string out;
  append_exact(out, v);
  return out;
}

void append_exact(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::uint8_t srgb8(float linear) {
  return std::uint8_t(std::lround(linear_to_srgb(std::clamp(linear, 0.f, 1.f)) * 255.f));
}

namespace {

// A name usable as a file name as it is: else "frame<k>".
std::string file_stem(const std::string& name, std::size_t k) {
  const bool plain = !name.empty() && name != "." && name != ".." &&
                     name.find_first_of("/\\") == std::string::npos && is_utf8(name) &&
                     name.find('\0') == std::string::npos;
  return plain ? name : "frame" + std::to_string(k);
}

}  // namespace

Result<std::vector<Frame>> frames_of(std::span<const Scene> scenes, const State& state,
                                     FrameOptions::Cameras which,
                                     std::span<const fs::path> camera_files) {
  std::vector<Frame> frames;
  if (which == FrameOptions::Cameras::kViews) {
    for (const DisplayView& v : state.views) frames.push_back({v.name, "", v.camera});
  } else if (which == FrameOptions::Cameras::kFiles) {
    for (const fs::path& file : camera_files) {
      auto cam = read_camera_file(file);
      if (!cam) return fail_with("--cameras " + file.string(), cam.error());
      frames.push_back({file.stem().string(), "", *cam});
    }
  } else {
    IBR_TRY(refs, reference_cameras(scenes, state));
    for (NamedCamera& r : refs) frames.push_back({std::move(r.name), "", r.camera});
  }
  std::set<std::string> used;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    std::string stem = file_stem(frames[k].name, k);
    if (!used.insert(stem).second) stem = "frame" + std::to_string(k);
    used.insert(stem);
    frames[k].stem = stem;
  }
  return frames;
}

TempFolder::TempFolder(TempFolder&& o) noexcept
    : target(std::move(o.target)), temp(std::move(o.temp)), force(o.force) {
  o.temp.clear();
}

TempFolder::~TempFolder() {
  std::error_code ec;
  if (!temp.empty()) fs::remove_all(temp, ec);
}

std::vector<fs::path> input_files(std::span<const Scene> scenes, std::span<const fs::path> also) {
  std::vector<fs::path> files(also.begin(), also.end());
  for (const Scene& s : scenes) {
    files.push_back(s.manifest_path);
    for (const ComponentInfo& c : s.components) {
      for (const fs::path* p : {&c.color_path, &c.depth_path, &c.packed_path})
        if (!p->empty()) files.push_back(*p);
    }
  }
  return files;
}

namespace {

// Whether `inner` is `outer` or lies under it (both absolute and normal).
bool is_within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// Removes the temporary folders "<prefix>PID-N" in `dir` of processes that no longer run
// (killed exports: SIGKILL runs no cleanup), as write_atomically does for files.
void remove_dead_temps(const fs::path& dir, const std::string& prefix) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!name.starts_with(prefix)) continue;
    const std::string rest = name.substr(prefix.size());
    const std::size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos || dash > 9 ||
        rest.find_first_not_of("0123456789-") != std::string::npos)
      continue;
    if (!process_ended(std::stol(rest.substr(0, dash)))) continue;
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}

fs::path absolute_normal(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) a = fs::absolute(p, ec).lexically_normal();
  if (a.filename().empty() && a.has_relative_path()) a = a.parent_path();
  return a;
}

}  // namespace

Result<TempFolder> start_folder(const fs::path& dir, bool force,
                                const std::vector<std::string>& subfolders,
                                std::span<const fs::path> inputs) {
  std::error_code ec;
  TempFolder t;
  t.target = dir.lexically_normal();
  if (t.target.filename().empty()) t.target = t.target.parent_path();
  t.force = force;
  if (fs::exists(t.target, ec)) {
    if (!fs::is_directory(t.target, ec))
      return fail(dir.string() + ": exists and is not a folder");
    if (!force && !fs::is_empty(t.target, ec))
      return fail(dir.string() + ": exists and is not empty (--force replaces it)");
  }
  // The folder a finished export replaces must hold nothing of the user's but an earlier
  // export: never the root, the working folder or one above it, nor a folder holding an input.
  const fs::path where = absolute_normal(dir);
  if (where == where.root_path())
    return fail(dir.string() + ": is the root folder; give a new folder");
  if (is_within(absolute_normal(fs::current_path(ec)), where))
    return fail(dir.string() + ": is the current folder or holds it; give a new folder");
  for (const fs::path& input : inputs) {
    if (is_within(absolute_normal(input), where))
      return fail(dir.string() + ": holds the input " + input.string() + "; give a new folder");
  }
  // A sibling of the target, unique to this process, so exports at once never share one.
  const fs::path parent = t.target.parent_path().empty() ? fs::path(".") : t.target.parent_path();
  if (auto w = check_writable_target(parent / ".probe"); !w)
    return fail(dir.string() + ": cannot write: folder does not exist or is not writable");
  std::string prefix(".");  // (appended: GCC 12 warns wrongly of "." + string)
  prefix.append(t.target.filename().string()).append(".tmp-export-");
  remove_dead_temps(parent, prefix);
  const std::string stem = prefix + std::to_string(::getpid()) + "-";
  for (int n = 0; t.temp.empty(); ++n) {
    const fs::path temp = parent / (stem + std::to_string(n));
    if (fs::create_directory(temp, ec))
      t.temp = temp;
    else if (ec && ec != std::errc::file_exists)
      return fail(temp.string() + ": cannot create folder (" + ec.message() + ")");
  }
  for (const std::string& sub : subfolders) {
    if (!fs::create_directories(t.temp / sub, ec) || ec)
      return fail((t.temp / sub).string() + ": cannot create folder (" + ec.message() + ")");
  }
  return t;
}

Status finish_folder(TempFolder& t) {
  // A missing or empty target: rename(2) puts the export in its place. One that is not empty
  // (--force, or an export that finished meanwhile): renameat2's RENAME_EXCHANGE swaps the two
  // folders in one step, so the target is always one export whole, never a mix; the old one,
  // now at the temporary name, goes with the TempFolder.
  if (::rename(t.temp.c_str(), t.target.c_str()) == 0) {
    t.temp.clear();
    return {};
  }
  const int err = errno;
  if (err != ENOTEMPTY && err != EEXIST)
    return fail(t.target.string() + ": cannot rename the export into place (" + std::strerror(err) +
                ")");
  if (!t.force)
    return fail(t.target.string() +
                ": another export finished there meanwhile (--force replaces it)");
  if (::renameat2(AT_FDCWD, t.temp.c_str(), AT_FDCWD, t.target.c_str(), RENAME_EXCHANGE) != 0)
    return fail(t.target.string() + ": cannot replace (" + std::strerror(errno) + ")");
  return {};
}

Result<FrameExport> start_frame_export(std::span<const Scene> scenes, const State& state,
                                       const fs::path& out_dir, const FrameOptions& options,
                                       CameraAxes axes,
                                       const std::vector<std::string>& subfolders) {
  IBR_TRY(frames, frames_of(scenes, state, options.cameras, options.camera_files));
  std::vector<Pinhole> pinholes;
  for (const Frame& f : frames) {
    auto ph = pinhole_of(f.camera, axes);
    if (!ph) return fail_with("frame " + f.name, ph.error());
    pinholes.push_back(*ph);
  }
  IBR_CHECK(check_component_names(state, options.references.names));
  std::vector<fs::path> kept = options.inputs;
  kept.insert(kept.end(), options.camera_files.begin(), options.camera_files.end());
  IBR_TRY(folder, start_folder(out_dir, options.force, subfolders, input_files(scenes, kept)));
  return FrameExport{std::move(frames), std::move(pinholes), std::move(folder)};
}

namespace {

// Per state component, the pixels that some sublayer draws with a surface of its own (empty
// for a component with none).
std::vector<Mask> surfaced_pixels(const State& state) {
  std::vector<Mask> out(state.components.size());
  for (const Layer& l : state.layers) {
    for (const Sublayer& sub : l.sublayers) {
      for (const auto& [c, text] : sub.surface) {
        const ComponentRef& cr = state.components[c];
        const Mask mine = surfaced_pixels(sub, c, cr.width, cr.height);
        if (out[c].empty()) out[c].assign(mine.size(), 0);
        for (std::size_t p = 0; p < mine.size(); ++p) out[c][p] |= mine[p];
      }
    }
  }
  return out;
}

}  // namespace

Status render_frames(RenderContext& ctx, std::span<const Scene> scenes, const State& state,
                     std::span<const Frame> frames, const FrameOptions& options,
                     const std::function<Status(std::size_t, FrameImages&)>& sink,
                     ExportStats& stats, const std::function<Status(const DrawList&)>& with_list) {
  SequenceOptions seq;
  seq.settings.mode = state.render.mode;
  seq.settings.skin_threshold = state.render.skin_threshold;
  seq.settings.aovs.z = true;
  seq.settings.aovs.component = seq.settings.aovs.source = options.mask_filled;
  const std::vector<Mask> made = options.mask_filled ? surfaced_pixels(state) : std::vector<Mask>();
  seq.references = options.references;
  std::vector<Clock::time_point> started(frames.size());
  seq.before = [&](std::size_t k, std::size_t n) {
    started[k] = Clock::now();
    if (options.progress) options.progress(k, n, frames[k].name);
  };
  std::vector<Camera> cameras;
  for (const Frame& f : frames) cameras.push_back(f.camera);
  // The render's own buffers become the frame's (no copy): z kept where a reference pixel
  // landed, RGBA compacted to RGB in place.
  auto to_frame = [&](std::size_t k, RenderResult& r) -> Status {
    const std::size_t n = std::size_t(r.color.width) * r.color.height;
    // (fill_holes fills r.z too, and the frame's depth keeps its holes: a copy then.)
    Image z = options.fill_holes ? r.z : std::move(r.z);
    std::uint64_t sky = 0;
    for (std::size_t p = 0; p < n; ++p) {
      if (!(r.color.pixels[4 * p + 3] > 0 && z.pixels[p] > 0 && std::isfinite(z.pixels[p])))
        z.pixels[p] = 0.f;
      else if (z.pixels[p] >= kSkyZ)  // the sky (core/conventions.hpp): drawn, no depth
        z.pixels[p] = -1.f, ++sky;
    }
    stats.sky_pixels += sky;
    if (options.fill_holes) fill_holes(r.color, r.z, std::max(r.color.width, r.color.height));
    Image& color = r.color;
    for (std::size_t p = 0; p < n; ++p) {
      for (int c = 0; c < 3; ++c) color.pixels[3 * p + c] = color.pixels[4 * p + c];
    }
    color.channels = 3;
    color.pixels.resize(3 * n);
    FrameImages out{std::move(color), std::move(z), {}};
    if (options.mask_filled) {
      out.filled.assign(n, 0);
      for (std::size_t p = 0; p < n; ++p) {
        const std::uint32_t c = r.ids[4 * p], source = r.ids[4 * p + 1];
        out.filled[p] = c != ~0u && !made[c].empty() && made[c][source];
      }
    }
    IBR_CHECK(sink(k, out));
    if (options.written)
      options.written(k, frames.size(), "images/" + frames[k].stem + ".png", ms_since(started[k]));
    return {};
  };
  SequenceStats ss;
  const Status done = render_sequence(ctx, scenes, state, cameras, seq, to_frame, ss, with_list);
  stats.frames += ss.frames;
  stats.pixels_warped += ss.pixels_warped;
  stats.ms_load += ss.ms_load;
  stats.ms_render += ss.ms_render;
  return done;
}

}  // namespace ibr::export_detail
