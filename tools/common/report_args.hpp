// -q/--quiet, -v/--verbose and --stats: one meaning on every tool (docs/cli.md).
//   -q  nothing on stderr but errors and warnings (no progress or info lines);
//   -v  one line "TOOL: STAGE: N ms" on stderr as each stage ends (load, render, ..., write);
//   --stats  after the output is written, one line on stderr: a JSON object of the tool's
//       counters and "ms": {stage: milliseconds}.
// Stages are timed from the previous stage's end (or the Report's construction).
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <string>

#include "core/json_io.hpp"

namespace ibr::tool {

struct Report {
  explicit Report(std::string tool_name) : tool(std::move(tool_name)) {}
  std::string tool;
  bool quiet = false, verbose = false, stats = false;
  Json counters = Json::object(), ms = Json::object();

  // Adds -q, -v and (with_stats) --stats to `app`; -q and -v exclude each other.
  void add_to(CLI::App& app, bool with_stats = true) {
    auto* q = app.add_flag("-q,--quiet", quiet, "print nothing on stderr but errors and warnings");
    auto* v =
        app.add_flag("-v,--verbose", verbose, "print a line per stage with its time on stderr");
    q->excludes(v);
    if (with_stats)
      app.add_flag("--stats", stats,
                   "print counters and milliseconds as one JSON object on stderr");
  }
  // Ends the current stage, named `name`, and starts the next.
  void stage(const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    record(name, std::chrono::duration<double, std::milli>(now - t0_).count());
    t0_ = now;
  }
  // A stage timed elsewhere; the next stage starts now.
  void record(const std::string& name, double milliseconds) {
    ms[name] = milliseconds;
    if (verbose) std::cerr << tool << ": " << name << ": " << milliseconds << " ms\n";
    t0_ = std::chrono::steady_clock::now();
  }
  // An info line (not with -q).
  void info(const std::string& line) const {
    if (!quiet) std::cerr << tool << ": " << line << "\n";
  }
  // The --stats line, when asked for.
  void print_stats() const {
    if (!stats) return;
    Json j = counters;
    j["ms"] = ms;
    std::cerr << j.dump() << "\n";
  }

 private:
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace ibr::tool
