// What the command-line tools report about their own run: wall-clock milliseconds and peak resident memory.
#pragma once
#include <chrono>

namespace prism::app {

using Clock = std::chrono::steady_clock;

// Milliseconds from `t` to now.
inline double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Peak resident set size of this process so far, in MiB (getrusage).
double peakRssMb();

}  // namespace prism::app
