// Times loadVolume on one file: `corridor_read_timer FILE [REPEATS]` prints the volume's size,
// spacing, origin and a hash of its samples (FNV-1a, to compare two loaders' output), then each
// read's wall-clock seconds and their median (the file is read once first, untimed, so every timed
// read finds it in the page cache). A measurement tool for the README's "Opening" numbers, not a test.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "io/volume_io.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE [REPEATS (default 5)]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  try {
    corridor::Volume warm = corridor::loadVolume(path);
    uint64_t hash = 1469598103934665603ull;
    for (int16_t v : warm.hu) {
      const auto bits = uint16_t(v);
      hash = (hash ^ (bits & 0xff)) * 1099511628211ull;
      hash = (hash ^ (bits >> 8)) * 1099511628211ull;
    }
    std::printf("%s: %dx%dx%d, spacing %.9g %.9g %.9g, origin %.9g %.9g %.9g, samples hash %016llx\n",
                path.c_str(), warm.dims.x, warm.dims.y, warm.dims.z, warm.spacing.x, warm.spacing.y,
                warm.spacing.z, warm.origin.x, warm.origin.y, warm.origin.z,
                static_cast<unsigned long long>(hash));
    warm = corridor::Volume();
    std::vector<double> seconds;
    for (int r = 0; r < repeats; ++r) {
      const auto start = std::chrono::steady_clock::now();
      const corridor::Volume vol = corridor::loadVolume(path);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::printf("read %d: %.3f s\n", r + 1, seconds.back());
    }
    std::sort(seconds.begin(), seconds.end());
    std::printf("median of %d: %.3f s\n", repeats, seconds[seconds.size() / 2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "corridor: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
