// Wall-clock timing of the stages a tool reports (--stats): milliseconds on the steady clock.
#pragma once

#include <chrono>

namespace ibr {

using Clock = std::chrono::steady_clock;

// Milliseconds elapsed since t0 (Clock::now() at the start of the stage).
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace ibr
