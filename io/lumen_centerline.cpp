#include "io/lumen_centerline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace corridor {
namespace {

std::string mm(const glm::dvec3& p) {
  std::ostringstream s;
  s.precision(5);
  s << "(" << p.x << ", " << p.y << ", " << p.z << ") mm";
  return s.str();
}

// Grid coordinates of linear index `v` (x fastest): the inverse of Volume::index.
glm::ivec3 coordsOf(size_t v, const glm::ivec3& dims) {
  const size_t sy = size_t(dims.x), sz = sy * size_t(dims.y);
  return glm::ivec3(int(v % sy), int(v / sy % size_t(dims.y)), int(v / sz));
}

struct Component {
  std::vector<uint32_t> voxels;  // indices into the volume
  glm::ivec3 lo{0}, hi{0};       // inclusive bounding box
  bool touchesSides = false;     // reaches an x or y face of the volume
};

// 6-connected flood fill over voxels below `airBelowHu`, marking `visited`.
Component floodFill(const Volume& vol, size_t seed, int16_t airBelowHu, std::vector<uint8_t>& visited) {
  Component c;
  const glm::ivec3 d = vol.dims;
  const size_t sx = 1, sy = size_t(d.x), sz = size_t(d.x) * size_t(d.y);
  c.lo = glm::ivec3(d);
  c.hi = glm::ivec3(-1);
  visited[seed] = 1;
  c.voxels.push_back(uint32_t(seed));
  for (size_t head = 0; head < c.voxels.size(); ++head) {
    const size_t v = c.voxels[head];
    const glm::ivec3 p = coordsOf(v, d);
    c.lo = glm::min(c.lo, p);
    c.hi = glm::max(c.hi, p);
    if (p.x == 0 || p.y == 0 || p.x == d.x - 1 || p.y == d.y - 1) c.touchesSides = true;
    auto visit = [&](bool inside, size_t n) {
      if (inside && !visited[n] && vol.hu[n] < airBelowHu) {
        visited[n] = 1;
        c.voxels.push_back(uint32_t(n));
      }
    };
    visit(p.x > 0, v - sx);
    visit(p.x + 1 < d.x, v + sx);
    visit(p.y > 0, v - sy);
    visit(p.y + 1 < d.y, v + sy);
    visit(p.z > 0, v - sz);
    visit(p.z + 1 < d.z, v + sz);
  }
  return c;
}

glm::ivec3 voxelIndexOf(const Volume& vol, const glm::dvec3& world, const char* what) {
  glm::dvec3 v = glm::round(vol.voxelOf(world));
  for (int a = 0; a < 3; ++a)
    if (!(v[a] >= 0 && v[a] <= vol.dims[a] - 1))
      throw std::runtime_error(std::string(what) + " " + mm(world) + " lies outside the volume (" + mm(vol.worldMin()) +
                               " to " + mm(vol.worldMax()) + ")");
  return glm::ivec3(v);
}

// The air voxel nearest to `world` within 5 mm.
size_t airVoxelNear(const Volume& vol, const glm::dvec3& world, int16_t airBelowHu, const char* what) {
  const glm::ivec3 c = voxelIndexOf(vol, world, what);
  if (vol.at(c.x, c.y, c.z) < airBelowHu) return vol.index(c.x, c.y, c.z);
  const glm::ivec3 reach = glm::ivec3(glm::ceil(glm::dvec3(5.0) / vol.spacing));
  double best = std::numeric_limits<double>::infinity();
  size_t found = SIZE_MAX;
  for (int z = std::max(0, c.z - reach.z); z <= std::min(vol.dims.z - 1, c.z + reach.z); ++z)
    for (int y = std::max(0, c.y - reach.y); y <= std::min(vol.dims.y - 1, c.y + reach.y); ++y)
      for (int x = std::max(0, c.x - reach.x); x <= std::min(vol.dims.x - 1, c.x + reach.x); ++x) {
        if (vol.at(x, y, z) >= airBelowHu) continue;
        double dist = glm::length(vol.worldOf(glm::dvec3(x, y, z)) - world);
        if (dist <= 5.0 && dist < best) best = dist, found = vol.index(x, y, z);
      }
  if (found == SIZE_MAX)
    throw std::runtime_error(std::string(what) + " " + mm(world) + " is not in air (" +
                             std::to_string(vol.at(c.x, c.y, c.z)) + " HU, no voxel below " +
                             std::to_string(airBelowHu) + " HU within 5 mm)");
  return found;
}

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
      if (s <= z[k] && k > 0) --k;
      else break;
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

// Local grid over the component's bounding box plus a one-voxel wall margin.
struct LocalGrid {
  glm::ivec3 lo{0}, dims{0};
  glm::dvec3 spacing{1.0};
  std::vector<uint8_t> lumen;
  std::vector<float> wallMm;  // distance to the nearest non-lumen voxel centre, mm (0 outside)
  size_t size() const { return size_t(dims.x) * size_t(dims.y) * size_t(dims.z); }
  size_t index(int x, int y, int z) const { return size_t(x) + size_t(dims.x) * (size_t(y) + size_t(dims.y) * size_t(z)); }
  size_t index(const glm::ivec3& p) const { return index(p.x, p.y, p.z); }
};

LocalGrid localGrid(const Volume& vol, const Component& c) {
  LocalGrid g;
  g.lo = c.lo - 1;
  g.dims = c.hi - c.lo + 3;
  g.spacing = vol.spacing;
  g.lumen.assign(g.size(), 0);
  for (uint32_t v : c.voxels) g.lumen[g.index(coordsOf(v, vol.dims) - g.lo)] = 1;
  // Separable exact EDT: x lines, then y, then z, in double to keep the large "far" value exact.
  std::vector<double> d2(g.size());
  for (size_t i = 0; i < g.size(); ++i) d2[i] = g.lumen[i] ? 1e30 : 0.0;
  const glm::ivec3 n = g.dims;
  const std::array<size_t, 3> stride = {1, size_t(g.dims.x), size_t(g.dims.x) * size_t(g.dims.y)};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const int len = n[axis], n1 = n[a1];
    const size_t sAxis = stride[size_t(axis)], s1 = stride[size_t(a1)], s2 = stride[size_t(a2)];
    const double step = g.spacing[axis];
    tbb::parallel_for(tbb::blocked_range<int>(0, n[a1] * n[a2], 64), [&d2, len, n1, sAxis, s1, s2, step](const tbb::blocked_range<int>& r) {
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

struct Neighbour {
  glm::ivec3 offset;
  double lengthMm;
};

std::vector<Neighbour> neighbours26(const glm::dvec3& spacing) {
  std::vector<Neighbour> out;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x)
        if (x || y || z) out.push_back({{x, y, z}, glm::length(glm::dvec3(x, y, z) * spacing)});
  return out;
}

// Dijkstra over lumen voxels from `start`. weighted: step cost grows near the wall (the centerline
// metric); otherwise plain path length (to find the far end). Returns the cost per voxel and parents.
void shortestPaths(const LocalGrid& g, size_t start, bool weighted, std::vector<float>& cost, std::vector<int64_t>* parent) {
  const std::vector<Neighbour> nb = neighbours26(g.spacing);
  cost.assign(g.size(), std::numeric_limits<float>::infinity());
  if (parent) parent->assign(g.size(), -1);
  using Item = std::pair<float, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  cost[start] = 0;
  queue.push({0.f, start});
  // 1 / (d^2 + c): the path runs where the lumen is widest; c keeps the wall voxels finite.
  auto weight = [&](size_t i) { return weighted ? 1.0 / (double(g.wallMm[i]) * g.wallMm[i] + 0.25) : 1.0; };
  while (!queue.empty()) {
    auto [c, v] = queue.top();
    queue.pop();
    if (c > cost[v]) continue;
    const glm::ivec3 p = coordsOf(v, g.dims);
    const double wv = weight(v);
    for (const Neighbour& n : nb) {
      // The margin is never lumen, so neighbours of lumen voxels stay inside the grid.
      const size_t u = g.index(p + n.offset);
      if (!g.lumen[u]) continue;
      const float next = float(c + n.lengthMm * 0.5 * (wv + weight(u)));
      if (next < cost[u]) {
        cost[u] = next;
        if (parent) (*parent)[u] = int64_t(v);
        queue.push({next, u});
      }
    }
  }
}

size_t farthest(const std::vector<float>& cost) {
  size_t best = 0;
  float bestCost = -1;
  for (size_t i = 0; i < cost.size(); ++i)
    if (std::isfinite(cost[i]) && cost[i] > bestCost) bestCost = cost[i], best = i;
  return best;
}

// Points along the polyline each exactly `step` (straight-line distance) from the one before;
// the end point is appended when the remainder is at least half a step, else replaces the last.
std::vector<glm::dvec3> resample(const std::vector<glm::dvec3>& in, double step) {
  std::vector<glm::dvec3> out{in.front()};
  size_t seg = 0;  // current segment in[seg] -> in[seg + 1]
  double t0 = 0;   // parameter on it where the search resumes
  while (seg + 1 < in.size()) {
    const glm::dvec3 p = out.back(), a = in[seg], ab = in[seg + 1] - a;
    // Smallest t >= t0 on this segment with |a + t ab - p| = step.
    const double A = glm::dot(ab, ab), B = 2 * glm::dot(a - p, ab), C = glm::dot(a - p, a - p) - step * step;
    double t = -1;
    if (A > 0) {
      const double disc = B * B - 4 * A * C;
      if (disc >= 0) {
        const double root = (-B + std::sqrt(disc)) / (2 * A);  // the far crossing: moving away from p
        if (root >= t0 && root <= 1) t = root;
      }
    }
    if (t < 0) {
      ++seg;
      t0 = 0;
      continue;
    }
    out.push_back(a + t * ab);
    t0 = t;
  }
  const double rest = glm::length(in.back() - out.back());
  if (rest >= 0.5 * step || out.size() == 1) out.push_back(in.back());
  else out.back() = in.back();
  return out;
}

// Gaussian along the polyline (points evenly spaced by `step`); the window shrinks towards the
// ends so the end points stay where they are.
std::vector<glm::dvec3> smooth(const std::vector<glm::dvec3>& in, double sigmaMm, double step) {
  if (sigmaMm <= 0) return in;
  const int n = int(in.size());
  const double sigma = sigmaMm / step;
  std::vector<glm::dvec3> out(in.size());
  for (int i = 0; i < n; ++i) {
    const int reach = std::min({int(std::min(1e9, std::ceil(3 * sigma))), i, n - 1 - i});  // NaN, huge: no INT_MIN
    const double s = std::min(sigma, std::max(reach / 3.0, 1e-9));
    glm::dvec3 sum(0.0);
    double wsum = 0;
    for (int k = -reach; k <= reach; ++k) {
      double w = std::exp(-0.5 * k * k / (s * s));
      sum += w * in[size_t(i + k)];
      wsum += w;
    }
    out[size_t(i)] = sum / wsum;
  }
  return out;
}

}  // namespace

Centerline findLumenCenterline(const Volume& vol, const CenterlineOptions& options) {
  vol.validate();
  if (!(options.spacingMm > 0) || !std::isfinite(options.spacingMm)) throw std::runtime_error("centerline spacing must be positive");
  if (vol.voxelCount() >= size_t(UINT32_MAX)) throw std::runtime_error("volume too large for the centerline search");
  auto progress = [&](double f) {
    if (options.progress) options.progress(f);
  };
  const auto threshold = int16_t(std::clamp(options.airBelowHu, -32768.0, 32767.0));
  Centerline result;
  std::vector<uint8_t> visited(vol.voxelCount(), 0);
  Component lumen;
  if (options.seedMm) {
    lumen = floodFill(vol, airVoxelNear(vol, *options.seedMm, threshold, "seed"), threshold, visited);
  } else {
    // The air around the body reaches the x/y sides; gas inside it does not (the z ends may be cut).
    // Lung parenchyma (about -850 HU) also falls below a lumen threshold; gas in a bowel or airway
    // is near -1000 HU, so regions whose mean is above kGasMeanHu are passed over while any gas one exists.
    constexpr double kGasMeanHu = -900;
    result.automaticSeed = true;
    Component largestAny;
    for (size_t v = 0; v < vol.voxelCount(); ++v) {
      if (visited[v] || vol.hu[v] >= threshold) continue;
      Component c = floodFill(vol, v, threshold, visited);
      if ((v & 0xFFFFF) == 0) progress(0.3 * double(v) / double(vol.voxelCount()));
      if (c.touchesSides || c.voxels.size() < 8) continue;
      double sum = 0;
      for (uint32_t i : c.voxels) sum += vol.hu[i];
      const bool gas = sum / double(c.voxels.size()) < kGasMeanHu;
      if (gas && c.voxels.size() > lumen.voxels.size()) lumen = c;
      if (c.voxels.size() > largestAny.voxels.size()) largestAny = std::move(c);
    }
    if (lumen.voxels.empty()) lumen = std::move(largestAny);
    if (lumen.voxels.empty())
      throw std::runtime_error("no air region below " + std::to_string(threshold) +
                               " HU inside the body (give --seed or another --threshold)");
  }
  progress(0.3);
  visited = {};
  result.lumenVoxels = lumen.voxels.size();
  result.lumenMl = double(lumen.voxels.size()) * vol.spacing.x * vol.spacing.y * vol.spacing.z / 1000.0;
  const LocalGrid g = localGrid(vol, lumen);
  progress(0.5);
  auto worldOfLocal = [&](size_t i) { return vol.worldOf(glm::dvec3(g.lo + coordsOf(i, g.dims))); };
  // Local grid coordinates of the voxel nearest to a world point (may lie outside the grid).
  auto localVoxelOf = [&](const glm::dvec3& p) { return glm::ivec3(glm::round(vol.voxelOf(p))) - g.lo; };

  size_t seed;
  if (options.seedMm) {
    seed = g.index(coordsOf(lumen.voxels.front(), vol.dims) - g.lo);
  } else {
    seed = size_t(std::max_element(g.wallMm.begin(), g.wallMm.end()) - g.wallMm.begin());  // the deepest point
  }
  result.seedMm = worldOfLocal(seed);
  std::vector<float> lengthFrom;
  size_t start = seed, end;
  if (options.endMm) {
    const size_t endVoxel = airVoxelNear(vol, *options.endMm, threshold, "end point");
    const glm::ivec3 local = coordsOf(endVoxel, vol.dims) - g.lo;
    if (glm::any(glm::lessThan(local, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(local, g.dims)) ||
        !g.lumen[g.index(local)])
      throw std::runtime_error("end point " + mm(*options.endMm) + " is not in the lumen connected to the seed");
    end = g.index(local);
  } else {
    shortestPaths(g, seed, false, lengthFrom, nullptr);
    end = farthest(lengthFrom);
    if (!options.seedMm) {
      // Automatic seed: run end to end (the two mutually farthest points), not from the middle.
      progress(0.6);
      start = end;
      shortestPaths(g, start, false, lengthFrom, nullptr);
      end = farthest(lengthFrom);
    }
  }
  progress(0.75);
  std::vector<float> cost;
  std::vector<int64_t> parent;
  shortestPaths(g, start, true, cost, &parent);
  if (!std::isfinite(cost[end])) throw std::runtime_error("end point is not connected to the seed through the lumen");
  std::vector<glm::dvec3> raw;
  for (int64_t v = int64_t(end); v >= 0; v = parent[size_t(v)]) raw.push_back(worldOfLocal(size_t(v)));
  std::reverse(raw.begin(), raw.end());
  if (raw.size() < 2) raw.push_back(raw.front());
  if (!options.seedMm && !options.endMm) {
    // End to end with no seed: start at the wider end (the trachea, not a bronchus tip), so a
    // fly-through enters the lumen the way an endoscope would.
    auto meanWidth = [&](auto first, auto last) {
      double sum = 0, run = 0;
      int count = 0;
      for (auto it = first; it != last && run < 20.0; ++it, ++count) {
        if (it != first) run += glm::length(*it - *(it - 1));
        sum += g.wallMm[g.index(localVoxelOf(*it))];
      }
      return count ? sum / count : 0.0;
    };
    if (meanWidth(raw.rbegin(), raw.rend()) > meanWidth(raw.begin(), raw.end())) std::reverse(raw.begin(), raw.end());
  }
  result.startMm = raw.front();
  result.endMm = raw.back();
  progress(0.9);

  auto insideLumen = [&](const glm::dvec3& p) {
    const glm::ivec3 l = localVoxelOf(p);
    if (glm::any(glm::lessThan(l, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(l, g.dims))) return false;
    return g.lumen[g.index(l)] != 0;
  };
  const double fine = std::min(0.5, options.spacingMm);
  const std::vector<glm::dvec3> even = resample(raw, fine);
  for (double sigma = options.smoothingMm;; sigma = sigma > 0.25 ? sigma / 2 : 0) {
    std::vector<glm::dvec3> pts = resample(smooth(even, sigma, fine), options.spacingMm);
    if (sigma == 0 || std::all_of(pts.begin(), pts.end(), insideLumen)) {
      result.points = std::move(pts);
      result.smoothingUsedMm = sigma;
      break;
    }
  }
  result.lengthMm = 0;
  for (size_t i = 1; i < result.points.size(); ++i) result.lengthMm += glm::length(result.points[i] - result.points[i - 1]);
  for (const glm::dvec3& p : result.points) {
    const glm::ivec3 l = glm::clamp(localVoxelOf(p), glm::ivec3(0), g.dims - 1);
    result.wallDistanceMm.push_back(g.wallMm[g.index(l)]);
  }
  progress(1.0);
  return result;
}

}  // namespace corridor
