// What the frame exports share (edit/export.hpp; not installed): the frames' cameras, the
// output folder written through a temporary one, and the render of every frame from one load.
#pragma once

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "edit/export.hpp"

namespace ibr::export_detail {

struct Frame {
  std::string name;  // the component's or view's name
  std::string stem;  // file name stem: the name where it is a plain file name, else "frame<k>"
  Camera camera;
};

// The frames `which` chooses, in the state's (or the files') order. A reference whose
// component was skipped when the scene was loaded (off in every layer, or disabled) gets its
// camera from its manifest, read again.
Result<std::vector<Frame>> frames_of(std::span<const Scene> scenes, const State& state,
                                     FrameOptions::Cameras which,
                                     std::span<const std::filesystem::path> camera_files);

// An output folder written as `temp` (a hidden folder beside `target`), renamed onto `target`
// by finish_folder; removed on destruction if never finished.
struct TempFolder {
  std::filesystem::path target, temp;
  bool force = false;
  TempFolder() = default;
  TempFolder(TempFolder&& o) noexcept;
  TempFolder& operator=(TempFolder&&) = delete;
  ~TempFolder();
};
// Every file the scenes are read from (manifests, color, depth and packed files), and `also`.
std::vector<std::filesystem::path> input_files(std::span<const Scene> scenes,
                                               std::span<const std::filesystem::path> also);
// Refuses `dir` when it is the root, the working folder or a folder above it, or holds one of
// `inputs` (the folder --force would replace must hold nothing of the user's); when it exists
// and is not an empty folder (unless `force`: it is replaced at the end); or when its parent
// is missing or not writable. The temporary folder is a sibling unique to this process
// (".NAME.tmp-export-PID-N"), with `subfolders` created in it.
Result<TempFolder> start_folder(const std::filesystem::path& dir, bool force,
                                const std::vector<std::string>& subfolders,
                                std::span<const std::filesystem::path> inputs);
// Moves the temporary folder into place: rename(2) onto a missing or empty target, else
// (force) an atomic exchange with the old folder, which is then removed. The target is always
// one export whole. Without force, a target that filled meanwhile is an error.
Status finish_folder(TempFolder& folder);

// What a frame export starts with: its frames (frames_of), the pinhole form of each frame's
// camera in `axes` (pinhole_of; refused naming the frame), the --references names checked,
// and the output folder started (start_folder with `subfolders`). Nothing is written on error.
struct FrameExport {
  std::vector<Frame> frames;
  std::vector<Pinhole> pinholes;
  TempFolder folder;
};
Result<FrameExport> start_frame_export(std::span<const Scene> scenes, const State& state,
                                       const std::filesystem::path& out_dir,
                                       const FrameOptions& options, CameraAxes axes,
                                       const std::vector<std::string>& subfolders);

// One rendered frame, at the frame camera's size.
struct FrameImages {
  Image color;  // RGB linear; holes black, or filled with FrameOptions::fill_holes
  Image z;      // z-depth in scene units along the frame camera's axis; 0 where no reference
                // pixel landed, -1 where the sky did (core/conventions.hpp: no depth)
  // With FrameOptions::mask_filled, per pixel: 1 where the reference pixel drawn there has a
  // surface of its own (state/surface.hpp: a fill made it); else empty.
  std::vector<std::uint8_t> filled;
};
// The frames through render_sequence (pipeline/sequence.hpp: every drawn reference loaded
// once), each in the state's mode with the references options.references chooses for it (as
// ibr-render draws that camera), calling options.progress before and `sink` (then
// options.written) after each. The sink of frame k runs on a writer thread while frame k + 1
// renders; sinks run one at a time, in frame order, and must not touch GL. Adds frames (the sunk
// ones), pixels_warped and ms_load / ms_render to `stats` (the sink's time, which overlaps the
// renders, is the caller's). `with_list`, when given, is called with the loaded references after
// the last frame's sink.
Status render_frames(RenderContext& ctx, std::span<const Scene> scenes, const State& state,
                     std::span<const Frame> frames, const FrameOptions& options,
                     const std::function<Status(std::size_t, FrameImages&)>& sink,
                     ExportStats& stats,
                     const std::function<Status(const DrawList&)>& with_list = {});

// The PLY file export_ply writes, of the items of `list` (all of them: the caller chose the
// layers); refuses an empty one ("no point to write ...").
struct PlyBytes {
  std::string bytes;
  std::uint64_t points = 0;
};
Result<PlyBytes> ply_bytes(ThreadPool& pool, const DrawList& list, const PlyOptions& options);

// A number for messages (6 significant digits), and the shortest text that reads back as the
// same double (std::to_chars; for files).
std::string num(double v);
std::string exact(double v);
void append_exact(std::string& out, double v);  // exact(v) appended, without a temporary

// A linear color channel as an 8-bit sRGB value (clamped to [0, 1]).
std::uint8_t srgb8(float linear);

}  // namespace ibr::export_detail
