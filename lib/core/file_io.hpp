// Files: bounded reads, atomic writes, paths relative to a manifest.
// Atomic write = write a temporary file in the target's folder, flush it, rename it over the
// target. A failure at any point leaves the previous target untouched and removes the
// temporary file; no other path is ever written.
// The temporary file is ".<stem>.tmp<PID><ext>" (target "a/out.json": "a/.out.tmp123.json").
// Only a process that dies without running any code (SIGKILL, a crash, a power loss) can
// leave one behind (SIGINT, SIGTERM and SIGHUP remove it, once remove_temp_files_on_signals()
// was called); the next write of the same target removes such a leftover when no process of
// that PID exists.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "core/result.hpp"

namespace ibr {

// Reads a whole file ("-" = standard input), refusing more than max_bytes.
Result<std::string> read_text_file(const std::filesystem::path& path, std::size_t max_bytes);

// Writes bytes to `path` atomically ("-" = standard output, not atomic by nature).
Status write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// Runs `write_to(temp_path)` and renames the temporary file over `path` if it succeeded.
// The temporary path keeps the target's extension, so writers that pick a format by
// extension (OpenImageIO) still pick the right one.
Status write_atomically(const std::filesystem::path& path,
                        const std::function<Status(const std::filesystem::path&)>& write_to);

// Installs handlers of SIGINT, SIGTERM and SIGHUP that remove the temporary files of the
// atomic writes in progress and then end the process by the signal, as without a handler
// (signals the process inherited as ignored stay ignored). For programs (the tools call it).
void remove_temp_files_on_signals();

// Whether the process `pid` has ended (no such process), so a temporary file or folder named
// by it is a leftover (SIGKILL runs no cleanup); false for this process and live ones.
bool process_ended(long pid);

// Fails with "<path>: cannot write: folder does not exist" (or is not writable) before any
// work starts, so a long command fails fast and writes nothing.
Status check_writable_target(const std::filesystem::path& path);

// `target` expressed relative to the folder `base_dir` (both made absolute first), with '/'
// separators, for writing paths into a manifest.
std::string relative_to(const std::filesystem::path& target, const std::filesystem::path& base_dir);

}  // namespace ibr
