// What every ibr tool's main shares: the error line, exit codes, CLI11 setup.
//   exit 0 ok, 1 failure (bad data, I/O), 2 usage (docs/design.md §9).
#pragma once

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>

#include "core/file_io.hpp"
#include "core/image.hpp"
#include "core/result.hpp"
#include "gl/context.hpp"
#include "ibr/version.hpp"

namespace ibr::tool {

constexpr int kOk = 0, kFailure = 1, kUsage = 2;
constexpr const char* kVersion = IBR_VERSION;  // project(VERSION) in CMakeLists.txt

// Prints "<tool>: error: <message>" as one line on stderr and returns kFailure.
inline int report(const std::string& tool, const Error& e) {
  std::string msg = e.message;
  for (char& ch : msg) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  std::cerr << tool << ": error: " << msg << "\n";
  return kFailure;
}

inline int usage_error(const std::string& tool, const std::string& msg) {
  std::cerr << tool << ": error: " << msg << " (see " << tool << " --help)\n";
  return kUsage;
}

// The limit of lib/core/image.hpp (what an image header may ask for), set by every tool.
inline std::int64_t& max_image_mb_option() {
  static std::int64_t mb = kDefaultMaxImageMB;
  return mb;
}

// What a tool's flags and environment say about the process: the library reads no
// environment and keeps no setting of its own, so parse() reads them here and the tool passes
// them on (a RenderContext's options: common/context.hpp).
struct ProcessFlags {
  int threads = 0;                           // --threads (0: the hardware's count)
  std::string gl;                            // --gl's value, else empty
  gl::Backend backend = gl::Backend::kAuto;  // --gl, else $IBR_GL, else auto (after parse())
  // What parse() calls on them, set by add_gl_option and add_threads_option (a tool without
  // them links no GL library).
  Result<gl::Backend> (*backend_of)(const std::string& flag) = nullptr;
  void (*driver_threads)(int n) = nullptr;
};
inline ProcessFlags& process_flags() {
  static ProcessFlags f;
  return f;
}

// The backend `flag` (a --gl value, checked by gl_backend_check) names, else $IBR_GL's (an
// error naming it when it is not a backend), else auto.
inline Result<gl::Backend> gl_backend_of(const std::string& flag) {
  if (!flag.empty()) return gl::parse_backend(flag);
  const char* env = std::getenv("IBR_GL");
  if (!env || !*env) return gl::Backend::kAuto;
  auto b = gl::parse_backend(env);
  if (!b) return fail_with("IBR_GL", b.error());
  return b;
}

// The environment, read once the flags are parsed: $IBR_GL (where --gl is an option and not
// given; a bad value is an error naming it), $IBR_EXR_THREADS (OpenEXR's pool, else
// --threads' count: core/image.hpp), $IBR_OIIO_PLUGIN (core/image_plugin.hpp), and the GL
// driver's threads for --threads (gl/context.hpp).
inline Status apply_process_flags() {
  ProcessFlags& f = process_flags();
  if (f.backend_of) {
    IBR_TRY(b, f.backend_of(f.gl));
    f.backend = b;
  }
  if (const char* env = std::getenv("IBR_EXR_THREADS")) {
    set_exr_threads(std::atoi(env));
  } else if (f.threads > 0) {
    set_exr_threads(f.threads == 1 ? 0 : f.threads);
  }
  if (const char* env = std::getenv("IBR_OIIO_PLUGIN"); env && *env) set_oiio_plugin_path(env);
  if (f.threads > 0 && f.driver_threads) f.driver_threads(f.threads);
  return {};
}

// What every tool does first: a write beyond the file-size limit (ulimit -f) fails with
// EFBIG, reported as an error, instead of killing the tool with SIGXFSZ; SIGINT, SIGTERM and
// SIGHUP remove the temporary file of a write in progress before the tool dies.
inline void setup_process() {
  std::signal(SIGXFSZ, SIG_IGN);
  ibr::remove_temp_files_on_signals();
}

// Parses argv (after setup_process()); returns -1 to continue, else the exit code (0 after
// --help/--version).
// The first value given to a FLOAT option of `app` or of a subcommand it ran that is not a
// finite number (CLI11 reads "nan", "inf" and 1e999 as doubles): "--degrees: nan is not a
// finite number"; empty when there is none.
inline std::string non_finite_value(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_type_name().rfind("FLOAT", 0) != 0) continue;
    for (const std::string& v : o->results()) {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (end != v.c_str() && *end == 0 && !std::isfinite(d))
        return o->get_name() + ": " + v + " is not a finite number";
    }
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    if (std::string bad = non_finite_value(*sub); !bad.empty()) return bad;
  }
  return {};
}

inline int parse(CLI::App& app, int argc, char** argv) {
  setup_process();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return kOk;
  } catch (const CLI::CallForVersion&) {
    std::cout << app.get_name() << " " << kVersion << "\n";
    return kOk;
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    return usage_error(app.get_name(), what);
  }
  if (std::string bad = non_finite_value(app); !bad.empty())
    return usage_error(app.get_name(), bad);
  set_max_image_mb(max_image_mb_option());
  if (Status s = apply_process_flags(); !s) return report(app.get_name(), s.error());
  return -1;
}

// --version, and --max-image-mb (docs/design.md §10: bound what untrusted headers may ask for).
inline void add_version(CLI::App& app) {
  app.set_version_flag("--version", kVersion);
  app.add_option("--max-image-mb", max_image_mb_option(),
                 "refuse images (read or rendered) of more than this many MB (default 4096)")
      ->check(CLI::Range(std::int64_t(1), std::int64_t(1) << 30));
}

// A finite number > 0 (CLI::PositiveNumber lets NaN and infinity through and prints its
// range in 300 digits).
inline CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& v) {
        char* end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        return end != v.c_str() && *end == 0 && std::isfinite(d) && d > 0
                   ? std::string()
                   : std::string("must be a finite number > 0");
      },
      "POSITIVE");
}

// auto|osmesa|egl (gl/context.hpp's parse_backend); or nothing, where allow_empty.
inline CLI::Validator gl_backend_check(bool allow_empty = false) {
  return CLI::Validator(
      [allow_empty](std::string& v) {
        if (allow_empty && v.empty()) return std::string();
        auto b = gl::parse_backend(v);
        return b ? std::string() : b.error().message;
      },
      "auto|osmesa|egl");
}

// --gl BACKEND, on every tool that renders with OpenGL: the backend of its GL contexts
// (gl/context.hpp), over the environment variable IBR_GL. A bad value is a usage error.
inline CLI::Option* add_gl_option(CLI::App& app) {
  process_flags().backend_of = gl_backend_of;
  return app
      .add_option("--gl", process_flags().gl,
                  "OpenGL backend: auto (OSMesa, else EGL), osmesa or egl (default: $IBR_GL, else "
                  "auto)")
      ->type_name("BACKEND")
      ->check(gl_backend_check());
}

// --threads N, on every tool that renders with OpenGL: the size of its RenderContext's pool
// (render/render_context.hpp), OpenEXR's pool and the GL driver's threads to match
// (gl/context.hpp); 0, the default, is the hardware's count. The bytes written do not depend
// on it.
inline CLI::Option* add_threads_option(CLI::App& app) {
  process_flags().driver_threads = gl::set_driver_threads;
  return app
      .add_option("--threads", process_flags().threads,
                  "threads to use, the GL driver's included; 0: one per hardware thread (default "
                  "0)")
      ->type_name("N")
      ->check(CLI::Range(0, 1024));
}

}  // namespace ibr::tool
