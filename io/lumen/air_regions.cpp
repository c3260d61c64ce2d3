#include "io/lumen/air_regions.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <glm/common.hpp>
#include <glm/vector_relational.hpp>
#include <numeric>

namespace corridor {
namespace {

void checkCancel(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw SearchCancelled{};
}

// Union-find over run indices, with path halving; the smaller index becomes the root, so the root of
// a region is its first run in storage order and labels come out deterministic.
struct DisjointRuns {
  std::vector<uint32_t> parent;
  explicit DisjointRuns(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a < b)
      parent[b] = a;
    else if (b < a)
      parent[a] = b;
  }
};

// Joins the runs of two rows that overlap in x (6-connectivity across rows).
void joinOverlapping(const std::vector<AirRun>& runs, size_t a0, size_t a1, size_t b0, size_t b1,
                     DisjointRuns& sets) {
  size_t i = a0, j = b0;
  while (i < a1 && j < b1) {
    const AirRun &a = runs[i], &b = runs[j];
    if (a.x0 < b.x1 && b.x0 < a.x1) sets.join(uint32_t(i), uint32_t(j));
    if (a.x1 < b.x1)
      ++i;
    else
      ++j;
  }
}

// Sum of i and of i^2 for i in [a, b).
double sumRange(double a, double b) {
  return (b * (b - 1) - a * (a - 1)) / 2;
}
double sumSquares(double a, double b) {
  auto s = [](double n) { return (n - 1) * n * (2 * n - 1) / 6; };  // sum of i^2 for i < n
  return s(b) - s(a);
}

}  // namespace

