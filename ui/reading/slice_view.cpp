#include "ui/reading/slice_view.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>
#include <vector>

namespace corridor::reading {

SliceDisplay SliceDisplay::flippedOnScreenHorizontally() const {
  SliceDisplay d = *this;
  // After an odd number of quarter turns the image's vertical axis lies horizontally on screen.
  (quarterTurns % 2 ? d.flipVertical : d.flipHorizontal) ^= true;
  return d;
}

SliceDisplay SliceDisplay::flippedOnScreenVertically() const {
  SliceDisplay d = *this;
  (quarterTurns % 2 ? d.flipHorizontal : d.flipVertical) ^= true;
  return d;
}

SliceDisplay SliceDisplay::rotatedClockwise() const {
  SliceDisplay d = *this;
  d.quarterTurns = (quarterTurns + 1) % 4;
  return d;
}

const char* toString(SliceAxis axis) {
  switch (axis) {
    case SliceAxis::Axial:
      return "axial";
    case SliceAxis::Coronal:
      return "coronal";
    case SliceAxis::Sagittal:
      return "sagittal";
  }
  return "?";
}

OrientationLabels orientationLabels(SliceAxis axis) {
  switch (axis) {
    case SliceAxis::Axial:
      return {'R', 'L', 'A', 'P'};
    case SliceAxis::Coronal:
      return {'R', 'L', 'S', 'I'};
    case SliceAxis::Sagittal:
      return {'A', 'P', 'S', 'I'};
  }
  return {'?', '?', '?', '?'};
}

WindowLevel WindowLevel::dragged(double dxPixels, double dyPixels) const {
  // One pixel of drag changes the window by 0.5 % of its width, at least 1 HU.
  const double huPerPixel = std::max(1.0, 0.005 * width);
  WindowLevel w = *this;
  w.width = std::max(1.0, width + dxPixels * huPerPixel);
  w.level = level + dyPixels * huPerPixel;
  return w;
}

uint8_t WindowLevel::grey(double hu) const {
  const double t = std::clamp((hu - (level - 0.5 * width)) / width, 0.0, 1.0);
  return uint8_t(std::lround(t * 255.0));
}

const std::array<WindowPreset, 4>& windowPresets() {
  static const std::array<WindowPreset, 4> presets{
      {{"abdomen", {400, 40}}, {"lung", {1500, -600}}, {"bone", {1800, 400}}, {"colon", {2000, -600}}}};
  return presets;
}

WindowLevel windowPreset(const std::string& name) {
  for (const WindowPreset& p : windowPresets())
    if (name == p.name) return p.window;
  throw std::invalid_argument("window preset '" + name + "': expected abdomen, lung, bone or colon");
}

OrientationLabels SliceGeometry::labels() const {
  return {patientLetter(frame, rightAxis, rightSign < 0), patientLetter(frame, rightAxis, rightSign > 0),
          patientLetter(frame, downAxis, downSign < 0), patientLetter(frame, downAxis, downSign > 0)};
}

SliceGeometry SliceGeometry::through(const Volume& volume, SliceAxis axis, const glm::dvec3& world,
                                     PatientFrame frame, const SliceDisplay& display) {
  SliceGeometry g;
  g.axis = axis;
  g.frame = frame;
  g.display = display;
  // Image right and down in LPS; RAS flips the x and y world axes.
  switch (axis) {
    case SliceAxis::Axial:  // right = patient left (+x), down = posterior (+y)
      g.normalAxis = 2, g.rightAxis = 0, g.downAxis = 1, g.rightSign = 1, g.downSign = 1;
      break;
    case SliceAxis::Coronal:  // right = patient left (+x), down = inferior (-z)
      g.normalAxis = 1, g.rightAxis = 0, g.downAxis = 2, g.rightSign = 1, g.downSign = -1;
      break;
    case SliceAxis::Sagittal:  // right = posterior (+y), down = inferior (-z)
      g.normalAxis = 0, g.rightAxis = 1, g.downAxis = 2, g.rightSign = 1, g.downSign = -1;
      break;
  }
  if (frame == PatientFrame::RAS) {
    if (g.rightAxis < 2) g.rightSign = -g.rightSign;
    if (g.downAxis < 2) g.downSign = -g.downSign;
  }
  if (display.flipHorizontal) g.rightSign = -g.rightSign;
  if (display.flipVertical) g.downSign = -g.downSign;
  for (int turn = 0; turn < ((display.quarterTurns % 4) + 4) % 4; ++turn) {
    // A quarter turn clockwise: what was at the top comes to the right, the left edge to the top.
    const int oldRight = g.rightAxis, oldDown = g.downAxis;
    const double oldRightSign = g.rightSign, oldDownSign = g.downSign;
    g.rightAxis = oldDown, g.rightSign = -oldDownSign;
    g.downAxis = oldRight, g.downSign = oldRightSign;
  }
  g.worldMin = volume.worldMin();
  g.worldMax = volume.worldMax();
  g.pixelMm = std::min(volume.spacing[g.rightAxis], volume.spacing[g.downAxis]);
  g.width = int(std::floor((g.worldMax[g.rightAxis] - g.worldMin[g.rightAxis]) / g.pixelMm + 1e-9)) + 1;
  g.height = int(std::floor((g.worldMax[g.downAxis] - g.worldMin[g.downAxis]) / g.pixelMm + 1e-9)) + 1;
  g.sliceCount = volume.dims[g.normalAxis];
  const double v = volume.voxelOf(world)[g.normalAxis];
  g.sliceIndex = std::clamp(int(std::lround(std::isfinite(v) ? v : 0.0)), 0, g.sliceCount - 1);
  return g;
}

double SliceGeometry::planeMm() const {
  const int n = normalAxis;
  const double spacing = sliceCount > 1 ? (worldMax[n] - worldMin[n]) / (sliceCount - 1) : 0.0;
  return worldMin[n] + sliceIndex * spacing;
}

glm::dvec3 SliceGeometry::rightDirection() const {
  glm::dvec3 d(0.0);
  d[rightAxis] = rightSign;
  return d;
}

glm::dvec3 SliceGeometry::downDirection() const {
  glm::dvec3 d(0.0);
  d[downAxis] = downSign;
  return d;
}

glm::dvec3 SliceGeometry::normalDirection() const {
  glm::dvec3 d(0.0);
  d[normalAxis] = 1.0;
  return d;
}

SliceGeometry SliceGeometry::stepped(int steps) const {
  SliceGeometry g = *this;
  g.sliceIndex = std::clamp(sliceIndex + steps, 0, sliceCount - 1);
  return g;
}

glm::dvec3 SliceGeometry::toWorld(const glm::dvec2& pixel) const {
  glm::dvec3 w(0.0);
  w[normalAxis] = planeMm();
  const double r = (pixel.x - 0.5) * pixelMm, d = (pixel.y - 0.5) * pixelMm;
  w[rightAxis] = rightSign > 0 ? worldMin[rightAxis] + r : worldMax[rightAxis] - r;
  w[downAxis] = downSign > 0 ? worldMin[downAxis] + d : worldMax[downAxis] - d;
  return w;
}

glm::dvec2 SliceGeometry::toPixel(const glm::dvec3& world) const {
  const double r =
      rightSign > 0 ? world[rightAxis] - worldMin[rightAxis] : worldMax[rightAxis] - world[rightAxis];
  const double d = downSign > 0 ? world[downAxis] - worldMin[downAxis] : worldMax[downAxis] - world[downAxis];
  return {r / pixelMm + 0.5, d / pixelMm + 0.5};
}

double SliceGeometry::distanceFromPlane(const glm::dvec3& world) const {
  return world[normalAxis] - planeMm();
}

bool SliceGeometry::contains(const glm::dvec2& pixel) const {
  return pixel.x >= 0 && pixel.y >= 0 && pixel.x < width && pixel.y < height;
}

Image renderSlice(const Volume& volume, const SliceGeometry& slice, const WindowLevel& window) {
  Image image;
  image.resize(slice.width, slice.height);
  const int ra = slice.rightAxis, da = slice.downAxis;
  const int nr = volume.dims[ra], nd = volume.dims[da];
  // The mapping is separable: image x moves along one voxel axis, image y along the other, so the
  // bilinear taps and weights are computed once per column and once per row.
  struct Tap {
    size_t offset0, offset1;  // sample offsets along the axis (index * stride)
    double t;                 // weight of offset1
  };
  auto strideOf = [&](int axis) {
    return axis == 0   ? size_t(1)
           : axis == 1 ? size_t(volume.dims.x)
                       : size_t(volume.dims.x) * size_t(volume.dims.y);
  };
  glm::ivec3 planeVoxel(0);
  planeVoxel[slice.normalAxis] = slice.sliceIndex;
  const int16_t* plane = volume.hu.data() + volume.index(planeVoxel.x, planeVoxel.y, planeVoxel.z);
  size_t rightStride = strideOf(ra), downStride = strideOf(da);
  // A plane whose image rows do not run along x (the sagittal view: y and z) is first gathered into
  // a contiguous copy, each sample read once: read in place, every pixel's four taps are a row or a
  // slab of the volume apart, a cache miss each (about 40x slower on a 512x512x430 scan). The values,
  // and so the image, are the same.
  std::vector<int16_t> gathered;
  if (rightStride != 1) {
    gathered.resize(size_t(nr) * size_t(nd));
    for (int d = 0; d < nd; ++d) {
      const int16_t* from = plane + size_t(d) * downStride;
      int16_t* to = gathered.data() + size_t(d) * size_t(nr);
      for (int r = 0; r < nr; ++r) to[r] = from[size_t(r) * rightStride];
    }
    plane = gathered.data();
    rightStride = 1;
    downStride = size_t(nr);
  }
  auto taps = [&](int count, int axis, int n, size_t stride, bool alongX) {
    std::vector<Tap> out(static_cast<size_t>(count));
    for (int i = 0; i < count; ++i) {
      const glm::dvec2 pixel = alongX ? glm::dvec2(i + 0.5, 0.5) : glm::dvec2(0.5, i + 0.5);
      const double f = std::clamp(volume.voxelOf(slice.toWorld(pixel))[axis], 0.0, double(n - 1));
      const int i0 = std::min(int(f), std::max(n - 2, 0)), i1 = std::min(i0 + 1, n - 1);
      out[size_t(i)] = {size_t(i0) * stride, size_t(i1) * stride, f - i0};
    }
    return out;
  };
  const std::vector<Tap> columns = taps(slice.width, ra, nr, rightStride, true),
                         rows = taps(slice.height, da, nd, downStride, false);
  const double lo = window.level - 0.5 * window.width, scale = 255.0 / window.width;
  for (int y = 0; y < slice.height; ++y) {
    const Tap& row = rows[size_t(y)];
    const int16_t* top = plane + row.offset0;
    const int16_t* bottom = plane + row.offset1;
    uint8_t* px = &image.rgba[size_t(y) * size_t(slice.width) * 4];
    for (int x = 0; x < slice.width; ++x, px += 4) {
      const Tap& col = columns[size_t(x)];
      const double t = top[col.offset0] * (1 - col.t) + top[col.offset1] * col.t;
      const double b = bottom[col.offset0] * (1 - col.t) + bottom[col.offset1] * col.t;
      const double g = std::clamp(((t * (1 - row.t) + b * row.t) - lo) * scale, 0.0, 255.0);
      px[0] = px[1] = px[2] = uint8_t(g + 0.5);
      px[3] = 255;
    }
  }
  return image;
}

std::optional<VoxelValue> voxelUnder(const Volume& volume, const SliceGeometry& slice,
                                     const glm::dvec2& pixel) {
  if (!slice.contains(pixel)) return std::nullopt;
  const glm::dvec3 v = glm::round(volume.voxelOf(slice.toWorld(pixel)));
  const glm::ivec3 voxel(v);
  for (int a = 0; a < 3; ++a)
    if (voxel[a] < 0 || voxel[a] >= volume.dims[a]) return std::nullopt;
  return VoxelValue{voxel, volume.at(voxel.x, voxel.y, voxel.z)};
}

CameraMarker cameraMarker(const SliceGeometry& slice, const glm::dvec3& position, const glm::dvec3& forward,
                          double fovDeg, double lengthMm) {
  CameraMarker m;
  m.position = slice.toPixel(position);
  m.distanceFromPlaneMm = slice.distanceFromPlane(position);
  // The view direction in image pixels (right, down), per mm of world travel.
  glm::dvec2 dir(forward[slice.rightAxis] * slice.rightSign, forward[slice.downAxis] * slice.downSign);
  const double len = glm::length(dir);
  if (len < 1e-6) return m;
  m.inPlane = true;
  dir /= len;
  const double scale = lengthMm / slice.pixelMm;
  const double half = 0.5 * fovDeg * M_PI / 180.0;
  auto rotated = [&](double a) {
    return glm::dvec2(dir.x * std::cos(a) - dir.y * std::sin(a), dir.x * std::sin(a) + dir.y * std::cos(a));
  };
  m.directionTip = m.position + dir * scale;
  // Image y grows downward, so a positive angle turns clockwise on screen: the wedge's right edge.
  m.wedgeRight = m.position + rotated(half) * scale;
  m.wedgeLeft = m.position + rotated(-half) * scale;
  return m;
}

}  // namespace corridor::reading
