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
  // The winding sign makes the half-plane test work for either vertex order.
  double area2 = 0;
  for (int i = 0; i < o.count; ++i) {
    const glm::dvec2& a = o.v[i];
    const glm::dvec2& b = o.v[(i + 1) % o.count];
    area2 += a.x * b.y - b.x * a.y;
  }
  const double orient = area2 >= 0 ? 1.0 : -1.0;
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
    } else {
      // Intersect the scanline with each edge's inner half-plane.
      for (int i = 0; i < o.count && xl <= xr; ++i) {
        const glm::dvec2& a = o.v[i];
        const glm::dvec2& b = o.v[(i + 1) % o.count];
        // Inside: orient * cross(b - a, p - a) >= -grow * |b - a|, which on this row is linear in x.
        double ex = b.x - a.x, ey = b.y - a.y;
        double len = std::sqrt(ex * ex + ey * ey);
        if (len == 0) continue;
        double cy = ex * (yc - a.y) + ey * a.x;
        double coef = -orient * ey;
        double rhs = -grow * len - orient * cy;
        if (coef > 0) {
          xl = std::max(xl, rhs / coef);
        } else if (coef < 0) {
          xr = std::min(xr, rhs / coef);
        } else if (rhs > 0) {
          xr = -1e300;  // horizontal edge with the row outside
        }
      }
    }
    if (xl > xr) continue;
    int px0 = std::max(clip.x0, int(std::ceil(std::max(xl, -1e9) - 0.5)));
    int px1 = std::min(clip.x1 - 1, int(std::floor(std::min(xr, 1e9) - 0.5)));
    for (int px = px0; px <= px1; ++px) visit(px, py);
  }
}

}  // namespace corridor
