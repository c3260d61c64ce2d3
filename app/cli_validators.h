#pragma once
// The one validation layer for numbers given on the command line. CLI11's own range checks let NaN
// through (every comparison with NaN is false), so every floating-point flag uses these instead.
#include <CLI/CLI.hpp>
#include <string>

namespace corridor::app {

// Largest coordinate accepted for --camera, --look, --seed, --to (world mm): 1 km either side of
// the origin, far beyond any scanner, small enough that ray set-up stays exact in double and float.
inline constexpr double kMaxCoordinateMm = 1e6;
// Worker threads a command may ask for (TBB fails inside when asked for ~100000).
inline constexpr int kMaxThreads = 256;
// Longest run (real or virtual seconds) of the viewer commands, and latest event-script time.
inline constexpr double kMaxRunSeconds = 3600.0;
// Longest headless run (`corridor screenshot`: --seconds or the script's last event), virtual seconds:
// each is 30 rendered frames, so an hour would run for hours; 60 s keeps a refused or accepted run short.
inline constexpr double kMaxHeadlessSeconds = 60.0;

// A finite number in [lo, hi] (each element of a vector option). The message names the value and
// the range, e.g. "value 'nan' is not a finite number in [0.01, 179]".
CLI::Validator finiteIn(double lo, double hi);
// A world coordinate or direction component in mm: finite, within +-kMaxCoordinateMm.
CLI::Validator finiteCoordinate();
// Worker thread count: 0 (all hardware threads) .. kMaxThreads.
CLI::Validator threadCount();
// A size "WxH" (parts 2) or "WxHxD" (parts 3): whole numbers in 1..maxEach joined by 'x', e.g.
// "value 'nanx3' is not WxH: 2 whole numbers in 1..8192 joined by 'x'" (CLI11 puts the flag in front).
CLI::Validator sizeFields(size_t parts, int maxEach);
// A spacing "SXxSYxSZ" (parts 3): finite numbers in (0, maxEach] mm joined by 'x'.
CLI::Validator spacingFields(size_t parts, double maxEach);

}  // namespace corridor::app
