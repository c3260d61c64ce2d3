#include "io/lumen/lumen_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace corridor {
namespace {

// Squared Euclidean distance (mm^2) along one line, lower envelope of parabolas (Felzenszwalb &
// Huttenlocher), with sample positions q * step.
void distanceLine(const double* f, int n, double step, double* out, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s;
    for (;;) {
      const double pq = q * step, pv = v[k] * step;
      s = ((f[q] + pq * pq) - (f[v[k]] + pv * pv)) / (2.0 * (pq - pv));
      if (s <= z[k] && k > 0)
        --k;
      else
        break;
    }
    if (s <= z[k]) {  // k == 0: q replaces the first parabola
      v[0] = q;
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q * step) ++k;
    const double dq = (q - v[k]) * step;
    out[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

// The region's voxels as a mask over its bounding box plus a one-voxel margin, and their distance to the
// wall.
LocalGrid localGrid(const Volume& vol, const AirRegions& regions, uint32_t region) {
  const AirRegion& c = regions.regions[region];
  LocalGrid g;
  g.lo = c.lo - 1;
  g.dims = c.hi - c.lo + 3;
  g.spacing = vol.spacing;
  g.lumen.assign(g.size(), 0);
  regions.forEachRun(region, [&](const AirRun& r) {
    const size_t at = g.index(r.x0 - g.lo.x, r.y - g.lo.y, r.z - g.lo.z);
    std::fill_n(g.lumen.begin() + std::ptrdiff_t(at), r.x1 - r.x0, uint8_t(1));
  });
  // Separable exact EDT: x lines, then y, then z, in double to keep the large "far" value exact.
  std::vector<double> d2(g.size());
  for (size_t i = 0; i < g.size(); ++i) d2[i] = g.lumen[i] ? 1e30 : 0.0;
  const glm::ivec3 n = g.dims;
  const std::array<size_t, 3> stride = {1, size_t(g.dims.x), size_t(g.dims.x) * size_t(g.dims.y)};
  for (int axis = 0; axis < 3; ++axis) {
    // Lines ordered with the lowest-stride other axis fastest, so neighbouring lines share cache lines.
    const int a1 = axis == 0 ? 1 : 0, a2 = 3 - axis - a1;
    const int len = n[axis], n1 = n[a1];
    const size_t sAxis = stride[size_t(axis)], s1 = stride[size_t(a1)], s2 = stride[size_t(a2)];
    const double step = g.spacing[axis];
    tbb::parallel_for(tbb::blocked_range<int>(0, n[a1] * n[a2], 64),
                      [&d2, len, n1, sAxis, s1, s2, step](const tbb::blocked_range<int>& r) {
                        const size_t count = static_cast<size_t>(len);
                        std::vector<double> f(count), out(count), z(count + 1);
                        std::vector<int> v(count);
                        for (int line = r.begin(); line != r.end(); ++line) {
                          const size_t base = size_t(line % n1) * s1 + size_t(line / n1) * s2;
                          for (int q = 0; q < len; ++q) f[size_t(q)] = d2[base + size_t(q) * sAxis];
                          distanceLine(f.data(), len, step, out.data(), v.data(), z.data());
                          for (int q = 0; q < len; ++q) d2[base + size_t(q) * sAxis] = out[size_t(q)];
                        }
                      });
  }
  g.wallMm.resize(g.size());
  for (size_t i = 0; i < g.size(); ++i) g.wallMm[i] = float(std::sqrt(std::min(d2[i], 1e12)));
  return g;
}

}  // namespace corridor