int64_t AirRegions::regionAt(const glm::ivec3& p) const {
  if (glm::any(glm::lessThan(p, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(p, dims))) return -1;
  const size_t row = size_t(p.y) + size_t(dims.y) * size_t(p.z);
  auto first = runs.begin() + std::ptrdiff_t(rowStart[row]),
       last = runs.begin() + std::ptrdiff_t(rowStart[row + 1]);
  auto it = std::upper_bound(first, last, p.x, [](int x, const AirRun& r) { return x < r.x1; });
  if (it == last || it->x0 > p.x) return -1;
  return int64_t(it->region);
}

std::vector<uint32_t> AirRegions::voxelsOf(uint32_t region) const {
  std::vector<uint32_t> out;
  out.reserve(regions.at(region).voxels);
  forEachRun(region, [&](const AirRun& r) {
    const size_t base = size_t(dims.x) * (size_t(r.y) + size_t(dims.y) * size_t(r.z));
    for (int x = r.x0; x < r.x1; ++x) out.push_back(uint32_t(base + size_t(x)));
  });
  return out;
}

AirRegions labelAirRegions(const Volume& vol, int16_t belowHu, const std::atomic<bool>* cancel) {
  vol.validate();
  AirRegions out;
  out.dims = vol.dims;
  const glm::ivec3 d = vol.dims;
  const size_t rows = size_t(d.y) * size_t(d.z);
  // Runs per row, counted then written in parallel (one z-slice per task).
  std::vector<size_t> count(rows + 1, 0);
  auto forRows = [&](auto&& body) {
    tbb::parallel_for(tbb::blocked_range<int>(0, d.z), [&](const tbb::blocked_range<int>& zr) {
      if (cancel && cancel->load(std::memory_order_relaxed)) return;
      for (int z = zr.begin(); z != zr.end(); ++z)
        for (int y = 0; y < d.y; ++y)
          body(y, z, size_t(y) + size_t(d.y) * size_t(z), &vol.hu[vol.index(0, y, z)]);
    });
    checkCancel(cancel);
  };
  forRows([&](int, int, size_t row, const int16_t* hu) {
    size_t n = 0;
    bool inside = false;
    for (int x = 0; x < d.x; ++x) {
      const bool air = hu[x] < belowHu;
      n += air && !inside;
      inside = air;
    }
    count[row] = n;
  });
  out.rowStart.assign(rows + 1, 0);
  for (size_t r = 0; r < rows; ++r) out.rowStart[r + 1] = out.rowStart[r] + count[r];
  count = {};
  out.runs.resize(out.rowStart[rows]);
  forRows([&](int y, int z, size_t row, const int16_t* hu) {
    size_t at = out.rowStart[row];
    for (int x = 0; x < d.x;) {
      if (hu[x] >= belowHu) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < d.x && hu[x] < belowHu) ++x;
      out.runs[at++] = AirRun{x0, x, y, z, 0};
    }
  });

  // Join runs with the rows at y-1 and z-1.
  DisjointRuns sets(out.runs.size());
  for (int z = 0; z < d.z; ++z) {
    if ((z & 15) == 0) checkCancel(cancel);
    for (int y = 0; y < d.y; ++y) {
      const size_t row = size_t(y) + size_t(d.y) * size_t(z);
      const size_t a0 = out.rowStart[row], a1 = out.rowStart[row + 1];
      if (a0 == a1) continue;
      if (y > 0) joinOverlapping(out.runs, a0, a1, out.rowStart[row - 1], out.rowStart[row], sets);
      if (z > 0) {
        const size_t below = row - size_t(d.y);
        joinOverlapping(out.runs, a0, a1, out.rowStart[below], out.rowStart[below + 1], sets);
      }
    }
  }

  // Compact region numbers in order of their first run; statistics per region.
  std::vector<uint32_t> regionOfRoot(out.runs.size(), UINT32_MAX);
  std::vector<double> huSum;
  for (size_t i = 0; i < out.runs.size(); ++i) {
    AirRun& r = out.runs[i];
    const uint32_t root = sets.find(uint32_t(i));
    if (regionOfRoot[root] == UINT32_MAX) {
      regionOfRoot[root] = uint32_t(out.regions.size());
      AirRegion fresh;
      fresh.lo = glm::ivec3(r.x0, r.y, r.z);
      fresh.hi = glm::ivec3(r.x1 - 1, r.y, r.z);
      out.regions.push_back(fresh);
      huSum.push_back(0.0);
    }
    r.region = regionOfRoot[root];
  }
  sets = DisjointRuns(0);
  regionOfRoot = {};
  for (const AirRun& r : out.runs) {
    AirRegion& g = out.regions[r.region];
    const double n = double(r.x1 - r.x0), y = r.y, z = r.z;
    g.voxels += size_t(r.x1 - r.x0);
    g.lo = glm::min(g.lo, glm::ivec3(r.x0, r.y, r.z));
    g.hi = glm::max(g.hi, glm::ivec3(r.x1 - 1, r.y, r.z));
    g.touchesSides |= r.x0 == 0 || r.x1 == d.x || r.y == 0 || r.y == d.y - 1;
    const double sx = sumRange(r.x0, r.x1);
    g.sum += glm::dvec3(sx, n * y, n * z);
    g.sumXX += sumSquares(r.x0, r.x1);
    g.sumYY += n * y * y;
    g.sumZZ += n * z * z;
    g.sumXY += sx * y;
    g.sumXZ += sx * z;
    g.sumYZ += n * y * z;
    const int16_t* hu = &vol.hu[vol.index(0, r.y, r.z)];
    int64_t s = 0;
    for (int x = r.x0; x < r.x1; ++x) s += hu[x];
    huSum[r.region] += double(s);
  }
  for (size_t i = 0; i < out.regions.size(); ++i)
    out.regions[i].meanHu = huSum[i] / double(out.regions[i].voxels);
  // Group the runs by region (a counting sort, stable).
  out.regionRunStart.assign(out.regions.size() + 1, 0);
  for (const AirRun& r : out.runs) ++out.regionRunStart[r.region + 1];
  for (size_t i = 0; i < out.regions.size(); ++i) out.regionRunStart[i + 1] += out.regionRunStart[i];
  out.runsByRegion.resize(out.runs.size());
  std::vector<size_t> next(out.regionRunStart.begin(), out.regionRunStart.end() - 1);
  for (size_t i = 0; i < out.runs.size(); ++i) out.runsByRegion[next[out.runs[i].region]++] = uint32_t(i);
  return out;
}

}  // namespace corridor
