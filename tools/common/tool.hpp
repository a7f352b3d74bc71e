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
#include "core/parallel.hpp"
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

// --gl BACKEND, on every tool that renders with OpenGL: the backend of gl/context.hpp for the
// whole process, over the environment variable IBR_GL. A bad value is a usage error.
inline CLI::Option* add_gl_option(CLI::App& app) {
  return app
      .add_option_function<std::string>(
          "--gl", [](const std::string& v) { gl::set_backend(*gl::parse_backend(v)); },
          "OpenGL backend: auto (OSMesa, else EGL), osmesa or egl (default: $IBR_GL, else "
          "auto)")
      ->type_name("BACKEND")
      ->check(gl_backend_check());
}

// --threads N, on every tool that renders with OpenGL: the process's thread budget
// (core/parallel.hpp: ibr's own threads, OpenEXR's pool) and the GL driver's threads to match
// (gl/context.hpp); 0, the default, is the hardware's count. The bytes written do not depend
// on it. Set while parsing, before any thread starts.
inline CLI::Option* add_threads_option(CLI::App& app) {
  return app
      .add_option_function<int>(
          "--threads",
          [](int n) {
            set_thread_budget(n);
            gl::set_driver_threads(n);
          },
          "threads to use, the GL driver's included; 0: one per hardware thread (default 0)")
      ->type_name("N")
      ->check(CLI::Range(0, 1024));
}

}  // namespace ibr::tool
