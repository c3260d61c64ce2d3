#pragma once
// Inline body of rasterizeOutline: it runs once per projected cell, so it stays header-only.
#include <algorithm>
#include <cmath>

namespace corridor {

template <class Visit>
void rasterizeOutline(const ConvexOutline& o, const PixelRect& clip, double grow, Visit&& visit) {
  if (o.count < 1) return;
  double ymin = o.v[0].y, ymax = o.v[0].y;
  for (int i = 1; i < o.count; ++i) {
    ymin = std::min(ymin, o.v[i].y);
    ymax = std::max(ymax, o.v[i].y);
  }
  // Each edge's inner half-plane, orient * cross(b - a, p - a) >= -grow * |b - a|, is linear in x on a
  // row: x >= (or <=) base + slope * y. The winding sign makes it work for either vertex order.
  double area2 = 0;
  for (int i = 0; i < o.count; ++i) {
    const glm::dvec2& a = o.v[i];
    const glm::dvec2& b = o.v[(i + 1) % o.count];
    area2 += a.x * b.y - b.x * a.y;
  }
  const double orient = area2 >= 0 ? 1.0 : -1.0;
  struct EdgeBound {
    double base, slope;
    int side;       // +1: left bound (x >=), -1: right bound (x <=), 0: horizontal (y test only)
    double yLimit;  // horizontal edges: the row must satisfy side0 * y >= yLimit
  };
  EdgeBound edges[8];
  int edgeCount = 0;
  if (o.count > 1) {
    for (int i = 0; i < o.count; ++i) {
      const glm::dvec2& a = o.v[i];
      const glm::dvec2& b = o.v[(i + 1) % o.count];
      double ex = b.x - a.x, ey = b.y - a.y;
      double len = std::sqrt(ex * ex + ey * ey);
      if (len == 0) continue;
      // orient * (ex * (y - a.y) - ey * (x - a.x)) >= -grow * len
      double coef = -orient * ey;                               // multiplies x
      double k = -grow * len + orient * (ex * a.y - ey * a.x);  // rhs = k - orient * ex * y
      EdgeBound& e = edges[edgeCount++];
      if (coef != 0) {
        e.side = coef > 0 ? 1 : -1;
        e.base = k / coef;
        e.slope = -orient * ex / coef;
      } else {
        // coef * x >= k - orient * ex * y  ->  orient * ex * y >= k
        e.side = 0;
        e.slope = orient * ex;
        e.yLimit = k;
      }
    }
  }
  ymin -= grow;
  ymax += grow;
  // Rows whose centre y = py + 0.5 lies in [ymin, ymax].
  int py0 = std::max(clip.y0, int(std::ceil(ymin - 0.5)));
  int py1 = std::min(clip.y1 - 1, int(std::floor(ymax - 0.5)));
  for (int py = py0; py <= py1; ++py) {
    double yc = py + 0.5;
    double xl = -1e300, xr = 1e300;
    if (o.count == 1) {
      xl = o.v[0].x - grow;
      xr = o.v[0].x + grow;
    }
    for (int i = 0; i < edgeCount; ++i) {
      const EdgeBound& e = edges[i];
      if (e.side > 0) {
        xl = std::max(xl, e.base + e.slope * yc);
      } else if (e.side < 0) {
        xr = std::min(xr, e.base + e.slope * yc);
      } else if (e.slope * yc < e.yLimit) {
        xr = -1e300;  // horizontal edge with the row outside
      }
    }
    if (xl > xr) continue;
    int px0 = std::max(clip.x0, int(std::ceil(std::max(xl, -1e9) - 0.5)));
    int px1 = std::min(clip.x1 - 1, int(std::floor(std::min(xr, 1e9) - 0.5)));
    for (int px = px0; px <= px1; ++px) visit(px, py);
  }
}

}  // namespace corridor
